#include "multigrid.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include <Eigen/Eigenvalues>

#include "parallel.h"

namespace mock3d::modeling::detail {

namespace {

constexpr int kCoarsestCells = 64;
// Sweeps before and after each coarse correction in the sketch solves' V-cycles (1 and 3 both
// cost more at 1 MP: 9 cycles of 1 sweep, 5 of 3, against 6 of 2).
constexpr int kSmooth = 2;

// a . b summed in fixed blocks over the cores (parallel_sum): the same value on every machine.
template <class A, class B>
double dot(const A& a, const B& b) {
  return parallel_sum<1>(int(a.size()), 1, [&](int i0, int i1) {
    std::array<double, 1> s{};
    for (int i = i0; i < i1; ++i) s[0] += double(a[std::size_t(i)]) * double(b[std::size_t(i)]);
    return s;
  })[0];
}

// f(i) for every index of [0, n), over the cores.
template <class F>
void for_each_index(std::size_t n, F&& f) {
  parallel_rows(int(n), 1, [&](int, int i0, int i1) {
    for (int i = i0; i < i1; ++i) f(std::size_t(i));
  });
}

}  // namespace

template <class Real, int K>
BasicMultigrid<Real, K>::BasicMultigrid(int w, int h, const Vec& wx, const Vec& wy, int pre_smooth, int post_smooth,
                                        const Vec* diag)
    : pre_(pre_smooth), post_(post_smooth) {
  Level fine;
  fine.w = w;
  fine.h = h;
  fine.stride = w + 2;
  if constexpr (std::is_same_v<Real, double>) {
    fine.wx = wx.data();
    fine.wy = wy.data();
    fine.dd = diag ? diag->data() : nullptr;
  } else {
    fine.own_wx.assign(wx.begin(), wx.end());
    fine.own_wy.assign(wy.begin(), wy.end());
    fine.wx = fine.own_wx.data();
    fine.wy = fine.own_wy.data();
    if (diag) {
      fine.own_dd.assign(diag->begin(), diag->end());
      fine.dd = fine.own_dd.data();
    }
  }
  levels_.push_back(std::move(fine));
  while (levels_.back().w * levels_.back().h > kCoarsestCells) {
    const Level& f = levels_.back();
    Level c;
    c.w = (f.w + 1) / 2;
    c.h = (f.h + 1) / 2;
    c.stride = c.w + 2;
    c.own_wx.assign(c.size(), Real(0));
    c.own_wy.assign(c.size(), Real(0));
    for (int V = 0; V < c.h; ++V)
      for (int U = 0; U < c.w; ++U) {
        const std::size_t I = c.index(U, V);
        // A child beyond the fine grid (odd or 1-pixel sides) is the zero-weight pad.
        c.own_wx[I] = Real(0.5) * (f.wx[f.index(2 * U + 1, 2 * V)] + f.wx[f.index(2 * U + 1, 2 * V + 1)]);
        c.own_wy[I] = Real(0.5) * (f.wy[f.index(2 * U, 2 * V + 1)] + f.wy[f.index(2 * U + 1, 2 * V + 1)]);
      }
    c.wx = c.own_wx.data();
    c.wy = c.own_wy.data();
    if (f.dd) {
      c.own_dd.assign(c.size(), Real(0));
      for (int v = 0; v < f.h; ++v)
        for (int u = 0; u < f.w; ++u) c.own_dd[c.index(u / 2, v / 2)] += f.dd[f.index(u, v)];
      c.dd = c.own_dd.data();
    }
    c.own_b.assign(c.size() * K, Real(0));
    c.own_x.assign(c.size() * K, Real(0));
    c.b = c.own_b.data();
    c.x = c.own_x.data();
    levels_.push_back(std::move(c));
  }
  for (Level& l : levels_) {
    const std::size_t s = std::size_t(l.stride);
    l.inv_diag.assign(l.size(), Real(0));
    l.r.assign(l.size() * K, Real(0));
    for (int v = 0; v < l.h; ++v)
      for (int u = 0; u < l.w; ++u) {
        const std::size_t i = l.index(u, v);
        const double d = double(l.wx[i]) + double(l.wx[i - 1]) + double(l.wy[i]) + double(l.wy[i - s]) +
                         (l.dd ? double(l.dd[i]) : 0.0);
        l.inv_diag[i] = d > 0 ? Real(1.0 / d) : Real(0);
      }
  }
  build_coarsest();
}

template <class Real, int K>
void BasicMultigrid<Real, K>::build_coarsest() {
  const Level& l = levels_.back();
  const std::size_t s = std::size_t(l.stride);
  std::vector<int> id(l.inv_diag.size(), -1);
  coarse_cells_.clear();
  for (int v = 0; v < l.h; ++v)
    for (int u = 0; u < l.w; ++u) {
      const std::size_t i = l.index(u, v);
      if (l.inv_diag[i] > 0) {
        id[i] = int(coarse_cells_.size());
        coarse_cells_.push_back(i);
      }
    }
  const Eigen::Index n = Eigen::Index(coarse_cells_.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::size_t i = coarse_cells_[std::size_t(k)];
    a(k, k) = double(l.wx[i]) + double(l.wx[i - 1]) + double(l.wy[i]) + double(l.wy[i - s]) + (l.dd ? double(l.dd[i]) : 0.0);
    const std::pair<std::size_t, double> nb[4] = {
        {i + 1, double(l.wx[i])}, {i - 1, double(l.wx[i - 1])}, {i + s, double(l.wy[i])}, {i - s, double(l.wy[i - s])}};
    for (const auto& [j, w] : nb)
      if (w > 0 && id[j] >= 0) a(k, id[j]) -= w;
  }
  coarse_pinv_ = Eigen::MatrixXd::Zero(n, n);
  if (n == 0) return;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(a);
  const Eigen::VectorXd& lambda = eig.eigenvalues();
  const double cut = 1e-10 * std::max(lambda.cwiseAbs().maxCoeff(), 1e-300);
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < n; ++k)
    if (lambda(k) > cut) inv(k) = 1.0 / lambda(k);
  coarse_pinv_ = eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

template <class Real, int K>
void BasicMultigrid<Real, K>::sweep(Level& l, int first) {
  // One red-black Gauss-Seidel sweep (colour `first` of every row, then the other), fused in a
  // single pass over memory: row v's first colour, then row v - 1's second colour, whose
  // neighbours of the first colour (rows v - 2 .. v) are all updated by then. Same result as two
  // separate passes, half the memory traffic.
  const std::size_t s = std::size_t(l.stride);
  Real* x = l.x;
  const Real *b = l.b, *wx = l.wx, *wy = l.wy, *inv = l.inv_diag.data();
  auto relax_row = [&](int v, int colour) {
    for (int u = (v + colour) & 1; u < l.w; u += 2) {
      const std::size_t i = l.index(u, v);
      if (inv[i] == Real(0)) continue;
      const Real e = wx[i], w = wx[i - 1], so = wy[i], n = wy[i - s];
      for (int k = 0; k < K; ++k)
        x[i * K + k] = (b[i * K + k] + e * x[(i + 1) * K + k] + w * x[(i - 1) * K + k] + so * x[(i + s) * K + k] +
                        n * x[(i - s) * K + k]) *
                       inv[i];
    }
  };
  // A large level runs the fused pass over the cores, a band of rows each, except each band's
  // first and last rows' second colour: those read the first colour of the neighbouring bands'
  // edge rows (not yet updated there), and run after every band is done, as a serial pass would
  // order them.
  const int chunks = parallel_chunks(l.h, l.w);
  if (chunks > 1 && l.h >= 4 * chunks) {
    parallel_rows(l.h, l.w, [&](int, int v0, int v1) {
      for (int v = v0; v < v1; ++v) {
        relax_row(v, first);
        if (v - 1 > v0) relax_row(v - 1, 1 - first);
      }
    });
    for (int c = 0; c < chunks; ++c) {  // parallel_rows' bands
      const int v0 = int((long long)l.h * c / chunks), v1 = int((long long)l.h * (c + 1) / chunks);
      relax_row(v0, 1 - first);
      relax_row(v1 - 1, 1 - first);
    }
    return;
  }
  for (int v = 0; v <= l.h; ++v) {
    if (v < l.h) relax_row(v, first);
    if (v > 0) relax_row(v - 1, 1 - first);
  }
}

template <class Real, int K>
void BasicMultigrid<Real, K>::residual(Level& l) {
  const std::size_t s = std::size_t(l.stride);
  const Real *x = l.x, *b = l.b, *wx = l.wx, *wy = l.wy, *dd = l.dd;
  parallel_rows(l.h, l.w, [&](int, int v0, int v1) {
    for (int v = v0; v < v1; ++v) {
      std::size_t i = l.index(0, v);
      for (int u = 0; u < l.w; ++u, ++i) {
        const Real e = wx[i], w = wx[i - 1], so = wy[i], n = wy[i - s];
        const Real diag = e + w + so + n + (dd ? dd[i] : Real(0));
        for (int k = 0; k < K; ++k)
          l.r[i * K + k] = b[i * K + k] - (diag * x[i * K + k] - e * x[(i + 1) * K + k] - w * x[(i - 1) * K + k] -
                                           so * x[(i + s) * K + k] - n * x[(i - s) * K + k]);
      }
    }
  });
}

template <class Real, int K>
void BasicMultigrid<Real, K>::cycle(std::size_t li, bool from_zero) {
  Level& l = levels_[li];
  if (from_zero) std::fill(l.x, l.x + l.size() * K, Real(0));
  if (li + 1 == levels_.size()) {
    const Eigen::Index n = Eigen::Index(coarse_cells_.size());
    Eigen::VectorXd b(n);
    for (int k = 0; k < K; ++k) {
      for (Eigen::Index c = 0; c < n; ++c) b(c) = double(l.b[coarse_cells_[std::size_t(c)] * K + std::size_t(k)]);
      const Eigen::VectorXd x = coarse_pinv_ * b;
      for (Eigen::Index c = 0; c < n; ++c) l.x[coarse_cells_[std::size_t(c)] * K + std::size_t(k)] = Real(x(c));
    }
    return;
  }
  for (int k = 0; k < pre_; ++k) sweep(l, 0);
  residual(l);
  Level& c = levels_[li + 1];
  parallel_rows(c.h, 4 * c.w, [&](int, int V0, int V1) {
    for (int V = V0; V < V1; ++V)
      for (int U = 0; U < c.w; ++U) {
        Real sum[K] = {};
        for (int b = 0; b < 2; ++b)
          for (int a = 0; a < 2; ++a) {
            const int u = 2 * U + a, v = 2 * V + b;
            if (u < l.w && v < l.h)
              for (int k = 0; k < K; ++k) sum[k] += l.r[l.index(u, v) * K + k];
          }
        for (int k = 0; k < K; ++k) c.own_b[c.index(U, V) * K + k] = sum[k];
      }
  });
  cycle(li + 1);
  parallel_rows(l.h, l.w, [&](int, int v0, int v1) {
    for (int v = v0; v < v1; ++v)
      for (int u = 0; u < l.w; ++u) {
        const std::size_t i = l.index(u, v);
        if (l.inv_diag[i] > Real(0))
          for (int k = 0; k < K; ++k) l.x[i * K + k] += c.x[c.index(u / 2, v / 2) * K + k];
      }
  });
  for (int k = 0; k < post_; ++k) sweep(l, 1);  // the adjoint order: symmetric preconditioner
}

template <class Real, int K>
void BasicMultigrid<Real, K>::vcycle(const Real* b, Real* x) {
  levels_[0].b = b;
  levels_[0].x = x;
  cycle(0);
}

template <class Real, int K>
void BasicMultigrid<Real, K>::fmg(const Real* b, Real* x) {
  levels_[0].b = b;
  levels_[0].x = x;
  // The right-hand side on every level (sums of children, as the V-cycle restricts residuals).
  for (std::size_t li = 0; li + 1 < levels_.size(); ++li) {
    const Level& f = levels_[li];
    Level& c = levels_[li + 1];
    std::fill(c.own_b.begin(), c.own_b.end(), Real(0));
    for (int v = 0; v < f.h; ++v)
      for (int u = 0; u < f.w; ++u)
        for (int k = 0; k < K; ++k) c.own_b[c.index(u / 2, v / 2) * K + k] += f.b[f.index(u, v) * K + k];
  }
  cycle(levels_.size() - 1);
  for (std::size_t li = levels_.size() - 1; li-- > 0;) {
    Level& f = levels_[li];
    const Level& c = levels_[li + 1];
    for (int v = 0; v < f.h; ++v)
      for (int u = 0; u < f.w; ++u) {
        const std::size_t i = f.index(u, v);
        for (int k = 0; k < K; ++k) f.x[i * K + k] = f.inv_diag[i] > Real(0) ? c.x[c.index(u / 2, v / 2) * K + k] : Real(0);
      }
    // The coarse level's b is overwritten by the correction's cycle below, once it is used.
    cycle(li, false);
  }
}

template class BasicMultigrid<double, 1>;
template class BasicMultigrid<float, 1>;
template class BasicMultigrid<float, 2>;
template class BasicMultigrid<float, 4>;

void FloatMultigrid::vcycle(const Vec& b, Vec& x) {
  bf_.resize(b.size());
  xf_.resize(b.size());
  for_each_index(b.size(), [&](std::size_t i) { bf_[i] = float(b[i]); });
  BasicMultigrid<float, 1>::vcycle(bf_.data(), xf_.data());
  x.resize(b.size());
  for_each_index(b.size(), [&](std::size_t i) { x[i] = double(xf_[i]); });
}

void apply_operator(int w, int h, const Vec& wx, const Vec& wy, const Vec* diag, const Vec& x, Vec& y) {
  const std::size_t s = std::size_t(w + 2);
  y.assign(s * std::size_t(h + 2), 0.0);
  const double* dd = diag ? diag->data() : nullptr;
  parallel_rows(h, w, [&](int, int v0, int v1) {
    for (int v = v0; v < v1; ++v) {
      std::size_t i = std::size_t(v + 1) * s + 1;
      for (int u = 0; u < w; ++u, ++i) {
        const double e = wx[i], we = wx[i - 1], so = wy[i], n = wy[i - s];
        y[i] = (e + we + so + n + (dd ? dd[i] : 0.0)) * x[i] - e * x[i + 1] - we * x[i - 1] - so * x[i + s] - n * x[i - s];
      }
    }
  });
}

IterativeResult solve_multigrid(const GridProblem& p, const Vec& wx, const Vec& wy,
                                const Vec& b, Vec& x, double tolerance,
                                int max_iterations, bool krylov, int pre_smooth, int post_smooth) {
  return solve_multigrid_system(p.w, p.h, wx, wy, nullptr, b, x, tolerance, max_iterations, krylov, pre_smooth,
                                post_smooth);
}

IterativeResult solve_multigrid_system(int w, int h, const Vec& wx, const Vec& wy, const Vec* diag, const Vec& b, Vec& x,
                                       double tolerance, int max_iterations, bool krylov, int pre_smooth, int post_smooth) {
  IterativeResult res;
  const double bnorm = std::sqrt(dot(b, b));
  if (bnorm == 0.0) {
    std::fill(x.begin(), x.end(), 0.0);
    res.converged = true;
    return res;
  }
  // The V-cycle in single precision preconditions the Krylov loop in double: the sweeps are
  // bandwidth-bound, and at 1 MP on a disc with holes a solve to 1e-6 takes the same 6
  // iterations in 120 ms instead of 200 (2 cores); the residual the loop measures stays double.
  FloatMultigrid mg(w, h, wx, wy, pre_smooth, post_smooth, diag);
  Vec r, ax, z, d;
  auto apply = [&](const Vec& in, Vec& out) { apply_operator(w, h, wx, wy, diag, in, out); };
  apply(x, ax);
  r.resize(b.size());
  for_each_index(b.size(), [&](std::size_t i) { r[i] = b[i] - ax[i]; });
  res.relative_residual = std::sqrt(dot(r, r)) / bnorm;
  if (res.relative_residual <= tolerance) {
    res.converged = true;
    return res;
  }
  if (!krylov) {
    while (res.iterations < max_iterations) {
      mg.vcycle(r, z);
      for_each_index(x.size(), [&](std::size_t i) { x[i] += z[i]; });
      apply(x, ax);
      for_each_index(b.size(), [&](std::size_t i) { r[i] = b[i] - ax[i]; });
      ++res.iterations;
      res.relative_residual = std::sqrt(dot(r, r)) / bnorm;
      if (res.relative_residual <= tolerance) {
        res.converged = true;
        break;
      }
    }
    return res;
  }
  // Preconditioned CG with the float V-cycle working on float copies of r and z: r's copy is
  // written in the pass that updates r (and sums r . r, in fixed blocks), z is read as it is.
  const std::size_t n = b.size();
  Buffer<float> rf(n), zf(n);
  for_each_index(n, [&](std::size_t i) { rf[i] = float(r[i]); });
  mg.BasicMultigrid<float, 1>::vcycle(rf.data(), zf.data());
  d.resize(n);
  for_each_index(n, [&](std::size_t i) { d[i] = double(zf[i]); });
  double rz = dot(r, zf);
  while (res.iterations < max_iterations) {
    apply(d, ax);
    const double dad = dot(d, ax);
    if (!(dad > 0.0)) break;  // breakdown: the residual is numerically in the null space
    const double alpha = rz / dad;
    const double rr = parallel_sum<1>(int(n), 1, [&](int i0, int i1) {
      std::array<double, 1> s{};
      for (int k = i0; k < i1; ++k) {
        const std::size_t i = std::size_t(k);
        x[i] += alpha * d[i];
        r[i] -= alpha * ax[i];
        rf[i] = float(r[i]);
        s[0] += r[i] * r[i];
      }
      return s;
    })[0];
    ++res.iterations;
    res.relative_residual = std::sqrt(rr) / bnorm;
    if (res.relative_residual <= tolerance) {
      res.converged = true;
      break;
    }
    mg.BasicMultigrid<float, 1>::vcycle(rf.data(), zf.data());
    const double rz_new = dot(r, zf);
    const double beta = rz_new / rz;
    rz = rz_new;
    for_each_index(n, [&](std::size_t i) { d[i] = double(zf[i]) + beta * d[i]; });
  }
  return res;
}

namespace {

// Flush denormals to zero while a solve runs: far from every constraint a correction decays
// through the float range's denormals, where x86 arithmetic is ~100 times slower.
struct FlushDenormals {
#if defined(__SSE__)
  unsigned saved = _mm_getcsr();
  FlushDenormals() { _mm_setcsr(saved | 0x8040u); }  // FTZ | DAZ
  ~FlushDenormals() { _mm_setcsr(saved); }
#endif
};

// K channels interleaved: see solve_multigrid_channels. S is the scalar of the Krylov vectors
// (double: float ones measured slower here, their products widened to double for the sums).
template <int K, class S = double>
IterativeResult solve_channels(int w, int h, const Vec& wx, const Vec& wy, const Vec* diag, const std::vector<Vec>& b,
                               std::vector<Vec>& xs, double tolerance, int max_iterations,
                               std::vector<IterativeResult>* per_channel, bool fmg_start) {
  const FlushDenormals flush;
  const std::size_t s = std::size_t(w + 2), n = s * std::size_t(h + 2);
  std::vector<IterativeResult> res(K);
  const double* dd = diag ? diag->data() : nullptr;
  // Residuals are measured in the norm of the symmetrically Jacobi-scaled equations,
  // ||r||^2 = sum r_i^2 / A_ii: every unknown's equation counts alike, however strongly a curve
  // ties it (a link's weight 1/t reaches 1000 next to a curve and would otherwise dominate).
  Buffer<float> inv_a(n, 0.0f);
  for (int v = 0; v < h; ++v) {
    std::size_t i = std::size_t(v + 1) * s + 1;
    for (int u = 0; u < w; ++u, ++i) {
      const double a = wx[i] + wx[i - 1] + wy[i] + wy[i - s] + (dd ? dd[i] : 0.0);
      inv_a[i] = a > 0 ? float(1.0 / a) : 0.0f;
    }
  }
  double bnorm[K] = {}, rz[K] = {};
  bool active[K] = {};
  for (int k = 0; k < K; ++k) {
    const Vec& bk = b[std::size_t(k)];
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += bk[i] * bk[i] * double(inv_a[i]);
    bnorm[k] = std::sqrt(sum);
    if (bnorm[k] == 0.0) {
      std::fill(xs[std::size_t(k)].begin(), xs[std::size_t(k)].end(), 0.0);
      res[std::size_t(k)].converged = true;
    }
  }
  Buffer<S> X(n * K), R(n * K), D(n * K), AD(n * K);
  Buffer<float> RF(n * K), Z(n * K);
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < K; ++k) X[i * K + k] = S(xs[std::size_t(k)][i]);
  BasicMultigrid<float, K> mg(w, h, wx, wy, kSmooth, kSmooth, diag);
  const float *fx = mg.fine_wx(), *fy = mg.fine_wy(), *fd = mg.fine_diag();
  // out = A in for every channel, the weights read once; returns in . out per channel in dots.
  auto apply = [&](const Buffer<S>& in, Buffer<S>& out, double dots[K]) {
    for (int k = 0; k < K; ++k) dots[k] = 0;
    for (int v = 0; v < h; ++v) {
      std::size_t i = std::size_t(v + 1) * s + 1;
      for (int u = 0; u < w; ++u, ++i) {
        const S e = S(fx[i]), we = S(fx[i - 1]), so = S(fy[i]), no = S(fy[i - s]);
        const S c = e + we + so + no + (fd ? S(fd[i]) : S(0));
        for (int k = 0; k < K; ++k) {
          const S y = c * in[i * K + k] - e * in[(i + 1) * K + k] - we * in[(i - 1) * K + k] - so * in[(i + s) * K + k] -
                      no * in[(i - s) * K + k];
          out[i * K + k] = y;
          dots[k] += double(y) * double(in[i * K + k]);
        }
      }
    }
  };
  double rn[K], unused[K];
  apply(X, AD, unused);
  if (fmg_start) {  // x += FMG(b - A x): the smooth part of the error gone before the first iteration
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < K; ++k) RF[i * K + k] = float(S(b[std::size_t(k)][i]) - AD[i * K + k]);
    mg.fmg(RF.data(), Z.data());
    for (std::size_t i = 0; i < n * K; ++i) X[i] += S(Z[i]);
    apply(X, AD, unused);
  }
  for (int k = 0; k < K; ++k) rn[k] = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < K; ++k) {
      const S r = S(b[std::size_t(k)][i]) - AD[i * K + k];
      R[i * K + k] = r;
      RF[i * K + k] = float(r);
      rn[k] += double(r) * double(r) * double(inv_a[i]);
    }
  bool any = false;
  for (int k = 0; k < K; ++k) {
    if (res[std::size_t(k)].converged) continue;
    res[std::size_t(k)].relative_residual = std::sqrt(rn[k]) / bnorm[k];
    active[k] = res[std::size_t(k)].relative_residual > tolerance;
    res[std::size_t(k)].converged = !active[k];
    any = any || active[k];
  }
  if (any) {
    mg.vcycle(RF.data(), Z.data());
    for (int k = 0; k < K; ++k) rz[k] = 0;
    for (std::size_t i = 0; i < n; ++i)
      for (int k = 0; k < K; ++k) {
        D[i * K + k] = S(Z[i * K + k]);
        rz[k] += double(R[i * K + k]) * double(Z[i * K + k]);
      }
    for (int it = 0; it < max_iterations && any; ++it) {
      double dad[K];
      apply(D, AD, dad);
      S alpha[K] = {};
      for (int k = 0; k < K; ++k)
        if (active[k]) {
          if (!(dad[k] > 0.0)) {  // breakdown: the residual is numerically in the null space
            active[k] = false;
            continue;
          }
          alpha[k] = S(rz[k] / dad[k]);
          ++res[std::size_t(k)].iterations;
        }
      // One pass: the step, the new residual (and its float copy for the V-cycle), its scaled
      // norm and its product with the old preconditioned residual (the flexible beta's).
      double r_zold[K];
      for (int k = 0; k < K; ++k) rn[k] = r_zold[k] = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double ia = double(inv_a[i]);
        for (int k = 0; k < K; ++k) {
          X[i * K + k] += alpha[k] * D[i * K + k];
          const S r = R[i * K + k] - alpha[k] * AD[i * K + k];
          R[i * K + k] = r;
          RF[i * K + k] = float(r);
          rn[k] += double(r) * double(r) * ia;
          r_zold[k] += double(r) * double(Z[i * K + k]);
        }
      }
      any = false;
      for (int k = 0; k < K; ++k) {
        if (!active[k]) continue;
        res[std::size_t(k)].relative_residual = std::sqrt(rn[k]) / bnorm[k];
        if (res[std::size_t(k)].relative_residual <= tolerance) {
          res[std::size_t(k)].converged = true;
          active[k] = false;
        }
        any = any || active[k];
      }
      if (!any) break;
      mg.vcycle(RF.data(), Z.data());
      double rz_new[K];
      for (int k = 0; k < K; ++k) rz_new[k] = 0;
      for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < K; ++k) rz_new[k] += double(R[i * K + k]) * double(Z[i * K + k]);
      S beta[K] = {};
      for (int k = 0; k < K; ++k)
        if (active[k]) {
          beta[k] = S(std::max(0.0, (rz_new[k] - r_zold[k]) / rz[k]));
          rz[k] = rz_new[k];
        }
      for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < K; ++k)
          if (active[k]) D[i * K + k] = S(Z[i * K + k]) + beta[k] * D[i * K + k];
    }
  }
  IterativeResult all;
  all.converged = true;
  for (int k = 0; k < K; ++k) {
    if (bnorm[k] != 0.0)
      for (std::size_t i = 0; i < n; ++i) xs[std::size_t(k)][i] = double(X[i * K + k]);
    all.iterations = std::max(all.iterations, res[std::size_t(k)].iterations);
    all.relative_residual = std::max(all.relative_residual, res[std::size_t(k)].relative_residual);
    all.converged = all.converged && res[std::size_t(k)].converged;
  }
  if (per_channel) *per_channel = res;
  return all;
}

}  // namespace

