#pragma once
// What the tests of the grid march share (test_light_lines.cpp, test_line_march_both_ways.cpp):
// the lights whose grids they build over one domain box, and shells along a few of a grid's lines
// for the march to run through. Include after mock3d/core/glsl_math.h (namespace mock3d::glsl).
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "mock3d/core/scene.h"

namespace mock3d::glsl {
namespace {

[[maybe_unused]] Light point(double x, double y, double z) {
  Light l;
  l.position = {x, y, z};
  return l;
}
[[maybe_unused]] Light directional(double x, double y, double z) {
  Light l;
  l.type = LightType::Directional;
  l.direction = {x, y, z};
  return l;
}

const std::array<double, 4> kBox = {40.5, 60.25, 200.0, 230.75};  // pixels, of a 256 x 256 output

[[maybe_unused]] std::vector<Light> lights() {
  return {point(0.3, 0.6, 0.4),    // foot inside the box: a fan all round
          point(-0.4, 1.3, 0.5),   // outside, beyond a corner: two edges
          point(0.5, -0.6, 0.5),   // outside, below the middle: three edges
          point(0.79, 0.5, 0.3),   // just inside an edge
          directional(-0.6, 0.3, 0.5), directional(0.0, 1.0, 0.2), directional(1.0, 0.0, 0.7)};
}

/// Shells (hi, lo, front, status) of w samples along each of h lines, row after row, with gaps
/// outside the domain (status 0) every 53 samples and rays stopping (status -1) at the lines' end.
/// `rough`: bumps with noise as large as the film, so rays cross the shell every few samples.
/// Otherwise smooth slopes under a film of 0.01 over a back 0.05 below, so that a ray leaving its
/// surface at a grazing angle stays in its own film, and one that re-enters the shell stays in
/// it, for tens of samples.
[[maybe_unused]] std::vector<vec4> march_shells(int w, int h, bool rough, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<vec4> bounds(std::size_t(w) * std::size_t(h));
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const double status = (i % 53 < 4) ? 0.0 : (i > w - 3 ? -1.0 : 1.0);
      vec4 b(-1e30, 1e30, 0.0, status);
      if (status > 0.5 && rough) {
        const double front = 0.05 * std::sin(0.05 * i + j) + 0.02 * unit(rng);
        b = vec4(front + 0.004, front - 0.03 * unit(rng) - 0.004, front, 1.0);
      } else if (status > 0.5) {
        const double front = 0.08 * std::sin(0.013 * i + 0.7 * j) + 0.0005 * unit(rng);
        b = vec4(front + 0.01, front - 0.05, front, 1.0);
      }
      bounds[std::size_t(j) * std::size_t(w) + std::size_t(i)] = b;
    }
  return bounds;
}

}  // namespace
}  // namespace mock3d::glsl
