#include "mock3d/modeling/sketch_scene.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "mock3d/core/error.h"
#include "mock3d/core/scene_file.h"

namespace fs = std::filesystem;

namespace mock3d::modeling {

namespace {

using nlohmann::json;

std::string sibling(const std::string& base, const std::string& suffix, const std::string& ext) {
  const fs::path p(base);
  return (p.parent_path() / (p.stem().string() + "-" + suffix + ext)).string();
}

std::string relative_to(const std::string& path, const std::string& dir) {
  return fs::proximate(fs::absolute(path), fs::absolute(dir.empty() ? "." : dir)).generic_string();
}

// Objects merge key by key, recursively; anything else replaces.
void overlay(json& base, const json& top) {
  for (auto it = top.begin(); it != top.end(); ++it) {
    if (it->is_object() && base.contains(it.key()) && base[it.key()].is_object()) overlay(base[it.key()], *it);
    else base[it.key()] = *it;
  }
}

}  // namespace

Image shadow_colours(const Image& colour) {
  Image dark = colour;
  // A painter's shadow: darker and cooler (toward the dark default's blue-violet).
  const float scale[3] = {0.20f, 0.19f, 0.26f}, lift[3] = {0.035f, 0.030f, 0.060f};
  for (std::size_t i = 0; i < dark.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c) {
      float& x = dark.pixels[i * std::size_t(dark.channels) + std::size_t(c)];
      x = lift[c] + scale[c] * x;
    }
  return dark;
}

SketchOutputs sketch_outputs(const std::string& shape_path, const SketchMaps& maps) {
  SketchOutputs o;
  const std::string ext = fs::path(shape_path).extension().string();
  o.shape = shape_path;
  if (!maps.displacement.empty()) o.displacement = sibling(shape_path, "displacement", ext);
  if (!maps.colour.empty()) {
    o.colour = sibling(shape_path, "colour", ext == ".exr" ? ".exr" : ".png");
    o.dark = sibling(shape_path, "dark", ext == ".exr" ? ".exr" : ".png");
  }
  if (!maps.gloss.empty()) o.gloss = sibling(shape_path, "gloss", ext);
  o.scene = sibling(shape_path, "scene", ".json");
  return o;
}

Scene sketch_scene(const Sketch& sketch, const SketchMaps& maps, const SketchOutputs& out) {
  const std::string dir = fs::path(out.scene).parent_path().string();
  bool transparent = false;
  if (!maps.colour.empty())
    for (std::size_t i = 0; i < maps.colour.pixel_count() && !transparent; ++i) transparent = maps.colour.pixels[4 * i + 3] < 0.999f;
  json layer = {{"name", sketch.source.empty() ? "sketch" : fs::path(sketch.source).stem().string()},
                {"shape", relative_to(out.shape, dir)}};
  if (!out.displacement.empty()) {
    layer["displacement"] = relative_to(out.displacement, dir);
    layer["displacement_mode"] = "relative";
  }
  layer["dark"] = out.dark.empty() ? json("#241f33") : json(relative_to(out.dark, dir));
  layer["light"] = out.colour.empty() ? json("#f1d8b4") : json(relative_to(out.colour, dir));
  // Heights from the normals (s0 = 1: scene units), displacement steps of s1 Z, and a back
  // surface s2 T below the front with s2 the widest silhouette's inflated height.
  layer["shadow"] = {{"normal_scale", 1.0},
                     {"displacement_scale", 0.1},
                     {"thickness_scale", maps.thickness_unit > 0 ? maps.thickness_unit : 0.1},
                     {"film", 0.004},
                     {"gain", 40.0}};
  layer["ambient_occlusion"] = {{"radius", 4}, {"spacing", 1.0 / 256}, {"gain", 1.0}};
  if (transparent || !out.gloss.empty()) {
    json reflection = {{"offset", 0.35}, {"light_follow", 0.5}};
    if (!out.gloss.empty()) reflection["gloss"] = relative_to(out.gloss, dir);
    layer["reflection"] = reflection;
    if (transparent) {
      layer["refraction"] = {{"ior", 1.5}, {"depth", 0.5}};
      layer["fresnel"] = json::object();
    }
  }
  json scene = {{"format", kSceneFormat},
                {"background", "#e8e2d6"},
                {"light", {{"type", "directional"}, {"direction", {-0.45, 0.55, 0.70}}}}};
  const std::string source = (sketch.source.empty() ? std::string("sketch") : sketch.source);
  if (!sketch.scene_keys.empty()) {
    json top = json::parse(sketch.scene_keys);
    if (top.contains("layers")) fail(source, "scene.layers: the scene has the sketch's one layer; set its keys in \"layer\"");
    if (top.contains("format")) fail(source, "scene.format: is always " + std::string(kSceneFormat));
    // A light replaces the default one whole ("light" and "lights" are alternatives).
    if (top.contains("lights") || top.contains("light")) scene.erase("light");
    overlay(scene, top);
  }
  if (!sketch.layer_keys.empty()) {
    json top = json::parse(sketch.layer_keys);
    for (const char* k : {"shape", "displacement", "displacement_mode"})
      if (top.contains(k)) fail(source, std::string("layer.") + k + ": is the sketch's own output; it cannot be set");
    overlay(layer, top);
  }
  scene["layers"] = json::array({layer});
  return parse_scene(scene.dump(), source + " (its scene and layer keys)", dir.empty() ? "." : dir);
}

}  // namespace mock3d::modeling
