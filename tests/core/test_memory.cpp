// keep_freed_memory(): large blocks come from the heap (and stay there when freed) instead of
// from mappings of their own that free() returns to the kernel.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdlib>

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

}  // namespace
}  // namespace mock3d
