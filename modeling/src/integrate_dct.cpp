// The DCT (Fourier) Poisson solver for full rectangles.
#include <fftw3.h>

#include <cmath>
#include <mutex>

#include "mock3d/core/error.h"
#include "solver_common.h"

namespace mock3d::modeling {

namespace detail {

Integration finish(const GridProblem& p, detail::Vec& x, const detail::Vec& b, const std::string& solver) {
  Integration out;
  out.report.solver = solver;
  out.report.components = p.components;
  out.report.relative_residual = relative_residual(p, p.wx, p.wy, x, b);
  remove_component_means(p, x);
  out.height = to_image(p, x);
  return out;
}

}  // namespace detail

namespace {

// FFTW's planner is not thread-safe; execution is.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

struct FftwBuffer {
  double* data;
  explicit FftwBuffer(std::size_t n) : data(static_cast<double*>(fftw_malloc(sizeof(double) * n))) {
    if (!data) throw std::bad_alloc();
  }
  ~FftwBuffer() { fftw_free(data); }
  FftwBuffer(const FftwBuffer&) = delete;
  FftwBuffer& operator=(const FftwBuffer&) = delete;
};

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
  FftwBuffer a(std::size_t(w) * std::size_t(h));
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) a.data[std::size_t(v) * std::size_t(w) + std::size_t(u)] = b[p.index(u, v)];
  // DCT-II diagonalises the Neumann graph Laplacian of a path of n nodes: eigenvalues
  // 2 - 2 cos(pi k / n). REDFT01 inverts REDFT10 up to a factor 2n per axis.
  transform(a.data, w, h, FFTW_REDFT10);
  const double pi = std::acos(-1.0);
  for (int k = 0; k < h; ++k)
    for (int j = 0; j < w; ++j) {
      const double lambda = (2.0 - 2.0 * std::cos(pi * j / w)) + (2.0 - 2.0 * std::cos(pi * k / h));
      double& c = a.data[std::size_t(k) * std::size_t(w) + std::size_t(j)];
      c = (j == 0 && k == 0) ? 0.0 : c / lambda;
    }
  transform(a.data, w, h, FFTW_REDFT01);
  const double scale = 1.0 / (4.0 * double(w) * double(h));
  detail::Vec x(p.size(), 0.0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) x[p.index(u, v)] = a.data[std::size_t(v) * std::size_t(w) + std::size_t(u)] * scale;
  Integration out = detail::finish(p, x, b, "dct");
  out.report.iterations = out.report.inner_iterations = 1;
  out.report.converged = true;
  return out;
}

}  // namespace mock3d::modeling
