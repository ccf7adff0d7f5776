#pragma once
// Subcommands of the `mock3d` program. Each registers itself on the CLI11 app and sets the
// callback that runs it; a callback throws mock3d::Error for bad input (main() prints it as one
// line and exits 2).
#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "mock3d/core/mesh.h"
#include "mock3d/data/capture_examples.h"
#include "mock3d/modeling/sketch.h"
#include "mock3d/render/context.h"
#include "staged_outputs.h"

namespace mock3d::app {

/// Some of a run's independent items failed (each was named on stderr as it failed) while the
/// others completed: main() prints this and exits with status 1, not 2.
struct FramesFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void register_render(CLI::App& app);
void register_demo(CLI::App& app);
void register_make_examples(CLI::App& app);
void register_bake(CLI::App& app);
void register_make_mesh(CLI::App& app);
void register_diagnose(CLI::App& app);
void register_sketch(CLI::App& app);
void register_capture(CLI::App& app);
void register_studio(CLI::App& app);
void register_layered(CLI::App& app);  ///< import-ora, export-ora, import-psd

/// Writes a solved sketch's maps beside `shape_path` and the scene that renders them (scene_path,
/// or "" for <shape>-scene.json), optionally a render and the sketch itself as JSON ("" for none),
/// all or nothing. Returns the files written.
std::vector<std::string> write_sketch(const modeling::Sketch& sketch, const modeling::SketchMaps& maps,
                                      const std::string& shape_path, const std::string& scene_path,
                                      const std::string& render_path, const std::string& save_sketch_path);

/// `mock3d bake`'s arguments (docs/baking.md); the studio fills them from its bake dialog.
struct BakeArgs {
  std::vector<std::string> meshes;
  std::string output, displacement, scene, render, size = "512", rotate, up = "y", thickness = "first";
  int supersample = 2;
  double margin = 0.05, thickness_scale = 1.0, crease = 60.0;
  bool stats = false;
  bool floor = false;       ///< add a floor card under the meshes (a billboard scene)
  bool print_files = true;  ///< print each map written on stdout (the command does; the studio does not)
  bool quiet = false;       ///< no progress line
};

/// Bakes the meshes into their maps and the scene that renders them with `context` (made
/// current); returns the scene file. `fit`, when given, receives the fit to the unit cube. The
/// files are written all or nothing: staged into `into` when given (the caller commits them, with
/// whatever else it stages), else renamed into place before it returns. `scene`, when given,
/// receives the scene as written.
std::string bake_meshes(const BakeArgs& args, render::GLContext& context, MeshFit* fit = nullptr, StagedOutputs* into = nullptr,
                        Scene* scene = nullptr);

/// `mock3d capture`'s arguments (docs/capture.md); the studio fills them from its capture dialog.
struct CaptureArgs {
  std::vector<std::string> photos, spheres, dirs;
  std::string output, render, scene, key = "auto", segment = "key", red_from = "right", green_from = "top",
                                      response = "srgb", thickness = "0.5", sphere;
  double key_tolerance = 8;
  bool stats = false;
  bool quiet = false;  ///< --quiet: no progress line and no calibration line (also the bundled examples)
};

/// `capture red-green` and `capture lights`: capture, write the shape map, albedo, scene and
/// calibration all or nothing, and return the files written (the scene among them).
std::vector<std::string> run_red_green(const CaptureArgs& args);
std::vector<std::string> run_lights(const CaptureArgs& args);

/// Captures a bundled capture example (calibrated from its spheres) into shape.png and its scene
/// in its folder; returns the scene file.
std::string capture_example(const data::CaptureExample& example);

/// `import-ora` or `import-psd` (by the extension) of `input` into `scene_path`, without progress
/// or warnings (the bundled layered examples).
void import_layered_file(const std::string& input, const std::string& scene_path);

/// Writes every example into `dir`: the scenes of data::write_examples, the bundled sketches (each
/// sketched into its maps and scene) and the capture examples (each captured). Returns the scene files, the demo first.
std::vector<std::string> write_all_examples(const std::string& dir);

/// Parses "x,y,z" (three numbers); Error naming `option` otherwise.
void parse_vec3(const std::string& text, const std::string& option, double out[3]);
/// Parses "WxH"; Error naming `option` otherwise.
void parse_size(const std::string& text, const std::string& option, int& w, int& h);

}  // namespace mock3d::app