IterativeResult solve_multigrid_channels(int w, int h, const Vec& wx, const Vec& wy, const Vec* diag,
                                         const std::vector<Vec>& b, std::vector<Vec>& x, double tolerance,
                                         int max_iterations, std::vector<IterativeResult>* per_channel, bool fmg_start) {
  switch (b.size()) {
    case 1: return solve_channels<1>(w, h, wx, wy, diag, b, x, tolerance, max_iterations, per_channel, fmg_start);
    case 2: return solve_channels<2>(w, h, wx, wy, diag, b, x, tolerance, max_iterations, per_channel, fmg_start);
    case 3: {  // the fourth channel idle
      std::vector<Vec> b4 = b, x4 = x;
      b4.push_back(Vec(b[0].size(), 0.0));
      x4.push_back(Vec(b[0].size(), 0.0));
      const IterativeResult r = solve_channels<4>(w, h, wx, wy, diag, b4, x4, tolerance, max_iterations, per_channel, fmg_start);
      x4.pop_back();
      x = std::move(x4);
      if (per_channel) per_channel->pop_back();
      return r;
    }
    case 4: return solve_channels<4>(w, h, wx, wy, diag, b, x, tolerance, max_iterations, per_channel, fmg_start);
    default: break;
  }
  IterativeResult r;
  return r;
}

}  // namespace mock3d::modeling::detail
