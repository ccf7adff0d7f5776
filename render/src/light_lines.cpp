#include "mock3d/render/light_lines.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

// line_grid.glsl in double (glsl_math.h): the grid is built by the functions the stages use.
#include "cpu_lines.h"
#include "mock3d/core/error.h"

namespace mock3d::render {
namespace {
// The first sample of line j (continuous) inside the box; 1e300 when the line misses it.
double entry_sample(const LineGrid& g, const glsl::LineFrame& F, double j) {
  if (g.kind == 0) {  // p(i) = o + i hs e + j hl e_perp against the box's two slabs
    const double ox = g.a[0] - j * g.b[1] * g.a[3], oy = g.a[1] + j * g.b[1] * g.a[2];
    const double dx = g.b[0] * g.a[2], dy = g.b[0] * g.a[3];
    double lo = -1e300, hi = 1e300;
    auto slab = [&](double o, double d, double b0, double b1) {
      if (std::fabs(d) < 1e-15) {
        if (o < b0 || o > b1) lo = 1e300, hi = -1e300;
        return;
      }
      double a = (b0 - o) / d, b = (b1 - o) / d;
      if (a > b) std::swap(a, b);
      lo = std::max(lo, a), hi = std::min(hi, b);
    };
    slab(ox, dx, g.box[0], g.box[2]);
    slab(oy, dy, g.box[1], g.box[3]);
    return lo <= hi ? lo : 1e300;
  }
  const glsl::vec2 x = glsl::chain_point(F, (j - g.b[3]) * g.b[1]);  // where a fan's line leaves the box
  return (g.b[2] - std::hypot(x.x - g.a[0], x.y - g.a[1])) / g.b[0];
}

// LineGrid::rects: chunks of 8 lines, each from 3 samples before the earliest entry into the box
// of any line within 3 lines of the chunk (sampled every quarter line) to the grid's end.
void add_rects(LineGrid& g) {
  const glsl::LineFrame F = glsl::frame_of(g);
  constexpr int kChunk = 8;
  for (int j0 = 0; j0 < g.lines; j0 += kChunk) {
    const int j1 = std::min(j0 + kChunk, g.lines);
    double e = 1e300;
    for (double j = j0 - 3.0; j <= j1 + 3.0; j += 0.25) e = std::min(e, entry_sample(g, F, j));
    if (e >= 1e299) continue;  // no line near the chunk meets the box
    const int i0 = int(std::clamp(std::floor(e) - 3.0, 0.0, double(g.samples)));
    if (i0 < g.samples) g.rects.push_back({i0, j0, g.samples, j1});
  }
}

LineGrid grid_frame(const Light& light, const std::array<double, 4>& box, int width, int height, double step,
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
  // A point light: lines through its foot c that leave the chain of box edges (all four when c is
  // inside) a pixel apart across their direction (lines.glsl edge_lines), sample 0 beyond the
  // farthest corner.
  const double cu = light.position.x * S, cv = height - light.position.y * S;
  double r_max = 0;
  for (const auto& c : corners) r_max = std::max(r_max, std::hypot(c[0] - cu, c[1] - cv));
  const double r0 = r_max + 2 * hs;
  const double samples = std::ceil(r0 / hs) + 2;
  if (samples > max_size) return g;
  // Edges clockwise on screen from the top; a line leaves through edge k when c is on its inner side.
  const bool back[4] = {cv > box[1], cu < box[2], cv < box[3], cu > box[0]};
  int edges = 0, first = 0;
  for (int k = 0; k < 4; ++k) edges += back[k] ? 1 : 0;
  if (edges == 0) return g;
  if (edges < 4)
    for (int k = 0; k < 4; ++k)
      if (back[k] && !back[(k + 3) % 4]) first = k;
  g.kind = edges == 4 ? 2 : 1;
  g.a = {cu, cv, double(first), double(edges)};
  g.box = box;
  g.samples = int(samples);
  const glsl::mat4 c = glsl::fan_chain(glsl::frame_of(g));
  for (int k = 0; k < 16; ++k) g.chain[std::size_t(k)] = c[k / 4][k % 4];
  const double chain = glsl::chain_span(glsl::frame_of(g));  // the lines' parameter J over the chain (edge_lines)
  if (edges == 4) {
    const double lines = std::min(std::ceil(chain / hl), double(max_size));
    g.b = {hs, chain / lines, r0, 0.0};
    g.lines = int(lines);
  } else {
    double spacing = hl, lines = std::ceil(chain / hl) + 5;
    if (lines > max_size) {
      lines = max_size;
      spacing = chain / (lines - 5);
    }
    g.b = {hs, spacing, r0, 2.0};
    g.lines = int(lines);
  }
  return g;
}

}  // namespace

LineGrid light_line_grid(const Light& light, const std::array<double, 4>& box, int width, int height, double step,
                         int max_size) {
  LineGrid g = grid_frame(light, box, width, height, step, max_size);
  if (g.kind >= 0) add_rects(g);
  return g;
}

bool shadow_lines_on_cpu(bool software_device) {
  const char* e = std::getenv("MOCK3D_SHADOW_LINES");
  if (!e || !*e) return software_device;
  const std::string v = e;
  if (v != "device" && v != "cpu") fail("MOCK3D_SHADOW_LINES", "\"" + v + "\" is not one of device, cpu (or unset it)");
  return v == "cpu";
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
