#pragma once
// Ambient occlusion by FFT (the "ambient_occlusion" pass's other method, same result): the
// kernel of SPEC §3 / effects.glsl's ao_mean is, where the sample spacing is a whole number of
// pixels, a sum of correlations of the decoded fields with fixed kernels,
//
//   sum(p)  = sum_d w(d) m(p+d) (n(p+d) - n(p)) . o(d)
//           = (m n_x * w o_x)(p) + (m n_y * w o_y)(p) - n_x(p) (m * w o_x)(p) - n_y(p) (m * w o_y)(p),
//   wsum(p) = (m * w)(p),           A(p) = sum / wsum (0 where wsum = 0 or p is outside D),
//
// m the domain's indicator (coverage > 0), d = s (i, j) over the (2M + 1)^2 window without its
// centre, o(d) = (i, -j) / |(i, j)| (texel rows grow downward), w(d) 1 or the Gaussian of
// sigma = M / 2. Samples beyond the image count as outside. Each correlation is a product of
// spectra (FFTW, single precision, zero-padded so nothing wraps), so the cost does not depend on
// M: 3 forward and 4 inverse transforms of the padded image, the kernels' spectra cached.
#include <cstddef>

#include "mock3d/core/memory.h"

namespace mock3d::render {

// Buffers of n T, 2 MiB aligned (which also satisfies FFTW's SIMD alignment) and in transparent
// huge pages where Linux offers them: a one-shot render at 1 MP touches ~80 MB here, and with
// 4 KiB pages the first touches cost more than the transforms.
template <class T>
struct HugeBuffer {
  T* data = nullptr;
  explicit HugeBuffer(std::size_t n) : data(static_cast<T*>(allocate_huge_block(n * sizeof(T)))) {}
  ~HugeBuffer() { free_huge_block(data); }
  HugeBuffer(const HugeBuffer&) = delete;
  HugeBuffer& operator=(const HugeBuffer&) = delete;
  T& operator[](std::size_t i) { return data[i]; }
};

/// True when ao_by_fft computes what ao.frag computes: the spacing a whole number of pixels
/// (within 1e-4), and the image large enough to be worth it.
bool ao_fft_applies(int width, int height, int radius, double spacing_px);

/// A for every texel of `aux` (RGBA: coverage, n_z, n_x, n_y; width x height, texel rows as
/// OpenGL numbers them) into `out` (width x height floats).
void ao_by_fft(const float* aux, int width, int height, int radius, int spacing_px, bool gaussian, float* out);

}  // namespace mock3d::render
