#include "mock3d/core/scene_assets.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "mock3d/core/colour.h"
#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"

namespace mock3d {
namespace {

std::string size_str(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

Image to_rgba(const Image& in) {
  if (in.channels == 4) return in;
  Image out(in.width, in.height, 4, 1.0f, in.encoding);
  for (std::size_t p = 0; p < in.pixel_count(); ++p) {
    const float* s = &in.pixels[p * std::size_t(in.channels)];
    float* d = &out.pixels[p * 4];
    if (in.channels == 1 || in.channels == 2) {
      d[0] = d[1] = d[2] = s[0];
      if (in.channels == 2) d[3] = s[1];
    } else {
      d[0] = s[0]; d[1] = s[1]; d[2] = s[2];
    }
  }
  return out;
}

// The scene-file key of control image k: "dark" / "light" for one axis of two images (the form
// scene_to_json writes), else "controls.images[k]".
std::string control_key(const Controls& controls, std::size_t k) {
  if (controls.axes == 1 && controls.images.size() == 2) return k == 0 ? "dark" : "light";
  return "controls.images[" + std::to_string(k) + "]";
}

// Colour images: RGBA, non-finite samples -> 0 (documented in docs/conventions.md).
Image load_colour(const Scene& scene, const ColourSource& src, const std::string& key) {
  if (!src.is_image()) return constant_image(src.constant);
  const std::string path = scene.resolve(src.path);
  Image img;
  try {
    img = to_rgba(read_image(path, {ImageRole::Colour, {}}));
  } catch (const Error& e) {
    fail(scene.source_path, key + ": " + e.what());
  }
  for (float& x : img.pixels)
    if (!std::isfinite(x)) x = 0.0f;
  return img;
}

}  // namespace

std::vector<std::pair<std::string, std::string*>> scene_image_refs(Scene& scene) {
  std::vector<std::pair<std::string, std::string*>> out;
  if (scene.background.is_image()) out.push_back({"background", &scene.background.path});
  if (scene.environment.is_image()) out.push_back({"environment", &scene.environment.path});
  for (std::size_t i = 0; i < scene.layers.size(); ++i) {
    Layer& l = scene.layers[i];
    const std::string key = "layers[" + std::to_string(i) + "]";
    out.push_back({key + ".shape", &l.shape});
    if (!l.displacement.empty()) out.push_back({key + ".displacement", &l.displacement});
    if (!l.reflection.gloss_image.empty()) out.push_back({key + ".reflection.gloss", &l.reflection.gloss_image});
    for (std::size_t k = 0; k < l.controls.images.size(); ++k)
      if (l.controls.images[k].is_image()) out.push_back({key + "." + control_key(l.controls, k), &l.controls.images[k].path});
  }
  return out;
}

std::vector<std::pair<std::string, std::string>> scene_image_paths(const Scene& scene) {
  Scene copy = scene;
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [key, path] : scene_image_refs(copy)) out.push_back({key, *path});
  return out;
}

void check_paths_within_scene_folder(const Scene& scene) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path folder = fs::weakly_canonical(fs::absolute(scene.base_dir.empty() ? "." : scene.base_dir), ec);
  for (const auto& [key, path] : scene_image_paths(scene)) {
    const fs::path to = fs::weakly_canonical(fs::absolute(scene.resolve(path)), ec);
    // Inside when the folder is a prefix of the path, element by element.
    auto f = folder.begin(), t = to.begin();
    for (; f != folder.end() && t != to.end() && *f == *t; ++f, ++t) {
    }
    if (f != folder.end() || t == to.end())
      fail(scene.source_path, key + ": \"" + path + "\" leads to " + to.string() + ", outside the scene's folder " + folder.string() +
                                  " (--restrict-paths)");
  }
}

Image constant_image(const glm::dvec4& c) {
  Image img(1, 1, 4, 0.0f, Encoding::SRGB);
  for (int i = 0; i < 4; ++i) img.pixels[std::size_t(i)] = float(c[i]);
  return img;
}

