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

namespace {

// Half resolution: a coarse pixel is in D when any of its (up to 4) children is, with the mean G
// of those children. Scene units are unchanged (S halves, h doubles).
void downsample(const Image& field, const Image& coverage, Image& cf, Image& cc) {
  const int w = (field.width + 1) / 2, h = (field.height + 1) / 2;
  cf = Image(w, h, 2);
  cc = Image(w, h, 1);
  for (int V = 0; V < h; ++V)
    for (int U = 0; U < w; ++U) {
      double gx = 0, gy = 0;
      int n = 0;
      for (int v = 2 * V; v < std::min(2 * V + 2, field.height); ++v)
        for (int u = 2 * U; u < std::min(2 * U + 2, field.width); ++u)
          if (coverage.at(u, v, 0) > 0.0f) {
            gx += double(field.at(u, v, 0));
            gy += double(field.at(u, v, 1));
            ++n;
          }
      if (!n) continue;
      cf.at(U, V, 0) = float(gx / n);
      cf.at(U, V, 1) = float(gy / n);
      cc.at(U, V) = 1.0f;
    }
}

// The coarse height carried to the fine pixels: each fine pixel takes its parent's height plus
// the fine field's slope times its offset from the parent's centre, so slopes stay smooth and a
// step between two parents stays a step (interpolating across it would blur it over 2 pixels).
detail::Vec upsample(const detail::GridProblem& p, const Image& coarse, const Image& field) {
  detail::Vec x(p.size(), 0.0);
  for (int v = 0; v < p.h; ++v)
    for (int u = 0; u < p.w; ++u) {
      const std::size_t i = p.index(u, v);
      if (!p.inside[i]) continue;
      const int U = u / 2, V = v / 2;
      const double dx = ((u + 0.5) - (2 * U + 1)) * p.pixel, dy = -((v + 0.5) - (2 * V + 1)) * p.pixel;
      x[i] = double(coarse.at(U, V)) + double(field.at(u, v, 0)) * dx + double(field.at(u, v, 1)) * dy;
    }
  return x;
}

struct RobustLevel {
  detail::Vec x;
  int rounds = 0, inner = 0;
  double relative_residual = 0;
  bool converged = false;
};

// Robust integration of one level, started from the robust height of the level below (half
// resolution) while the image is larger than 64 pixels on its longer side, else from least
// squares. sigma: the finest level's robust scale (slope units), shared by every level, so the
// threshold means the same slope everywhere. Coarse to fine, each level starts with the steps
// already in place; started from least squares at full resolution IRLS needs more rounds the
// larger the image (a 1024^2 step kept 8 % after 10 rounds, 20 % after 30).
RobustLevel robust_level(const Image& field, const Image& coverage, const RobustOptions& o, double sigma,
                         detail::GridProblem& p, bool finest) {
  p = detail::make_problem(field, coverage, "integrate_robust");
  if (sigma < 0) sigma = robust_scale(p);
  RobustLevel out;
  const bool coarsest = !(std::max(p.w, p.h) > 64 && std::min(p.w, p.h) >= 2);
  // Below finer levels the coarsest one costs little and carries the steps up: 4x the budget.
  const int budget = coarsest && !finest ? 4 * o.max_rounds : o.max_rounds;
  if (!coarsest) {
    Image cf, cc;
    downsample(field, coverage, cf, cc);
    detail::GridProblem cp;
    const RobustLevel coarse = robust_level(cf, cc, o, sigma, cp, false);
    out.x = upsample(p, detail::to_image(cp, coarse.x), field);
    out.inner = coarse.inner;
  } else {
    out.x.assign(p.size(), 0.0);
    const detail::Vec b = detail::divergence(p, p.wx, p.wy);
    const detail::IterativeResult r = detail::solve_multigrid(p, p.wx, p.wy, b, out.x, o.inner.tolerance,
                                                              o.inner.max_iterations, o.inner.krylov,
                                                              o.inner.pre_smooth, o.inner.post_smooth);
    out.inner += r.iterations;
    out.relative_residual = r.relative_residual;
    out.converged = r.converged;
  }
  if (sigma == 0.0) {  // a zero field: F = 0 is exact
    out.converged = true;
    return out;
  }
  const double eps = o.threshold * sigma * p.pixel;
  const std::size_t s = std::size_t(p.stride);
  detail::Vec wx(p.size(), 0.0), wy(p.size(), 0.0), previous, change(p.size());
  bool settled = false;
  while (!settled && out.rounds < budget) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.wx[i] > 0) wx[i] = irls_weight(o.loss, out.x[i + 1] - out.x[i] - p.gx[i], eps);
      if (p.wy[i] > 0) wy[i] = irls_weight(o.loss, out.x[i + s] - out.x[i] - p.gy[i], eps);
    }
    const detail::Vec b = detail::divergence(p, wx, wy);
    previous = out.x;
    const detail::IterativeResult r = detail::solve_multigrid(p, wx, wy, b, out.x, o.inner.tolerance,
                                                              o.inner.max_iterations, o.inner.krylov,
                                                              o.inner.pre_smooth, o.inner.post_smooth);
    out.inner += r.iterations;
    out.relative_residual = r.relative_residual;
    out.converged = r.converged;
    ++out.rounds;
    detail::remove_component_means(p, out.x);
    detail::remove_component_means(p, previous);
    for (std::size_t i = 0; i < change.size(); ++i) change[i] = out.x[i] - previous[i];
    const double scale = rms(out.x);
    settled = scale == 0.0 || rms(change) <= o.tolerance * scale;
  }
  out.converged = out.converged && settled;
  return out;
}

}  // namespace

Integration integrate_robust(const Image& field, const Image& coverage, const RobustOptions& o) {
  check(o.inner, "integrate_robust");
  if (!(o.threshold > 0) || o.max_rounds < 0 || !(o.tolerance > 0))
    fail("integrate_robust", "needs threshold > 0, max_rounds >= 0 and tolerance > 0");
  detail::GridProblem p;
  RobustLevel r = robust_level(field, coverage, o, -1.0, p, true);
  const detail::Vec b_ls = detail::divergence(p, p.wx, p.wy);
  Integration out = detail::finish(p, r.x, b_ls, "robust");
  out.report.iterations = r.rounds;
  out.report.inner_iterations = r.inner;
  out.report.relative_residual = r.relative_residual;
  out.report.converged = r.converged;
  out.report.robust_scale = robust_scale(p);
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
