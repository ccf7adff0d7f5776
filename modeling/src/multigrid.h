#pragma once
// Geometric multigrid for the weighted graph Laplacian of a masked grid, optionally plus a
// non-negative diagonal (internal header).
//
// The operator: (A x)_i = sum over the 4 edges of i of w_e (x_i - x_j) + d_i x_i. Without d it is
// the graph Laplacian of the Poisson solvers (Neumann, singular on each component); with d > 0
// somewhere on a component it is that component's Dirichlet problem: d_i is the weight of pixel
// i's links to fixed values (a curve crossing one of its edges, docs/sketch-format.md), whose
// right-hand side the caller folds into b.
//
// Levels: each coarse cell covers 2x2 fine cells (1x2 or 2x1 where a side is 1 pixel); a coarse
// edge weight is half the sum of the fine edge weights that cross it, which for unit weights is
// the 5-point Laplacian rediscretised at twice the spacing and, for a mask, keeps exactly the
// connections the fine domain has (holes stay holes). Transfer: restriction sums the 4 children's
// residuals, prolongation copies a coarse correction to its children. Smoother: red-black
// Gauss-Seidel, the post-smoother the adjoint of the pre-smoother, so one V-cycle is a symmetric
// positive (semi)definite operator and serves as a conjugate-gradient preconditioner. The
// coarsest level (at most 64 cells) is solved exactly by a dense pseudo-inverse. A coarse cell's
// diagonal d is the sum of its children's (Galerkin for piecewise-constant transfer: a link's
// strength does not depend on the spacing the way an edge's does).
//
// One hierarchy serves K right-hand sides at once (K channels interleaved per pixel: x[i K + k]),
// so the weights are read once for all of them, and may store its levels in float: a V-cycle is
// memory-bound, and as a preconditioner it needs no more precision than that (the conjugate
// gradients around it run in double).
#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include "grid_problem.h"

namespace mock3d::modeling::detail {

template <class Real, int K>
class BasicMultigrid {
 public:
  /// Builds the hierarchy for a w x h grid with padded (stride w + 2) east/south edge weights and
  /// an optional padded diagonal (null: none). In double they are read in place and must
  /// outlive it; in float they are copied.
  BasicMultigrid(int w, int h, const Vec& wx, const Vec& wy, int pre_smooth, int post_smooth, const Vec* diag = nullptr);

  /// x = M^-1 b: one V-cycle from x = 0, K channels interleaved per padded pixel (size() K values).
  void vcycle(const Real* b, Real* x);
  /// x ~ A^-1 b by full multigrid: b restricted to every level, solved on the coarsest, and
  /// each finer level started from the coarser solution (copied to its children) and corrected
  /// by one V-cycle. About 1.3 V-cycles of work; it leaves the error of the smooth components as
  /// small as the discretisation's, which a V-cycle from x = 0 does not.
  void fmg(const Real* b, Real* x);

  int levels() const { return int(levels_.size()); }
  std::size_t size() const { return levels_.front().size(); }
  /// The finest level's weights and diagonal as this hierarchy stores them (null: no diagonal).
  const Real* fine_wx() const { return levels_.front().wx; }
  const Real* fine_wy() const { return levels_.front().wy; }
  const Real* fine_diag() const { return levels_.front().dd; }

 private:
  struct Level {
    int w = 0, h = 0, stride = 0;
    const Real* wx = nullptr;
    const Real* wy = nullptr;
    const Real* dd = nullptr;  ///< diagonal, null when none
    const Real* b = nullptr;
    Real* x = nullptr;
    std::vector<Real> own_wx, own_wy, own_dd, own_b, own_x, inv_diag, r;
    std::size_t size() const { return std::size_t(stride) * std::size_t(h + 2); }
    std::size_t index(int u, int v) const { return std::size_t(v + 1) * std::size_t(stride) + std::size_t(u + 1); }
  };
  void sweep(Level& level, int first_colour);
  void residual(Level& level);
  void cycle(std::size_t l, bool from_zero = true);
  void build_coarsest();

  std::vector<Level> levels_;
  int pre_ = 2, post_ = 2;
  std::vector<std::size_t> coarse_cells_;
  Eigen::MatrixXd coarse_pinv_;
};

/// The Poisson solvers' multigrid: double, one channel, on Vec.
class Multigrid : public BasicMultigrid<double, 1> {
 public:
  using BasicMultigrid<double, 1>::BasicMultigrid;
  using BasicMultigrid<double, 1>::vcycle;
  /// x = M^-1 b (padded vectors of the fine grid, x sized like b).
  void vcycle(const Vec& b, Vec& x) {
    x.resize(b.size());
    vcycle(b.data(), x.data());
  }
};

/// The same V-cycle in single precision, as the preconditioner of a Krylov loop in double: half
/// the memory traffic of the sweeps, which are bandwidth-bound.
class FloatMultigrid : public BasicMultigrid<float, 1> {
 public:
  using BasicMultigrid<float, 1>::BasicMultigrid;
  using BasicMultigrid<float, 1>::vcycle;
  void vcycle(const Vec& b, Vec& x);

 private:
  Buffer<float> bf_, xf_;
};

/// What an iterative solve reached.
struct IterativeResult {
  int iterations = 0;
  double relative_residual = 0.0;
  bool converged = false;
};

/// y = A x for the operator above on a w x h grid (padded vectors, stride w + 2; diag may be null).
void apply_operator(int w, int h, const Vec& wx, const Vec& wy, const Vec* diag, const Vec& x, Vec& y);

/// Solves A x = b on a w x h grid (weights wx, wy, optional diagonal) by multigrid, starting from
/// x (padded): as solve_multigrid below.
IterativeResult solve_multigrid_system(int w, int h, const Vec& wx, const Vec& wy, const Vec* diag, const Vec& b, Vec& x,
                                       double tolerance, int max_iterations, bool krylov, int pre_smooth, int post_smooth);

/// Solves A X = B for `channels` (1 to 4) right-hand sides at once (b[k], x[k] padded vectors),
/// by conjugate gradients, one per channel, preconditioned by one float V-cycle of a shared
/// K-channel hierarchy per iteration (flexible: Polak-Ribiere beta, since a float V-cycle is
/// symmetric only to rounding), with the Krylov vectors in double. A channel stops when the relative residual of the symmetrically Jacobi-scaled
/// equations, sqrt(sum r_i^2 / A_ii) / sqrt(sum b_i^2 / A_ii), is <= tolerance; the result reports
/// the largest iteration count and residual over the channels. `fmg_start`: first correct x by a
/// full-multigrid cycle (for a cold start; a warm one's error is local, where a V-cycle does it).
IterativeResult solve_multigrid_channels(int w, int h, const Vec& wx, const Vec& wy, const Vec* diag,
                                         const std::vector<Vec>& b, std::vector<Vec>& x, double tolerance,
                                         int max_iterations, std::vector<IterativeResult>* per_channel = nullptr,
                                         bool fmg_start = false);

/// Solves L x = b (weights wx, wy of problem p's grid) by multigrid, starting from x (padded):
/// preconditioned conjugate gradients with one V-cycle per iteration when `krylov`, else plain
/// V-cycles x += M^-1 (b - L x). Stops at ||b - L x|| / ||b|| <= tolerance or after
/// max_iterations.
IterativeResult solve_multigrid(const GridProblem& p, const Vec& wx, const Vec& wy,
                                const Vec& b, Vec& x, double tolerance,
                                int max_iterations, bool krylov, int pre_smooth, int post_smooth);

}  // namespace mock3d::modeling::detail
