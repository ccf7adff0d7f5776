// The DCT (Fourier) Poisson solver for full rectangles.
#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <vector>

#include "mock3d/core/error.h"
#include "solver_common.h"

namespace mock3d::modeling {

namespace {

// FFTW's planner is not thread-safe; execution is.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

// Transforms `a` (h rows of w) in place by the 2D real-to-real transform `kind` on both axes.
void transform(double* a, int w, int h, fftw_r2r_kind kind) {
  fftw_plan plan;
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    plan = fftw_plan_r2r_2d(h, w, a, a, kind, kind, FFTW_ESTIMATE);
  }
  if (!plan) fail("integrate_dct", "FFTW could not plan a " + std::to_string(w) + "x" + std::to_string(h) + " DCT");
  fftw_execute(plan);
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  fftw_destroy_plan(plan);
}

}  // namespace

Integration integrate_dct(const Image& field, const Image& coverage) {
  const detail::GridProblem p = detail::make_problem(field, coverage, "integrate_dct");
  if (!p.full_rectangle)
    fail("integrate_dct", std::to_string(field.pixel_count() - p.domain_pixels) +
                              " pixel(s) lie outside the domain; the DCT solver needs the whole rectangle "
                              "(use the multigrid, cg or direct solver for masked domains)");
  const detail::Vec b = detail::divergence(p, p.wx, p.wy);
  const int w = p.w, h = p.h;
  detail::Vec a(std::size_t(w) * std::size_t(h));  // large blocks are 2 MiB aligned, small ones 16 bytes
  for (int v = 0; v < h; ++v) std::copy_n(b.begin() + std::ptrdiff_t(p.index(0, v)), w, a.begin() + std::ptrdiff_t(v) * w);
  // DCT-II diagonalises the Neumann graph Laplacian of a path of n nodes: eigenvalues
  // 2 - 2 cos(pi k / n). REDFT01 inverts REDFT10 up to a factor 2n per axis.
  transform(a.data(), w, h, FFTW_REDFT10);
  const double pi = std::acos(-1.0);
  std::vector<double> lx(static_cast<std::size_t>(w)), ly(static_cast<std::size_t>(h));
  for (int j = 0; j < w; ++j) lx[std::size_t(j)] = 2.0 - 2.0 * std::cos(pi * j / w);
  for (int k = 0; k < h; ++k) ly[std::size_t(k)] = 2.0 - 2.0 * std::cos(pi * k / h);
  const double scale = 1.0 / (4.0 * double(w) * double(h));  // and the inverse's normalisation
  for (int k = 0; k < h; ++k) {
    double* row = a.data() + std::size_t(k) * std::size_t(w);
    for (int j = 0; j < w; ++j) row[j] = (j == 0 && k == 0) ? 0.0 : row[j] * scale / (lx[std::size_t(j)] + ly[std::size_t(k)]);
  }
  transform(a.data(), w, h, FFTW_REDFT01);
  detail::Vec x(p.size(), 0.0);
  for (int v = 0; v < h; ++v) std::copy_n(a.begin() + std::ptrdiff_t(v) * w, w, x.begin() + std::ptrdiff_t(p.index(0, v)));
  Integration out = detail::finish(p, x, b, "dct");
  out.report.iterations = out.report.inner_iterations = 1;
  out.report.converged = true;
  return out;
}

}  // namespace mock3d::modeling
