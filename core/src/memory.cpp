#include "mock3d/core/memory.h"

#include <cstdio>

#include <cstddef>  // defines __GLIBC__ (through <features.h>) where the C library is glibc
#if defined(__GLIBC__)
#include <malloc.h>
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
