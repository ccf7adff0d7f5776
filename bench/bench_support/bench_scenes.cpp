#include "bench_scenes.h"

#include <filesystem>

#include "mock3d/core/image_io.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/shape_map.h"
#include "mock3d/data/examples.h"

namespace mock3d::bench {

Bench torus_scene(int n) {
  Bench b;
  Light l;
  l.position = {0.12, 0.85, 0.3};
  b.scene.lights = {l};
  b.scene.background = {"", {0.9, 0.88, 0.82, 1}};
  Layer layer;
  layer.shape = "(generated torus)";
  layer.controls.images = {ColourSource{}, ColourSource{}};
  b.scene.layers = {layer};
  LayerAssets la;
  la.shape_encoded = data::rasterise_shape(data::torus(0.27, 0.13), n, n, {0.5, 0.5}, 2);
  la.shape = decode_shape_map(la.shape_encoded);
  const float d0[3] = {0.08f, 0.12f, 0.14f}, d1[3] = {0.12f, 0.16f, 0.18f};
  const float l0[3] = {0.60f, 0.90f, 0.80f}, l1[3] = {0.72f, 0.96f, 0.86f};
  la.controls = {data::painted_image(n, n, d0, d1, 1), data::painted_image(n, n, l0, l1, 2)};
  for (Image& c : la.controls)
    for (std::size_t p = 0; p < c.pixel_count(); ++p) c.pixels[p * 4 + 3] = 0.7f;  // let the optics show
  b.assets.layers = {la};
  b.assets.background = data::background_image(n, n);
  b.assets.environment = data::environment_image(n, n);
  b.assets.width = b.assets.height = n;
  return b;
}

void enable_all(Layer& l) {
  l.ao.enabled = true;
  l.shadow.enabled = true;
  l.reflection.enabled = true;
  l.refraction.enabled = true;
  l.reflection.gloss = 0.2;
  l.refraction.translucency = 0.5;
}

std::string write_bench_scene(const Bench& b, const std::string& dir) {
  std::filesystem::create_directories(dir);
  Scene scene = b.scene;
  const LayerAssets& la = b.assets.layers[0];
  write_image(dir + "/shape.png", la.shape_encoded);
  scene.layers[0].shape = dir + "/shape.png";
  for (std::size_t k = 0; k < la.controls.size(); ++k) {
    const std::string f = dir + "/control" + std::to_string(k) + ".png";
    write_image(f, la.controls[k]);
    scene.layers[0].controls.images[k].path = f;
  }
  write_image(dir + "/background.png", b.assets.background);
  write_image(dir + "/environment.png", b.assets.environment);
  scene.background.path = dir + "/background.png";
  scene.environment.path = dir + "/environment.png";
  save_scene(scene, dir + "/scene.json");
  return dir + "/scene.json";
}

}  // namespace mock3d::bench
