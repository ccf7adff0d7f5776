#pragma once
// Pieces every solver shares (internal header): finishing a solution into an Integration.
#include <string>
#include <vector>

#include "grid_problem.h"
#include "mock3d/modeling/poisson.h"

namespace mock3d::modeling::detail {

/// Fixes the free constants (mean 0 per component), converts x to the height image and fills
/// the report's solver, components and (least-squares, unit weights) relative residual.
Integration finish(const GridProblem& p, Vec& x, const Vec& b, const std::string& solver);

}  // namespace mock3d::modeling::detail
