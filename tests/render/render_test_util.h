#pragma once
// Builds in-memory scenes for render tests: one layer from an encoded shape map, constant
// control images, a constant background.
#include "mock3d/core/scene.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/core/shape_map.h"

namespace mock3d::test {

inline Scene one_layer_scene(const Light& light) {
  Scene s;
  s.background = {"", {0.0, 0.0, 1.0, 1.0}};
  s.lights = {light};
  Layer l;
  l.shape = "(memory)";
  l.controls.images = {ColourSource{"", {0, 0, 0, 1}}, ColourSource{"", {1, 1, 1, 1}}};
  s.layers = {l};
  return s;
}

/// Assets for `scene` from an encoded shape map; controls are constants expanded to its size.
inline SceneAssets assets_for(const Scene& scene, const Image& encoded) {
  SceneAssets a;
  LayerAssets la;
  la.shape_encoded = encoded;
  la.shape = decode_shape_map(encoded, scene.layers[0].shape_options);
  for (const ColourSource& c : scene.layers[0].controls.images) {
    Image full(encoded.width, encoded.height, 4, 0.0f, Encoding::SRGB);
    for (std::size_t p = 0; p < full.pixel_count(); ++p)
      for (int ch = 0; ch < 4; ++ch) full.pixels[p * 4 + std::size_t(ch)] = float(c.constant[ch]);
    la.controls.push_back(full);
  }
  a.layers.push_back(la);
  a.background = constant_image(scene.background.constant);
  a.environment = constant_image(scene.environment.constant);
  a.width = encoded.width;
  a.height = encoded.height;
  return a;
}

}  // namespace mock3d::test
