// keep_freed_memory(): large blocks come from the heap (and stay there when freed) instead of
// from mappings of their own that free() returns to the kernel; the heap marked for huge pages.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "mock3d/core/error.h"
#include "mock3d/core/memory.h"
#include "support/test_support.h"
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace mock3d {
namespace {

TEST(Memory, LargeBlocksComeFromTheHeapOnceFreedMemoryIsKept) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer replaces malloc: glibc's mallopt has no say (make test-asan)";
#elif defined(__GLIBC__)
  ASSERT_TRUE(keep_freed_memory());
  const std::size_t bytes = std::size_t(64) << 20;  // one 2048^2 RGBA32F image
  const std::size_t mapped_before = mallinfo2().hblkhd;
  void* block = std::malloc(bytes);
  ASSERT_NE(block, nullptr);
  EXPECT_EQ(mallinfo2().hblkhd, mapped_before) << "a 64 MB block got a mapping of its own";
  std::free(block);
  EXPECT_TRUE(keep_freed_memory()) << "calling again is harmless";
#else
  GTEST_SKIP() << "not glibc: the C library's default policy applies";
#endif
}

// allocate_huge_block: 2 MiB aligned, the whole size writable, and freed blocks reused. A
// solver's round of buffers (several sizes, freed in another order than allocated, small blocks
// between them) repeated 30 times must not grow the heap past what the first rounds took: with
// glibc 2.36's aligned_alloc it grew by about a round per round.
TEST(Memory, HugeBlocksAreAlignedAndTheirMemoryIsReused) {
  constexpr std::size_t huge = std::size_t(2) << 20;
  for (std::size_t bytes : {std::size_t(1), huge - 1, huge, 5 * huge + 3}) {
    unsigned char* p = static_cast<unsigned char*>(allocate_huge_block(bytes));
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % huge, 0u) << bytes;
    std::memset(p, 0xab, bytes);
    EXPECT_EQ(p[bytes - 1], 0xab);
    free_huge_block(p);
  }
  free_huge_block(nullptr);
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer replaces malloc: the heap's size is its own";
#elif defined(__GLIBC__)
  ASSERT_TRUE(keep_freed_memory());
  auto round = [] {
    std::vector<void*> big, small;
    for (std::size_t mb : {8, 8, 9, 4, 8, 17, 8, 4}) {
      big.push_back(allocate_huge_block(mb << 20));
      std::memset(big.back(), 1, std::size_t(64) << 10);
      small.push_back(std::malloc(std::size_t(300) << 10));
    }
    for (std::size_t k = 0; k < big.size(); k += 2) free_huge_block(big[k]);
    for (std::size_t k = 1; k < big.size(); k += 2) free_huge_block(big[k]);
    for (void* s : small) std::free(s);
  };
  for (int r = 0; r < 3; ++r) round();
  const std::size_t heap = mallinfo2().arena;
  for (int r = 0; r < 30; ++r) round();
  EXPECT_LE(mallinfo2().arena, heap + (std::size_t(8) << 20)) << "the heap grew from " << heap << " bytes";
#else
  GTEST_SKIP() << "not glibc: the C library's default policy applies";
#endif
}

// The VmFlags of the mapping that holds address `a` (/proc/self/smaps), empty when none does.
std::string vm_flags_at(const void* a) {
  std::ifstream smaps("/proc/self/smaps");
  const std::uintptr_t at = reinterpret_cast<std::uintptr_t>(a);
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    unsigned long long lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (line.find(':') > line.find(' ') && head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = at >= lo && at < hi;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      return line;
    }
  }
  return "";
}

std::string thp_mode() {
  std::ifstream f("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  std::getline(f, mode);
  return mode;
}

// back_heap_with_huge_pages: where the kernel gives transparent huge pages on request, a block the
// heap serves afterwards lies in a mapping advised for them (VmFlags "hg"); elsewhere it declines.
TEST(Memory, TheHeapIsMarkedForHugePagesWhereTheKernelGivesThemOnRequest) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer replaces malloc: the heap is its own";
#elif defined(__GLIBC__) && defined(__linux__)
  ASSERT_TRUE(keep_freed_memory());
  EXPECT_FALSE(back_heap_with_huge_pages(std::size_t(1) << 20)) << "less than two huge pages";
  const bool marked = back_heap_with_huge_pages(std::size_t(64) << 20);
  if (thp_mode().find("[madvise]") == std::string::npos) {
    EXPECT_FALSE(marked);
    GTEST_SKIP() << "transparent huge pages are \"" << thp_mode() << "\" here: nothing to ask for";
  }
  ASSERT_TRUE(marked);
  const std::size_t bytes = std::size_t(16) << 20;  // a 1 MP RGBA32F image
  unsigned char* p = static_cast<unsigned char*>(std::malloc(bytes));
  ASSERT_NE(p, nullptr);
  std::memset(p, 1, bytes);
  const std::string flags = vm_flags_at(p + bytes / 2);
  EXPECT_NE((flags + " ").find(" hg "), std::string::npos) << "the block's mapping: " << flags;
  std::free(p);
#else
  GTEST_SKIP() << "not glibc on Linux: the C library's default policy applies";
#endif
}

TEST(Memory, HugePagesAreWantedUnlessMock3dHugePagesIsZero) {
  for (const auto& [value, wanted] : std::vector<std::pair<const char*, bool>>{{nullptr, true}, {"", true}, {"1", true}, {"0", false}}) {
    test::ScopedEnv env("MOCK3D_HUGE_PAGES", value);
    EXPECT_EQ(huge_pages_wanted(), wanted) << "\"" << (value ? value : "(unset)") << "\"";
  }
  test::ScopedEnv env("MOCK3D_HUGE_PAGES", "yes");
  try {
    huge_pages_wanted();
    ADD_FAILURE() << "\"yes\" was taken";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("MOCK3D_HUGE_PAGES: \"yes\" is not 0 or 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mock3d
