#include "mock3d/core/layered_import.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "mock3d/core/error.h"
#include "mock3d/core/scene_file.h"

namespace mock3d {
namespace {

// `s` without the spaces around it.
std::string trimmed(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// Trimmed and lower-case: how names are compared.
std::string normalised(const std::string& s) {
  std::string out = trimmed(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return out;
}

struct Suffix {
  const char* text;
  LayerRole role;
};
constexpr Suffix kSuffixes[] = {{"shape", LayerRole::Shape},           {"dark", LayerRole::Dark},
                                {"light", LayerRole::Light},           {"displacement", LayerRole::Displacement},
                                {"gloss", LayerRole::Gloss}};

const char* role_word(LayerRole r) {
  switch (r) {
    case LayerRole::Shape: return "shape";
    case LayerRole::Dark: return "dark";
    case LayerRole::Light: return "light";
    case LayerRole::Displacement: return "displacement";
    case LayerRole::Gloss: return "gloss";
    case LayerRole::Background: return "background";
    case LayerRole::Environment: return "environment";
  }
  return "";
}

// "apple.shape" -> (apple, Shape); "background" -> ("", Background); false when it matches nothing.
bool match(const std::string& full, std::string& layer, LayerRole& role) {
  const std::string n = normalised(full);
  if (n == "background") return role = LayerRole::Background, layer.clear(), true;
  if (n == "environment") return role = LayerRole::Environment, layer.clear(), true;
  const std::size_t dot = n.rfind('.');
  if (dot == std::string::npos || dot == 0) return false;
  const std::string suffix = n.substr(dot + 1);
  for (const Suffix& s : kSuffixes)
    if (suffix == s.text) {
      role = s.role;
      // The scene layer keeps the name's own case ("Apple.shape" is layer "Apple").
      const std::string original = trimmed(full);
      layer = trimmed(original.substr(0, original.rfind('.')));
      return !layer.empty();
    }
  return false;
}

std::string file_stem(const std::string& layer) {
  std::string s;
  for (unsigned char c : layer) s += (std::isalnum(c) || c == '-' || c == '_') ? char(c) : '_';
  return s.empty() ? "layer" : s;
}

}  // namespace

NamingPlan plan_by_names(const std::string& file, const std::vector<SourceLayerName>& names) {
  NamingPlan plan;
  std::map<std::string, std::map<LayerRole, std::size_t>> by_layer;  // normalised layer -> role -> source
  std::map<std::string, std::string> display;                        // normalised layer -> its name
  std::map<LayerRole, std::size_t> scene_wide;
  auto quoted_name = [&](std::size_t i) {
    return "\"" + (names[i].group.empty() ? "" : names[i].group + "/") + names[i].name + "\"";
  };
  for (std::size_t i = 0; i < names.size(); ++i) {
    std::string layer;
    LayerRole role;
    bool ok = match(names[i].name, layer, role);
    if (!ok && !names[i].group.empty()) ok = match(names[i].group + "." + names[i].name, layer, role);
    if (!ok) {
      plan.ignored.push_back(names[i].name.empty() ? "(unnamed)" : names[i].name);
      continue;
    }
    if (layer.empty()) {
      if (scene_wide.count(role))
        fail(file, "layer " + quoted_name(i) + ": a second " + role_word(role) + " layer (the first is " +
                       quoted_name(scene_wide[role]) + "); rename or merge one");
      scene_wide[role] = i;
      continue;
    }
    const std::string key = normalised(layer);
    auto& roles = by_layer[key];
    if (roles.count(role))
      fail(file, "layer " + quoted_name(i) + ": a second " + role_word(role) + " layer for \"" + layer + "\" (the first is " +
                     quoted_name(roles[role]) + "); rename or merge one");
    roles[role] = i;
    if (!display.count(key)) display[key] = layer;
  }
  for (const auto& [key, roles] : by_layer)
    if (!roles.count(LayerRole::Shape)) {
      const std::size_t first = roles.begin()->second;
      fail(file, "layer " + quoted_name(first) + ": no \"" + display[key] + ".shape\" layer to go with it (each scene layer needs one)");
    }
  if (by_layer.empty())
    fail(file, "no layer named NAME.shape, so no scene layer (docs/layered-files.md gives the naming convention)");

  // Back to front in the order of the shape layers, bottom first.
  std::vector<std::pair<std::size_t, std::string>> order;
  for (const auto& [key, roles] : by_layer) order.push_back({roles.at(LayerRole::Shape), key});
  std::sort(order.begin(), order.end());
  std::set<std::string> stems;
  for (const auto& [shape_index, key] : order) {
    const std::string name = display[key];
    plan.scene_layers.push_back(name);
    std::string stem = file_stem(name);
    for (int k = 2; stems.count(normalised(stem)); ++k) stem = file_stem(name) + "-" + std::to_string(k);
    stems.insert(normalised(stem));
    for (const auto& [role, source] : by_layer[key])
      plan.roles.push_back({source, role, name, stem + "-" + role_word(role) + ".png"});
  }
  for (const auto& [role, source] : scene_wide) {
    std::string stem = role_word(role);
    for (int k = 2; stems.count(stem); ++k) stem = std::string(role_word(role)) + "-" + std::to_string(k);
    plan.roles.push_back({source, role, "", stem + ".png"});
  }
  return plan;
}

Scene scene_from_plan(const NamingPlan& plan, int width, int height) {
  // The scene file's own defaults, from the smallest scene file.
  Scene scene = parse_scene(std::string("{\"format\": \"") + kSceneFormat + "\", \"layers\": [{\"shape\": \"-\"}]}", "", "");
  const Layer defaults = scene.layers.front();
  scene.layers.clear();
  scene.size = std::array<int, 2>{width, height};
  for (const std::string& name : plan.scene_layers) {
    Layer l = defaults;
    l.name = name;
    scene.layers.push_back(l);
  }
  for (const RoleOf& r : plan.roles) {
    if (r.role == LayerRole::Background) {
      scene.background.path = r.file;
      continue;
    }
    if (r.role == LayerRole::Environment) {
      scene.environment.path = r.file;
      continue;
    }
    const auto it = std::find(plan.scene_layers.begin(), plan.scene_layers.end(), r.layer);
    Layer& l = scene.layers[std::size_t(it - plan.scene_layers.begin())];
    switch (r.role) {
      case LayerRole::Shape: l.shape = r.file; break;
      case LayerRole::Dark: l.controls.images[0].path = r.file; break;
      case LayerRole::Light: l.controls.images[1].path = r.file; break;
      case LayerRole::Displacement: l.displacement = r.file; break;
      case LayerRole::Gloss: l.reflection.gloss_image = r.file; break;
      default: break;
    }
  }
  return scene;
}

Image place_on_canvas(const Image& layer, int x, int y, int width, int height) {
  const bool covers = x <= 0 && y <= 0 && x + layer.width >= width && y + layer.height >= height;
  const bool add_alpha = !covers && (layer.channels == 1 || layer.channels == 3);
  const int c_in = layer.channels, c_out = c_in + (add_alpha ? 1 : 0);
  Image out(width, height, c_out, 0.0f, layer.encoding);
  for (int v = std::max(0, y); v < std::min(height, y + layer.height); ++v)
    for (int u = std::max(0, x); u < std::min(width, x + layer.width); ++u) {
      const float* src = &layer.pixels[(std::size_t(v - y) * std::size_t(layer.width) + std::size_t(u - x)) * std::size_t(c_in)];
      float* dst = &out.pixels[(std::size_t(v) * std::size_t(width) + std::size_t(u)) * std::size_t(c_out)];
      for (int k = 0; k < c_in; ++k) dst[k] = src[k];
      if (add_alpha) dst[c_in] = 1.0f;
    }
  return out;
}

}  // namespace mock3d
