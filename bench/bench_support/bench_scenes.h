#pragma once
// The benchmarks' shared scene: a generated torus with painted colours, a background and an
// environment, so that `mock3d-bench-render --cost` and `mock3d-bench-studio` time the same work.
#include <string>

#include "mock3d/core/scene.h"
#include "mock3d/core/scene_assets.h"

namespace mock3d::bench {

struct Bench {
  Scene scene;
  SceneAssets assets;
};

/// An n x n torus (data::torus(0.27, 0.13)) under a point light low on the left, diffuse only.
Bench torus_scene(int n);

/// Ambient occlusion, shadows, reflection (gloss 0.2) and refraction (translucency 0.5) on.
void enable_all(Layer& l);

/// Writes the scene's images into `dir` and the scene as `dir/scene.json`; returns that path.
std::string write_bench_scene(const Bench& b, const std::string& dir);

}  // namespace mock3d::bench
