// `mock3d studio`: the window (docs/studio.md).
#include <memory>

#include "commands.h"
#include "mock3d/core/error.h"
#ifdef MOCK3D_HAVE_STUDIO
#include "studio/studio.h"
#endif

namespace mock3d::app {

void register_studio(CLI::App& app) {
  auto input = std::make_shared<std::string>();
  auto size = std::make_shared<std::string>("1280x800");
  auto screenshot = std::make_shared<std::string>();
  auto frames = std::make_shared<int>(0);
  auto trace = std::make_shared<bool>(false);
  auto preview = std::make_shared<int>(0);
  auto inspect = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("studio", "Open the studio window: relight a scene, drag its lights, edit every parameter, "
                                               "sketch, bake and capture into layers");
  cmd->add_option("file", *input, "A scene (.json), a shape map image, a mesh (.obj, .ply, .gltf, ...) or a sketch (.json, .svg)");
  cmd->add_option("--size", *size, "Window size WxH (at least 640x480)")->capture_default_str();
  cmd->add_option("--screenshot", *screenshot,
                  "Write the whole window as PNG after --frames frames with the first full-quality render on screen, then exit 0");
  cmd->add_option("--frames", *frames, "Frames to run before --screenshot (after the first full render)")->capture_default_str();
  cmd->add_option("--preview", *preview,
                  "While a light or point is dragged, render at 1/N of the size (0: automatic; 1: full quality every step)")
      ->capture_default_str();
  cmd->add_option("--inspect", *inspect, "Start in this view: composite, c, c_D, c_A, c_S, normal, height, coverage, curl, residual");
  cmd->add_flag("--trace", *trace, "Print what happens on stdout, one line each (for scripts and tests; docs/studio.md)");
  cmd->footer("\nNeeds a display; on a server run it under `xvfb-run -a`. Shortcuts: Ctrl+O open, Ctrl+S save, Ctrl+Shift+S save as,\n"
              "Ctrl+Z undo, Ctrl+Shift+Z redo, Ctrl+E export the render, H handles (lights, sketch curves), F fit, 1 100 %.");
  cmd->callback([=] {
#ifdef MOCK3D_HAVE_STUDIO
    studio::StudioOptions so;
    so.input = *input;
    parse_size(*size, "--size", so.width, so.height);
    so.screenshot = *screenshot;
    so.frames = *frames;
    so.trace = *trace;
    so.preview = *preview;
    so.inspect = *inspect;
    if (cmd->count("--frames") && screenshot->empty()) fail("--frames", "counts frames before --screenshot; give --screenshot FILE too");
    const int status = studio::run_studio(so);
    if (status != 0) std::exit(status);
#else
    fail("studio", "this mock3d was built without the studio (configured with -DMOCK3D_BUILD_STUDIO=OFF)");
#endif
  });
}

}  // namespace mock3d::app
