#pragma once
// The CPU reference renderer: every pass of the GPU renderer in double precision, from the same
// shared GLSL source (mock3d/core/glsl/*.glsl compiled as C++). It is the oracle of the tests
// (GPU against reference, per pass) and the converged result of the accuracy benchmarks. Slow:
// meant for small images (it runs the same per-pixel kernels on the CPU, a few threads).
#include <vector>

#include "mock3d/core/image.h"
#include "mock3d/core/scene.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/render/renderer.h"

namespace mock3d::render {

/// The intermediate results of one layer, as the GPU keeps them (same channels as its views).
struct ReferencePasses {
  Image normal;   ///< (n, T)
  Image aux;      ///< (coverage, n_z, n_x, n_y)
  Image geo;      ///< (G_x, G_y, T or -1 outside, Z)
  Image ao;       ///< A (1 channel), empty without AO
  Image shadow;   ///< c_S per light (4 channels), empty without shadows
  Image detail;   ///< (own height, L_own, L_cast, 0) toward light 0, empty without shadows
  Image shade;    ///< c per axis (4 channels)
};

/// Renders like Renderer::render (same options; the output must not be smaller than the scene's
/// own size: the reference has no mip levels for the maps). `passes`, when given, receives each
/// layer's intermediate results. `threads` <= 0: all cores.
Image reference_render(const Scene& scene, const SceneAssets& assets, const RenderOptions& options,
                       std::vector<ReferencePasses>* passes = nullptr, int threads = 0);

}  // namespace mock3d::render