SceneAssets load_scene_assets(const Scene& scene) {
  SceneAssets a;
  if (scene.layers.empty()) fail(scene.source_path, "layers: the scene has no layers");
  for (std::size_t i = 0; i < scene.layers.size(); ++i) {
    const Layer& layer = scene.layers[i];
    const std::string key = "layers[" + std::to_string(i) + "]";
    LayerAssets la;
    const std::string shape_path = scene.resolve(layer.shape);
    try {
      la.shape_encoded = read_image(shape_path, {ImageRole::Data, {}});
      la.shape = decode_shape_map(la.shape_encoded, layer.shape_options, shape_path);
    } catch (const Error& e) {
      fail(scene.source_path, key + ".shape: " + e.what());
    }
    // Outside D (non-finite pixels among it: ShapeMap::nonfinite_pixels says how many) the GPU
    // decode must see the same domain and no stray values. Outside D the encoded map holds one value, (0.5, 0.5, 0, 0) — what the decode pass reads off
    // a card — whatever was stored there: non-finite samples, and the colour a paint program
    // keeps (or drops) under zero alpha, which the filtered reads at D's edge would otherwise
    // pull in.
    {
      const int c = la.shape_encoded.channels;
      for (int v = 0; v < la.shape.height; ++v)
        for (int u = 0; u < la.shape.width; ++u)
          if (la.shape.coverage.at(u, v) == 0.0f)
            for (int k = 0; k < c; ++k) la.shape_encoded.at(u, v, k) = (k == 0 || k == 1) ? 0.5f : 0.0f;
    }
    const int w = la.shape.width, h = la.shape.height;
    if (!layer.displacement.empty()) {
      const std::string dpath = scene.resolve(layer.displacement);
      try {
        Image d = read_image(dpath, {ImageRole::Data, {}});
        if ((d.width != w || d.height != h) && layer.resample) d = resample(d, w, h);
        attach_displacement(la.shape, d, layer.displacement_mode, dpath);
      } catch (const Error& e) {
        fail(scene.source_path, key + ".displacement: " + e.what());
      }
    }
    if (!layer.reflection.gloss_image.empty()) {
      const std::string gpath = scene.resolve(layer.reflection.gloss_image);
      try {
        Image g = read_image(gpath, {ImageRole::Data, {}});
        if ((g.width != w || g.height != h) && layer.resample) g = resample(g, w, h);
        if (g.width != w || g.height != h)
          fail(gpath, size_str(g.width, g.height) + " does not match the shape map's " + size_str(w, h) +
                          " (or set \"resample\": true on the layer)");
        la.gloss = extract_channels(g, 0, 1);
        for (float& x : la.gloss.pixels) x = std::isfinite(x) ? std::clamp(x, 0.0f, 1.0f) : 0.0f;
      } catch (const Error& e) {
        fail(scene.source_path, key + ".reflection.gloss: " + e.what());
      }
    }
    for (std::size_t k = 0; k < layer.controls.images.size(); ++k) {
      const std::string ckey = key + "." + control_key(layer.controls, k);
      Image c = load_colour(scene, layer.controls.images[k], ckey);
      if (!layer.controls.images[k].is_image()) {
        Image full(w, h, 4, 0.0f, c.encoding);
        for (std::size_t p = 0; p < full.pixel_count(); ++p)
          for (int ch = 0; ch < 4; ++ch) full.pixels[p * 4 + std::size_t(ch)] = c.pixels[std::size_t(ch)];
        c = std::move(full);
      } else if (c.width != w || c.height != h) {
        if (!layer.resample)
          fail(scene.source_path, ckey + ": " + scene.resolve(layer.controls.images[k].path) + " is " + size_str(c.width, c.height) +
                                      " but the layer's shape map is " + size_str(w, h) +
                                      "; maps of one layer must match (or set \"resample\": true on the layer)");
        c = resample(c, w, h);
      }
      la.controls.push_back(std::move(c));
    }
    a.layers.push_back(std::move(la));
  }
  a.background = load_colour(scene, scene.background, "background");
  a.environment = load_colour(scene, scene.environment, "environment");
  if (scene.size) {
    a.width = (*scene.size)[0];
    a.height = (*scene.size)[1];
  } else {
    a.width = a.layers[0].shape.width;
    a.height = a.layers[0].shape.height;
  }
  check_billboards(scene, a.width, a.height);
  return a;
}

}  // namespace mock3d
