#include "mock3d/core/shape_map.h"

#include <algorithm>
#include <cmath>

#include "mock3d/core/error.h"
#include "mock3d/core/glsl_math.h"

namespace mock3d {

ShapeMap decode_shape_map(const Image& enc, const ShapeMapOptions& opt, const std::string& source) {
  if (enc.empty()) fail(source, "empty image");
  if (enc.channels < 3) fail(source, std::to_string(enc.channels) + " channel(s); a shape map needs R, G, B (and optional alpha)");
  if (!(opt.quality > 0.0 && opt.quality <= 1.0)) fail(source, "quality must be in (0, 1]");
  if (!(opt.n2_min > 0.0 && opt.n2_min < 1.0)) fail(source, "n2_min must be in (0, 1)");

  ShapeMap s;
  s.width = enc.width;
  s.height = enc.height;
  s.normal = Image(enc.width, enc.height, 3);
  s.thickness = Image(enc.width, enc.height, 1);
  s.coverage = Image(enc.width, enc.height, 1);
  const bool has_alpha = enc.channels >= 4;
  const glsl::vec2 flip(opt.flip_x ? -1.0 : 1.0, opt.flip_y ? -1.0 : 1.0);
  const int blue = opt.blue == BlueChannel::Thickness ? 0 : opt.blue == BlueChannel::NormalZ ? 1 : 2;

  for (int v = 0; v < enc.height; ++v) {
    for (int u = 0; u < enc.width; ++u) {
      const float r = enc.at(u, v, 0), g = enc.at(u, v, 1), b = enc.at(u, v, 2);
      const float a = has_alpha ? enc.at(u, v, 3) : 1.0f;
      if (!(std::isfinite(r) && std::isfinite(g) && std::isfinite(b) && std::isfinite(a))) {
        if (s.nonfinite_pixels++ == 0) { s.first_nonfinite_u = u; s.first_nonfinite_v = v; }
      }
      // The decode rule shared with the GPU's decode pass (shape.glsl).
      const glsl::vec2 domain = glsl::decode_domain(glsl::vec4(r, g, b, a), blue, has_alpha);
      s.coverage.at(u, v) = float(domain.x);
      if (domain.x > 0.0) {
        const glsl::vec3 n = glsl::decode_normal(glsl::vec2(r, g), flip, opt.quality, opt.n2_min);
        s.normal.at(u, v, 0) = float(n.x);
        s.normal.at(u, v, 1) = float(n.y);
        s.normal.at(u, v, 2) = float(n.z);
        s.thickness.at(u, v) = float(domain.y);
      } else {
        s.normal.at(u, v, 2) = 1.0f;
      }
    }
  }
  return s;
}

void attach_displacement(ShapeMap& shape, const Image& d, DisplacementMode mode, const std::string& source) {
  if (mode == DisplacementMode::None) {
    shape.displacement = Image();
    shape.displacement_mode = DisplacementMode::None;
    return;
  }
  if (d.empty()) fail(source, "empty image");
  if (d.width != shape.width || d.height != shape.height)
    fail(source, std::to_string(d.width) + "x" + std::to_string(d.height) + " does not match the shape map's " +
                     std::to_string(shape.width) + "x" + std::to_string(shape.height) +
                     " (resample it, or set the layer's \"resample\": true)");
  shape.displacement = Image(d.width, d.height, 1);
  for (int v = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u) {
      // The rule the GPU's decode pass applies to the same sample (shape.glsl).
      shape.displacement.at(u, v) = float(glsl::decode_height(double(d.at(u, v, 0)), mode == DisplacementMode::Absolute ? 2 : 1));
    }
  shape.displacement_mode = mode;
}

Image gradient_field(const ShapeMap& shape) {
  Image g(shape.width, shape.height, 2);
  for (int v = 0; v < shape.height; ++v)
    for (int u = 0; u < shape.width; ++u) {
      if (!shape.inside(u, v)) continue;
      const glsl::vec2 gv = glsl::gradient_from_normal(
          glsl::vec3(shape.normal.at(u, v, 0), shape.normal.at(u, v, 1), shape.normal.at(u, v, 2)));
      g.at(u, v, 0) = float(gv.x);
      g.at(u, v, 1) = float(gv.y);
    }
  return g;
}

double domain_box_margin(double scale) { return std::max(1.0, 0.5 * scale + 0.5); }

std::array<int, 4> domain_bounds(const ShapeMap& s) {
  int u0 = s.width, v0 = s.height, u1 = -1, v1 = -1;
  for (int v = 0; v < s.height; ++v)
    for (int u = 0; u < s.width; ++u)
      if (s.inside(u, v)) {
        u0 = std::min(u0, u);
        v0 = std::min(v0, v);
        u1 = std::max(u1, u);
        v1 = std::max(v1, v);
      }
  if (u1 < 0) return {0, 0, 0, 0};
  return {u0, v0, u1 + 1, v1 + 1};
}

Image encode_shape_map(const Image& normal, const Image& thickness, const Image& coverage) {
  if (normal.channels < 2 || thickness.channels < 1 || coverage.channels < 1 || normal.width != thickness.width ||
      normal.height != thickness.height || normal.width != coverage.width || normal.height != coverage.height)
    fail("encode_shape_map", "normal (>= 2 channels), thickness and coverage must have one size");
  Image out(normal.width, normal.height, 4);
  for (int v = 0; v < normal.height; ++v)
    for (int u = 0; u < normal.width; ++u) {
      const float cov = coverage.at(u, v);
      out.at(u, v, 0) = cov > 0 ? 0.5f * (normal.at(u, v, 0) + 1.0f) : 0.5f;
      out.at(u, v, 1) = cov > 0 ? 0.5f * (normal.at(u, v, 1) + 1.0f) : 0.5f;
      out.at(u, v, 2) = cov > 0 ? thickness.at(u, v) : 0.0f;
      out.at(u, v, 3) = cov;
    }
  return out;
}

}  // namespace mock3d
