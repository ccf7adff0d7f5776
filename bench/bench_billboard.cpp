// What billboard scenes cost: five layers (tori and spheres) as simple full-image layers and as cards standing
// at five depths (composited per pixel in depth order, each receiving the shadows the others
// cast), cold and after a light move, at 512^2 and 1 MP. Writes the "billboard" section of
// DIR/performance.md.
//
//   mock3d-bench-billboard [--out DIR] [--quick]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "bench_support.h"
#include "mock3d/core/error.h"
#include "mock3d/data/examples.h"
#include "mock3d/render/context.h"
#include "mock3d/render/renderer.h"

namespace fs = std::filesystem;
using namespace mock3d;
using bench::fmt;
using Clock = std::chrono::steady_clock;

namespace {

struct Bench {
  Scene scene;
  SceneAssets assets;
};

/// Five torus and sphere layers in a row; as cards (depths 0.2 to 0.6, each 0.3 wide) or simple
/// layers of the whole image. Every layer shades with ambient occlusion and shadows.
Bench five_layers(int n, bool cards) {
  Bench b;
  Light l;
  l.position = {0.1, 0.9, 0.9};
  b.scene.lights = {l};
  b.scene.background = {"", {0.9, 0.88, 0.82, 1}};
  const int m = n / 3;  // each layer's maps
  for (int i = 0; i < 5; ++i) {
    Layer layer;
    layer.shape = "(generated)";
    layer.controls.images = {ColourSource{"", {0.1, 0.12, 0.16, 1}}, ColourSource{"", {0.9, 0.8, 0.7, 1}}};
    layer.ao.enabled = true;
    layer.shadow.enabled = true;
    layer.shadow.film = 0.0;
    layer.shadow.gain = 25.0;
    layer.shadow.step = 1.0 / 512;
    layer.shadow.max_steps = 768;
    layer.shadow.thickness_scale = 0.1;
    const double x = 0.18 + 0.16 * i, y = 0.3 + 0.1 * (i % 2);
    if (cards) {
      Billboard c;
      c.centre = {x, y, 0.2 + 0.1 * i};
      c.size = {0.3, 0.3};
      c.centre_given = c.size_given = true;
      layer.billboard = c;
    }
    b.scene.layers.push_back(layer);
    LayerAssets la;
    const data::ShapeFn shape = i % 2 == 0 ? data::torus(0.3, 0.14) : data::sphere(0.44);
    la.shape_encoded = cards ? data::rasterise_shape(shape, m, m, {0.5, 0.5}, 1)
                             : data::rasterise_shape(i % 2 == 0 ? data::torus(0.09, 0.042) : data::sphere(0.13), n, n, {x, 1.0 - y}, 1);
    la.shape = decode_shape_map(la.shape_encoded);
    const int w = la.shape_encoded.width, h = la.shape_encoded.height;
    for (const ColourSource& c : layer.controls.images) {
      Image full(w, h, 4, 0.0f, Encoding::SRGB);
      for (std::size_t p = 0; p < full.pixel_count(); ++p)
        for (int k = 0; k < 4; ++k) full.pixels[p * 4 + std::size_t(k)] = float(c.constant[k]);
      la.controls.push_back(full);
    }
    b.assets.layers.push_back(la);
  }
  b.assets.background = data::background_image(n, n);
  b.assets.environment = data::environment_image(n, n);
  b.assets.width = b.assets.height = n;
  b.scene.size = std::array<int, 2>{n, n};
  return b;
}

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string out = "docs";
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--out" && i + 1 < argc) out = argv[++i];
      else if (a == "--quick") quick = true;
      else fail(a, "usage: mock3d-bench-billboard [--out DIR] [--quick]");
    }
    auto context = render::create_headless_context();
    render::Renderer r(*context);
    const int repeats = quick ? 1 : 3;
    std::vector<std::vector<std::string>> rows;
    std::vector<int> sizes = {512};
    if (!quick) sizes.push_back(1024);
    for (int n : sizes) {
      double simple_cold = 0, simple_move = 0;
      for (bool cards : {false, true}) {
        const Bench b = five_layers(n, cards);
        std::vector<double> cold, move, cast;
        for (int k = 0; k <= repeats; ++k) {  // the first run warms the programs up
          auto t0 = Clock::now();
          r.set_scene(b.scene, b.assets);
          r.render();
          const double c = ms_since(t0);
          Light l = b.scene.lights[0];
          l.position.x += 0.05 * (k + 1);
          t0 = Clock::now();
          r.render({0, 0, std::vector<Light>{l}, render::View::Composite});
          const double m = ms_since(t0);
          double cs = 0;
          for (const render::PassTiming& p : r.stats().passes)
            if (p.name == "cast_shadow") cs = p.gpu_ms;
          if (k == 0) continue;
          cold.push_back(c);
          move.push_back(m);
          cast.push_back(cs);
        }
        const double mc = bench::median(cold), mm = bench::median(move);
        if (!cards) simple_cold = mc, simple_move = mm;
        rows.push_back({fmt("%d^2", n), cards ? "5 cards (depth order, shadows cast between them)" : "5 simple layers",
                        fmt("%.0f", mc), fmt("%.0f", mm), cards ? fmt("%.0f", bench::median(cast)) : "-",
                        cards ? fmt("%.1f", mc / simple_cold) : "1", cards ? fmt("%.1f", mm / simple_move) : "1"});
        std::fprintf(stderr, "%d^2 %s: cold %.0f ms, light move %.0f ms\n", n, cards ? "cards" : "simple", mc, mm);
      }
    }
    // Reflections between cards: a mirror floor under a mirror ball and a matte ring; the change
    // of the picture from one iteration of the composite to the next, and the render's time.
    std::vector<std::vector<std::string>> iter_rows;
    {
      const int n = 512;
      Bench b = five_layers(n, true);
      b.scene.layers.resize(3);
      b.assets.layers.resize(3);
      Layer& floor = b.scene.layers[0];
      Billboard f;
      f.centre = {0.5, 0.3, 0.5};
      f.size = {1.0, 0.6};
      f.normal = glm::normalize(glm::dvec3(0.0, 1.5, 1.0));
      f.centre_given = f.size_given = true;
      floor.billboard = f;
      for (int i : {0, 1}) {  // the floor and the ball mirror, clear
        Layer& l = b.scene.layers[std::size_t(i)];
        l.controls.images = {ColourSource{"", {0.1, 0.1, 0.12, 0.15}}, ColourSource{"", {0.9, 0.9, 0.95, 0.15}}};
        l.reflection.enabled = true;
        l.reflection.offset = 0.1;
        l.fresnel.constant = 0.85;
        for (Image& c : b.assets.layers[std::size_t(i)].controls)
          for (std::size_t p = 0; p < c.pixel_count(); ++p) c.pixels[p * 4 + 3] = 0.15f;
      }
      b.scene.layers[1].billboard->centre = {0.35, 0.33, 0.55};
      b.scene.layers[2].billboard->centre = {0.65, 0.38, 0.42};
      Image last;
      for (int k = 1; k <= 5; ++k) {
        b.scene.optics_iterations = k;
        r.set_scene(b.scene, b.assets);
        r.render();  // warm
        const auto t0 = Clock::now();
        const Image img = r.render();
        const double ms = ms_since(t0);
        double change = 0;
        if (!last.empty()) {
          for (std::size_t p = 0; p < img.pixels.size(); ++p) change = std::max(change, double(std::fabs(img.pixels[p] - last.pixels[p])));
        }
        iter_rows.push_back({std::to_string(k), k == 1 ? "-" : fmt("%.4f", change), fmt("%.0f", ms)});
        std::fprintf(stderr, "optics iterations %d: max change %.4f, %.0f ms\n", k, change, ms);
        last = img;
      }
    }
    std::string md = "## Billboard scenes: what cards cost\n\n";
    md += fmt("Measured on %s, Mesa llvmpipe, with `build/bench/mock3d-bench-billboard` (medians of %d after a warm-up). Five "
              "layers (tori and spheres) with ambient occlusion and shadows (step 1/512, at most 768 steps), as simple layers "
              "and as cards at depths 0.2 to 0.6: the cards are composited per pixel in depth order and each receives the "
              "shadows the other four cast.\n\n",
              bench::machine_description().c_str(), repeats);
    md += bench::markdown_table({"size", "scene", "cold ms", "light move ms", "of which cast_shadow ms", "cold / simple",
                                 "light move / simple"},
                                rows);
    md += "\n- The casting marches every receiving pixel's ray through each other layer's shell: it grows with the layers "
          "squared and with the march's length, and re-runs with every light move.\n";
    md += "\n### Reflections between cards: how many iterations\n\nA mirror floor card under a mirror ball card and a ring "
          "card at 512^2 (`optics_iterations` 1 to 5): the largest change of any channel from the iteration before, and the "
          "render's time. The second iteration brings the cards into the mirrors; the third their reflections in each other.\n\n";
    md += bench::markdown_table({"optics_iterations", "max change from the one before", "render ms (light-independent passes cached)"}, iter_rows);
    bench::write_section((fs::path(out) / "performance.md").string(), "billboard", md);
    std::printf("%s\n", (fs::path(out) / "performance.md").string().c_str());
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "mock3d-bench-billboard: error: %s\n", e.what());
    return 2;
  }
}
