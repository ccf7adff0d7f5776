// Eigen's sparse solvers on the masked Laplacian: conjugate gradients and sparse Cholesky.
// GCC 12 reports a false null dereference inside Eigen's sparse Ref when it is inlined here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#pragma GCC diagnostic pop

#include "mock3d/core/error.h"
#include "solver_common.h"

namespace mock3d::modeling {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// The Laplacian restricted to the pixels of D that have at least one edge (the others keep
// F = 0), their padded indices and, per unknown, its component.
struct SparseSystem {
  SparseMatrix a;
  Eigen::VectorXd b;
  std::vector<std::size_t> pixel;  ///< unknown -> padded index
};

SparseSystem assemble(const detail::GridProblem& p, const detail::Vec& b) {
  const std::size_t s = std::size_t(p.stride);
  std::vector<int> id(p.size(), -1);
  SparseSystem sys;
  for (int v = 0; v < p.h; ++v)
    for (int u = 0; u < p.w; ++u) {
      const std::size_t i = p.index(u, v);
      if (p.wx[i] + p.wx[i - 1] + p.wy[i] + p.wy[i - s] > 0) {
        id[i] = int(sys.pixel.size());
        sys.pixel.push_back(i);
      }
    }
  const Eigen::Index n = Eigen::Index(sys.pixel.size());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(std::size_t(n) * 5);
  sys.b.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::size_t i = sys.pixel[std::size_t(k)];
    sys.b(k) = b[i];
    const std::pair<std::size_t, double> nb[4] = {{i + 1, p.wx[i]}, {i - 1, p.wx[i - 1]}, {i + s, p.wy[i]}, {i - s, p.wy[i - s]}};
    double d = 0;
    for (const auto& [j, w] : nb)
      if (w > 0) {
        t.emplace_back(int(k), id[j], -w);
        d += w;
      }
    t.emplace_back(int(k), int(k), d);
  }
  sys.a.resize(n, n);
  sys.a.setFromTriplets(t.begin(), t.end());
  return sys;
}

// b with its mean over each component removed: the singular system is then consistent
// (exact arithmetic already gives sum b = 0 per component; this removes round-off).
void project_rhs(const detail::GridProblem& p, SparseSystem& sys) {
  detail::Vec sum(std::size_t(p.components), 0.0), count(std::size_t(p.components), 0.0);
  for (std::size_t k = 0; k < sys.pixel.size(); ++k) {
    const std::size_t c = std::size_t(p.component[sys.pixel[k]]);
    sum[c] += sys.b(Eigen::Index(k));
    count[c] += 1;
  }
  for (std::size_t k = 0; k < sys.pixel.size(); ++k) {
    const std::size_t c = std::size_t(p.component[sys.pixel[k]]);
    sys.b(Eigen::Index(k)) -= sum[c] / count[c];
  }
}

detail::Vec scatter(const detail::GridProblem& p, const SparseSystem& sys, const Eigen::VectorXd& x) {
  detail::Vec out(p.size(), 0.0);
  for (std::size_t k = 0; k < sys.pixel.size(); ++k) out[sys.pixel[k]] = x(Eigen::Index(k));
  return out;
}

}  // namespace

Integration integrate_cg(const Image& field, const Image& coverage, const CgOptions& options) {
  if (!(options.tolerance > 0) || options.max_iterations < 1)
    fail("integrate_cg", "the tolerance must be > 0 and the iteration budget >= 1");
  const detail::GridProblem p = detail::make_problem(field, coverage, "integrate_cg");
  const detail::Vec b = detail::divergence(p, p.wx, p.wy);
  SparseSystem sys = assemble(p, b);
  project_rhs(p, sys);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.b.size());
  int iterations = 0;
  bool converged = true;
  if (sys.b.size() > 0 && sys.b.squaredNorm() > 0) {
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper> cg;
    cg.setTolerance(options.tolerance);
    cg.setMaxIterations(options.max_iterations);
    cg.compute(sys.a);
    x = cg.solve(sys.b);
    iterations = int(cg.iterations());
    converged = cg.info() == Eigen::Success;
  }
  detail::Vec xs = scatter(p, sys, x);
  Integration out = detail::finish(p, xs, b, "cg");
  out.report.iterations = out.report.inner_iterations = iterations;
  out.report.converged = converged;
  return out;
}

Integration integrate_direct(const Image& field, const Image& coverage) {
  const detail::GridProblem p = detail::make_problem(field, coverage, "integrate_direct");
  const detail::Vec b = detail::divergence(p, p.wx, p.wy);
  SparseSystem sys = assemble(p, b);
  project_rhs(p, sys);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(sys.b.size());
  if (sys.b.size() > 0) {
    // Pin the first unknown of each component (F = 0 there): adding 1 to its diagonal makes
    // the matrix positive definite and leaves the pinned solution of L F = b unchanged.
    std::vector<bool> pinned(std::size_t(p.components), false);
    for (std::size_t k = 0; k < sys.pixel.size(); ++k) {
      const std::size_t c = std::size_t(p.component[sys.pixel[k]]);
      if (pinned[c]) continue;
      pinned[c] = true;
      sys.a.coeffRef(Eigen::Index(k), Eigen::Index(k)) += 1.0;
    }
    Eigen::SimplicialLDLT<SparseMatrix> ldlt(sys.a);
    if (ldlt.info() != Eigen::Success) fail("integrate_direct", "the sparse factorisation failed (out of memory?)");
    x = ldlt.solve(sys.b);
  }
  detail::Vec xs = scatter(p, sys, x);
  Integration out = detail::finish(p, xs, b, "direct");
  out.report.iterations = out.report.inner_iterations = 1;
  out.report.converged = true;
  return out;
}

}  // namespace mock3d::modeling
