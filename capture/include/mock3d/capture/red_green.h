#pragma once
// Photographs under a red light and a green light to shape maps (SPEC §8, seed §4.3.4).
#include <array>

#include "mock3d/core/image.h"

namespace mock3d::capture {

struct RedGreenOptions {
  std::array<float, 3> key_colour{1.0f, 1.0f, 0.0f};  ///< background colour (sRGB-encoded)
  float key_tolerance = 0.15f;   ///< max RGB distance to the key that counts as background
  int cleanup_radius = 1;        ///< morphological opening radius (pixels) of the mask; 0: none
  bool red_from_left = false;    ///< the red light stood on the LEFT (the seed's set-up): flip n0
  float thickness = 0.5f;        ///< constant thickness T inside the object
};

/// A 4-channel shape map from one photo lit by a red light from the right (n0) and a green light
/// from the top (n1): each channel is normalised to [-1, 1] over the object (its darkest and
/// brightest 1% map to -1 and +1), the background (near the key colour) gets alpha 0.
/// Throws Error for photos with fewer than 3 channels or no object left after keying.
Image shape_from_red_green(const Image& photo, const RedGreenOptions& options = {});

}  // namespace mock3d::capture
