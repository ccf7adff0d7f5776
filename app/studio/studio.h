#pragma once
// `mock3d studio`: a GLFW + Dear ImGui window where an artist works (SPEC §10, docs/studio.md), on
// the renderer, scene model and modules the command line uses.
#include <string>

namespace mock3d::studio {

struct StudioOptions {
  std::string input;       ///< a scene, an image, a mesh or a sketch to open ("" for none)
  int width = 1280, height = 800;  ///< the window (at least 640 x 480)
  std::string screenshot;  ///< write the whole window here after `frames` frames, then exit 0
  int frames = 0;
  /// Print what happens on stdout, one line each ("ready", "layout image X Y W H zoom Z", "light 0
  /// point X Y Z handle U V", "render full MS", "saved PATH", "status TEXT", ...): for tests and
  /// scripts that drive the window (docs/studio.md, "Trace").
  bool trace = false;
  /// While a handle is dragged, render at 1/preview of the size (0: automatic, about a quarter
  /// megapixel; 1: full quality at every step).
  int preview = 0;
  std::string inspect;  ///< the view to start in ("composite", "c", "c_D", ... as `--inspect` names them)
};

/// Opens the window and runs until it is closed; returns the exit status. Errors before the window
/// opens (no display) are mock3d::Errors; every error after it shows in the status line.
int run_studio(const StudioOptions& options);

}  // namespace mock3d::studio
