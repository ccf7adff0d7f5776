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
#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include "grid_problem.h"

namespace mock3d::modeling::detail {

class Multigrid {
 public:
  /// Builds the hierarchy for a w x h grid with padded (stride w + 2) east/south edge weights and
  /// an optional padded diagonal (null: none), which must outlive it.
  Multigrid(int w, int h, const Vec& wx, const Vec& wy, int pre_smooth, int post_smooth, const Vec* diag = nullptr);

  /// x = M^-1 b: one V-cycle from x = 0 (padded vectors of the fine grid, x sized like b).
  void vcycle(const Vec& b, Vec& x);

  int levels() const { return int(levels_.size()); }

 private:
  // The finest level reads the caller's weights, right-hand side and solution in place; the
  // coarser ones own theirs.
  struct Level {
    int w = 0, h = 0, stride = 0;
    const double* wx = nullptr;
    const double* wy = nullptr;
    const double* dd = nullptr;  ///< diagonal, null when none
    const double* b = nullptr;
    double* x = nullptr;
    Vec own_wx, own_wy, own_dd, own_b, own_x, inv_diag, r;
    std::size_t size() const { return std::size_t(stride) * std::size_t(h + 2); }
    std::size_t index(int u, int v) const { return std::size_t(v + 1) * std::size_t(stride) + std::size_t(u + 1); }
  };
  void sweep(Level& level, int first_colour);
  void residual(Level& level);
  void cycle(std::size_t l);
  void build_coarsest();

  std::vector<Level> levels_;
  int pre_ = 2, post_ = 2;
  std::vector<std::size_t> coarse_cells_;
  Eigen::MatrixXd coarse_pinv_;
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

/// Solves L x = b (weights wx, wy of problem p's grid) by multigrid, starting from x (padded):
/// preconditioned conjugate gradients with one V-cycle per iteration when `krylov`, else plain
/// V-cycles x += M^-1 (b - L x). Stops at ||b - L x|| / ||b|| <= tolerance or after
/// max_iterations.
IterativeResult solve_multigrid(const GridProblem& p, const Vec& wx, const Vec& wy,
                                const Vec& b, Vec& x, double tolerance,
                                int max_iterations, bool krylov, int pre_smooth, int post_smooth);

}  // namespace mock3d::modeling::detail
