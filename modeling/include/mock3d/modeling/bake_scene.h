#pragma once
// The scene a bake writes (mock3d bake, the studio's mesh import): its light, its colours and how
// each baked layer casts shadows. One policy, used by every caller (docs/baking.md, "The scene").
#include <string>
#include <vector>

#include "mock3d/core/scene.h"

namespace mock3d::modeling {

/// One baked mesh: its shape map and absolute displacement files (paths as the caller has them),
/// and the mesh's nearest z in the fitted unit cube, which orders the layers back to front.
struct BakedLayer {
  std::string mesh, shape, displacement;
  double front_z = 0.0;
};

/// The scene of one or more baked meshes, to be saved as `scene_path`:
/// - the layers back to front (nearest z last; equal z keep their order), each named after its
///   mesh file, its maps referred to relative to the scene file's folder;
/// - a directional light from the upper left, in front, (-0.45, 0.55, 0.70); a pale blue-grey
///   background; a dark violet and a warm light colour;
/// - ambient occlusion on, and shadows whose heights come from the baked front depth alone
///   (s0 = 0: not the normals; s1 = 0.5: Z in [-1, 1] spans the cube's depth of 1, so the heights
///   are in scene units; s2 = 1: the baked thickness is in scene units already; no quantisation).
Scene baked_scene(std::vector<BakedLayer> layers, const std::string& scene_path);

}  // namespace mock3d::modeling
