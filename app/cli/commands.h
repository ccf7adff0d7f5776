#pragma once
// Subcommands of the `mock3d` program. Each registers itself on the CLI11 app and sets the
// callback that runs it; a callback throws mock3d::Error for bad input (main() prints it as one
// line and exits 2).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "mock3d/data/capture_examples.h"
#include "mock3d/modeling/sketch.h"

namespace mock3d::app {

void register_render(CLI::App& app);
void register_demo(CLI::App& app);
void register_make_examples(CLI::App& app);
void register_bake(CLI::App& app);
void register_make_mesh(CLI::App& app);
void register_diagnose(CLI::App& app);
void register_sketch(CLI::App& app);
void register_capture(CLI::App& app);

/// Writes a solved sketch's maps beside `shape_path` and the scene that renders them (scene_path,
/// or "" for <shape>-scene.json), optionally a render and the sketch itself as JSON ("" for none),
/// all or nothing. Returns the files written.
std::vector<std::string> write_sketch(const modeling::Sketch& sketch, const modeling::SketchMaps& maps,
                                      const std::string& shape_path, const std::string& scene_path,
                                      const std::string& render_path, const std::string& save_sketch_path);

/// Captures a bundled capture example (calibrated from its spheres) into shape.png and its scene
/// in its folder; returns the scene file.
std::string capture_example(const data::CaptureExample& example);

/// Writes every example into `dir`: the scenes of data::write_examples, the bundled sketches (each
/// sketched into its maps and scene) and the capture examples (each captured). Returns the scene files, the demo first.
std::vector<std::string> write_all_examples(const std::string& dir);

/// Parses "x,y,z" (three numbers); Error naming `option` otherwise.
void parse_vec3(const std::string& text, const std::string& option, double out[3]);
/// Parses "WxH"; Error naming `option` otherwise.
void parse_size(const std::string& text, const std::string& option, int& w, int& h);

}  // namespace mock3d::app
