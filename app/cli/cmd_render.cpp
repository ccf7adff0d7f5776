#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "commands.h"
#include "mock3d/data/layered_examples.h"
#include "progress.h"
#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"
#include "mock3d/render/light_lines.h"
#include "mock3d/render/plan.h"
#include "mock3d/core/memory.h"
#include "mock3d/core/light_path.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/data/examples.h"
#include "mock3d/data/sketches.h"
#include "mock3d/modeling/sketch_file.h"
#include "mock3d/core/scene_ranges.h"
#include "mock3d/render/renderer.h"

namespace mock3d::app {
void parse_vec3(const std::string& text, const std::string& option, double out[3]) {
  std::stringstream s(text);
  std::string part;
  int i = 0;
  while (std::getline(s, part, ',')) {
    if (i >= 3) fail(option, "\"" + text + "\" has more than three numbers (expected x,y,z)");
    try {
      std::size_t used = 0;
      out[i] = std::stod(part, &used);
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      fail(option, "\"" + part + "\" is not a number (expected x,y,z)");
    }
    // As a scene file's light coordinates are checked (scene_ranges.h): finite, within +-1e6.
    if (!std::isfinite(out[i])) fail(option, "\"" + part + "\" is not a finite number (expected x,y,z)");
    if (std::abs(out[i]) > scene_range::light_coordinate.hi)
      fail(option, "\"" + part + "\" is out of range [-1e6, 1e6] (scene units)");
    ++i;
  }
  if (i != 3) fail(option, "\"" + text + "\" needs three numbers x,y,z");
}

void parse_size(const std::string& text, const std::string& option, int& w, int& h) {
  const auto x = text.find('x');
  try {
    if (x == std::string::npos) throw std::invalid_argument(text);
    std::size_t a = 0, b = 0;
    w = std::stoi(text.substr(0, x), &a);
    h = std::stoi(text.substr(x + 1), &b);
    if (a != x || b != text.size() - x - 1) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    fail(option, "\"" + text + "\" is not a size like 512x512");
  }
  if (w < 1 || h < 1 || w > 16384 || h > 16384) fail(option, "sizes are 1 to 16384 pixels per side");
}

namespace {

struct RenderArgs {
  std::string scene, output = "render.png", light, light_dir, size, view = "composite";
  bool stats = false;
  bool explain = false;
  bool restrict_paths = false;  ///< images only under the scene's folder (render farms)
  std::string light_path, frames;  ///< a light animation (docs/light-paths.md) and the frames to render
  bool no_clobber = false, quiet = false;
};

render::View parse_view(const std::string& v) {
  if (v == "composite") return render::View::Composite;
  if (v == "shading") return render::View::Shading;
  if (v == "normal") return render::View::Normal;
  if (v == "coverage") return render::View::Coverage;
  if (v == "ao") return render::View::AmbientOcclusion;
  if (v == "shadow") return render::View::Shadow;
  if (v == "height") return render::View::Height;
  fail("--view", "\"" + v + "\" is not one of composite, shading, normal, coverage, ao, shadow, height");
}

}  // namespace

/// Refuses a render whose estimated memory (render::estimate_render_bytes, the input maps from
/// their headers) exceeds what the machine has, naming the size that would fit, before anything is
/// allocated.
void check_memory(const Scene& scene, const render::RenderOptions& opt, const std::string& option) {
  const unsigned long long available = available_memory_bytes();
  if (available == 0) return;
  unsigned long long image_pixels = 0;
  int w0 = 0, h0 = 0;
  for (const auto& [key, path] : scene_image_paths(scene)) {
    try {
      const ImageHeader hd = probe_image(scene.resolve(path));
      image_pixels += (unsigned long long)(hd.width) * (unsigned long long)(hd.height);
      if (key == "layers[0].shape") w0 = hd.width, h0 = hd.height;
    } catch (const Error&) {
      // A missing or unreadable image is reported with its key when the images are loaded.
    }
  }
  const int w = opt.width > 0 ? opt.width : scene.size ? (*scene.size)[0] : w0;
  const int h = opt.height > 0 ? opt.height : scene.size ? (*scene.size)[1] : h0;
  if (w <= 0 || h <= 0) return;
  const std::vector<bool> opaque(scene.layers.size(), false);  // the fullest plan: every effect's lookups
  const unsigned long long need = render::estimate_render_bytes(scene, render::plan_render(scene, opaque), w, h, image_pixels);
  if (need <= available) return;
  const unsigned long long maps = 2ull * 16ull * image_pixels;
  const double scale = available > maps ? std::sqrt(double(available - maps) / double(need - maps)) : 0.0;
  const int fw = int(w * scale), fh = int(h * scale);
  fail(option.empty() ? scene.source_path : option,
       std::to_string(w) + "x" + std::to_string(h) + " needs about " + format_gigabytes(need) + " of memory and " + format_gigabytes(available) +
           " are available" + (fw >= 1 && fh >= 1 ? "; at most about " + std::to_string(fw) + "x" + std::to_string(fh) + " would fit" : ""));
}

/// A light animation (docs/light-paths.md): every frame of the list (or of the path) rendered with
/// the path's lights by one renderer, so that the light-independent passes are computed once.
/// Everything is checked before the first frame (an Error: status 2); a frame that fails is named
/// on stderr and the others still render (FramesFailed at the end: status 1).
void render_frames(const RenderArgs& a, const Scene& scene, render::RenderOptions opt) {
  if (!a.light.empty() || !a.light_dir.empty()) fail("--light-path", "give --light-path or --light/--light-dir, not both");
  const LightPath path = load_light_path(a.light_path);
  std::vector<int> frames;
  if (a.frames.empty())
    for (int f = path.first_frame(); f <= path.last_frame(); ++f) frames.push_back(f);
  else
    frames = parse_frame_list(a.frames, "-f");
  check_image_target(frame_file_name(a.output, frames.front(), "-o"));  // the pattern has its '#'; its first frame can be written
  const SceneAssets assets = load_scene_assets(scene);
  auto context = render::create_headless_context();
  render::Renderer renderer(*context);
  renderer.set_scene(scene, assets);
  Progress progress(a.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  int failed = 0, done = 0, skipped = 0;
  for (const int f : frames) {
    const std::string out = frame_file_name(a.output, f, "-o");
    std::error_code ec;
    if (a.no_clobber && std::filesystem::exists(out, ec)) {
      ++skipped;
      continue;
    }
    try {
      opt.lights = lights_at(path, scene.lights, f);
      write_image(out, renderer.render(opt));
      std::printf("%s\n", out.c_str());
      std::fflush(stdout);
      ++done;
    } catch (const Error& e) {
      progress.clear();
      std::fprintf(stderr, "mock3d: error: frame %d: %s\n", f, e.what());
      ++failed;
    }
    if (progress.active()) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      char line[160];
      std::snprintf(line, sizeof line, "render: frame %d, %d of %zu done, %.2f s a frame", f, done + failed + skipped, frames.size(),
                    s / std::max(1, done + failed));
      progress.show(line);
    }
  }
  progress.clear();
  if (failed > 0) throw FramesFailed(std::to_string(failed) + " of " + std::to_string(frames.size()) + " frames failed");
}

/// Renders `scene_path` to `output`; prints the path written and, with `stats`, the pass times.
void run_render(const RenderArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  check_image_target(a.output);  // a missing folder or an unwritable format is found before the work
  const Scene scene = load_scene(a.scene);
  if (a.restrict_paths) check_paths_within_scene_folder(scene);  // before any image is opened
  render::RenderOptions opt;
  if (!a.size.empty()) parse_size(a.size, "--size", opt.width, opt.height);
  if (!a.light.empty() && !a.light_dir.empty()) fail("--light", "give --light or --light-dir, not both");
  if (!a.light.empty() || !a.light_dir.empty()) {
    double v[3];
    Light l;
    if (!a.light.empty()) {
      parse_vec3(a.light, "--light", v);
      l.type = LightType::Point;
      l.position = {v[0], v[1], v[2]};
    } else {
      parse_vec3(a.light_dir, "--light-dir", v);
      if (v[0] == 0 && v[1] == 0 && v[2] == 0) fail("--light-dir", "must not be the zero vector");
      l.type = LightType::Directional;
      l.direction = {v[0], v[1], v[2]};
    }
    std::vector<Light> lights = scene.lights;
    lights[0] = l;
    opt.lights = lights;
  }
  opt.view = parse_view(a.view);
  opt.profile = a.stats;  // --stats also times the steps inside passes
  check_memory(scene, opt, a.size.empty() ? "" : "--size");
  if (!a.light_path.empty()) return render_frames(a, scene, opt);
  if (!a.frames.empty()) fail("-f", "a frame list needs --light-path");
  const SceneAssets assets = load_scene_assets(scene);
  for (std::size_t i = 0; i < assets.layers.size(); ++i) {
    const ShapeMap& s = assets.layers[i].shape;
    if (s.nonfinite_pixels > 0)
      std::fprintf(stderr, "mock3d: warning: %s: layers[%zu].shape: %zu pixel(s) with NaN/Inf (first at %d,%d) treated as outside the shape\n",
                   a.scene.c_str(), i, s.nonfinite_pixels, s.first_nonfinite_u, s.first_nonfinite_v);
  }
  const auto t_loaded = std::chrono::steady_clock::now();
  auto context = render::create_headless_context();
  render::Renderer renderer(*context);
  renderer.set_scene(scene, assets);
  const auto t_ready = std::chrono::steady_clock::now();
  Progress progress(a.quiet);
  progress.show("render: " + a.scene);
  const Image img = renderer.render(opt);
  progress.clear();
  const auto t_rendered = std::chrono::steady_clock::now();
  write_image(a.output, img);
  const auto t_written = std::chrono::steady_clock::now();
  auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
  std::printf("%s\n", a.output.c_str());
  if (a.explain) {
    const render::RenderStats& st = renderer.stats();
    auto time_of = [&](const std::string& name) {
      for (const auto& p : st.passes)
        if (p.name == name) return p;
      return render::PassTiming{name, 0, 0.0, 0};
    };
    std::fprintf(stderr, "plan for %s (%dx%d, %s):\n", a.scene.c_str(), img.width, img.height, context->description().c_str());
    std::vector<std::string> printed;
    for (const render::PlannedPass& p : renderer.plan().passes) {
      const render::PassTiming t = time_of(p.name);
      const bool first = std::find(printed.begin(), printed.end(), p.name) == printed.end();
      printed.push_back(p.name);
      std::string reason = p.reason;
      if (p.name == "ambient_occlusion" && p.layer >= 0 &&
          render::ambient_occlusion_by_fft(scene.layers[std::size_t(p.layer)], img.width, img.height, context->is_software()))
        reason += "; summed by FFT on the CPU (no GPU: the same A, at a cost that does not grow with the window)";
      if (p.name == "shadow" && p.layer >= 0 && scene.layers[std::size_t(p.layer)].shadow.method == ShadowMethod::Lines &&
          render::shadow_lines_on_cpu(context->is_software()))
        reason += "; light lines sampled, summed, marched and gathered on the CPU (no GPU: loops along each line, exact marches per marked pixel)";
      if (first)
        std::fprintf(stderr, "  %-18s %8.2f ms %2d run%s  %s\n", p.name.c_str(), t.gpu_ms, t.runs, t.runs == 1 ? " " : "s", reason.c_str());
      else
        std::fprintf(stderr, "  %-18s %8s             %s\n", p.name.c_str(), "\"", reason.c_str());
    }
    for (const std::string& s : renderer.plan().skipped) std::fprintf(stderr, "  skipped: %s\n", s.c_str());
    if (st.programs_compiled > 0)
      std::fprintf(stderr, "  compiled %d program variant%s for this scene's effects and lights: %.2f ms (once per renderer)\n",
                   st.programs_compiled, st.programs_compiled == 1 ? "" : "s", st.compile_ms);
    std::fprintf(stderr, "  render total %.2f ms (a pass that runs for several layers shows its summed time once)\n", st.total_ms);
  }
  if (a.stats) {
    const render::RenderStats& st = renderer.stats();
    std::fprintf(stderr, "device: %s\n", context->description().c_str());
    std::fprintf(stderr, "output: %dx%d\n", img.width, img.height);
    std::fprintf(stderr, "load images      %9.2f ms\n", ms(t_loaded - t0));
    std::fprintf(stderr, "context+programs %9.2f ms\n", ms(t_ready - t_loaded) - st.upload_ms);
    std::fprintf(stderr, "upload           %9.2f ms\n", st.upload_ms);
    std::fprintf(stderr, "  render targets   %9.2f ms\n", st.targets_ms);
    for (const auto& p : st.passes) std::fprintf(stderr, "  pass %-10s %9.2f ms (%d run%s)\n", p.name.c_str(), p.gpu_ms, p.runs, p.runs == 1 ? "" : "s");
    for (const auto& p : st.stages) std::fprintf(stderr, "    %-20s %7.2f ms\n", p.name.c_str(), p.gpu_ms);
    std::fprintf(stderr, "  compile variants %9.2f ms (%d)\n", st.compile_ms, st.programs_compiled);
    std::fprintf(stderr, "readback         %9.2f ms\n", st.readback_ms);
    std::fprintf(stderr, "render total     %9.2f ms\n", ms(t_rendered - t_ready));
    std::fprintf(stderr, "write output     %9.2f ms\n", ms(t_written - t_rendered));
    std::fprintf(stderr, "whole command    %9.2f ms\n", ms(t_written - t0));
  }
}

std::vector<std::string> write_all_examples(const std::string& dir) {
  std::vector<std::string> scenes = data::write_examples(dir);
  for (const std::string& path : data::write_sketch_examples(dir)) {
    const modeling::Sketch sketch = modeling::load_sketch(path);
    const modeling::SketchMaps maps = modeling::solve_sketch(sketch);
    const std::filesystem::path p(path);
    const std::string shape = (p.parent_path() / (p.stem().string() + ".png")).string();
    for (const std::string& f : write_sketch(sketch, maps, shape, "", "", ""))
      if (f.size() > 5 && f.compare(f.size() - 5, 5, ".json") == 0) scenes.push_back(f);
  }
  for (const data::CaptureExample& e : data::write_capture_examples(dir)) scenes.push_back(capture_example(e));
  // The layered examples, imported as an artist would: the painted files and the scenes they give.
  const data::LayeredExample layered = data::write_layered_examples(dir);
  for (const std::string& file : {layered.ora, layered.psd}) {
    const std::filesystem::path p(file);
    const std::string scene = (p.parent_path() / (p.stem().string() + "_" + p.extension().string().substr(1)) / "scene.json").string();
    import_layered_file(file, scene);
    scenes.push_back(scene);
  }
  return scenes;
}

void register_render(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render a scene file to an image");
  cmd->add_option("scene", args->scene, "Scene file (mock3d-scene/1 JSON)")->required();
  cmd->add_option("-o,--output", args->output, "Output image (.png, .tif, .exr); written via a temporary file")->capture_default_str();
  cmd->add_option("--light", args->light, "Replace the first light by a point light at x,y,z (scene units, y up)");
  cmd->add_option("--light-dir", args->light_dir, "Replace the first light by a directional light toward x,y,z");
  cmd->add_option("--size", args->size, "Output size WxH (default: the scene's size)");
  cmd->add_option("--view", args->view, "composite | shading | normal | coverage | ao | shadow | height (intermediate passes, written as data)")->capture_default_str();
  cmd->add_flag("--stats", args->stats, "Print the device and the time of each step and pass");
  cmd->add_option("--light-path", args->light_path,
                  "Render a light animation: a mock3d-light-path/1 file of keyed lights (docs/light-paths.md); -o names the "
                  "frames with # for the frame number's digits (frames/shot_####.png)");
  cmd->add_option("-f,--frames", args->frames, "Frames to render: 1-100, 1-100x5 (every fifth), 3,7,9-12 (default: the path's first to last)");
  cmd->add_flag("--no-clobber", args->no_clobber, "Skip frames whose file exists (a farm's retried chunk)");
  cmd->add_flag("--quiet", args->quiet, "No progress line (there is none anyway when stderr is not a terminal)");
  cmd->add_flag("--restrict-paths", args->restrict_paths,
                "Refuse a scene whose images lie outside its folder (.., absolute paths, links): for scenes from elsewhere");
  cmd->add_flag("--explain", args->explain, "Print the pass plan: each pass the scene needs, why, and its time; what is skipped and why");
  cmd->callback([args] { run_render(*args); });
}

void register_demo(CLI::App& app) {
  auto out = std::make_shared<std::string>("build/demo.png");
  auto dir = std::make_shared<std::string>("build/examples");
  auto stats = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand("demo", "Generate the bundled example scenes (if missing) and render the demo");
  cmd->add_option("-o,--output", *out, "Output image")->capture_default_str();
  cmd->add_option("--data", *dir, "Folder of the generated examples")->capture_default_str();
  cmd->add_flag("--stats", *stats, "Print timings");
  cmd->callback([out, dir, stats] {
    const std::string scene = data::demo_scene_path(*dir);
    check_image_target(*out);  // before the examples are written
    check_folder_target(*dir);
    if (!std::filesystem::exists(scene)) write_all_examples(*dir);
    RenderArgs a;
    a.scene = scene;
    a.output = *out;
    a.stats = *stats;
    run_render(a);
  });
}

void register_make_examples(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("make-examples", "Write the example scenes (generated by code) into a folder");
  cmd->add_option("dir", *dir, "Target folder (created)")->required();
  cmd->callback([dir] {
    check_folder_target(*dir);
    for (const std::string& s : write_all_examples(*dir)) std::printf("%s\n", s.c_str());
  });
}

}  // namespace mock3d::app
