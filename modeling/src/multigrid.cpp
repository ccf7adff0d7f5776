#include "multigrid.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace mock3d::modeling::detail {

namespace {

constexpr int kCoarsestCells = 64;

double dot(const Vec& a, const Vec& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

Multigrid::Multigrid(int w, int h, const Vec& wx, const Vec& wy, int pre_smooth, int post_smooth, const Vec* diag)
    : pre_(pre_smooth), post_(post_smooth) {
  Level fine;
  fine.w = w;
  fine.h = h;
  fine.stride = w + 2;
  fine.wx = wx.data();
  fine.wy = wy.data();
  fine.dd = diag ? diag->data() : nullptr;
  levels_.push_back(std::move(fine));
  while (levels_.back().w * levels_.back().h > kCoarsestCells) {
    const Level& f = levels_.back();
    Level c;
    c.w = (f.w + 1) / 2;
    c.h = (f.h + 1) / 2;
    c.stride = c.w + 2;
    c.own_wx.assign(c.size(), 0.0);
    c.own_wy.assign(c.size(), 0.0);
    for (int V = 0; V < c.h; ++V)
      for (int U = 0; U < c.w; ++U) {
        const std::size_t I = c.index(U, V);
        // A child beyond the fine grid (odd or 1-pixel sides) is the zero-weight pad.
        c.own_wx[I] = 0.5 * (f.wx[f.index(2 * U + 1, 2 * V)] + f.wx[f.index(2 * U + 1, 2 * V + 1)]);
        c.own_wy[I] = 0.5 * (f.wy[f.index(2 * U, 2 * V + 1)] + f.wy[f.index(2 * U + 1, 2 * V + 1)]);
      }
    c.wx = c.own_wx.data();
    c.wy = c.own_wy.data();
    if (f.dd) {
      c.own_dd.assign(c.size(), 0.0);
      for (int v = 0; v < f.h; ++v)
        for (int u = 0; u < f.w; ++u) c.own_dd[c.index(u / 2, v / 2)] += f.dd[f.index(u, v)];
      c.dd = c.own_dd.data();
    }
    c.own_b.assign(c.size(), 0.0);
    c.own_x.assign(c.size(), 0.0);
    c.b = c.own_b.data();
    c.x = c.own_x.data();
    levels_.push_back(std::move(c));
  }
  for (Level& l : levels_) {
    const std::size_t s = std::size_t(l.stride);
    l.inv_diag.assign(l.size(), 0.0);
    l.r.assign(l.size(), 0.0);
    for (int v = 0; v < l.h; ++v)
      for (int u = 0; u < l.w; ++u) {
        const std::size_t i = l.index(u, v);
        const double d = l.wx[i] + l.wx[i - 1] + l.wy[i] + l.wy[i - s] + (l.dd ? l.dd[i] : 0.0);
        l.inv_diag[i] = d > 0 ? 1.0 / d : 0.0;
      }
  }
  build_coarsest();
}

void Multigrid::build_coarsest() {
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
    a(k, k) = 1.0 / l.inv_diag[i];
    const std::pair<std::size_t, double> nb[4] = {{i + 1, l.wx[i]}, {i - 1, l.wx[i - 1]}, {i + s, l.wy[i]}, {i - s, l.wy[i - s]}};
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

void Multigrid::sweep(Level& l, int first) {
  // One red-black Gauss-Seidel sweep (colour `first` of every row, then the other), fused in a
  // single pass over memory: row v's first colour, then row v - 1's second colour, whose
  // neighbours of the first colour (rows v - 2 .. v) are all updated by then. Same result as two
  // separate passes, half the memory traffic.
  const std::size_t s = std::size_t(l.stride);
  double* x = l.x;
  const double *b = l.b, *wx = l.wx, *wy = l.wy, *inv = l.inv_diag.data();
  auto relax_row = [&](int v, int colour) {
    for (int u = (v + colour) & 1; u < l.w; u += 2) {
      const std::size_t i = l.index(u, v);
      if (inv[i] == 0.0) continue;
      x[i] = (b[i] + wx[i] * x[i + 1] + wx[i - 1] * x[i - 1] + wy[i] * x[i + s] + wy[i - s] * x[i - s]) * inv[i];
    }
  };
  for (int v = 0; v <= l.h; ++v) {
    if (v < l.h) relax_row(v, first);
    if (v > 0) relax_row(v - 1, 1 - first);
  }
}

void Multigrid::residual(Level& l) {
  const std::size_t s = std::size_t(l.stride);
  const double *x = l.x, *b = l.b, *wx = l.wx, *wy = l.wy, *dd = l.dd;
  for (int v = 0; v < l.h; ++v) {
    std::size_t i = l.index(0, v);
    for (int u = 0; u < l.w; ++u, ++i) {
      const double e = wx[i], w = wx[i - 1], so = wy[i], n = wy[i - s];
      const double diag = e + w + so + n + (dd ? dd[i] : 0.0);
      l.r[i] = b[i] - (diag * x[i] - e * x[i + 1] - w * x[i - 1] - so * x[i + s] - n * x[i - s]);
    }
  }
}

void Multigrid::cycle(std::size_t li) {
  Level& l = levels_[li];
  std::fill(l.x, l.x + l.size(), 0.0);
  if (li + 1 == levels_.size()) {
    const Eigen::Index n = Eigen::Index(coarse_cells_.size());
    Eigen::VectorXd b(n);
    for (Eigen::Index k = 0; k < n; ++k) b(k) = l.b[coarse_cells_[std::size_t(k)]];
    const Eigen::VectorXd x = coarse_pinv_ * b;
    for (Eigen::Index k = 0; k < n; ++k) l.x[coarse_cells_[std::size_t(k)]] = x(k);
    return;
  }
  for (int k = 0; k < pre_; ++k) sweep(l, 0);
  residual(l);
  Level& c = levels_[li + 1];
  for (int V = 0; V < c.h; ++V)
    for (int U = 0; U < c.w; ++U) {
      double sum = 0;
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) {
          const int u = 2 * U + a, v = 2 * V + b;
          if (u < l.w && v < l.h) sum += l.r[l.index(u, v)];
        }
      c.own_b[c.index(U, V)] = sum;
    }
  cycle(li + 1);
  for (int v = 0; v < l.h; ++v)
    for (int u = 0; u < l.w; ++u) {
      const std::size_t i = l.index(u, v);
      if (l.inv_diag[i] > 0) l.x[i] += c.x[c.index(u / 2, v / 2)];
    }
  for (int k = 0; k < post_; ++k) sweep(l, 1);  // the adjoint order: symmetric preconditioner
}

void Multigrid::vcycle(const Vec& b, Vec& x) {
  x.resize(b.size());
  levels_[0].b = b.data();
  levels_[0].x = x.data();
  cycle(0);
}

void apply_operator(int w, int h, const Vec& wx, const Vec& wy, const Vec* diag, const Vec& x, Vec& y) {
  const std::size_t s = std::size_t(w + 2);
  y.assign(s * std::size_t(h + 2), 0.0);
  const double* dd = diag ? diag->data() : nullptr;
  for (int v = 0; v < h; ++v) {
    std::size_t i = std::size_t(v + 1) * s + 1;
    for (int u = 0; u < w; ++u, ++i) {
      const double e = wx[i], we = wx[i - 1], so = wy[i], n = wy[i - s];
      y[i] = (e + we + so + n + (dd ? dd[i] : 0.0)) * x[i] - e * x[i + 1] - we * x[i - 1] - so * x[i + s] - n * x[i - s];
    }
  }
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
  Multigrid mg(w, h, wx, wy, pre_smooth, post_smooth, diag);
  Vec r, ax, z, d;
  auto apply = [&](const Vec& in, Vec& out) { apply_operator(w, h, wx, wy, diag, in, out); };
  apply(x, ax);
  r.resize(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) r[i] = b[i] - ax[i];
  res.relative_residual = std::sqrt(dot(r, r)) / bnorm;
  if (res.relative_residual <= tolerance) {
    res.converged = true;
    return res;
  }
  if (!krylov) {
    while (res.iterations < max_iterations) {
      mg.vcycle(r, z);
      for (std::size_t i = 0; i < x.size(); ++i) x[i] += z[i];
      apply(x, ax);
      for (std::size_t i = 0; i < b.size(); ++i) r[i] = b[i] - ax[i];
      ++res.iterations;
      res.relative_residual = std::sqrt(dot(r, r)) / bnorm;
      if (res.relative_residual <= tolerance) {
        res.converged = true;
        break;
      }
    }
    return res;
  }
  mg.vcycle(r, z);
  d = z;
  double rz = dot(r, z);
  while (res.iterations < max_iterations) {
    apply(d, ax);
    const double dad = dot(d, ax);
    if (!(dad > 0.0)) break;  // breakdown: the residual is numerically in the null space
    const double alpha = rz / dad;
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] += alpha * d[i];
      r[i] -= alpha * ax[i];
    }
    ++res.iterations;
    res.relative_residual = std::sqrt(dot(r, r)) / bnorm;
    if (res.relative_residual <= tolerance) {
      res.converged = true;
      break;
    }
    mg.vcycle(r, z);
    const double rz_new = dot(r, z);
    const double beta = rz_new / rz;
    rz = rz_new;
    for (std::size_t i = 0; i < d.size(); ++i) d[i] = z[i] + beta * d[i];
  }
  return res;
}

}  // namespace mock3d::modeling::detail
