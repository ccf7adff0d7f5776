#pragma once
// The pass inspector (docs/studio.md, "Inspect"): each intermediate the renderer or `diagnose`
// computes, as a picture a person can read. Pure functions of images, no window: the studio shows
// what they return, tests call them directly.
#include <string>

#include "mock3d/core/image.h"
#include "mock3d/core/scene.h"
#include "mock3d/core/shape_map.h"

namespace mock3d::studio {

enum class Inspect {
  Composite,         ///< the render
  Shading,           ///< c: the combined shading parameter(s) of the layer
  Diffuse,           ///< c_D toward light 0
  AmbientOcclusion,  ///< c_A
  Shadow,            ///< c_S toward light 0
  Normal,            ///< n as (n + 1) / 2 in RGB
  Height,            ///< the fuzzy height toward light 0, lowest black to highest white
  Coverage,          ///< the domain's coverage
  Curl,              ///< curl G, diverging blue / grey / red (diagnose's curl.png)
  Residual,          ///< |grad F - G| of the least-squares height (diagnose's residual.png)
};
inline constexpr int kInspectCount = 10;
const char* inspect_name(Inspect view);   ///< "c_D (diffuse)", ...
const char* inspect_legend(Inspect view); ///< one line: what black and white mean
/// The views by their command-line names: composite, c, c_D, c_A, c_S, normal, height, coverage,
/// curl, residual. Error naming `option` for another name.
Inspect parse_inspect(const std::string& name, const std::string& option);

/// Display pictures (RGBA, sRGB-encoded, alpha 0 outside the domain) from the renderer's views
/// of one layer (render::View). `normal` is View::Normal's (n_x, n_y, n_z, T), `coverage`
/// View::Coverage's.
Image grey_view(const Image& values, int channel, const Image& coverage);
Image normal_view(const Image& normal, const Image& coverage);
/// c_D = the clamped cosine toward `light` at every pixel centre (scene space, z = 0), from the
/// decoded normals, with the same shading function as the GPU (glsl/shading.glsl).
Image diffuse_view(const Image& normal, const Image& coverage, const Light& light);
/// c_A = ao_term(A) with the layer's gain and its combination's form (product or mean).
Image ao_view(const Image& ao, const Image& coverage, const Layer& layer);

/// curl and residual of a decoded shape (diagnose's maps and colour scales, on its opaque core).
struct DiagnosticViews {
  Image curl, residual;
  double non_integrable_share = 0;  ///< diagnose's figure, for the legend
};
DiagnosticViews diagnostic_views(const ShapeMap& shape);

/// The diagnostic views of the selected layer, computed once per (layer, shape, reload).
struct InspectCache {
  std::string key;
  DiagnosticViews views;
};

}  // namespace mock3d::studio
