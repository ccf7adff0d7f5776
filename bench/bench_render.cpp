// Accuracy against time for the renderer's quality knobs, and the cost of each effect, cold and
// after a light move. Writes the "render" section of docs/performance.md and
// docs/render-accuracy-time.png. Not a test: it measures this machine.
//
//   mock3d-bench-render [--out DIR] [--quick] [--cost N (only the cost table at N^2, printed)]
//                       [--profile N (where the full stack's time goes at N^2, printed)]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "bench_scenes.h"
#include "bench_support.h"
#include "mock3d/core/memory.h"
#include "mock3d/core/image.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"
#include <glm/geometric.hpp>
#include "mock3d/data/examples.h"
#include "mock3d/render/reference.h"
#include "mock3d/render/plan.h"
#include "mock3d/render/renderer.h"

using namespace mock3d;
using bench::fmt;

namespace {

struct Errors {
  double mean = 0, p99 = 0;
};

Errors errors(const Image& a, const Image& b, int channels) {
  std::vector<double> d;
  for (std::size_t p = 0; p < a.pixel_count(); ++p)
    for (int c = 0; c < channels; ++c)
      d.push_back(std::fabs(double(a.pixels[p * std::size_t(a.channels) + std::size_t(c)]) -
                            double(b.pixels[p * std::size_t(b.channels) + std::size_t(c)])));
  std::sort(d.begin(), d.end());
  Errors e;
  for (double x : d) e.mean += x;
  e.mean /= double(d.size());
  e.p99 = d[std::size_t(double(d.size() - 1) * 0.99)];
  return e;
}

using bench::Bench;
using bench::enable_all;
using bench::torus_scene;

Image render_once(render::Renderer& r, const Bench& b, render::View view, double* ms, bool cold) {
  const auto t0 = std::chrono::steady_clock::now();
  if (cold) r.set_scene(b.scene, b.assets);
  Image out = r.render({0, 0, std::nullopt, view});
  *ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

double median_render_ms(render::Renderer& r, const Bench& b, int repeats, bool cold, bool move_light) {
  std::vector<double> t;
  r.set_scene(b.scene, b.assets);
  r.render();
  for (int i = 0; i < repeats; ++i) {
    double ms = 0;
    if (move_light) {
      std::vector<Light> lights = b.scene.lights;
      lights[0].position.x += 0.01 * (i + 1);
      const auto t0 = std::chrono::steady_clock::now();
      r.render({0, 0, lights, render::View::Composite});
      ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    } else {
      render_once(r, b, render::View::Composite, &ms, cold);
    }
    t.push_back(ms);
  }
  return bench::median(t);
}

// Medians of a cold render, a light move across (the light's foot moves: every shadow stage
// re-runs) and a light raised after it (only its height changes: the light lines and their
// shell are reused), measured in turn within each repetition so that a slow spell of the machine
// weighs on all three alike. Each repetition moves the light across, and raises it, kMoves times
// (as a drag does), so that the two medians are of kMoves times as many runs as the cold one.
struct ColdMoveRaise {
  double cold, moved, raised;
};
ColdMoveRaise cold_move_raise_ms(render::Renderer& r, const Bench& b, int repeats) {
  constexpr int kMoves = 3;
  std::vector<double> cold, moved, raised;
  r.set_scene(b.scene, b.assets);
  r.render();
  auto timed_ms = [](auto&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  for (int i = 0; i < repeats; ++i) {
    cold.push_back(timed_ms([&] {
      r.set_scene(b.scene, b.assets);
      r.render();
    }));
    std::vector<Light> lights = b.scene.lights;
    for (int k = 0; k < kMoves; ++k) {
      lights[0].position.x += 0.01 * (i + 1);
      lights[0].position.z = b.scene.lights[0].position.z;
      moved.push_back(timed_ms([&] { r.render({0, 0, lights, render::View::Composite}); }));
      lights[0].position.z += 0.02;
      raised.push_back(timed_ms([&] { r.render({0, 0, lights, render::View::Composite}); }));
    }
  }
  return {bench::median(cold), bench::median(moved), bench::median(raised)};
}

// A cold render as a user starts one: the scene file and its images read from disk (written
// once into `dir`), uploaded, every pass run. The GL context and programs already exist.
double median_cold_from_files_ms(render::Renderer& r, const Bench& b, const std::string& dir, int repeats) {
  const std::string scene_file = bench::write_bench_scene(b, dir);
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const Scene loaded = load_scene(scene_file);
    r.set_scene(loaded, load_scene_assets(loaded));
    r.render();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::filesystem::remove_all(dir);
  return bench::median(t);
}

std::string cost_tmp_dir() {
  return (std::filesystem::temp_directory_path() / fmt("mock3d-bench-render-%d", int(::getpid()))).string();
}

std::vector<std::string> cost_header() {
  return {"size", "effects", "cold from files ms", "cold ms", "light move ms", "light raised ms", "cold / diffuse-only",
          "light move / cold", "light raised / cold", "light move / cold from files"};
}

struct Config {
  const char* name;
  bool ao, shadow, optics;
  ShadowMethod method;
  bool other_stages = false;  ///< the `lines` shadows where this device would not run them (MOCK3D_SHADOW_LINES)
};

// Sets MOCK3D_SHADOW_LINES for its lifetime (null: leaves it), then restores it.
struct LineStagesOverride {
  std::string old;
  bool had = false, set = false;
  explicit LineStagesOverride(const char* value) {
    if (!value) return;
    if (const char* e = std::getenv("MOCK3D_SHADOW_LINES")) had = true, old = e;
    setenv("MOCK3D_SHADOW_LINES", value, 1);
    set = true;
  }
  ~LineStagesOverride() {
    if (!set) return;
    if (had) setenv("MOCK3D_SHADOW_LINES", old.c_str(), 1);
    else unsetenv("MOCK3D_SHADOW_LINES");
  }
};

// What each effect costs at each size, cold and after a light move (table rows).
std::vector<std::vector<std::string>> cost_rows(render::Renderer& r, const std::vector<int>& sizes, int repeats,
                                               const std::string& tmp_dir, bool software) {
  std::vector<std::vector<std::string>> rows;
  const ShadowMethod lines = ShadowMethod::Lines, rays = ShadowMethod::Rays;
  // Without a GPU the line grid's steps run on the CPU by default: the extra row runs them as
  // device passes (and on a GPU, on the CPU), to show what the choice buys.
  const char* other = software ? "full stack, `lines` shadows as device passes" : "full stack, `lines` shadows on the CPU";
  const Config configs[] = {{"diffuse only", false, false, false, lines},
                            {"+ ambient occlusion", true, false, false, lines},
                            {"+ shadows", false, true, false, lines},
                            {"+ shadows, `rays` method", false, true, false, rays},
                            {"+ reflection, refraction, Fresnel, gloss, translucency", false, false, true, lines},
                            {"full stack", true, true, true, lines},
                            {other, true, true, true, lines, true},
                            {"full stack, `rays` shadows", true, true, true, rays}};
  for (int n : sizes) {
    double base = 0;
    {  // a throwaway cold render first, so that the first row pays no one-time costs
      Bench b = torus_scene(n);
      median_render_ms(r, b, 1, true, false);
    }
    for (const Config& c : configs) {
      const LineStagesOverride stages(c.other_stages ? (software ? "device" : "cpu") : nullptr);
      Bench b = torus_scene(n);
      Layer& l = b.scene.layers[0];
      l.ao.enabled = c.ao;
      l.shadow.enabled = c.shadow;
      l.shadow.method = c.method;
      l.reflection.enabled = l.refraction.enabled = c.optics;
      if (c.optics) {
        l.reflection.gloss = 0.2;
        l.refraction.translucency = 0.5;
      }
      const int reps = n >= 2048 && c.shadow && c.method == rays ? 1 : repeats;
      const ColdMoveRaise t = cold_move_raise_ms(r, b, reps);
      const double cold = t.cold, moved = t.moved, raised = t.raised;
      const double from_files = median_cold_from_files_ms(r, b, tmp_dir, n >= 2048 ? 1 : reps);
      if (base == 0) base = cold;
      rows.push_back({fmt("%d^2", n), c.name, fmt("%.0f", from_files), fmt("%.0f", cold), fmt("%.0f", moved),
                      fmt("%.0f", raised), fmt("%.2f", cold / base), fmt("%.2f", moved / cold), fmt("%.2f", raised / cold),
                      fmt("%.2f", moved / from_files)});
      std::fprintf(stderr, "%s at %d: cold %.0f ms, light move %.0f ms, light raised %.0f ms\n", c.name, n, cold, moved, raised);
    }
  }
  return rows;
}

// Where the time goes at n^2 (medians of `repeats`): the passes and the steps inside them, in order
// of first use, for one run kind: 0 full stack cold, 1 full stack light move, 2 diffuse only cold.
std::vector<std::pair<std::string, double>> time_profile(render::Renderer& r, int n, int repeats, int kind) {
  const bool full = kind < 2, move = kind == 1;
  Bench b = torus_scene(n);
  if (full) enable_all(b.scene.layers[0]);
  std::map<std::string, std::vector<double>> t;
  std::vector<std::string> order;
  auto add = [&](const std::string& name, double ms) {
    if (!t.count(name)) order.push_back(name);
    t[name].push_back(ms);
  };
  r.set_scene(b.scene, b.assets);
  r.render();
  for (int i = 0; i < repeats; ++i) {
    std::vector<Light> lights = b.scene.lights;
    lights[0].position.x += 0.01 * (i + 1);
    const auto t0 = std::chrono::steady_clock::now();
    if (!move) r.set_scene(b.scene, b.assets);
    const double upload = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    render::RenderOptions o;
    o.lights = lights;
    o.profile = true;
    r.render(o);
    const render::RenderStats& st = r.stats();
    if (!move) add("upload", upload);
    if (!move) add("render targets", st.targets_ms);
    for (const auto& p : st.passes) {
      if (p.runs == 0) continue;
      add("pass " + p.name, p.gpu_ms);
      for (const auto& q : st.stages)  // the steps of this pass ("shadow: scan" belongs to "shadow")
        if (q.name.rfind(p.name + ":", 0) == 0) add("  " + q.name, q.gpu_ms);
    }
    add("readback", st.readback_ms);
    add("total", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& name : order) out.push_back({name, bench::median(t[name])});
  return out;
}

void print_profile(render::Renderer& r, int n, int repeats) {
  const char* names[] = {"full stack, cold", "full stack, light move", "diffuse only, cold"};
  for (int kind = 0; kind < 3; ++kind) {
    std::printf("%s at %d^2 (medians of %d):\n", names[kind], n, repeats);
    for (const auto& [name, ms] : time_profile(r, n, repeats, kind)) std::printf("  %-26s %9.1f ms\n", name.c_str(), ms);
  }
}

}  // namespace

int main(int argc, char** argv) {
  mock3d::keep_freed_memory();  // as the mock3d command does: timings without fresh-page faults
  std::string out_dir = "docs";
  bool quick = false;
  int cost_only = 0;  // --cost N: only the cost table at N^2, printed
  int profile = 0;    // --profile N: where the full stack's time goes at N^2, printed
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out_dir = argv[++i];
    else if (!std::strcmp(argv[i], "--quick")) quick = true;
    else if (!std::strcmp(argv[i], "--cost") && i + 1 < argc) cost_only = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--profile") && i + 1 < argc) profile = std::atoi(argv[++i]);
    else {
      std::fprintf(stderr, "usage: mock3d-bench-render [--out DIR] [--quick] [--cost N] [--profile N]\n");
      return 2;
    }
  }
  const int repeats = quick ? 2 : 5;
  auto context = render::create_headless_context();
  render::Renderer r(*context);
  if (profile > 0) {
    print_profile(r, profile, repeats);
    return 0;
  }
  if (cost_only > 0) {
    const std::vector<std::vector<std::string>> rows = cost_rows(r, {cost_only}, repeats, cost_tmp_dir(), context->is_software());
    std::printf("%s", bench::markdown_table(cost_header(), rows).c_str());
    // The last line, for whoever reruns it (the performance issue's figures): integer medians.
    for (const auto& row : rows)
      if (row[1] == "full stack")
        std::printf("full stack at %d: cold %s ms, light move %s ms\n", cost_only, row[3].c_str(), row[4].c_str());
    return 0;
  }
  std::string md;
  md += "## Renderer: accuracy against time, and what each effect costs\n\n";
  md += fmt("Machine: %s; GPU: %s. Medians of %d runs after a warm-up; llvmpipe timings vary up to 2x between identical "
            "runs, so compare ratios within a table.\n\n",
            bench::machine_description().c_str(), context->description().c_str(), repeats);

  std::vector<std::string> plot_rows;  // "label time_ms mean_error"
  const std::vector<int> sizes = quick ? std::vector<int>{256} : std::vector<int>{512, 2048};

  // 1. March step. Error of c (the shading parameter) and of the colour against a converged
  //    render with a step of 1/8 pixel.
  md += "### Shadow march step and method\n\nTorus, point light low on the left (its foot inside the shape's box); shadows, "
        "film tf = 0.004. Error against the exact per-pixel march (`rays`) with a much finer step (1/8 pixel at 512^2; 2 pixels "
        "at 2048^2, where a finer march takes many minutes on this machine, and single timed runs there). `lines` is the "
        "default method (docs/rendering.md, \"Shadow methods\"). c is the shading parameter in [0, 1]; colour errors are in "
        "8-bit levels (x 255). Steps are in output pixels; the scene file gives them in scene units (1 px = 1/512 at 512^2). "
        "Time: the whole render after a light move.\n\n";
  std::vector<std::vector<std::string>> rows;
  for (int n : sizes) {
    Bench b = torus_scene(n);
    b.scene.layers[0].shadow.enabled = true;
    b.scene.layers[0].shadow.max_steps = 65536;
    b.scene.layers[0].shadow.method = ShadowMethod::Rays;
    const double ref_px = n >= 2048 ? 2.0 : 0.125;  // finer marches at 2048^2 take many minutes here
    b.scene.layers[0].shadow.step = ref_px / n;
    r.set_scene(b.scene, b.assets);
    const Image ref_c = r.render({0, 0, std::nullopt, render::View::Shading});
    const Image ref_rgb = r.render();
    const std::vector<double> steps = n >= 2048 ? std::vector<double>{16.0, 8.0, 4.0} : std::vector<double>{4.0, 2.0, 1.0, 0.5, 0.25};
    for (ShadowMethod method : {ShadowMethod::Lines, ShadowMethod::Rays}) {
      const char* name = method == ShadowMethod::Lines ? "lines" : "rays";
      b.scene.layers[0].shadow.method = method;
      for (double px : steps) {
        b.scene.layers[0].shadow.step = px / n;
        r.set_scene(b.scene, b.assets);
        const Image c = r.render({0, 0, std::nullopt, render::View::Shading});
        const Image rgb = r.render();
        const bool slow = n >= 2048 && method == ShadowMethod::Rays;
        const double ms = median_render_ms(r, b, slow ? 1 : repeats, false, true);
        const Errors ec = errors(c, ref_c, 1), ergb = errors(rgb, ref_rgb, 3);
        rows.push_back({fmt("%d^2", n), name, fmt("%g px", px), fmt("%.4f", ec.mean), fmt("%.4f", ec.p99),
                        fmt("%.2f", ergb.mean * 255), fmt("%.1f", ergb.p99 * 255), fmt("%.0f", ms)});
        plot_rows.push_back(fmt("%s_%gpx_%d %.2f %.6f", name, px, n, ms, ec.mean));
        std::fprintf(stderr, "%s step %g px at %d: %.0f ms, mean err %.4f\n", name, px, n, ms, ec.mean);
      }
    }
  }
  md += bench::markdown_table({"size", "method", "step", "mean err c", "p99 err c", "mean err colour", "p99 err colour", "ms (light move)"}, rows);

  // 2. AO window and spacing, against M = 12 at the same spacing.
  md += "\n### Ambient occlusion window\n\nError of A against M = 12 at the same spacing (scene units); time of the AO "
        "pass alone.\n\n";
  rows.clear();
  for (int n : sizes) {
    Bench b = torus_scene(n);
    const std::vector<double> spacings = n >= 2048 ? std::vector<double>{1.0 / 256} : std::vector<double>{1.0 / 256, 1.0 / 64};
    for (double spacing : spacings) {
      b.scene.layers[0].ao = {true, 12, spacing, 1.0, false};
      r.set_scene(b.scene, b.assets);
      const Image ref = r.render({0, 0, std::nullopt, render::View::AmbientOcclusion});
      for (int M : {1, 2, 4, 8, 16}) {
        b.scene.layers[0].ao.radius = M;
        r.set_scene(b.scene, b.assets);
        const Image a = r.render({0, 0, std::nullopt, render::View::AmbientOcclusion});
        double ao_ms = 0;
        {
          std::vector<double> t;
          for (int i = 0; i < (n >= 2048 ? 1 : repeats); ++i) {
            r.set_scene(b.scene, b.assets);
            r.render();
            for (const auto& p : r.stats().passes)
              if (p.name == "ambient_occlusion") t.push_back(p.gpu_ms);
          }
          ao_ms = bench::median(t);
        }
        const Errors e = errors(a, ref, 1);
        const bool fft = render::ambient_occlusion_by_fft(b.scene.layers[0], n, n, context->is_software());
        rows.push_back({fmt("%d^2", n), fmt("1/%.0f", 1 / spacing), fmt("%d (%d taps)", M, (2 * M + 1) * (2 * M + 1)),
                        fmt("%.4f", e.mean), fmt("%.4f", e.p99), fft ? "FFT" : "shader", fmt("%.1f", ao_ms)});
        plot_rows.push_back(fmt("ao_M%d_%d %.2f %.6f", M, n, ao_ms, e.mean));
        std::fprintf(stderr, "AO M=%d spacing 1/%.0f at %d: %.1f ms\n", M, 1 / spacing, n, ao_ms);
      }
    }
  }
  md += bench::markdown_table({"size", "spacing", "M", "mean err A", "p99 err A", "summed by", "AO pass ms"}, rows);
  md += "\nWithout a GPU the window's samples are the CPU's work, so where the spacing is a whole number of pixels the "
        "pass sums the same kernel as correlations by FFT (render/src/ao_fft.h; single precision, within 4e-7 of the "
        "shader's sums): its time does not grow with M. On a GPU the shader sums the window.\n";

  // 3. Film thickness against step: the film term against n . l (what it stands for).
  md += "\n### Thin film against march step\n\nThe film term c_S (no cast shadow: gain 0) should equal n . l on a "
        "sphere lit by a directional light; mean |c_S - n.l| over lit pixels away from the rim, at 512^2 (256^2 "
        "with --quick).\n\n";
  rows.clear();
  {
    const int n = quick ? 256 : 512;
    Bench b = torus_scene(n);
    b.assets.layers[0].shape_encoded = data::rasterise_shape(data::sphere(0.4), n, n, {0.5, 0.5}, 2);
    b.assets.layers[0].shape = decode_shape_map(b.assets.layers[0].shape_encoded);
    Light l;
    l.type = LightType::Directional;
    l.direction = {0.6, 0.3, 0.74};
    b.scene.lights = {l};
    b.scene.layers[0].shadow.enabled = true;
    b.scene.layers[0].shadow.gain = 0.0;
    const glm::dvec3 ld = l.direction / std::sqrt(glm::dot(l.direction, l.direction));
    for (double film : {0.001, 0.004, 0.016}) {
      std::vector<std::string> row{fmt("%g", film)};
      for (double px : {2.0, 1.0, 0.5}) {
        b.scene.layers[0].shadow.film = film;
        b.scene.layers[0].shadow.step = px / n;
        r.set_scene(b.scene, b.assets);
        const Image cs = r.render({0, 0, std::nullopt, render::View::Shadow});
        const ShapeMap& s = b.assets.layers[0].shape;
        double sum = 0;
        int k = 0;
        for (int v = 0; v < n; ++v)
          for (int u = 0; u < n; ++u) {
            if (s.coverage.at(u, v) < 1) continue;
            const glm::dvec3 nn(s.normal.at(u, v, 0), s.normal.at(u, v, 1), s.normal.at(u, v, 2));
            const double nl = glm::dot(nn, ld);
            if (nl < 0.1 || nn.z < 0.2) continue;
            sum += std::fabs(double(cs.at(u, v, 0)) - nl);
            ++k;
          }
        row.push_back(fmt("%.4f", sum / std::max(k, 1)));
      }
      rows.push_back(row);
    }
  }
  md += bench::markdown_table({"film tf (scene units)", "step 2 px", "step 1 px", "step 1/2 px"}, rows);

  // 4. Float (GPU) against double (CPU reference), same scene and parameters, small image.
  md += "\n### Float against double\n\nThe GPU renders in float; the CPU reference runs the same shared kernels in "
        "double. Full effect stack, 96^2, per pass.\n\n";
  rows.clear();
  {
    Bench b = torus_scene(96);
    enable_all(b.scene.layers[0]);
    b.scene.layers[0].shadow.step = 1.0 / 96;
    r.set_scene(b.scene, b.assets);
    std::vector<render::ReferencePasses> ref;
    double cpu_ms = 0;
    Image cpu;
    {
      const auto t0 = std::chrono::steady_clock::now();
      cpu = render::reference_render(b.scene, b.assets, {}, &ref);
      cpu_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    double gpu_ms = 0;
    const Image gpu = render_once(r, b, render::View::Composite, &gpu_ms, true);
    const Errors ea = errors(r.render({0, 0, std::nullopt, render::View::AmbientOcclusion}), ref[0].ao, 1);
    const Errors es = errors(r.render({0, 0, std::nullopt, render::View::Shadow}), ref[0].shadow, 1);
    const Errors ec = errors(r.render({0, 0, std::nullopt, render::View::Shading}), ref[0].shade, 1);
    const Errors eo = errors(gpu, cpu, 3);
    rows.push_back({"A (AO)", fmt("%.2e", ea.mean), fmt("%.2e", ea.p99)});
    rows.push_back({"c_S (shadow)", fmt("%.2e", es.mean), fmt("%.2e", es.p99)});
    rows.push_back({"c", fmt("%.2e", ec.mean), fmt("%.2e", ec.p99)});
    rows.push_back({"colour", fmt("%.2e", eo.mean), fmt("%.2e", eo.p99)});
    md += bench::markdown_table({"quantity", "mean |float - double|", "p99"}, rows);
    md += fmt("\nTime at 96^2: GPU (llvmpipe, float) %.0f ms cold, CPU reference (double, all cores) %.0f ms.\n", gpu_ms, cpu_ms);
  }

  // 5. What each effect costs, cold and after a light move.
  md += "\n### Cost of each effect\n\nTorus scene, point light with its foot inside the shape's box. \"cold from files\" "
        "reads the scene file and its PNGs, uploads them and renders every pass (what opening a scene costs, the GL "
        "context and programs aside); \"cold\" uploads images already in memory and renders every pass; \"light move\" "
        "renders again with the light moved across (decode and AO come from the cache, the shadows re-run); \"light raised\" "
        "moves it only up (the shadows' light lines and their shell come from the cache too; the block pyramid and the "
        "march re-run). After each cold render the light is moved across and raised three times, as a drag does; the "
        "medians are of those runs. Shadows use the "
        "default `lines` method unless the row says `rays`. Ratios to the diffuse-only render are at the same size.\n\n";
  rows = cost_rows(r, sizes, repeats, cost_tmp_dir(), context->is_software());
  md += bench::markdown_table(cost_header(), rows);
  md += "\n";
  for (int n : sizes) {  // the two ratios the cache and the planner are for, spelled out
    auto value = [&](const char* effects, int column) {
      for (const auto& row : rows)
        if (row[0] == fmt("%d^2", n) && row[1] == effects) return std::atof(row[std::size_t(column)].c_str());
      return 0.0;
    };
    const double full_cold = value("full stack", 3), full_move = value("full stack", 4), full_files = value("full stack", 2);
    const double full_raised = value("full stack", 5);
    const double diffuse_cold = value("diffuse only", 3), diffuse_move = value("diffuse only", 4);
    md += fmt("- %d^2: a light move on the full stack costs %.2f of a cold render (%.2f of one from files), raising the "
              "light %.2f; a diffuse-only scene costs %.2f of the full stack cold, %.2f per light move.\n",
              n, full_move / full_cold, full_move / full_files, full_raised / full_cold, diffuse_cold / full_cold,
              diffuse_move / full_move);
    const bool soft = context->is_software();
    const char* other = soft ? "full stack, `lines` shadows as device passes" : "full stack, `lines` shadows on the CPU";
    md += fmt("- %d^2: the `lines` shadows %s: a light move on the full stack costs %.0f ms, against %.0f ms %s "
              "(%.2f); cold %.0f against %.0f ms.\n",
              n, soft ? "on the CPU (the default without a GPU)" : "as device passes (the default on a GPU)", full_move,
              value(other, 4), soft ? "as device passes" : "on the CPU", full_move / std::max(value(other, 4), 1e-9), full_cold,
              value(other, 3));
  }

  // 6. Where the time goes: passes and the steps inside them (RenderOptions::profile).
  md += "\n### Where the time goes\n\nFull stack (AO, shadows, optics) on the torus; each step finished before the next "
        "(`--profile N` prints this at one size). Indented rows are steps of the pass above them; without a GPU the "
        "`lines` shadows run on the CPU (the grid's shells and march, the gather and its exact marches, the upload of "
        "c_S; the layer's read-back once per decode).\n\n";
  {
    std::vector<std::string> header = {"step"};
    std::vector<std::vector<std::pair<std::string, double>>> columns;
    for (int n : sizes)
      for (int kind = 0; kind < 2; ++kind) {
        header.push_back(fmt("%d^2 %s ms", n, kind == 0 ? "cold" : "light move"));
        columns.push_back(time_profile(r, n, repeats, kind));
      }
    std::vector<std::string> names;
    for (const auto& c : columns)
      for (const auto& [name, ms] : c)
        if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    std::vector<std::vector<std::string>> prof;
    for (const std::string& name : names) {
      std::vector<std::string> row = {name[0] == ' ' ? "&nbsp;&nbsp;" + name.substr(2) : name};
      for (const auto& c : columns) {
        std::string cell = "-";
        for (const auto& [k, ms] : c)
          if (k == name) cell = fmt("%.1f", ms);
        row.push_back(cell);
      }
      prof.push_back(row);
    }
    md += bench::markdown_table(header, prof);
  }

  // Plot: error against time, log-log, one point per setting.
  const std::string dat = out_dir + "/render-accuracy-time.dat";  // removed after plotting
  {
    std::string text = "# label time_ms mean_error\n";
    for (const auto& row : plot_rows) text += row + "\n";
    write_text_file(dat, text);
  }
  const std::string png = out_dir + "/render-accuracy-time.png";
  const std::string script = out_dir + "/render-accuracy-time.gp";
  write_text_file(script, "set terminal pngcairo size 960,600\nset output '" + png + "'\nset logscale xy\n"
                  "set xlabel 'time (ms, median)'\nset ylabel 'mean absolute error'\nset grid\n"
                  "set title 'mock3d renderer: accuracy against time (" + std::string(quick ? "quick run" : "512^2 and 2048^2") + ")' noenhanced\n"
                  "set key top right noenhanced\n"
                  "plot '" + dat + "' using 2:($3 + 1e-6):(stringcolumn(1)) with labels point pt 7 offset char 0.8,0.6 font ',7' noenhanced notitle\n");
  const std::string cmd = "gnuplot '" + script + "' 2>/dev/null";
  if (std::system(cmd.c_str()) == 0) md += "\n![accuracy against time](render-accuracy-time.png)\n";
  std::remove(script.c_str());
  std::remove(dat.c_str());
  bench::write_section(out_dir + "/performance.md", "render", md);
  std::printf("%s/performance.md (section render)\n", out_dir.c_str());
  return 0;
}
