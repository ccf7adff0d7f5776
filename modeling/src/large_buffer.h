#pragma once
// Storage for the solvers' big per-pixel vectors (internal header).
//
// A 2048 x 2048 solve allocates ~30 vectors of 32 MiB. With 4 KiB pages every first touch is a
// page fault, which costs more than the arithmetic; blocks of 4 MiB and more come from
// allocate_huge_block (2 MiB aligned, transparent huge pages where Linux has them in "madvise"
// mode: first touches ~20x cheaper), smaller ones from malloc.
#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#include "mock3d/core/memory.h"

namespace mock3d::modeling::detail {

template <class T>
struct LargeAllocator {
  using value_type = T;
  LargeAllocator() = default;
  template <class U>
  LargeAllocator(const LargeAllocator<U>&) noexcept {}

  static constexpr std::size_t kHugeFrom = std::size_t(4) << 20;  ///< bytes from which blocks are huge
  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_alloc();
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= kHugeFrom) return static_cast<T*>(allocate_huge_block(bytes));
    void* p = std::malloc(bytes ? bytes : 1);
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) >= kHugeFrom) free_huge_block(p);
    else std::free(p);
  }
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
