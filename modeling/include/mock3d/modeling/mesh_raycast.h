#pragma once
// The CPU reference of the mesh bake (SPEC §9): one ray along -z per sample through every
// triangle, in double precision, with the sampling, orientation and thickness rules of
// mock3d/core/mesh_bake.h and glsl/bake.glsl — the oracle the GPU baker is tested against.
// Triangles are binned into 8 x 8-pixel tiles; the cost grows with samples x triangles per tile,
// which suits the small meshes of tests (use mock3d::render::MeshBaker for real work).
#include "mock3d/core/mesh.h"
#include "mock3d/core/mesh_bake.h"

namespace mock3d::modeling {

/// Per-pixel sums of `fitted` (a mesh already in the bake frame: x in [0, W/S], y in [0, H/S],
/// z in [0, 1], see fit_to_unit_cube) sampled on options.supersample^2 points per pixel. A sample
/// on a triangle's edge counts as inside it; triangles seen edge-on are skipped.
BakeAccumulation raycast_accumulate(const Mesh& fitted, const BakeOptions& options);

/// finish_bake(raycast_accumulate(fitted, options), options).
BakedMaps raycast_bake(const Mesh& fitted, const BakeOptions& options);

}  // namespace mock3d::modeling
