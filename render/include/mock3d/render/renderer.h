#pragma once
// The GPU renderer: draws a scene (core::Scene + its loaded SceneAssets) into an RGBA image.
// Every pass is a fragment shader over a float render target at the output resolution; all
// lengths are scene units (docs/conventions.md), so a scene renders alike at any output size.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mock3d/core/image.h"
#include "mock3d/core/scene.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/render/context.h"
#include "mock3d/render/plan.h"

namespace mock3d::render {

/// What render() returns: the composite, or an intermediate pass for inspection.
enum class View {
  Composite,  ///< the final image, RGBA, sRGB-encoded (straight alpha)
  Shading,    ///< the shading parameters c of the last layer, (c0, c1, c2, c3) (Data)
  Normal,     ///< decoded (n_x, n_y, n_z, T) of the last layer (Data)
  Coverage,   ///< domain coverage of the last layer, 1 channel (Data)
  AmbientOcclusion,  ///< A of the last layer (1 channel; 0 flat, > 0 convex), needs its AO pass
  Shadow,     ///< c_S per light of the last layer (4 channels), needs its shadow pass
  Height,     ///< (own height, L_own, L_cast, 0) toward light 0 of the last layer, needs shadows
};

struct RenderOptions {
  int width = 0, height = 0;                 ///< 0: the scene's size
  std::optional<std::vector<Light>> lights;  ///< replaces the scene's lights
  View view = View::Composite;
  /// Also time the steps inside passes (RenderStats::stages), each finished before the next.
  bool profile = false;
};

struct PassTiming {
  std::string name;
  int runs = 0;          ///< times the pass ran in the last render()
  double gpu_ms = 0.0;   ///< wall time with the GPU finished (glFinish), last render()
  int cached = 0;        ///< times its cached result was reused instead, last render()
};

struct RenderStats {
  std::vector<PassTiming> passes;       ///< in order of first use, last render()
  std::vector<PassTiming> stages;       ///< steps inside passes ("shadow: scan", ...), with RenderOptions::profile
  std::map<std::string, int> total_runs;  ///< runs of each pass since set_scene()
  double upload_ms = 0.0;
  double targets_ms = 0.0;  ///< allocating render targets in the last render() (a new size or scene)
  /// Textures and targets made since set_scene() up to the end of the last render(), and those
  /// reused instead from the previous scene (a scene of the same size creates none).
  int textures_created = 0, textures_reused = 0;
  /// Program variants compiled in the last render(): the first scene that needs a variant (its
  /// effects, its light types) compiles it; the renderer keeps it for every later render.
  int programs_compiled = 0;
  double compile_ms = 0.0;
  /// `lines` shadows, last render(): light-line shells built (grid samples, scan, shell), and
  /// those reused because only the lights' heights (or elevations) changed since.
  int line_shells_built = 0, line_shells_reused = 0;
  double total_ms = 0.0;
  double readback_ms = 0.0;

  int runs(const std::string& pass) const;    ///< in the last render()
  int reused(const std::string& pass) const;  ///< cache hits in the last render()
};

class Renderer {
 public:
  /// Needs a current context (it stays the caller's); compiles and checks the programs that have
  /// one variant. The others compile when a scene first needs their variant (RenderStats).
  explicit Renderer(GLContext& context);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Uploads the scene's images and forgets every cached pass. Call again when images change.
  void set_scene(const Scene& scene, const SceneAssets& assets);

  /// Replaces the scene's parameters (same layers and images): only passes whose inputs changed
  /// re-run (a new compositing parameter re-runs compositing, not shading).
  void set_parameters(const Scene& scene);

  /// The plan of the current scene (plan.h).
  const Plan& plan() const;

  Image render(const RenderOptions& options = {});

  const RenderStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mock3d::render
