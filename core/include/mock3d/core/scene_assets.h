#pragma once
// Loading what a scene refers to: decoded shape maps and colour images, with the size rules of
// SPEC §2/§12 (maps of one layer must agree in size unless the layer says `resample`).
#include <string>
#include <utility>
#include <vector>

#include "mock3d/core/image.h"
#include "mock3d/core/scene.h"
#include "mock3d/core/shape_map.h"

namespace mock3d {

struct LayerAssets {
  Image shape_encoded;          ///< as read (Data), non-finite pixels made outside-D
  ShapeMap shape;               ///< decoded on the CPU (the reference; the GPU decodes again)
  std::vector<Image> controls;  ///< RGBA, Encoding::SRGB (or Linear), all of the shape's size
  Image gloss;                  ///< roughness (1 channel, Data) when reflection.gloss is an image
};

struct SceneAssets {
  std::vector<LayerAssets> layers;
  Image background;   ///< RGBA
  Image environment;  ///< RGBA
  int width = 0, height = 0;  ///< the scene's own size (first layer's shape map, or scene.size)
};

/// Loads and checks every image of `scene`. Errors name the scene key and the file.
SceneAssets load_scene_assets(const Scene& scene);

/// Every image file the scene names, as (key, path as written): "background", "environment",
/// "layers[i].shape", ".displacement", ".dark"/".light" or ".controls.images[k]", ".reflection.gloss".
std::vector<std::pair<std::string, std::string>> scene_image_paths(const Scene& scene);
/// The same keys with the scene's own path strings, to rewrite them (export and import of layered
/// files). The pointers stay valid while the scene's layers are not added or removed.
std::vector<std::pair<std::string, std::string*>> scene_image_refs(Scene& scene);

/// For scenes from elsewhere (`mock3d render --restrict-paths`): an error naming the key, the path
/// and where it leads unless every image the scene names lies inside the scene file's folder once
/// resolved — "..", absolute paths and symbolic links followed. Nothing is read.
void check_paths_within_scene_folder(const Scene& scene);

/// A constant colour as a 1x1 RGBA image (sRGB-encoded).
Image constant_image(const glm::dvec4& rgba);

}  // namespace mock3d
