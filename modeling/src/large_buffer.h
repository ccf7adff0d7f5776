#pragma once
// Storage for the solvers' big per-pixel vectors (internal header).
//
// A 2048 x 2048 solve allocates ~30 vectors of 32 MiB. With 4 KiB pages every first touch is a
// page fault, which costs more than the arithmetic; this allocator aligns blocks of 4 MiB and
// more to 2 MiB and asks Linux for transparent huge pages (madvise), which makes first touches
// ~20x cheaper where THP is in "madvise" mode and changes nothing elsewhere.
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace mock3d::modeling::detail {

template <class T>
struct LargeAllocator {
  using value_type = T;
  LargeAllocator() = default;
  template <class U>
  LargeAllocator(const LargeAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    constexpr std::size_t huge = std::size_t(2) << 20;
    if (bytes < 2 * huge) {
      void* p = std::malloc(bytes ? bytes : 1);
      if (!p) throw std::bad_alloc();
      return static_cast<T*>(p);
    }
    const std::size_t rounded = (bytes + huge - 1) / huge * huge;
    void* p = std::aligned_alloc(huge, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) noexcept { std::free(p); }
  template <class U>
  bool operator==(const LargeAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const LargeAllocator<U>&) const noexcept { return false; }
};

/// A per-pixel vector of the solvers.
template <class T>
using Buffer = std::vector<T, LargeAllocator<T>>;
using Vec = Buffer<double>;

}  // namespace mock3d::modeling::detail
