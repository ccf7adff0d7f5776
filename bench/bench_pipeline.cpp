// What a light animation costs (docs/light-paths.md): a 100-frame light orbit rendered by one
// renderer, as `mock3d render --light-path` does, against cold renders (a new renderer per frame,
// as 100 separate commands would do after loading). Writes the "pipeline" section of
// DIR/performance.md.
//
//   mock3d-bench-pipeline [--out DIR] [--quick]
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_support.h"
#include "mock3d/core/error.h"
#include "mock3d/core/light_path.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/data/examples.h"
#include "mock3d/data/layered_examples.h"
#include "mock3d/render/context.h"
#include "mock3d/render/renderer.h"

namespace fs = std::filesystem;
using namespace mock3d;
using bench::fmt;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

/// A point light orbiting above the image's centre: 8 keys over the frames, a closed circle.
LightPath orbit(int frames) {
  std::string keys;
  for (int k = 0; k <= 8; ++k) {
    const double a = 2 * M_PI * k / 8;
    keys += std::string(k ? ", " : "") + "{\"frame\": " + std::to_string(1 + (frames - 1) * k / 8) +
            ", \"light\": {\"type\": \"point\", \"position\": [" + std::to_string(0.5 + 0.4 * std::cos(a)) + ", " +
            std::to_string(0.5 + 0.4 * std::sin(a)) + ", 0.7]}}";
  }
  return parse_light_path("{\"format\": \"mock3d-light-path/1\", \"keys\": [" + keys + "]}", "orbit");
}

}  // namespace

// The command `args` through the program, in ms (the process's start included, as an artist or a
// farm pays it); fails when it fails.
double command_ms(const std::string& args, const std::string& env = "") {
  const auto t0 = Clock::now();
  const std::string cmd = (env.empty() ? "" : "env " + env + " ") + std::string(MOCK3D_CLI) + " " + args + " > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) fail(args, "the command failed");
  return ms_since(t0);
}

std::string q(const std::string& s) { return "'" + s + "'"; }

// Layered files: export, import with the stored scene, import by names (.ora and .psd), and the
// Krita round trip with --settings; medians of `runs`.
std::string layered_section(const std::string& dir, int runs) {
  const data::LayeredExample still = data::write_layered_examples(dir);
  const std::string demo = dir + "/demo/scene.json", ora = dir + "/demo.ora";
  struct Job {
    std::string what, args;
  };
  const std::vector<Job> jobs = {
      {"`export-ora` the demo (its render included)", "export-ora " + q(demo) + " " + q(ora)},
      {"`import-ora` the demo's export (the stored scene, members copied)", "import-ora " + q(ora) + " -o " + q(dir + "/i1/scene.json")},
      {"`import-ora --by-names` the demo's export (14 layers decoded and re-encoded)",
       "import-ora " + q(ora) + " --by-names -o " + q(dir + "/i2/scene.json")},
      {"`import-ora --settings` the demo's export", "import-ora " + q(ora) + " --settings " + q(demo) + " -o " + q(dir + "/i3/scene.json")},
      {"`import-ora` the still life (Krita's layout, 8 cropped layers)", "import-ora " + q(still.ora) + " -o " + q(dir + "/i4/scene.json")},
      {"`import-psd` the still life (8 layers)", "import-psd " + q(still.psd) + " -o " + q(dir + "/i5/scene.json")},
      {"`render` the demo, for scale", "render " + q(demo) + " -o " + q(dir + "/demo.png") + " --quiet"},
  };
  std::vector<std::vector<std::string>> rows;
  for (const Job& j : jobs) {
    std::vector<double> t;
    for (int k = 0; k < runs; ++k) t.push_back(command_ms(j.args));
    std::printf("%s: %.0f ms\n", j.what.c_str(), bench::median(t));
    rows.push_back({j.what, fmt("%.0f", bench::median(t))});
  }
  return "## Layered files\n\nMeasured on " + bench::machine_description() +
         ", Mesa llvmpipe, with `build/bench/mock3d-bench-pipeline`: each command run as a program (its start included), "
         "medians of " + std::to_string(runs) + ". The demo is 640x480 with 14 images (docs/layered-files.md).\n\n" +
         bench::markdown_table({"command", "ms"}, rows) +
         "\n- `export-ora` renders the scene for the merged image and the thumbnail: most of its time is that render.\n"
         "- The stored scene's import copies the members without re-encoding them (each is decoded once, to check it); "
         "by names every layer is placed on the canvas and encoded again as PNG, which is what it costs more.\n";
}

