// The DCT (Fourier) Poisson solver for full rectangles.
#include <fftw3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <map>
#include <mutex>
#include <tuple>
#include <vector>

#include "mock3d/core/error.h"
#include "mock3d/modeling/poisson.h"
#include "grid_problem.h"
#include "parallel.h"

namespace mock3d::modeling {

namespace {

// FFTW's planner is not thread-safe; execution is.
std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

// A plan for `rows` contiguous 1D transforms of length `len` and kind `kind`, in place, using
// parallel_chunks' threads; cached by shape. FFTW_ESTIMATE plans in about a millisecond and
// leaves the data alone; for rows it is as fast as a measured plan (a 2D plan's strided columns
// are not, which is why the 2D transform goes rows, transpose, rows). Executed on other arrays of
// the same alignment (fftw_execute_r2r); `a` is planned on when no cached plan fits it.
void transform_rows(double* a, int len, int rows, fftw_r2r_kind kind) {
  struct Key {
    int len, rows, kind, alignment;
    bool operator<(const Key& o) const {
      return std::tie(len, rows, kind, alignment) < std::tie(o.len, o.rows, o.kind, o.alignment);
    }
  };
  static std::map<Key, fftw_plan> plans;
  fftw_plan plan = nullptr;
  {
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    static const bool threads = fftw_init_threads() != 0;
    const Key key{len, rows, int(kind), fftw_alignment_of(a)};
    auto it = plans.find(key);
    if (it == plans.end()) {
      if (threads) fftw_plan_with_nthreads(detail::parallel_chunks(rows, len));
      plan = fftw_plan_many_r2r(1, &len, rows, a, nullptr, 1, len, a, nullptr, 1, len, &kind, FFTW_ESTIMATE);
      if (!plan) fail("integrate_dct", "FFTW could not plan " + std::to_string(rows) + " transforms of length " + std::to_string(len));
      it = plans.emplace(key, plan).first;
    }
    plan = it->second;
  }
  fftw_execute_r2r(plan, a, a);
}

// out (w rows of h) = the transpose of in (h rows of w), in cache-sized blocks.
void transpose(const double* in, double* out, int w, int h) {
  constexpr int B = 32;
  detail::parallel_rows((h + B - 1) / B, (long long)w * B, [&](int, int b0, int b1) {
    for (int y0 = b0 * B; y0 < std::min(h, b1 * B); y0 += B)
      for (int x0 = 0; x0 < w; x0 += B)
        for (int y = y0; y < std::min(h, y0 + B); ++y)
          for (int x = x0; x < std::min(w, x0 + B); ++x) out[std::size_t(x) * std::size_t(h) + std::size_t(y)] = in[std::size_t(y) * std::size_t(w) + std::size_t(x)];
  });
}

}  // namespace

namespace {

// The grid problem's numbers for a full rectangle without building it (grid_problem.h): the
// right-hand side b = D^T g with unit weights, in the order divergence() adds, unpadded. Refuses
// what make_problem refuses; false when some pixel lies outside D.
bool full_rectangle_rhs(const Image& field, const Image& coverage, detail::Vec& b) {
  if (field.empty() || field.channels < 2 || coverage.channels < 1 || coverage.width != field.width ||
      coverage.height != field.height)
    return false;  // make_problem says what is wrong
  const int w = field.width, h = field.height;
  const double px = 1.0 / double(std::max(w, h));
  constexpr int kBlocks = 16;
  long long bad[kBlocks];
  std::fill(std::begin(bad), std::end(bad), -1LL);
  bool outside[kBlocks] = {};
  b.resize(std::size_t(w) * std::size_t(h));
  detail::parallel_blocks(h, w, kBlocks, [&](int block, int v0, int v1) {
    for (int v = v0; v < v1; ++v)
      for (int u = 0; u < w; ++u) {
        if (!(coverage.at(u, v, 0) > 0.0f)) outside[block] = true;
        if (!std::isfinite(field.at(u, v, 0)) || !std::isfinite(field.at(u, v, 1))) {
          if (bad[block] < 0) bad[block] = (long long)v * w + u;
          continue;
        }
        // Edge targets as build_edges makes them: east and south of (u, v), and of its neighbours.
        const double fx = u + 1 < w ? 0.5 * px * (double(field.at(u, v, 0)) + double(field.at(u + 1, v, 0))) : 0.0;
        const double fy = v + 1 < h ? -0.5 * px * (double(field.at(u, v, 1)) + double(field.at(u, v + 1, 1))) : 0.0;
        const double left = u > 0 ? 0.5 * px * (double(field.at(u - 1, v, 0)) + double(field.at(u, v, 0))) : 0.0;
        const double up = v > 0 ? -0.5 * px * (double(field.at(u, v - 1, 1)) + double(field.at(u, v, 1))) : 0.0;
        b[std::size_t(v) * std::size_t(w) + std::size_t(u)] = (up + left) - (fx + fy);
      }
  });
  for (int k = 0; k < kBlocks; ++k)
    if (outside[k]) return false;
  for (int k = 0; k < kBlocks; ++k)
    if (bad[k] >= 0)
      fail("integrate_dct", "field pixel (" + std::to_string(bad[k] % w) + ", " + std::to_string(bad[k] / w) +
                                ") inside the domain is not finite");
  return true;
}

// ||b - L x|| / ||b|| for the full rectangle's Neumann Laplacian (relative_residual), unpadded.
double full_rectangle_residual(const detail::Vec& x, const detail::Vec& b, int w, int h) {
  return detail::residual_ratio(detail::parallel_sum<3>(h, w, [&](int v0, int v1) {
    std::array<double, 3> q{};  // |b - L x|^2, |b|^2, |L x|^2
    for (int v = v0; v < v1; ++v)
      for (int u = 0; u < w; ++u) {
        const std::size_t i = std::size_t(v) * std::size_t(w) + std::size_t(u);
        const double e = u + 1 < w ? 1.0 : 0.0, we = u > 0 ? 1.0 : 0.0, so = v + 1 < h ? 1.0 : 0.0, n = v > 0 ? 1.0 : 0.0;
        const double xe = e > 0 ? x[i + 1] : 0.0, xw = we > 0 ? x[i - 1] : 0.0;
        const double xs = so > 0 ? x[i + std::size_t(w)] : 0.0, xn = n > 0 ? x[i - std::size_t(w)] : 0.0;
        const double ax = (e + we + so + n) * x[i] - e * xe - we * xw - so * xs - n * xn;
        q[0] += (b[i] - ax) * (b[i] - ax);
        q[1] += b[i] * b[i];
        q[2] += ax * ax;
      }
    return q;
  }));
}

}  // namespace

Integration integrate_dct(const Image& field, const Image& coverage) {
  // The full rectangle needs no padded problem: b straight from the field, the DCT, then the
  // residual and the mean straight from the solution (the same numbers, without ~60 MB of
  // arrays at 1 MP).
  detail::Vec a;
  if (!full_rectangle_rhs(field, coverage, a)) {
    const detail::GridProblem p = detail::make_problem(field, coverage, "integrate_dct");  // says what is wrong
    fail("integrate_dct", std::to_string(field.pixel_count() - p.domain_pixels) +
                              " pixel(s) lie outside the domain; the DCT solver needs the whole rectangle "
                              "(use the multigrid, cg or direct solver for masked domains)");
  }
  const int w = field.width, h = field.height;
  const detail::Vec b = a;
  // DCT-II diagonalises the Neumann graph Laplacian of a path of n nodes: eigenvalues
  // 2 - 2 cos(pi k / n). REDFT01 inverts REDFT10 up to a factor 2n per axis. The 2D transform
  // runs along rows, transposes, and runs along rows again (transform_rows).
  transform_rows(a.data(), w, h, FFTW_REDFT10);  // along x
  detail::Vec t(a.size());
  transpose(a.data(), t.data(), w, h);             // t: w rows (x frequency j) of h
  transform_rows(t.data(), h, w, FFTW_REDFT10);  // along y
  const double pi = std::acos(-1.0);
  std::vector<double> lx(static_cast<std::size_t>(w)), ly(static_cast<std::size_t>(h));
  for (int j = 0; j < w; ++j) lx[std::size_t(j)] = 2.0 - 2.0 * std::cos(pi * j / w);
  for (int k = 0; k < h; ++k) ly[std::size_t(k)] = 2.0 - 2.0 * std::cos(pi * k / h);
  const double scale = 1.0 / (4.0 * double(w) * double(h));  // and the inverse's normalisation
  detail::parallel_rows(w, h, [&](int, int j0, int j1) {
    for (int j = j0; j < j1; ++j) {
      double* row = t.data() + std::size_t(j) * std::size_t(h);
      for (int k = 0; k < h; ++k) row[k] = (j == 0 && k == 0) ? 0.0 : row[k] * scale / (lx[std::size_t(j)] + ly[std::size_t(k)]);
    }
  });
  transform_rows(t.data(), h, w, FFTW_REDFT01);
  transpose(t.data(), a.data(), h, w);
  transform_rows(a.data(), w, h, FFTW_REDFT01);

  Integration out;
  out.report.solver = "dct";
  out.report.components = 1;
  out.report.relative_residual = full_rectangle_residual(a, b, w, h);
  out.report.iterations = out.report.inner_iterations = 1;
  out.report.converged = true;
  // Mean 0 (remove_component_means), summed in fixed blocks.
  const double sum = detail::parallel_sum<1>(h, w, [&](int v0, int v1) {
    std::array<double, 1> s{};
    for (std::size_t i = std::size_t(v0) * std::size_t(w); i < std::size_t(v1) * std::size_t(w); ++i) s[0] += a[i];
    return s;
  })[0];
  const double mean = sum / double(a.size());
  out.height = Image(w, h, 1);
  detail::parallel_rows(h, w, [&](int, int v0, int v1) {
    for (std::size_t i = std::size_t(v0) * std::size_t(w); i < std::size_t(v1) * std::size_t(w); ++i)
      out.height.pixels[i] = float(a[i] - mean);
  });
  return out;
}

}  // namespace mock3d::modeling
