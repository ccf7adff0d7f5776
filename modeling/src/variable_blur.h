#pragma once
// Spatially varying Gaussian blur of diffusion-curve maps (internal header): Orzan et al.'s blur
// of a diffusion curve image, whose width is itself diffused from the curves.
#include <vector>

namespace mock3d::modeling::detail {

/// The 10-90 % rise of a Gaussian-blurred step is 2 * 1.2816 sigma wide.
constexpr double kRiseWidthPerSigma = 2.0 * 1.2815515655446004;

/// Blurs each plane (w x h floats, row-major) inside `mask` (w x h, > 0 inside; the blur is a
/// normalised convolution over the mask, so nothing leaks in from outside it) with a per-pixel
/// width `width` (pixels: the 10-90 % rise of a step). Widths are realised exactly at a ladder of
/// levels (0.5 px and up by sqrt 2) and interpolated linearly in between; a constant width is
/// exact everywhere. Pixels outside the mask are left as they are.
void variable_blur(std::vector<std::vector<float>>& planes, int w, int h, const std::vector<float>& mask,
                   const std::vector<float>& width);

}  // namespace mock3d::modeling::detail
