#include "mock3d/core/scene_file.h"
#include "mock3d/core/scene_ranges.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mock3d/core/json_reader.h"
#include "mock3d/core/error.h"
#include "mock3d/core/text_file.h"

namespace mock3d {
namespace {

using detail::ObjectReader;
using detail::parse_document;
using nlohmann::json;
namespace R = scene_range;

// A colour source: "file.png", "#rrggbb", [r, g, b] or [r, g, b, a] (sRGB-encoded, in [0, 1]).
// Errors name `key` inside r's object (a key or an array element such as "images[2]").
ColourSource colour_value(const json* j, const ObjectReader& r, const std::string& key) {
  ColourSource c;
  if (j->is_string()) {
    const std::string s = j->get<std::string>();
    if (s.empty()) r.error(key, "empty path");
    if (s[0] == '#') c.constant = detail::parse_hex_colour(s, r, key);
    else c.path = s;
    return c;
  }
  if (j->is_array() && (j->size() == 3 || j->size() == 4)) {
    for (std::size_t i = 0; i < j->size(); ++i) {
      if (!(*j)[i].is_number()) r.error(key, "colour components must be numbers");
      const double x = (*j)[i].get<double>();
      if (!(x >= 0.0 && x <= 1.0)) r.error(key, "colour component " + std::to_string(i) + " must be in [0, 1]");
      c.constant[int(i)] = x;
    }
    return c;
  }
  r.error(key, "must be an image path, a \"#rrggbb\" colour or an array of 3 or 4 numbers in [0, 1]");
}

ColourSource parse_colour(ObjectReader& r, const std::string& key, const ColourSource& fallback) {
  const json* j = r.raw(key);
  return j ? colour_value(j, r, key) : fallback;
}


Wrap parse_wrap(ObjectReader& o) {
  const std::string w = o.choice("wrap", "mirror", {"clamp", "mirror", "repeat"});
  return w == "clamp" ? Wrap::Clamp : w == "repeat" ? Wrap::Repeat : Wrap::Mirror;
}
const char* wrap_name(Wrap w) { return w == Wrap::Clamp ? "clamp" : w == Wrap::Repeat ? "repeat" : "mirror"; }

std::vector<std::array<double, 2>> parse_curve(ObjectReader& o, const std::string& key,
                                                const std::vector<std::array<double, 2>>& fallback) {
  const json* j = o.raw(key);
  if (!j) return fallback;
  if (!j->is_array() || j->size() < 2 || j->size() > 8)
    o.error(key, "must be an array of 2 to 8 points [t, f] with t in [0, 1] increasing and f in [0, 1]");
  std::vector<std::array<double, 2>> c;
  for (std::size_t i = 0; i < j->size(); ++i) {
    const json& e = (*j)[i];
    if (!e.is_array() || e.size() != 2 || !e[0].is_number() || !e[1].is_number())
      o.error(key, "point " + std::to_string(i) + " must be [t, f]");
    const double t = e[0].get<double>(), f = e[1].get<double>();
    if (!(t >= 0 && t <= 1 && f >= 0 && f <= 1)) o.error(key, "point " + std::to_string(i) + " must have t and f in [0, 1]");
    if (!c.empty() && !(t > c.back()[0])) o.error(key, "points must have increasing t");
    c.push_back({t, f});
  }
  return c;
}

void parse_effects(ObjectReader& r, Layer& l, const std::string& file) {
  if (const json* j = r.raw("ambient_occlusion")) {
    ObjectReader o(*j, file, r.where("ambient_occlusion"));
    AmbientOcclusion& a = l.ao;
    a.enabled = o.boolean("enabled", true);
    a.method = o.choice("method", "normals", {"normals", "heights"}) == "heights" ? AoMethod::Heights : AoMethod::Normals;
    a.reach = o.number("reach", a.reach, R::ao_reach.lo, R::ao_reach.hi);
    a.radius = o.integer("radius", a.radius, int(R::ao_radius.lo), int(R::ao_radius.hi));
    a.spacing = o.number("spacing", a.spacing, R::ao_spacing.lo, R::ao_spacing.hi);
    a.gain = o.number("gain", a.gain, R::ao_gain.lo, R::ao_gain.hi);
    a.gaussian = o.choice("weights", "uniform", {"uniform", "gaussian"}) == "gaussian";
    if (a.method == AoMethod::Heights && l.displacement.empty())
      o.error("method", "\"heights\" needs the layer's \"displacement\" map (its heights); without one use \"normals\"");
    o.finish();
  }
  if (const json* j = r.raw("shadow")) {
    ObjectReader o(*j, file, r.where("shadow"));
    Shadow& s = l.shadow;
    s.enabled = o.boolean("enabled", true);
    s.method = o.choice("method", "lines", {"lines", "rays"}) == "rays" ? ShadowMethod::Rays : ShadowMethod::Lines;
    s.step = o.number("step", s.step, R::shadow_step.lo, R::shadow_step.hi);
    s.max_steps = o.integer("max_steps", s.max_steps, int(R::shadow_max_steps.lo), int(R::shadow_max_steps.hi));
    s.normal_scale = o.number("normal_scale", s.normal_scale, R::normal_scale.lo, R::normal_scale.hi);
    s.displacement_scale = o.number("displacement_scale", s.displacement_scale, R::displacement_scale.lo, R::displacement_scale.hi);
    s.thickness_scale = o.number("thickness_scale", s.thickness_scale, R::thickness_scale.lo, R::thickness_scale.hi);
    s.film = o.number("film", s.film, R::film.lo, R::film.hi);
    s.gain = o.number("gain", s.gain, R::shadow_gain.lo, R::shadow_gain.hi);
    s.quantum = o.number("quantum", s.quantum, R::quantum.lo, R::quantum.hi);
    s.back = o.choice("back", "parallel", {"parallel", "mirror"}) == "mirror" ? BackSide::Mirror : BackSide::Parallel;
    s.back_mirror = o.number("back_mirror", s.back_mirror, R::back_mirror.lo, R::back_mirror.hi);
    s.thickness_lift = o.number("thickness_lift", s.thickness_lift, R::thickness_lift.lo, R::thickness_lift.hi);
    o.finish();
  }
  if (const json* j = r.raw("combine")) {
    ObjectReader o(*j, file, r.where("combine"));
    const std::string m = o.choice("mode", "product", {"product", "mean", "geometric"});
    l.combine.mode = m == "product" ? Combine::Product : m == "mean" ? Combine::Mean : Combine::Geometric;
    double w[3] = {1, 1, 1};
    o.numbers("weights", w, 3, R::weight.lo, R::weight.hi);
    if (w[0] + w[1] + w[2] <= 0) o.error("weights", "at least one weight must be positive");
    l.combine.weight_diffuse = w[0];
    l.combine.weight_ao = w[1];
    l.combine.weight_shadow = w[2];
    o.finish();
  }
  if (const json* j = r.raw("reflection")) {
    ObjectReader o(*j, file, r.where("reflection"));
    Reflection& x = l.reflection;
    x.enabled = o.boolean("enabled", true);
    x.offset = o.number("offset", x.offset, R::reflection_offset.lo, R::reflection_offset.hi);
    x.light_follow = o.number("light_follow", x.light_follow, R::light_follow.lo, R::light_follow.hi);
    if (const json* g = o.raw("gloss")) {
      if (g->is_string()) {
        x.gloss_image = g->get<std::string>();
        if (x.gloss_image.empty()) o.error("gloss", "empty path");
      } else if (g->is_number()) {
        x.gloss = o.number("gloss", 0.0, R::gloss.lo, R::gloss.hi);
      } else {
        o.error("gloss", "must be a roughness in [0, 1] or an image path");
      }
    }
    x.wrap = parse_wrap(o);
    o.finish();
  }
  if (const json* j = r.raw("refraction")) {
    ObjectReader o(*j, file, r.where("refraction"));
    Refraction& x = l.refraction;
    x.enabled = o.boolean("enabled", true);
    x.ior = o.number("ior", x.ior, R::ior.lo, R::ior.hi);
    x.depth = o.number("depth", x.depth, R::refraction_depth.lo, R::refraction_depth.hi);
    x.translucency = o.number("translucency", x.translucency, R::translucency.lo, R::translucency.hi);
    x.wrap = parse_wrap(o);
    o.finish();
  }
  if (const json* j = r.raw("fresnel")) {
    if (!j->is_number() && !j->is_object())
      r.error("fresnel", "must be a constant in [0, 1] or an object with \"sensitivity\", \"minus\", \"plus\"");
    if (j->is_number()) {
      const json wrapped{{"fresnel", *j}};
      ObjectReader o(wrapped, file, r.path());
      l.fresnel.constant = o.number("fresnel", 0.0, R::fresnel_constant.lo, R::fresnel_constant.hi);
    } else {
      ObjectReader o(*j, file, r.where("fresnel"));
      l.fresnel.sensitivity = o.number("sensitivity", 1.0, R::fresnel_sensitivity.lo, R::fresnel_sensitivity.hi);
      l.fresnel.minus = parse_curve(o, "minus", l.fresnel.minus);
      l.fresnel.plus = parse_curve(o, "plus", l.fresnel.plus);
      o.finish();
    }
  }
}

Layer parse_layer(const json& j, const std::string& file, const std::string& path) {
  ObjectReader r(j, file, path);
  Layer l;
  l.name = r.string("name", "");
  r.require("shape", "missing: every layer needs a shape map");
  l.shape = r.string("shape", "");
  if (l.shape.empty()) r.error("shape", "empty path");

  if (const json* so = r.raw("shape_options")) {
    ObjectReader o(*so, file, r.where("shape_options"));
    l.shape_options.quality = o.number("quality", 1.0, R::quality.lo, R::quality.hi);
    l.shape_options.n2_min = o.number("n2_min", 0.05, R::n2_min.lo, R::n2_min.hi);
    l.shape_options.flip_x = o.boolean("flip_x", false);
    l.shape_options.flip_y = o.boolean("flip_y", false);
    const std::string blue = o.choice("blue", "thickness", {"thickness", "normal_z", "normal_z_encoded"});
    l.shape_options.blue = blue == "thickness" ? BlueChannel::Thickness
                           : blue == "normal_z" ? BlueChannel::NormalZ
                                                : BlueChannel::NormalZEncoded;
    o.finish();
  }

  l.displacement = r.string("displacement", "");
  const std::string mode = r.choice("displacement_mode", "relative", {"relative", "absolute"});
  l.displacement_mode = mode == "absolute" ? DisplacementMode::Absolute : DisplacementMode::Relative;

  const bool two = r.has("dark") || r.has("light");
  if (const json* c = r.raw("controls")) {
    if (two) r.error("controls", "give either \"dark\"/\"light\" or \"controls\", not both");
    ObjectReader o(*c, file, r.where("controls"));
    l.controls.axes = o.integer("axes", 1, int(R::control_axes.lo), int(R::control_axes.hi));
    const json* imgs = o.raw("images");
    if (!imgs || !imgs->is_array()) o.error("images", "must be an array of K^axes colour sources (K >= 2)");
    for (std::size_t i = 0; i < imgs->size(); ++i)
      l.controls.images.push_back(colour_value(&(*imgs)[i], o, "images[" + std::to_string(i) + "]"));
    if (l.controls.per_axis() < 2)
      o.error("images", std::to_string(imgs->size()) + " images do not make K^" + std::to_string(l.controls.axes) +
                            " with K >= 2 (one axis: 2, 3, 4... images; two axes: 4, 9, 16...)");
    o.finish();
  } else {
    ColourSource dark{"", {0.08, 0.08, 0.12, 1.0}}, light{"", {0.95, 0.93, 0.88, 1.0}};
    l.controls.axes = 1;
    l.controls.images = {parse_colour(r, "dark", dark), parse_colour(r, "light", light)};
  }

  if (const json* m = r.raw("remap")) {
    ObjectReader o(*m, file, r.where("remap"));
    l.remap.center = o.number("center", 0.0, R::remap_center.lo, R::remap_center.hi);
    l.remap.width = o.number("width", 1.0, R::remap_width.lo, R::remap_width.hi);
    l.remap.bands = o.integer("bands", 0, int(R::remap_bands.lo), int(R::remap_bands.hi));
    if (l.remap.bands == 1) o.error("bands", "1 band would make everything one colour; use 0 (continuous) or >= 2");
    o.finish();
  }
  l.alpha = r.number("alpha", 1.0, R::alpha.lo, R::alpha.hi);
  l.resample = r.boolean("resample", false);
  if (const json* bj = r.raw("billboard")) {
    ObjectReader o(*bj, file, r.where("billboard"));
    Billboard b;
    double c[3] = {0.5, 0.5, 0.5}, sz[2] = {1, 1}, n[3] = {0, 0, 1};
    b.centre_given = o.has("centre");
    b.size_given = o.has("size");
    o.numbers("centre", c, 3, R::billboard_centre.lo, R::billboard_centre.hi);
    o.numbers("size", sz, 2, R::billboard_size.lo, R::billboard_size.hi);
    o.numbers("normal", n, 3, R::billboard_normal.lo, R::billboard_normal.hi);
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (!(len > 1e-12)) o.error("normal", "must not be (0, 0, 0): it is the card's plane normal");
    b.centre = {c[0], c[1], c[2]};
    b.size = {sz[0], sz[1]};
    // A normal that is already unit is kept bit for bit, so that a scene saved and read again is
    // the same scene (dividing by a length of 1 +- 1 ulp would move its last digits every time).
    const double k = std::abs(len - 1.0) < 1e-12 ? 1.0 : len;
    b.normal = {n[0] / k, n[1] / k, n[2] / k};
    if (b.normal.z < Billboard::kMinNormalZ) {
      char why[200];
      std::snprintf(why, sizeof why,
                    "n_z = %.4g after normalising: the card is seen edge-on or from behind (n_z must be at least %.2f; "
                    "tilt it toward the viewer, (0, 0, 1))",
                    b.normal.z, Billboard::kMinNormalZ);
      o.error("normal", why);
    }
    o.finish();
    l.billboard = b;
  }
  parse_effects(r, l, file);
  r.finish();
  return l;
}

json colour_json(const ColourSource& c) {
  if (c.is_image()) return c.path;
  return json::array({c.constant.r, c.constant.g, c.constant.b, c.constant.a});
}

// The blocks of the effects, every parameter but "enabled" (scene_to_json decides that).
json ao_json(const AmbientOcclusion& a) {
  json j = {{"radius", a.radius}, {"spacing", a.spacing}, {"gain", a.gain}, {"weights", a.gaussian ? "gaussian" : "uniform"}};
  if (a.method == AoMethod::Heights) j["method"] = "heights";
  if (a.reach != AmbientOcclusion{}.reach) j["reach"] = a.reach;
  return j;
}
json shadow_json(const Shadow& x) {
  json j = {{"method", x.method == ShadowMethod::Rays ? "rays" : "lines"},
          {"step", x.step},
          {"max_steps", x.max_steps},
          {"normal_scale", x.normal_scale},
          {"displacement_scale", x.displacement_scale},
          {"thickness_scale", x.thickness_scale},
          {"film", x.film},
          {"gain", x.gain},
          {"quantum", x.quantum},
          {"back", x.back == BackSide::Mirror ? "mirror" : "parallel"},
          {"back_mirror", x.back_mirror}};
  if (x.thickness_lift != 0.0) j["thickness_lift"] = x.thickness_lift;
  return j;
}
json combine_json(const Combination& c) {
  const char* mode = c.mode == Combine::Product ? "product" : c.mode == Combine::Mean ? "mean" : "geometric";
  return {{"mode", mode}, {"weights", {c.weight_diffuse, c.weight_ao, c.weight_shadow}}};
}
json reflection_json(const Reflection& x) {
  json r = {{"offset", x.offset}, {"light_follow", x.light_follow}, {"wrap", wrap_name(x.wrap)}};
  if (!x.gloss_image.empty()) r["gloss"] = x.gloss_image;
  else r["gloss"] = x.gloss;
  return r;
}
json refraction_json(const Refraction& x) {
  return {{"ior", x.ior}, {"depth", x.depth}, {"translucency", x.translucency}, {"wrap", wrap_name(x.wrap)}};
}
json fresnel_json(const Fresnel& f) {
  if (f.constant >= 0) return f.constant;
  json minus = json::array(), plus = json::array();
  for (const auto& p : f.minus) minus.push_back({p[0], p[1]});
  for (const auto& p : f.plus) plus.push_back({p[0], p[1]});
  return {{"sensitivity", f.sensitivity}, {"minus", minus}, {"plus", plus}};
}

}  // namespace

namespace detail {

Light parse_light(const json& j, const std::string& file, const std::string& path) {
  ObjectReader r(j, file, path);
  Light l;
  const std::string type = r.choice("type", "point", {"point", "directional"});
  l.type = type == "point" ? LightType::Point : LightType::Directional;
  if (l.type == LightType::Point) {
    double p[3] = {l.position.x, l.position.y, l.position.z};
    r.numbers("position", p, 3, R::light_coordinate.lo, R::light_coordinate.hi);
    l.position = {p[0], p[1], p[2]};
    l.falloff_distance = r.number("falloff_distance", 0.0, R::falloff_distance.lo, R::falloff_distance.hi);
    if (r.has("direction")) r.error("direction", "a point light has a position, not a direction (or set \"type\": \"directional\")");
  } else {
    double d[3] = {l.direction.x, l.direction.y, l.direction.z};
    r.numbers("direction", d, 3, R::light_coordinate.lo, R::light_coordinate.hi);
    if (d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0) r.error("direction", "must not be the zero vector");
    l.direction = {d[0], d[1], d[2]};
    if (r.has("position")) r.error("position", "a directional light has a direction, not a position (or set \"type\": \"point\")");
  }
  r.finish();
  return l;
}

}  // namespace detail

Scene parse_scene(const std::string& text, const std::string& source, const std::string& base_dir) {
  const json doc = parse_document(text, source);
  ObjectReader r(doc, source, "");
  Scene s;
  s.source_path = source;
  s.base_dir = base_dir;

  r.require("format", std::string("missing; a scene file starts with \"format\": \"") + kSceneFormat + "\"");
  const std::string format = r.string("format", "");
  if (format != kSceneFormat)
    r.error("format", "\"" + format + "\" is not supported; this version reads \"" + kSceneFormat + "\"");

  if (r.has("size")) {
    double sz[2] = {0, 0};
    r.numbers("size", sz, 2, R::size.lo, R::size.hi);
    if (sz[0] != std::floor(sz[0]) || sz[1] != std::floor(sz[1])) r.error("size", "must be whole pixels");
    s.size = std::array<int, 2>{int(sz[0]), int(sz[1])};
  }
  s.blend = r.choice("blend", "encoded", {"encoded", "linear"}) == "linear" ? BlendSpace::Linear : BlendSpace::Encoded;
  s.optics_iterations = r.integer("optics_iterations", 2, int(R::optics_iterations.lo), int(R::optics_iterations.hi));
  s.background = parse_colour(r, "background", s.background);
  s.environment = parse_colour(r, "environment", s.environment);

  const json* one = r.raw("light");
  const json* many = r.raw("lights");
  if (one && many) r.error("lights", "give either \"light\" or \"lights\", not both");
  if (one) s.lights = {detail::parse_light(*one, source, "light")};
  if (many) {
    if (!many->is_array() || many->empty() || many->size() > std::size_t(R::max_lights)) r.error("lights", "must be an array of 1 to 4 lights");
    s.lights.clear();
    for (std::size_t i = 0; i < many->size(); ++i) s.lights.push_back(detail::parse_light((*many)[i], source, "lights[" + std::to_string(i) + "]"));
  }

  r.require("layers", "missing: a scene needs a non-empty array of layers");
  const json* layers = r.raw("layers");
  if (!layers || !layers->is_array() || layers->empty()) r.error("layers", "must be a non-empty array of layers");
  if (layers->size() > std::size_t(kMaxLayers))  // before any layer is read, let alone an image decoded
    r.error("layers", std::to_string(layers->size()) + " layers; a scene has at most " + std::to_string(kMaxLayers) +
                          " (docs/conventions.md, \"Sizes and limits\")");
  for (std::size_t i = 0; i < layers->size(); ++i) s.layers.push_back(parse_layer((*layers)[i], source, "layers[" + std::to_string(i) + "]"));
  for (std::size_t i = 0; i < s.layers.size(); ++i)
    if (s.layers[i].controls.axes > int(s.lights.size()))
      fail(source, "layers[" + std::to_string(i) + "].controls.axes: " + std::to_string(s.layers[i].controls.axes) +
                       " shading axes need as many lights; the scene has " + std::to_string(s.lights.size()));
  r.finish();
  return s;
}

Scene load_scene(const std::string& path) {
  const std::string text = read_text_file(path);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_scene(text, path, dir.empty() ? "." : dir);
}

std::string scene_to_json(const Scene& s) {
  json j;
  j["format"] = kSceneFormat;
  if (s.size) j["size"] = {(*s.size)[0], (*s.size)[1]};
  j["blend"] = s.blend == BlendSpace::Linear ? "linear" : "encoded";
  if (s.optics_iterations != 2) j["optics_iterations"] = s.optics_iterations;
  j["background"] = colour_json(s.background);
  j["environment"] = colour_json(s.environment);
  json lights = json::array();
  for (const Light& l : s.lights) {
    json o;
    if (l.type == LightType::Point) {
      o["type"] = "point";
      o["position"] = {l.position.x, l.position.y, l.position.z};
      if (l.falloff_distance > 0) o["falloff_distance"] = l.falloff_distance;
    } else {
      o["type"] = "directional";
      o["direction"] = {l.direction.x, l.direction.y, l.direction.z};
    }
    lights.push_back(o);
  }
  if (lights.size() == 1) j["light"] = lights[0];
  else j["lights"] = lights;
  json layers = json::array();
  for (const Layer& l : s.layers) {
    json o;
    if (!l.name.empty()) o["name"] = l.name;
    o["shape"] = l.shape;
    const char* blue = l.shape_options.blue == BlueChannel::Thickness ? "thickness"
                       : l.shape_options.blue == BlueChannel::NormalZ ? "normal_z"
                                                                      : "normal_z_encoded";
    o["shape_options"] = {{"quality", l.shape_options.quality}, {"n2_min", l.shape_options.n2_min},
                          {"flip_x", l.shape_options.flip_x}, {"flip_y", l.shape_options.flip_y}, {"blue", blue}};
    if (!l.displacement.empty()) {
      o["displacement"] = l.displacement;
      o["displacement_mode"] = l.displacement_mode == DisplacementMode::Absolute ? "absolute" : "relative";
    }
    if (l.controls.axes == 1 && l.controls.images.size() == 2) {
      o["dark"] = colour_json(l.controls.images[0]);
      o["light"] = colour_json(l.controls.images[1]);
    } else {
      json imgs = json::array();
      for (const auto& c : l.controls.images) imgs.push_back(colour_json(c));
      o["controls"] = {{"axes", l.controls.axes}, {"images", imgs}};
    }
    o["remap"] = {{"center", l.remap.center}, {"width", l.remap.width}, {"bands", l.remap.bands}};
    o["alpha"] = l.alpha;
    if (l.resample) o["resample"] = true;
    if (l.billboard) {
      const Billboard& b = *l.billboard;
      json bj = json::object();
      if (b.centre_given) bj["centre"] = {b.centre.x, b.centre.y, b.centre.z};
      if (b.size_given) bj["size"] = {b.size.x, b.size.y};
      bj["normal"] = {b.normal.x, b.normal.y, b.normal.z};
      o["billboard"] = bj;
    }
    // An effect's block is written when the effect is on, and also when it is off but has
    // parameters of its own (then with "enabled": false), so that saving keeps every setting.
    // combine and fresnel have no switch: they are written when in use or not at their defaults.
    auto effect = [&o](const char* key, bool enabled, json value, const json& defaults) {
      if (!enabled && value == defaults) return;
      if (!enabled) value["enabled"] = false;
      o[key] = std::move(value);
    };
    auto setting = [&o](const char* key, bool in_use, json value, const json& defaults) {
      if (in_use || value != defaults) o[key] = std::move(value);
    };
    effect("ambient_occlusion", l.ao.enabled, ao_json(l.ao), ao_json({}));
    effect("shadow", l.shadow.enabled, shadow_json(l.shadow), shadow_json({}));
    setting("combine", l.ao.enabled || l.shadow.enabled, combine_json(l.combine), combine_json({}));
    effect("reflection", l.reflection.enabled, reflection_json(l.reflection), reflection_json({}));
    effect("refraction", l.refraction.enabled, refraction_json(l.refraction), refraction_json({}));
    setting("fresnel", l.reflection.enabled || l.refraction.enabled, fresnel_json(l.fresnel), fresnel_json({}));
    layers.push_back(o);
  }
  j["layers"] = layers;
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";  // text is UTF-8 already; never throw
}

void save_scene(const Scene& scene, const std::string& path) { write_text_file(path, scene_to_json(scene)); }

}  // namespace mock3d
