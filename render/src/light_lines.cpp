#include "mock3d/render/light_lines.h"

#include <algorithm>
#include <cmath>

namespace mock3d::render {
LineGrid light_line_grid(const Light& light, const std::array<double, 4>& box, int width, int height, double step,
                         int max_size) {
  LineGrid g;
  const double S = std::max(width, height);
  const double hs = step * S;  // pixels between samples
  const double hl = 1.0;       // pixels between lines
  const double corners[4][2] = {{box[0], box[1]}, {box[2], box[1]}, {box[0], box[3]}, {box[2], box[3]}};
  if (!(hs > 0) || box[2] <= box[0] || box[3] <= box[1]) return g;
  if (light.type == LightType::Directional) {
    const glm::dvec3 v = light.direction;
    const double len = std::hypot(v.x, v.y);
    if (len < 1e-9 * std::max(std::fabs(v.z), 1e-30)) return g;  // straight above: each pixel's own closed form
    const double eu = v.x / len, ev = -v.y / len;                  // toward the light, pixels (v down)
    double i0 = 1e300, i1 = -1e300, j0 = 1e300, j1 = -1e300;
    for (const auto& c : corners) {
      const double i = (c[0] * eu + c[1] * ev) / hs, j = (-c[0] * ev + c[1] * eu) / hl;
      i0 = std::min(i0, i), i1 = std::max(i1, i), j0 = std::min(j0, j), j1 = std::max(j1, j);
    }
    const double si = std::floor(i0) - 2, sj = std::floor(j0) - 2;
    const double samples = std::ceil(i1) - si + 3, lines = std::ceil(j1) - sj + 3;
    if (samples > max_size || lines > max_size) return g;
    g.kind = 0;
    g.box = box;
    g.a = {si * hs * eu + sj * hl * -ev, si * hs * ev + sj * hl * eu, eu, ev};
    g.b = {hs, hl, 0.0, 0.0};
    g.samples = int(samples);
    g.lines = int(lines);
    return g;
  }
  // A point light: lines through its foot c, one per pixel of the chain of box edges the lines
  // leave the box through (all four when c is inside), sample 0 beyond the farthest corner.
  const double cu = light.position.x * S, cv = height - light.position.y * S;
  double r_max = 0;
  for (const auto& c : corners) r_max = std::max(r_max, std::hypot(c[0] - cu, c[1] - cv));
  const double r0 = r_max + 2 * hs;
  const double samples = std::ceil(r0 / hs) + 2;
  if (samples > max_size) return g;
  // Edges clockwise on screen from the top; a line leaves through edge k when c is on its inner side.
  const bool back[4] = {cv > box[1], cu < box[2], cv < box[3], cu > box[0]};
  const double len[4] = {box[2] - box[0], box[3] - box[1], box[2] - box[0], box[3] - box[1]};
  int edges = 0, first = 0;
  for (int k = 0; k < 4; ++k) edges += back[k] ? 1 : 0;
  if (edges == 0) return g;
  if (edges < 4)
    for (int k = 0; k < 4; ++k)
      if (back[k] && !back[(k + 3) % 4]) first = k;
  double chain = 0;
  for (int m = 0; m < edges; ++m) chain += len[(first + m) % 4];
  g.a = {cu, cv, double(first), double(edges)};
  g.box = box;
  g.samples = int(samples);
  if (edges == 4) {
    const double lines = std::min(std::ceil(chain / hl), double(max_size));
    g.kind = 2;
    g.b = {hs, chain / lines, r0, 0.0};
    g.lines = int(lines);
  } else {
    double spacing = hl, lines = std::ceil(chain / hl) + 5;
    if (lines > max_size) {
      lines = max_size;
      spacing = chain / (lines - 5);
    }
    g.kind = 1;
    g.b = {hs, spacing, r0, 2.0};
    g.lines = int(lines);
  }
  return g;
}

int line_pyramid_levels(int samples) {
  int l = 0;
  while (l < 15 && (2 << l) <= samples) ++l;
  return l;
}

int line_pyramid_offset(int samples, int level) {
  int off = 0;
  for (int l = 1; l < level; ++l) off += (samples + (1 << l) - 1) >> l;
  return off;
}

}  // namespace mock3d::render
