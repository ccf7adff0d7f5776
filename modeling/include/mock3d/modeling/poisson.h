#pragma once
// Least-squares integration of a shape map's gradient field into a height field (SPEC §7, seed
// §3.3): the nearest *possible* shape to a painted, possibly impossible, one.
//
// Input, for every solver:
//  - `field`: >= 2 channels, G = (G_x, G_y) = grad F = -(n_x, n_y) / n_z per pixel (scene space:
//    x right, y UP; dimensionless slopes), as gradient_field() returns it. Only channels 0 and 1
//    are read.
//  - `coverage`: 1 channel (channel 0 is read), same size; the domain D is coverage > 0 (the
//    value itself is not a weight). G must be finite inside D (an Error names the first pixel
//    that is not); outside D it is ignored.
// Output: `height`, 1 channel, F in scene units (a W x H image spans [0, W/S] x [0, H/S],
// S = max(W, H)), z toward the viewer, 0 outside D.
//
// Discretisation (shared by every solver, so they agree to round-off): F lives at pixel centres;
// each edge between 4-neighbours a -> b both in D asks F_b - F_a to equal the trapezoid integral
// of G along it, h (G(a) + G(b)) / 2 . (step), h = 1/S. Least squares over these edges gives the
// 5-point Poisson equation lap F = div G with natural Neumann boundary conditions on the
// boundary of D, holes included. Pixels of D with no neighbour in D get F = 0.
// \note The free constant: F has mean 0 over each 4-connected component of D (every component
// floats freely; nothing ties the heights of two separate pieces).
// \note Tolerances are on the relative residual of the normal equations, ||b - L F|| / ||b||,
// the same measure for every solver; `relative_residual` is recomputed after the solve.
#include <string>

#include "mock3d/core/image.h"

namespace mock3d::modeling {

/// What a solver reached.
struct IntegrationReport {
  std::string solver;             ///< "dct", "cg", "direct", "multigrid", "robust"
  int iterations = 0;             ///< CG iterations, multigrid cycles, IRLS rounds (robust); 1 for direct solvers
  int inner_iterations = 0;       ///< robust: multigrid iterations summed over its rounds; else = iterations
  double relative_residual = 0;   ///< ||b - L F|| / ||b|| reached (robust: of its last weighted system)
  bool converged = false;         ///< the tolerance was met within the budget
  int components = 0;             ///< 4-connected components of D (each has its own free constant)
  double robust_scale = 0;        ///< robust: the scale sigma of G its thresholds are relative to (slope units)
};

struct Integration {
  Image height;  ///< 1 channel, scene units; mean 0 over each component of D; 0 outside D
  IntegrationReport report;
};

/// Fourier (DCT-II) solver for a domain that is the whole rectangle: exact in one pass,
/// O(N log N): row transforms by FFTW (FFTW_ESTIMATE plans, cached; threads) with a transpose
/// between them, ~22 ms at 1 MP on 2 cores. Error if D is not the full image.
Integration integrate_dct(const Image& field, const Image& coverage);

struct CgOptions {
  double tolerance = 1e-6;     ///< relative residual to reach
  int max_iterations = 20000;  ///< iteration budget
};
/// Eigen's conjugate gradients with a diagonal (Jacobi) preconditioner on the sparse Laplacian of
/// D: any mask, holes and separate pieces included; iterations grow with the image's side.
Integration integrate_cg(const Image& field, const Image& coverage, const CgOptions& options = {});

/// Eigen's sparse Cholesky (SimplicialLDLT, AMD ordering) with one pixel per component pinned:
/// any mask, exact to round-off; memory and time grow fast with size (minutes past ~2 MP).
Integration integrate_direct(const Image& field, const Image& coverage);

struct MultigridOptions {
  double tolerance = 1e-6;  ///< relative residual to reach
  int max_iterations = 100; ///< budget of V-cycles (each one CG iteration when `krylov`)
  bool krylov = true;       ///< accelerate the V-cycles with conjugate gradients (robust on masks)
  int pre_smooth = 2;       ///< red-black Gauss-Seidel sweeps before and after each coarse correction
  int post_smooth = 2;
};
/// Geometric multigrid on the masked grid (2x2 coarsening that keeps the mask's connections,
/// holes stay holes), by default as a conjugate-gradient preconditioner. Any mask; time linear
/// in the pixel count.
Integration integrate_multigrid(const Image& field, const Image& coverage, const MultigridOptions& options = {});

enum class RobustLoss {
  Huber,  ///< quadratic for edge residuals below threshold * sigma, linear above
  L1,     ///< smoothed absolute value sqrt(r^2 + eps^2), eps = threshold * sigma
};
struct RobustOptions {
  RobustLoss loss = RobustLoss::L1;
  /// Relative to sigma = the median of |G| over D's edges (the field's typical slope; the mean
  /// when more than half the edges are flat), so results do not change when G is scaled.
  double threshold = 0.05;
  /// IRLS rounds per resolution level; below finer levels the coarsest (<= 64 px a side) gets 4x.
  int max_rounds = 30;
  double tolerance = 1e-4;    ///< stop when a round changes F by less than this (RMS, relative to RMS F)
  /// The weighted least-squares solve of each round, warm-started from the last round: IRLS
  /// needs no tight inner solves (1e-4 and 1e-6 give the same result to 1e-3 after 40 rounds).
  MultigridOptions inner{1e-4, 100, true, 2, 2};
};
/// Robust integration by iteratively reweighted least squares: minimises sum_e rho(r_e) over the
/// edge residuals r_e = (F_b - F_a) / h - G_e (slope units) so that inconsistent edges (a painted
/// step, a cliff that stops in mid-air) take the whole error and stay sharp instead of being
/// smeared over the shape. Coarse to fine: the field is halved down to <= 64 pixels a side, solved
/// there from least squares, and each finer level starts from the coarser robust height (each
/// pixel: its parent's height plus its own slope times the offset), so steps are in place before
/// the expensive levels run. `iterations` counts the finest level's rounds, `inner_iterations`
/// every level's multigrid iterations.
/// \note Each round is a weighted multigrid solve: robust costs tens of least-squares solves. On
/// the test step it keeps ~97 % of the step at 64^2 and better at higher resolutions. Use it on
/// request, with a budget, where a sharp step matters more than time.
Integration integrate_robust(const Image& field, const Image& coverage, const RobustOptions& options = {});

enum class Solver { Auto, Dct, ConjugateGradient, Direct, Multigrid, Robust };

struct IntegrationOptions {
  Solver solver = Solver::Auto;  ///< Auto: dct when D is the whole rectangle, else multigrid
  double tolerance = 1e-6;       ///< for cg and multigrid (and robust's inner solves)
  int max_iterations = 0;        ///< 0: the solver's default budget
  RobustOptions robust;          ///< for Solver::Robust (tolerance/max_iterations do not override it)
};
/// Runs the solver `options.solver` picks.
Integration integrate(const Image& field, const Image& coverage, const IntegrationOptions& options = {});

/// "auto", "dct", "cg", "direct", "multigrid", "robust" <-> Solver. Error naming `where` for
/// other names, listing the valid ones.
Solver parse_solver(const std::string& name, const std::string& where = "--solver");
std::string solver_name(Solver solver);

}  // namespace mock3d::modeling
