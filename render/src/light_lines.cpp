#include "mock3d/render/light_lines.h"

#include <algorithm>
#include <cmath>

namespace mock3d::render {
namespace {
constexpr double kPi = 3.14159265358979323846;
double wrap_pi(double x) { return x - 2 * kPi * std::floor((x + kPi) / (2 * kPi)); }
}  // namespace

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
    g.a = {si * hs * eu + sj * hl * -ev, si * hs * ev + sj * hl * eu, eu, ev};
    g.b = {hs, hl, 0.0, 0.0};
    g.samples = int(samples);
    g.lines = int(lines);
    return g;
  }
  // A point light: lines through its foot c, sample 0 beyond the farthest corner, i toward c.
  const double cu = light.position.x * S, cv = height - light.position.y * S;
  double r_max = 0;
  for (const auto& c : corners) r_max = std::max(r_max, std::hypot(c[0] - cu, c[1] - cv));
  const double du = std::max({box[0] - cu, 0.0, cu - box[2]}), dv = std::max({box[1] - cv, 0.0, cv - box[3]});
  const double r_min = std::hypot(du, dv);
  const double r0 = r_max + 2 * hs;
  if (r_min <= 2 * hs + 2 * hl) {  // the foot is in or beside the box: the whole circle
    const double samples = std::ceil(r0 / hs) + 2;
    const double lines = std::min(std::ceil(2 * kPi * r_max / hl), double(max_size));
    if (samples > max_size || lines < 8) return g;
    g.kind = 2;
    g.a = {cu, cv, 0.0, 2 * kPi / lines};
    g.b = {hs, hl, r0, lines / 2};
    g.samples = int(samples);
    g.lines = int(lines);
    return g;
  }
  const double mid = std::atan2(0.5 * (box[1] + box[3]) - cv, 0.5 * (box[0] + box[2]) - cu);
  double p0 = 1e300, p1 = -1e300;
  for (const auto& c : corners) {
    const double p = wrap_pi(std::atan2(c[1] - cv, c[0] - cu) - mid);
    p0 = std::min(p0, p), p1 = std::max(p1, p);
  }
  double dtheta = hl / r_max;
  double lines = std::ceil((p1 - p0) / dtheta) + 5;
  if (lines > max_size) {
    lines = max_size;
    dtheta = (p1 - p0) / (lines - 5);
  }
  const double samples = std::ceil((r0 - (r_min - 2 * hs)) / hs) + 1;
  if (samples > max_size) return g;
  g.kind = 1;
  g.a = {cu, cv, mid + 0.5 * (p0 + p1), dtheta};
  g.b = {hs, hl, r0, 0.5 * (lines - 1)};
  g.samples = int(samples);
  g.lines = int(lines);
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
