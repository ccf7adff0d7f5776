#pragma once
// Curl of a shape map's gradient field (SPEC §7): where a painted map is an impossible shape.
#include "mock3d/core/image.h"
#include "mock3d/core/shape_map.h"

namespace mock3d::modeling {

/// curl G = dG_y/dx - dG_x/dy of G = -(n_x, n_y)/n_z (scene space, y up), in scene units^-1
/// (G is dimensionless, lengths are scene units: one pixel is 1/S with S = max(W, H)).
///
/// Discretisation: central differences where both neighbours are inside D, one-sided where one is,
/// 0 where neither is (so the domain's boundary contributes no spurious curl); image rows grow
/// downward, so d/dy = -d/dv. 1 channel, 0 outside D.
/// \note For a gradient field (G = grad F) the result is 0 up to O(h^2) truncation.
Image curl_map(const ShapeMap& shape);

/// Same, for a 2-channel field G given directly (coverage > 0 marks the domain).
Image curl_of_field(const Image& field, const Image& coverage);

}  // namespace mock3d::modeling
