#pragma once
// What the tests of the grid march share (test_light_lines.cpp, test_line_march_both_ways.cpp):
// the lights whose grids they build over one domain box, a few of each grid's lines, shells along
// them for the march to run through, and the accessors of the shared GLSL that a march over
// arrays does not read. Include after cpu_lines.h (namespace mock3d::glsl), before lines.glsl.
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "cpu_lines.h"
#include "mock3d/core/scene.h"
#include "mock3d/render/light_lines.h"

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

// A 256 x 256 layer, inside everywhere (only the pixel-side functions read these).
ivec2 grid_size() { return ivec2(256, 256); }
vec4 texel_geo(ivec2) { return vec4(0.0, 0.0, 1.0, 0.0); }
vec4 texel_aux(ivec2) { return vec4(1.0, 0.0, 0.0, 0.0); }
vec4 line_result_at(ivec2) { return vec4(0.0); }

/// The first 4 lines (of at most 200 samples) of light l's grid over kBox, and the light as
/// line_march takes it: type 0 a point light at v, 1 a directional light toward v.
struct MarchLight {
  LineFrame F;
  int type = 0;
  vec3 v;
};
[[maybe_unused]] MarchLight march_light(const Light& l) {
  const render::LineGrid G = render::light_line_grid(l, kBox, 256, 256, 1.0 / 256);
  MarchLight m{frame_of(G), l.type == LightType::Point ? 0 : 1, l.type == LightType::Point ? l.position : l.direction};
  m.F.n = ivec2(std::min(G.samples, 200), 4);  // a few lines are enough
  return m;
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
