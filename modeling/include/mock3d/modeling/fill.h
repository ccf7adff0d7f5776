#pragma once
// Smooth fills (harmonic inpainting) on the pixel grid, with the sketch solver's machinery
// (docs/sketch-format.md, "How a sketch is solved"): what capture uses for the pixels a photo
// cannot decide.
#include "mock3d/core/image.h"

namespace mock3d::modeling {

/// Laplace's equation over `domain` (1 channel, a pixel is in it when > 0; 4-neighbours connect)
/// with the pixels where `known` > 0 fixed at their `values` (1 to 4 channels): every other pixel
/// of the domain gets the smooth (harmonic) fill of them, within their range (maximum principle).
/// A piece of the domain that no known pixel reaches gets the mean of all known values. Pixels
/// outside the domain keep their values. Sizes must agree (an Error otherwise). `tolerance`: the
/// relative residual the solve reaches.
Image harmonic_fill(const Image& values, const Image& known, const Image& domain, double tolerance = 1e-5);

}  // namespace mock3d::modeling
