#pragma once
// Colour encodings (docs/conventions.md, "Colour"). Colour images are sRGB-encoded by default and
// blended in that encoded space, as paint programs do; `blend: linear` converts to linear light
// first. Data maps (shape, thickness, displacement) are never converted.
#include "mock3d/core/image.h"

namespace mock3d {

/// The sRGB transfer function (IEC 61966-2-1), encoded -> linear, for one sample in [0, 1]
/// (values outside are mirrored through 0 and extended linearly above 1).
float srgb_to_linear(float encoded);
/// Inverse of srgb_to_linear.
float linear_to_srgb(float linear);

/// Converts the colour channels (all but a 4th alpha channel) of `image` to `target` in place.
/// Data images are refused (an Error): they are not colour.
void convert_encoding(Image& image, Encoding target);

}  // namespace mock3d
