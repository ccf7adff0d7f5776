#include "studio/inspect.h"

#include <algorithm>

#include "mock3d/core/error.h"
#include "mock3d/core/glsl_math.h"
#include "mock3d/modeling/curl.h"
#include "mock3d/modeling/diagnostics.h"
#include "mock3d/modeling/poisson.h"

namespace mock3d::studio {

const char* inspect_name(Inspect view) {
  switch (view) {
    case Inspect::Composite: return "Composite";
    case Inspect::Shading: return "c (shading)";
    case Inspect::Diffuse: return "c_D (diffuse)";
    case Inspect::AmbientOcclusion: return "c_A (ambient occlusion)";
    case Inspect::Shadow: return "c_S (shadow)";
    case Inspect::Normal: return "Normals";
    case Inspect::Height: return "Height";
    case Inspect::Coverage: return "Coverage";
    case Inspect::Curl: return "Curl";
    case Inspect::Residual: return "Residual";
  }
  return "?";
}

Inspect parse_inspect(const std::string& name, const std::string& option) {
  static const char* names[kInspectCount] = {"composite", "c", "c_D", "c_A", "c_S", "normal", "height", "coverage", "curl", "residual"};
  for (int k = 0; k < kInspectCount; ++k)
    if (name == names[k]) return Inspect(k);
  fail(option, "\"" + name + "\" is not one of composite, c, c_D, c_A, c_S, normal, height, coverage, curl, residual");
}

const char* inspect_legend(Inspect view) {
  switch (view) {
    case Inspect::Composite: return "The render: every layer over the background.";
    case Inspect::Shading: return "c after combining and remapping: black 0 (dark control) to white 1 (light control).";
    case Inspect::Diffuse: return "c_D = n . l toward light 0, clamped: black faces away, white faces the light.";
    case Inspect::AmbientOcclusion: return "c_A: darker where the shape folds in (concave), brighter on convex rims (mean form).";
    case Inspect::Shadow: return "c_S toward light 0: black fully shadowed, white fully lit.";
    case Inspect::Normal: return "(n + 1) / 2: red faces right, green faces up, blue faces you.";
    case Inspect::Height: return "Fuzzy height toward light 0 (own height): lowest black, highest white.";
    case Inspect::Coverage: return "Coverage of the domain: black outside, white fully covered.";
    case Inspect::Curl: return "curl G: red counter-clockwise, blue clockwise, grey none (an impossible shape shows colour).";
    case Inspect::Residual: return "|grad F - G| of the least-squares height: black fits, yellow cannot be any height field.";
  }
  return "";
}

namespace {

float coverage_at(const Image& coverage, std::size_t p) {
  return coverage.empty() ? 1.0f : std::clamp(coverage.pixels[p * std::size_t(coverage.channels)], 0.0f, 1.0f);
}

}  // namespace

Image grey_view(const Image& values, int channel, const Image& coverage) {
  Image out(values.width, values.height, 4, 0.0f, Encoding::SRGB);
  for (std::size_t p = 0; p < out.pixel_count(); ++p) {
    const float v = std::clamp(values.pixels[p * std::size_t(values.channels) + std::size_t(channel)], 0.0f, 1.0f);
    float* o = &out.pixels[p * 4];
    o[0] = o[1] = o[2] = v;
    o[3] = coverage_at(coverage, p) > 0.0f ? 1.0f : 0.0f;
  }
  return out;
}

Image normal_view(const Image& normal, const Image& coverage) {
  Image out(normal.width, normal.height, 4, 0.0f, Encoding::SRGB);
  for (std::size_t p = 0; p < out.pixel_count(); ++p) {
    const float* n = &normal.pixels[p * std::size_t(normal.channels)];
    float* o = &out.pixels[p * 4];
    for (int c = 0; c < 3; ++c) o[c] = std::clamp(0.5f * (n[c] + 1.0f), 0.0f, 1.0f);
    o[3] = coverage_at(coverage, p) > 0.0f ? 1.0f : 0.0f;
  }
  return out;
}

Image diffuse_view(const Image& normal, const Image& coverage, const Light& light) {
  Image out(normal.width, normal.height, 4, 0.0f, Encoding::SRGB);
  const double S = std::max(normal.width, normal.height);
  for (int v = 0; v < normal.height; ++v)
    for (int u = 0; u < normal.width; ++u) {
      const std::size_t p = std::size_t(v) * std::size_t(normal.width) + std::size_t(u);
      const float* n = &normal.pixels[p * std::size_t(normal.channels)];
      const glm::dvec3 nn(n[0], n[1], n[2]);
      const glm::dvec3 pos((u + 0.5) / S, (normal.height - v - 0.5) / S, 0.0);
      const double c = light.type == LightType::Point ? glsl::diffuse_point(nn, pos, light.position, light.falloff_distance)
                                                      : glsl::diffuse_directional(nn, light.direction);
      float* o = &out.pixels[p * 4];
      o[0] = o[1] = o[2] = float(c);
      o[3] = coverage_at(coverage, p) > 0.0f ? 1.0f : 0.0f;
    }
  return out;
}

Image ao_view(const Image& ao, const Image& coverage, const Layer& layer) {
  Image out(ao.width, ao.height, 4, 0.0f, Encoding::SRGB);
  const bool product = layer.combine.mode == Combine::Product;
  for (std::size_t p = 0; p < out.pixel_count(); ++p) {
    const float c = float(glsl::ao_term(ao.pixels[p * std::size_t(ao.channels)], layer.ao.gain, product));
    float* o = &out.pixels[p * 4];
    o[0] = o[1] = o[2] = c;
    o[3] = coverage_at(coverage, p) > 0.0f ? 1.0f : 0.0f;
  }
  return out;
}

DiagnosticViews diagnostic_views(const ShapeMap& shape) {
  DiagnosticViews out;
  const Image coverage = modeling::opaque_core(shape.coverage);
  bool any = false;
  for (float c : coverage.pixels) any = any || c > 0.0f;
  if (!any) {  // an empty shape: nothing to diagnose
    out.curl = out.residual = Image(shape.width, shape.height, 4, 0.0f, Encoding::SRGB);
    return out;
  }
  const Image field = gradient_field(shape);
  const modeling::Integration f = modeling::integrate(field, coverage);
  const modeling::Diagnostics d = modeling::diagnose_field(field, coverage, f.height);
  out.curl = modeling::curl_preview(modeling::curl_of_field(field, coverage), coverage, modeling::curl_preview_scale(d));
  out.residual = modeling::residual_preview(modeling::residual_map(field, coverage, f.height), coverage, d.rms_slope);
  out.non_integrable_share = d.non_integrable_share;
  return out;
}

}  // namespace mock3d::studio
