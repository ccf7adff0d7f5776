#pragma once
// Curl of a shape map's gradient field (SPEC §7): where a painted map is an impossible shape.
#include "mock3d/core/image.h"
#include "mock3d/core/shape_map.h"

namespace mock3d::modeling {

/// curl G = dG_y/dx - dG_x/dy of G = -(n_x, n_y)/n_z (scene space, y up), per scene unit (G is
/// dimensionless and one pixel is h = 1/S scene units, S = max(W, H)), so the value does not
/// change with resolution: G = (-y, x) has curl 2 at every size. 1 channel, 0 outside D.
///
/// Discretisation (the one the Poisson solvers use, poisson.h): G is integrated along each edge
/// between 4-neighbours in D by the trapezoid rule; a 2x2 cell of pixels all in D has the
/// circulation C of those edge integrals around it, counter-clockwise with y up, and curl C / h^2
/// (exact for fields linear in x and y; exactly 0 when the edge integrals are differences of a
/// height, O(h^2) for the sampled gradient of a smooth one). A pixel's value is the mean over the
/// cells it is a corner of (up to 4).
/// \note Boundary: only cells wholly inside D count, so the silhouette adds no spurious curl;
/// pixels in no such cell (1-pixel-wide strips and spurs) get 0: along a strip any field is
/// integrable. A field that circles a hole of D with no curl inside D (a Penrose-stair loop) is
/// still impossible; that shows in the least-squares residual (diagnostics.h), not here.
/// \note Slope bound: G comes from normals with n_z >= n2_min (shape_map.h), so |G| is bounded and
/// so is the curl (by 4 |G|max / h). Clamping slopes at that bound is itself a source of curl
/// where the clamped slopes are not radially symmetric.
Image curl_map(const ShapeMap& shape);

/// Same, for a field G given directly: >= 2 channels (G_x, G_y), coverage channel 0 > 0 marks D
/// (same size; an Error otherwise, or for a non-finite G inside D naming the pixel). An empty
/// domain gives an all-zero image.
Image curl_of_field(const Image& field, const Image& coverage);

}  // namespace mock3d::modeling
