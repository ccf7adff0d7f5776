#include "mock3d/core/memory.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>

#include "mock3d/core/error.h"

#include <cstddef>  // defines __GLIBC__ (through <features.h>) where the C library is glibc
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace mock3d {

bool keep_freed_memory() {
#if defined(__GLIBC__)
  // Serve blocks up to 1 GB from the heap rather than from their own mappings (which free()
  // unmaps), and never trim the heap's top back to the kernel (-1 turns trimming off).
  const bool mmap_ok = mallopt(M_MMAP_THRESHOLD, 1 << 30) == 1;
  const bool trim_ok = mallopt(M_TRIM_THRESHOLD, -1) == 1;
  // One arena for every thread: the sketch solver's worker threads would otherwise allocate from
  // arenas of their own, whose heaps are mapped afresh (and trimmed) outside these rules.
  const bool arena_ok = mallopt(M_ARENA_MAX, 1) == 1;
  return mmap_ok && trim_ok && arena_ok;
#else
  return false;
#endif
}

bool back_heap_with_huge_pages(std::size_t bytes) {
#if defined(__GLIBC__) && defined(__linux__) && defined(MADV_HUGEPAGE)
  // Only where the kernel gives transparent huge pages on request: with "always" it already does,
  // with "never" it will not.
  std::FILE* f = std::fopen("/sys/kernel/mm/transparent_hugepage/enabled", "r");
  if (!f) return false;
  char mode[128] = {};
  const bool read = std::fgets(mode, sizeof mode, f) != nullptr;
  std::fclose(f);
  if (!read || !std::strstr(mode, "[madvise]")) return false;
  constexpr std::size_t huge = std::size_t(2) << 20;
  if (bytes < 2 * huge) return false;
  void* raw = std::malloc(bytes);
  if (!raw) return false;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(raw) + huge - 1) / huge * huge;
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(raw) + bytes) / huge * huge;
  const bool ok = end > begin && madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) == 0;
  std::free(raw);  // stays mapped in the heap (keep_freed_memory), marked for huge pages
  return ok;
#else
  (void)bytes;
  return false;
#endif
}

bool huge_pages_wanted() {
  const char* e = std::getenv("MOCK3D_HUGE_PAGES");
  if (!e || !*e) return true;
  const std::string v = e;
  if (v != "0" && v != "1") fail("MOCK3D_HUGE_PAGES", "\"" + v + "\" is not 0 or 1 (or unset it)");
  return v == "1";
}

void* allocate_huge_block(std::size_t bytes) {
  constexpr std::size_t huge = std::size_t(2) << 20;
  constexpr std::size_t header = sizeof(void*);  // the malloc block's start, just below the aligned one
  if (bytes > SIZE_MAX / 2) throw std::bad_alloc();
  const std::size_t rounded = (std::max<std::size_t>(bytes, 1) + huge - 1) / huge * huge;
  void* raw = std::malloc(rounded + huge + header);
  if (!raw) throw std::bad_alloc();
  const std::uintptr_t at = (reinterpret_cast<std::uintptr_t>(raw) + header + huge - 1) / huge * huge;
  void* block = reinterpret_cast<void*>(at);
  static_cast<void**>(block)[-1] = raw;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(block, rounded, MADV_HUGEPAGE);
#endif
  return block;
}

void free_huge_block(void* block) noexcept {
  if (block) std::free(static_cast<void**>(block)[-1]);
}

unsigned long long available_memory_bytes() {
  std::FILE* f = std::fopen("/proc/meminfo", "r");
  if (!f) return 0;
  char line[256];
  unsigned long long kb = 0;
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "MemAvailable: %llu kB", &kb) == 1) break;
  std::fclose(f);
  return kb * 1024ull;
}

std::string format_gigabytes(unsigned long long bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f GB", double(bytes) / 1e9);
  return b;
}

}  // namespace mock3d
