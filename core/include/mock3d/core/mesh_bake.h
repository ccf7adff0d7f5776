#pragma once
// What a mesh bake produces and how its samples become maps (SPEC §9, docs/baking.md). The GPU
// baker (mock3d::render::MeshBaker) and the CPU reference (mock3d::modeling::raycast_bake) both
// sample the fitted mesh along -z at the same points, sum the samples of each pixel into a
// BakeAccumulation, and finish it here, so the two differ only in how they find the surfaces.
//
// Per sample (scene point (x, y) of the bake frame, z toward the viewer):
//   front     the largest z of the mesh at (x, y): its shading normal, turned toward the viewer
//             (glsl/bake.glsl: baked_front_normal), and its depth z_f in [0, 1];
//   behind    FirstLayer: the largest z below z_f - peel_epsilon (the first surface behind the front
//             one: under an overhang it is the overhang's own underside, not the ground beneath);
//             Farthest: the smallest z below z_f - peel_epsilon (the back of everything);
//   thickness z_f - z_behind in scene units, 0 where nothing lies behind (an open sheet).
// Per pixel: coverage = covered samples / samples; the normal is the sum of the covered samples'
// unit normals, renormalised; thickness and depth are means over the covered samples.
#include "mock3d/core/image.h"

namespace mock3d {

enum class ThicknessMode {
  FirstLayer,  ///< depth of the first surface behind the front one minus the front depth
  Farthest,    ///< depth of the farthest surface behind the front one minus the front depth
};

struct BakeOptions {
  int width = 512, height = 512;  ///< output pixels; the frame is x in [0, W/S], y in [0, H/S]
  int supersample = 1;            ///< K: K x K samples per pixel on a regular grid (1 to 16)
  ThicknessMode thickness = ThicknessMode::FirstLayer;
  /// T = clamp(thickness_scale * thickness, 0, 1), thickness in scene units (the cube is 1 deep),
  /// so with the default 1 a renderer's s2 = 1 gives the mesh's true thickness back.
  double thickness_scale = 1.0;
  /// Scene units: a surface less than this behind the front one counts as the front (coincident
  /// duplicates, z-fighting); it is also the thinnest thickness a bake can report.
  double peel_epsilon = 1e-5;
};

/// Error naming the option for sizes outside [1, 16384], supersample outside [1, 16], a
/// non-positive or non-finite thickness_scale, or peel_epsilon outside [0, 0.01].
void check_bake_options(const BakeOptions& options);

/// The memory a bake of meshes whose files hold `mesh_file_bytes` in all needs at the options'
/// size, in bytes: the baker's float targets (56 bytes a pixel), their read-back and the maps
/// written (about 104 more), and the imported meshes (about 12 times their files' bytes), plus
/// 64 MiB. Supersampling adds passes, not memory.
unsigned long long estimate_bake_bytes(const BakeOptions& options, unsigned long long mesh_file_bytes);

/// Offset of sample (i, j) of a K x K grid from the pixel centre, in pixels along (u, v)
/// (u right, v down): ((i + 0.5) / K - 0.5, (j + 0.5) / K - 0.5).
double bake_sample_offset(int i, int K);

/// Per-pixel sums of the covered samples, width x height, row 0 on top.
struct BakeAccumulation {
  Image normal_count;     ///< 4 channels: (sum n_x, sum n_y, sum n_z, number of covered samples)
  Image thickness_depth;  ///< 4 channels: (sum thickness, sum front depth z_f, 0, 0)
  int samples = 1;        ///< samples per pixel (K^2)
};

/// The maps of a bake, width x height, row 0 on top, all Encoding::Data.
struct BakedMaps {
  Image shape;         ///< RGBA encoded shape map: R, G = 0.5 (n + 1) (Y+), B = T, A = coverage
  Image displacement;  ///< 1 channel: front depth z_f in [0, 1], so Z = 2 value - 1; 0 outside D
  Image normal;        ///< 3 channels: unit normals, (0, 0, 1) outside D
  Image thickness;     ///< 1 channel: T in [0, 1] as written to B
  Image coverage;      ///< 1 channel: covered fraction of the pixel's samples, as written to A
};

/// Finishes `acc` into maps (see the file comment). Error if its images differ in size.
BakedMaps finish_bake(const BakeAccumulation& acc, const BakeOptions& options);

}  // namespace mock3d