int main(int argc, char** argv) {
  try {
    std::string out = "docs";
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--out" && i + 1 < argc) out = argv[++i];
      else if (a == "--quick") quick = true;
      else fail(a, "usage: mock3d-bench-pipeline [--out DIR] [--quick]");
    }
    const int frames = quick ? 20 : 100, cold_runs = quick ? 2 : 5;
    const std::string dir = (fs::temp_directory_path() / "mock3d-bench-pipeline").string();
    data::write_examples(dir);
    std::vector<std::vector<std::string>> rows;
    for (const char* name : {"impossible_staircase", "demo"}) {
      const Scene scene = load_scene(dir + "/" + name + "/scene.json");
      const SceneAssets assets = load_scene_assets(scene);
      const LightPath path = orbit(frames);
      // Cold as a separate command per frame would be: a new context, the scene read and its images
      // loaded, then the render (the process start itself is not counted).
      std::vector<double> command;
      for (int k = 0; k < cold_runs; ++k) {
        const auto t0 = Clock::now();
        auto ctx = render::create_headless_context();
        const Scene sc = load_scene(dir + "/" + name + "/scene.json");
        const SceneAssets as = load_scene_assets(sc);
        render::Renderer r(*ctx);
        r.set_scene(sc, as);
        render::RenderOptions o;
        o.lights = lights_at(path, sc.lights, 1 + k);
        r.render(o);
        command.push_back(ms_since(t0));
      }
      auto context = render::create_headless_context();
      // Cold: a new renderer per frame (programs compiled, every pass computed).
      std::vector<double> cold;
      for (int k = 0; k < cold_runs; ++k) {
        const auto t0 = Clock::now();
        render::Renderer r(*context);
        r.set_scene(scene, assets);
        render::RenderOptions o;
        o.lights = lights_at(path, scene.lights, 1 + k);
        r.render(o);
        cold.push_back(ms_since(t0));
      }
      // One renderer for the whole orbit.
      const auto t0 = Clock::now();
      render::Renderer r(*context);
      r.set_scene(scene, assets);
      for (int f = 1; f <= frames; ++f) {
        render::RenderOptions o;
        o.lights = lights_at(path, scene.lights, f);
        r.render(o);
      }
      const double sequence = ms_since(t0), cold_ms = bench::median(cold), command_ms = bench::median(command);
      std::printf("%s (%dx%d): a command %.0f ms, a new renderer %.0f ms a frame; %d frames in one renderer %.0f ms (%.0f ms a frame), %.1fx less than %d cold\n",
                  name, assets.width, assets.height, command_ms, cold_ms, frames, sequence, sequence / frames, cold_ms * frames / sequence, frames);
      rows.push_back({name, fmt("%dx%d", scene.size ? (*scene.size)[0] : assets.width, scene.size ? (*scene.size)[1] : assets.height),
                      fmt("%.0f", command_ms), fmt("%.0f", cold_ms), fmt("%.0f", sequence / frames),
                      fmt("%.1f", sequence / 1000.0), fmt("%.1f", command_ms * frames / sequence), fmt("%.1f", cold_ms * frames / sequence)});
    }
    // What a command pays before and around its render: the program's start, and its first
    // touches of memory (with and without its heap marked for huge pages, docs/conventions.md).
    const std::string demo_args = "render '" + dir + "/demo/scene.json' -o '" + dir + "/demo.png' --quiet";
    std::vector<std::vector<std::string>> starts;
    for (const auto& [what, args, env] : std::vector<std::array<std::string, 3>>{
             {"`mock3d --help`: the program's start alone", "--help", ""},
             {"`render` the demo", demo_args, ""},
             {"`render` the demo, its heap not marked for huge pages (`MOCK3D_HUGE_PAGES=0`)", demo_args, "MOCK3D_HUGE_PAGES=0"},
             {"`render` the demo, with glibc's own huge pages (`GLIBC_TUNABLES=glibc.malloc.hugetlb=1`)", demo_args,
              "MOCK3D_HUGE_PAGES=0 GLIBC_TUNABLES=glibc.malloc.hugetlb=1"}}) {
      std::vector<double> t;
      for (int k = 0; k < cold_runs; ++k) t.push_back(command_ms(args, env));
      std::printf("%s: %.0f ms\n", what.c_str(), bench::median(t));
      starts.push_back({what, fmt("%.0f", bench::median(t))});
    }
    const std::string body =
        "## Light animations: one renderer against cold renders\n\n"
        "Measured on " + bench::machine_description() + ", Mesa llvmpipe, with `build/bench/mock3d-bench-pipeline`: a point "
        "light orbiting the image's centre (" + std::to_string(frames) + " frames of a `mock3d-light-path/1` path, 8 keys) rendered "
        "by one renderer, as `mock3d render --light-path` does, against cold frames (medians of " + std::to_string(cold_runs) +
        "). The light-independent passes — the decode, ambient occlusion, the card depth order — run once for the sequence.\n\n" +
        bench::markdown_table({"scene", "size", "a command per frame: ms", "a new renderer per frame: ms", "one renderer: ms a frame",
                               "one renderer, whole orbit: s", "commands / one renderer", "new renderers / one renderer"},
                              rows) +
        "\n- A command per frame also creates its context and reads and uploads the scene's images; a new renderer per "
        "frame compiles its programs and recomputes every pass. What one renderer saves is the light-independent work; "
        "where a scene's cost is mostly light-dependent (the demo's shadows cast between its cards and its composites) "
        "a frame still costs most of a cold render.\n\n"
        "A command on its own (medians of " + std::to_string(cold_runs) + ", the process's start included):\n\n" +
        bench::markdown_table({"command", "ms"}, starts) +
        "\n- The program's start is mostly the dynamic loader binding the libraries it links (OpenImageIO's image formats "
        "among them), before `main`.\n"
        "- A command's first render touches its images' and render targets' memory for the first time. Where the kernel "
        "gives transparent huge pages only on request (`/sys/kernel/mm/transparent_hugepage/enabled` reads `[madvise]`, "
        "Debian's default), that memory arrives one 4 KiB page fault at a time, which on a virtual machine is much of a "
        "cold render; `mock3d` marks its heap for huge pages (docs/conventions.md, Memory), much as glibc's tunable does "
        "for every allocation. The pictures are the same.\n";
    bench::write_section((fs::path(out) / "performance.md").string(), "pipeline", body);
    bench::write_section((fs::path(out) / "performance.md").string(), "layered", layered_section(dir, quick ? 2 : 5));
    std::printf("%s\n", (fs::path(out) / "performance.md").string().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mock3d-bench-pipeline: error: %s\n", e.what());
    return 2;
  }
}
