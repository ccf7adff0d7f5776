#pragma once
// Process-wide memory policy for applications that render.
#include <cstddef>
#include <string>

namespace mock3d {

/// Keeps large freed blocks in the process's heap instead of handing them back to the kernel,
/// so that buffers allocated again at the same sizes (copies of images, the GL driver's textures
/// and render targets for the next scene or frame) reuse pages that are already mapped. The
/// first touch of a fresh page is a page fault, and on virtual machines a slow one: ~10 µs per
/// 4 KiB page measured here, 170 ms for one 64 MB RGBA32F target at 2048^2, which made page
/// faults most of a cold 2048^2 render. The price: memory a process has used stays with it
/// until it exits. Call once, early in main(); calling again is harmless. Returns false where the
/// C library offers no such control (the policy is then the library's default).
bool keep_freed_memory();

/// After keep_freed_memory(): reserves `bytes` of the heap (address space only) and marks it for
/// transparent huge pages, where Linux gives them only on request ("madvise", Debian's default),
/// so that the blocks later carved out of it fault in 2 MiB at a time instead of 4 KiB. Returns
/// false where that does not apply (other modes, other C libraries) or failed.
bool back_heap_with_huge_pages(std::size_t bytes);

/// MOCK3D_HUGE_PAGES: unset, empty or 1 for back_heap_with_huge_pages, 0 against; throws
/// mock3d::Error naming it for any other value.
bool huge_pages_wanted();

/// A block of at least `bytes`, aligned to 2 MiB and marked for transparent huge pages where
/// Linux offers them (madvise), for the big per-pixel buffers whose first touches would
/// otherwise cost more than the arithmetic on them; throws std::bad_alloc. Free it with
/// free_huge_block. It is carved out of an ordinary malloc block rather than taken from
/// aligned_alloc: glibc 2.36 (Debian 12) seldom hands freed chunks back out to later aligned
/// requests, so a process that solved a 1 MP Poisson problem again and again grew its heap by
/// ~80 MB per solve and faulted every one of those pages in afresh (measured here; ~30% of the
/// solve's time).
void* allocate_huge_block(std::size_t bytes);
/// Frees a block of allocate_huge_block (null: nothing).
void free_huge_block(void* block) noexcept;

/// The memory the machine can give this process now (MemAvailable of /proc/meminfo), in bytes;
/// 0 when it cannot be read.
unsigned long long available_memory_bytes();

/// "12.3 GB": bytes in decimal gigabytes with one decimal, for the memory refusals.
std::string format_gigabytes(unsigned long long bytes);

}  // namespace mock3d
