#pragma once
// Process-wide memory policy for applications that render.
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

/// The memory the machine can give this process now (MemAvailable of /proc/meminfo), in bytes;
/// 0 when it cannot be read.
unsigned long long available_memory_bytes();

/// "12.3 GB": bytes in decimal gigabytes with one decimal, for the memory refusals.
std::string format_gigabytes(unsigned long long bytes);

}  // namespace mock3d
