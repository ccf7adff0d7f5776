#pragma once
// The GPU mesh baker (SPEC §9, docs/baking.md): rasterises a mesh that is already in the bake
// frame (mock3d/core/mesh.h: fit_to_unit_cube) orthographically along -z in the renderer's OpenGL
// context, and returns the maps of mock3d/core/mesh_bake.h. Per sample of a K x K grid per pixel:
//   1. front pass  depth test LESS on 1 - z: the front surface's normal (toward the viewer) and z;
//   2. peel pass   the same mesh again, keeping only surfaces more than peel_epsilon behind the
//                  front: LESS gives the first surface behind it (first-layer thickness), GREATER
//                  the farthest (ThicknessMode::Farthest);
//   3. resolve     adds the sample into per-pixel sums (additive blending, RGBA32F).
// The sums are read back once and finished on the CPU (finish_bake), exactly as the CPU reference
// (mock3d::modeling::raycast_bake) finishes its own. Memory: five W x H float targets, whatever K.
#include <memory>
#include <string>

#include "mock3d/core/mesh.h"
#include "mock3d/core/mesh_bake.h"
#include "mock3d/render/context.h"

namespace mock3d::render {

struct BakeStats {
  double upload_ms = 0.0;    ///< vertex buffer upload
  double draw_ms = 0.0;      ///< every pass of every sample, with the GPU finished (glFinish)
  double readback_ms = 0.0;  ///< the two sum images
  double finish_ms = 0.0;    ///< finish_bake on the CPU
  double total_ms = 0.0;
  int samples = 0;           ///< K^2
  std::size_t triangles = 0;
};

class MeshBaker {
 public:
  /// Needs a current context (it stays the caller's); compiles and checks the bake programs.
  explicit MeshBaker(GLContext& context);
  ~MeshBaker();
  MeshBaker(const MeshBaker&) = delete;
  MeshBaker& operator=(const MeshBaker&) = delete;

  /// The per-pixel sums of `fitted` (bake frame: x in [0, W/S], y in [0, H/S], z in [0, 1];
  /// parts outside are clipped). Errors for bad options or sizes beyond the GPU's limit.
  BakeAccumulation accumulate(const Mesh& fitted, const BakeOptions& options);

  /// finish_bake(accumulate(fitted, options), options).
  BakedMaps bake(const Mesh& fitted, const BakeOptions& options);

  const BakeStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mock3d::render
