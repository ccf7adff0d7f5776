// keep_freed_memory(): large blocks come from the heap (and stay there when freed) instead of
// from mappings of their own that free() returns to the kernel.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "mock3d/core/memory.h"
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

}  // namespace
}  // namespace mock3d
