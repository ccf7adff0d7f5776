#pragma once
// The pass plan (SPEC §5): which passes a scene needs, and why. Pure: no GL, testable on its own.
// The renderer runs exactly the planned passes; `mock3d render --explain` prints the plan with
// the time of each pass.
#include <string>
#include <vector>

#include "mock3d/core/scene.h"
#include "mock3d/core/scene_assets.h"

namespace mock3d::render {

struct PlannedPass {
  int layer = -1;             ///< -1: not tied to one layer
  std::string name;           ///< "decode", "ambient_occlusion", "shadow", "shade", "composite", ...
  std::string reason;         ///< one line, for --explain
  bool light_dependent = false;  ///< re-runs when only the light moves
};

struct Plan {
  std::vector<PlannedPass> passes;
  std::vector<std::string> skipped;  ///< what is left out and why ("layer 0: no reflection: ...")
  bool environment_mips = false;     ///< any layer reads a glossy (blurred) environment
  bool behind_mips = false;          ///< any layer blurs what is behind (translucency)
  /// A billboard scene of several layers: every layer is shaded first, then the layers are
  /// composited per pixel in depth order (the plan's "depth_order" pass) instead of file order.
  bool depth_order = false;
  /// How many times the depth-order composite runs: the scene's optics_iterations when a card
  /// reflects (its reflections then show the other cards), else 1.
  int optics_iterations = 1;

  bool has(const std::string& name, int layer = -2) const;
};

/// An upper estimate of the memory a render of `scene` at w x h takes, in bytes, from the plan's
/// passes before any image is loaded: the render targets of every pass (RGBA32F, 16 bytes a
/// pixel), the light-line grids, the picture read back, and `image_pixels` pixels of input maps
/// held as float RGBA (twice: decoded and uploaded). On llvmpipe all of it is the machine's memory.
unsigned long long estimate_render_bytes(const Scene& scene, const Plan& plan, int w, int h, unsigned long long image_pixels);

/// True when every control image of the layer has alpha 1 at every pixel (alpha_I = 1).
bool controls_are_opaque(const LayerAssets& assets);

/// True when alpha_C = alpha_G alpha_I is 1 at every pixel of the layer: nothing behind or in
/// front can show, so the layer needs no environment or background lookups.
inline bool layer_is_opaque(const Layer& layer, bool controls_opaque) { return controls_opaque && layer.alpha >= 1.0; }

/// Whether the shading of a layer uses c_D: not when the thin film already carries the cosine
/// (shadows with tf > 0), whatever the combination: c_D would count n . l twice.
bool layer_uses_diffuse(const Layer& layer);

Plan plan_render(const Scene& scene, const SceneAssets& assets);
/// The same from what the plan reads of the assets: controls_are_opaque() of each layer.
Plan plan_render(const Scene& scene, const std::vector<bool>& controls_opaque);

/// Whether the diffuse term measures a light from the layer's front surface instead of (x, y, 0)
/// (glsl diffuse_point_position): when its heights are true depths — an absolute displacement
/// with s1 > 0, whatever the shadow's gain — or in a scene with cards.
bool diffuse_at_surface(const Layer& layer, bool has_map, bool scene_has_cards);

/// Whether the ambient occlusion pass of `layer` (method "normals") computes its sums by FFT at a
/// w x h output (render/src/ao_fft.h): on a software device (llvmpipe), where the window's
/// (2M + 1)^2 samples a pixel are the CPU's work, when the spacing is a whole number of pixels.
/// Otherwise the shader sums the window. Both give the same A to single precision.
bool ambient_occlusion_by_fft(const Layer& layer, int w, int h, bool software_device);

}  // namespace mock3d::render
