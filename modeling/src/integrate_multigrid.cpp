// The multigrid and robust (IRLS) solvers, and the solver dispatch.
#include <algorithm>
#include <cmath>

#include "mock3d/core/error.h"
#include "multigrid.h"
#include "solver_common.h"

namespace mock3d::modeling {

namespace {

void check(const MultigridOptions& o, const std::string& who) {
  if (!(o.tolerance > 0) || o.max_iterations < 1 || o.pre_smooth < 0 || o.post_smooth < 0 || o.pre_smooth != o.post_smooth)
    fail(who, "multigrid needs tolerance > 0, an iteration budget >= 1 and pre_smooth == post_smooth >= 0");
}

double rms(const detail::Vec& x) {
  double s = 0;
  for (double v : x) s += v * v;
  return std::sqrt(s / double(std::max<std::size_t>(x.size(), 1)));
}

// sigma: the median |target| / h over the edges of D (slope units); the mean where more than half
// of the edges are flat; 0 only for a zero field.
double robust_scale(const detail::GridProblem& p) {
  detail::Vec a;
  a.reserve(p.edges);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.wx[i] > 0) a.push_back(std::fabs(p.gx[i]));
    if (p.wy[i] > 0) a.push_back(std::fabs(p.gy[i]));
  }
  if (a.empty()) return 0.0;
  auto mid = a.begin() + std::ptrdiff_t(a.size() / 2);
  std::nth_element(a.begin(), mid, a.end());
  double sigma = *mid;
  if (sigma == 0.0) {
    double sum = 0;
    for (double v : a) sum += v;
    sigma = sum / double(a.size());
  }
  return sigma / p.pixel;
}

// IRLS weight of an edge residual r (scene units) for the loss and its threshold eps (scene units).
double irls_weight(RobustLoss loss, double r, double eps) {
  const double m = std::fabs(r);
  if (loss == RobustLoss::Huber) return m <= eps ? 1.0 : eps / m;
  return eps / std::sqrt(r * r + eps * eps);
}

}  // namespace

Integration integrate_multigrid(const Image& field, const Image& coverage, const MultigridOptions& o) {
  check(o, "integrate_multigrid");
  const detail::GridProblem p = detail::make_problem(field, coverage, "integrate_multigrid");
  const detail::Vec b = detail::divergence(p, p.wx, p.wy);
  detail::Vec x(p.size(), 0.0);
  const detail::IterativeResult r =
      detail::solve_multigrid(p, p.wx, p.wy, b, x, o.tolerance, o.max_iterations, o.krylov, o.pre_smooth, o.post_smooth);
  Integration out = detail::finish(p, x, b, "multigrid");
  out.report.iterations = out.report.inner_iterations = r.iterations;
  out.report.converged = r.converged;
  return out;
}

Integration integrate_robust(const Image& field, const Image& coverage, const RobustOptions& o) {
  check(o.inner, "integrate_robust");
  if (!(o.threshold > 0) || o.max_rounds < 0 || !(o.tolerance > 0))
    fail("integrate_robust", "needs threshold > 0, max_rounds >= 0 and tolerance > 0");
  const detail::GridProblem p = detail::make_problem(field, coverage, "integrate_robust");
  const double sigma = robust_scale(p);
  const detail::Vec b_ls = detail::divergence(p, p.wx, p.wy);
  detail::Vec x(p.size(), 0.0);
  detail::IterativeResult r = detail::solve_multigrid(p, p.wx, p.wy, b_ls, x, o.inner.tolerance, o.inner.max_iterations,
                                                      o.inner.krylov, o.inner.pre_smooth, o.inner.post_smooth);
  int inner = r.iterations, rounds = 0;
  bool settled = sigma == 0.0;  // a zero field: F = 0 is exact
  const double eps = o.threshold * sigma * p.pixel;
  const std::size_t s = std::size_t(p.stride);
  detail::Vec wx(p.size(), 0.0), wy(p.size(), 0.0), previous;
  while (!settled && rounds < o.max_rounds) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.wx[i] > 0) wx[i] = irls_weight(o.loss, x[i + 1] - x[i] - p.gx[i], eps);
      if (p.wy[i] > 0) wy[i] = irls_weight(o.loss, x[i + s] - x[i] - p.gy[i], eps);
    }
    const detail::Vec b = detail::divergence(p, wx, wy);
    previous = x;
    r = detail::solve_multigrid(p, wx, wy, b, x, o.inner.tolerance, o.inner.max_iterations, o.inner.krylov,
                                o.inner.pre_smooth, o.inner.post_smooth);
    inner += r.iterations;
    ++rounds;
    detail::remove_component_means(p, x);
    detail::remove_component_means(p, previous);
    detail::Vec change(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) change[i] = x[i] - previous[i];
    const double scale = rms(x);
    settled = scale == 0.0 || rms(change) <= o.tolerance * scale;
  }
  Integration out = detail::finish(p, x, b_ls, "robust");
  out.report.iterations = rounds;
  out.report.inner_iterations = inner;
  out.report.relative_residual = r.relative_residual;
  out.report.converged = settled && r.converged;
  out.report.robust_scale = sigma;
  return out;
}

Integration integrate(const Image& field, const Image& coverage, const IntegrationOptions& o) {
  Solver solver = o.solver;
  if (solver == Solver::Auto) {
    bool full = !coverage.empty() && coverage.width == field.width && coverage.height == field.height;
    for (std::size_t i = 0; full && i < coverage.pixel_count(); ++i)
      full = coverage.pixels[i * std::size_t(coverage.channels)] > 0.0f;
    solver = full ? Solver::Dct : Solver::Multigrid;
  }
  switch (solver) {
    case Solver::Dct: return integrate_dct(field, coverage);
    case Solver::ConjugateGradient: {
      CgOptions c;
      c.tolerance = o.tolerance;
      if (o.max_iterations > 0) c.max_iterations = o.max_iterations;
      return integrate_cg(field, coverage, c);
    }
    case Solver::Direct: return integrate_direct(field, coverage);
    case Solver::Robust: return integrate_robust(field, coverage, o.robust);
    case Solver::Multigrid:
    case Solver::Auto: break;
  }
  MultigridOptions m;
  m.tolerance = o.tolerance;
  if (o.max_iterations > 0) m.max_iterations = o.max_iterations;
  return integrate_multigrid(field, coverage, m);
}

namespace {
const std::pair<Solver, const char*> kSolverNames[] = {{Solver::Auto, "auto"},
                                                        {Solver::Dct, "dct"},
                                                        {Solver::ConjugateGradient, "cg"},
                                                        {Solver::Direct, "direct"},
                                                        {Solver::Multigrid, "multigrid"},
                                                        {Solver::Robust, "robust"}};
}  // namespace

Solver parse_solver(const std::string& name, const std::string& where) {
  for (const auto& [s, n] : kSolverNames)
    if (name == n) return s;
  fail(where, "\"" + name + "\" is not a solver (auto, dct, cg, direct, multigrid, robust)");
}

std::string solver_name(Solver solver) {
  for (const auto& [s, n] : kSolverNames)
    if (s == solver) return n;
  return "?";
}

}  // namespace mock3d::modeling
