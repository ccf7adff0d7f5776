#include "ao_fft.h"

#include <fftw3.h>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <complex>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "mock3d/core/error.h"
#include "mock3d/render/plan.h"

namespace mock3d::render {
namespace {

// FFTW's planner is not thread-safe; execution is.
std::mutex& planner_mutex() {
  static std::mutex m;
  return m;
}

// The smallest even n' >= n whose prime factors are 2, 3, 5 and 7 (fast FFTW sizes; odd ones,
// such as 2187 = 3^7, are slower for real transforms).
int nice_size(int n) {
  for (int m = std::max(n, 2) + (std::max(n, 2) % 2);; m += 2) {
    int r = m;
    for (int p : {2, 3, 5, 7})
      while (r % p == 0) r /= p;
    if (r == 1) return m;
  }
}

using FloatBuffer = HugeBuffer<float>;
using ComplexBuffer = HugeBuffer<fftwf_complex>;
using Spectrum = HugeBuffer<std::complex<float>>;

// Plans for a padded size, made once (FFTW_ESTIMATE: no measuring, the data untouched) and run
// on other buffers of the same alignment (fftwf_alloc's).
struct Plans {
  fftwf_plan forward = nullptr, inverse = nullptr;
};
Plans plans_for(int pw, int ph) {
  static std::map<std::pair<int, int>, Plans> cache;
  std::lock_guard<std::mutex> lock(planner_mutex());
  auto it = cache.find({pw, ph});
  if (it != cache.end()) return it->second;
  static const bool threads = fftwf_init_threads() != 0;
  if (threads) fftwf_plan_with_nthreads(int(std::max(1u, std::min(8u, std::thread::hardware_concurrency()))));
  const std::size_t real = std::size_t(pw) * std::size_t(ph), half = std::size_t(ph) * std::size_t(pw / 2 + 1);
  FloatBuffer r(real);
  ComplexBuffer c(half);
  Plans p;
  p.forward = fftwf_plan_dft_r2c_2d(ph, pw, r.data, c.data, FFTW_ESTIMATE);
  p.inverse = fftwf_plan_dft_c2r_2d(ph, pw, c.data, r.data, FFTW_ESTIMATE);
  if (!p.forward || !p.inverse) fail("ambient_occlusion", "FFTW could not plan a " + std::to_string(pw) + "x" + std::to_string(ph) + " transform");
  cache.emplace(std::make_pair(pw, ph), p);
  return p;
}

// The spectra of the three kernels (w o_x, w o_y, w), reversed for a correlation, for one shape.
struct KernelSpectra {
  explicit KernelSpectra(std::size_t n) : kx(n), ky(n), kw(n) {}
  Spectrum kx, ky, kw;
};
const KernelSpectra& kernels_for(int pw, int ph, int M, int s, bool gaussian) {
  static std::map<std::tuple<int, int, int, int, bool>, std::unique_ptr<KernelSpectra>> cache;
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{pw, ph, M, s, gaussian}];
  if (slot) return *slot;
  const Plans plans = plans_for(pw, ph);
  const std::size_t real = std::size_t(pw) * std::size_t(ph), half = std::size_t(ph) * std::size_t(pw / 2 + 1);
  FloatBuffer r(real);
  slot = std::make_unique<KernelSpectra>(half);
  auto spectrum = [&](int which, Spectrum& to) {
    std::fill(r.data, r.data + real, 0.0f);
    const double sigma = std::max(double(M) * 0.5, 0.5);
    for (int j = -M; j <= M; ++j)
      for (int i = -M; i <= M; ++i) {
        if (i == 0 && j == 0) continue;
        const double w = gaussian ? std::exp(-double(i * i + j * j) / (2.0 * sigma * sigma)) : 1.0;
        const double len = std::sqrt(double(i * i + j * j));
        const double k = which == 0 ? w * i / len : which == 1 ? w * -j / len : w;
        // Reversed: the tap for offset d sits at -d (mod the padded size).
        const int x = ((-i * s) % pw + pw) % pw, y = ((-j * s) % ph + ph) % ph;
        r.data[std::size_t(y) * std::size_t(pw) + std::size_t(x)] = float(k);
      }
    fftwf_execute_dft_r2c(plans.forward, r.data, reinterpret_cast<fftwf_complex*>(to.data));
  };
  spectrum(0, slot->kx);
  spectrum(1, slot->ky);
  spectrum(2, slot->kw);
  return *slot;
}

}  // namespace

