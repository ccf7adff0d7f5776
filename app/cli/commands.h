#pragma once
// Subcommands of the `mock3d` program. Each registers itself on the CLI11 app and sets the
// callback that runs it; a callback throws mock3d::Error for bad input (main() prints it as one
// line and exits 2).
#include <CLI/CLI.hpp>

namespace mock3d::app {

void register_render(CLI::App& app);
void register_demo(CLI::App& app);
void register_make_examples(CLI::App& app);
void register_bake(CLI::App& app);
void register_make_mesh(CLI::App& app);
void register_diagnose(CLI::App& app);
void register_sketch(CLI::App& app);

/// Parses "x,y,z" (three numbers); Error naming `option` otherwise.
void parse_vec3(const std::string& text, const std::string& option, double out[3]);
/// Parses "WxH"; Error naming `option` otherwise.
void parse_size(const std::string& text, const std::string& option, int& w, int& h);

}  // namespace mock3d::app
