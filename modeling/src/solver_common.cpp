#include "solver_common.h"

namespace mock3d::modeling::detail {

Integration finish(const GridProblem& p, Vec& x, const Vec& b, const std::string& solver) {
  Integration out;
  out.report.solver = solver;
  out.report.components = p.components;
  out.report.relative_residual = relative_residual(p, p.wx, p.wy, x, b);
  remove_component_means(p, x);
  out.height = to_image(p, x);
  return out;
}

}  // namespace mock3d::modeling::detail