bool ambient_occlusion_by_fft(const Layer& layer, int w, int h, bool software_device) {
  return software_device && layer.ao.method == AoMethod::Normals &&
         ao_fft_applies(w, h, layer.ao.radius, layer.ao.spacing * std::max(w, h));
}

bool ao_fft_applies(int width, int height, int radius, double spacing_px) {
  const double s = std::round(spacing_px);
  return s >= 1.0 && std::fabs(spacing_px - s) <= 1e-4 && radius >= 1 && double(width) * double(height) >= 64.0 * 64.0 &&
         double(radius) * s < 4096.0;
}

void ao_by_fft(const float* aux, int w, int h, int M, int s, bool gaussian, float* out) {
  const int reach = M * s;  // the window's half-width in texels: padding this much keeps every sum from wrapping
  const int pw = nice_size(w + reach), ph = nice_size(h + reach);
  const std::size_t real = std::size_t(pw) * std::size_t(ph), half = std::size_t(ph) * std::size_t(pw / 2 + 1);
  const Plans plans = plans_for(pw, ph);
  const KernelSpectra& k = kernels_for(pw, ph, M, s, gaussian);

  // The fields m n_x, m n_y and m, zero beyond the image.
  FloatBuffer field(real);
  ComplexBuffer fx(half), fy(half), fm(half);
  auto forward = [&](int which, ComplexBuffer& to) {
    std::fill(field.data, field.data + real, 0.0f);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const float* a = &aux[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 4];
        const float m = a[0] > 0.0f ? 1.0f : 0.0f;
        field.data[std::size_t(y) * std::size_t(pw) + std::size_t(x)] = which == 0 ? m * a[2] : which == 1 ? m * a[3] : m;
      }
    fftwf_execute_dft_r2c(plans.forward, field.data, to.data);
  };
  forward(0, fx);
  forward(1, fy);
  forward(2, fm);

  // The four correlations, each a product of spectra and an inverse transform.
  const auto* X = reinterpret_cast<const std::complex<float>*>(fx.data);
  const auto* Y = reinterpret_cast<const std::complex<float>*>(fy.data);
  const auto* Mm = reinterpret_cast<const std::complex<float>*>(fm.data);
  ComplexBuffer product(half);
  auto* P = reinterpret_cast<std::complex<float>*>(product.data);
  HugeBuffer<float> along(std::size_t(w) * std::size_t(h) * 4);  // (n.o term, m o_x, m o_y, m w) per texel
  auto inverse = [&](int slot) {
    fftwf_execute_dft_c2r(plans.inverse, product.data, field.data);
    const float norm = 1.0f / float(real);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        along[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 4 + std::size_t(slot)] =
            field.data[std::size_t(y) * std::size_t(pw) + std::size_t(x)] * norm;
  };
  const std::complex<float>*KX = k.kx.data, *KY = k.ky.data, *KW = k.kw.data;
  for (std::size_t i = 0; i < half; ++i) P[i] = X[i] * KX[i] + Y[i] * KY[i];
  inverse(0);
  for (std::size_t i = 0; i < half; ++i) P[i] = Mm[i] * KX[i];
  inverse(1);
  for (std::size_t i = 0; i < half; ++i) P[i] = Mm[i] * KY[i];
  inverse(2);
  for (std::size_t i = 0; i < half; ++i) P[i] = Mm[i] * KW[i];
  inverse(3);

  for (std::size_t p = 0; p < std::size_t(w) * std::size_t(h); ++p) {
    const float* a = &aux[p * 4];
    out[p] = 0.0f;
    if (!(a[0] > 0.0f)) continue;
    const float* c = &along[p * 4];
    // No sample inside D: wsum is 0 up to round-off, while one sample weighs at least 1 (uniform)
    // or exp(-4) (the Gaussian's corner, sigma = M / 2).
    const float wsum = c[3];
    if (!(wsum > 0.5f * (gaussian ? std::exp(-4.0f) : 1.0f))) continue;
    out[p] = (c[0] - a[2] * c[1] - a[3] * c[2]) / wsum;
  }
}

}  // namespace mock3d::render
