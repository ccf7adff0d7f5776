#include "mock3d/core/light_path.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <glm/geometric.hpp>

#include "mock3d/core/error.h"
#include "mock3d/core/json_reader.h"
#include "mock3d/core/scene_ranges.h"
#include "mock3d/core/text_file.h"

namespace mock3d {
namespace detail {
Light parse_light(const json& j, const std::string& file, const std::string& path);  // scene_file.cpp
}  // namespace detail

namespace {

using detail::ObjectReader;
using detail::json;

constexpr int kMaxFrame = 9'999'999;
constexpr std::size_t kMaxFrames = 1'000'000;
constexpr std::size_t kMaxKeys = 100'000;

glm::dvec3 slerp(glm::dvec3 a, glm::dvec3 b, double t) {
  a = glm::normalize(a);
  b = glm::normalize(b);
  const double c = std::clamp(glm::dot(a, b), -1.0, 1.0);
  const double theta = std::acos(c);
  if (theta < 1e-9) return glm::normalize(a + t * (b - a));
  if (M_PI - theta < 1e-6) {  // opposite: turn through any perpendicular
    glm::dvec3 p = glm::cross(a, std::abs(a.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0));
    p = glm::normalize(p);
    return std::cos(t * M_PI) * a + std::sin(t * M_PI) * p;
  }
  const double s = std::sin(theta);
  return (std::sin((1 - t) * theta) / s) * a + (std::sin(t * theta) / s) * b;
}

glm::dvec3 catmull_rom(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2, const glm::dvec3& p3, double t) {
  const double t2 = t * t, t3 = t2 * t;
  return 0.5 * ((2.0 * p1) + (-p0 + p2) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 + (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t3);
}

int parse_int(const std::string& s, const std::string& option, const std::string& item) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos || std::stoi(s) > kMaxFrame)
    fail(option, "\"" + item + "\" is not a frame list item (N, A-B or A-BxS, frames 0 to 9999999)");
  return std::stoi(s);
}

}  // namespace

LightPath parse_light_path(const std::string& text, const std::string& source) {
  const json doc = detail::parse_document(text, source);
  ObjectReader r(doc, source, "");
  r.require("format", std::string("missing; a light path starts with \"format\": \"") + kLightPathFormat + "\"");
  const std::string format = r.string("format", "");
  if (format != kLightPathFormat) r.error("format", "\"" + format + "\" is not " + kLightPathFormat);
  r.require("keys", "missing: a light path needs an array of keys");
  const json* keys = r.raw("keys");
  if (!keys->is_array() || keys->empty()) r.error("keys", "must be a non-empty array of keys");
  if (keys->size() > kMaxKeys) r.error("keys", std::to_string(keys->size()) + " keys; at most " + std::to_string(kMaxKeys));
  r.finish();
  LightPath p;
  p.source = source;
  for (std::size_t i = 0; i < keys->size(); ++i) {
    const std::string where = "keys[" + std::to_string(i) + "]";
    detail::require_object((*keys)[i], source, where);
    ObjectReader k((*keys)[i], source, where);
    LightKey key;
    k.require("frame", "missing: every key has a frame number");
    key.frame = k.integer("frame", 0, 0, kMaxFrame);
    const json* one = k.raw("light");
    const json* many = k.raw("lights");
    if (one && many) k.error("lights", "give either \"light\" or \"lights\", not both");
    if (!one && !many) k.error("light", "missing: every key gives \"light\" (the scene's first light) or \"lights\" (all)");
    const bool all = many != nullptr;
    if (i == 0) p.all_lights = all;
    else if (all != p.all_lights)
      k.error(all ? "lights" : "light", std::string("keys[0] gives \"") + (p.all_lights ? "lights" : "light") + "\": every key must give the same");
    if (one) key.lights = {detail::parse_light(*one, source, where + ".light")};
    if (many) {
      if (!many->is_array() || many->empty() || many->size() > std::size_t(scene_range::max_lights))
        k.error("lights", "must be an array of 1 to 4 lights");
      for (std::size_t j = 0; j < many->size(); ++j)
        key.lights.push_back(detail::parse_light((*many)[j], source, where + ".lights[" + std::to_string(j) + "]"));
    }
    k.finish();
    if (i > 0) {
      const LightKey& prev = p.keys.back();
      if (key.frame <= prev.frame)
        fail(source, where + ".frame: " + std::to_string(key.frame) + " does not follow keys[" + std::to_string(i - 1) + "]'s " +
                         std::to_string(prev.frame) + "; frames must increase");
      if (key.lights.size() != prev.lights.size())
        fail(source, where + ".lights: " + std::to_string(key.lights.size()) + " lights where keys[0] has " +
                         std::to_string(p.keys.front().lights.size()));
      for (std::size_t j = 0; j < key.lights.size(); ++j)
        if (key.lights[j].type != prev.lights[j].type)
          fail(source, where + (p.all_lights ? ".lights[" + std::to_string(j) + "]" : std::string(".light")) +
                           ".type: a light keeps its type through the path (keys[0] has a " +
                           (p.keys.front().lights[j].type == LightType::Point ? "point" : "directional") + " light)");
    }
    p.keys.push_back(std::move(key));
  }
  return p;
}

LightPath load_light_path(const std::string& path) { return parse_light_path(read_text_file(path), path); }

std::vector<Light> lights_at(const LightPath& path, const std::vector<Light>& scene_lights, double frame) {
  const std::vector<LightKey>& k = path.keys;
  std::vector<Light> keyed;
  if (frame <= k.front().frame || k.size() == 1) keyed = k.front().lights;
  else if (frame >= k.back().frame) keyed = k.back().lights;
  else {
    std::size_t i = 0;  // the span k[i] .. k[i + 1] holding the frame
    while (!(frame >= k[i].frame && frame <= k[i + 1].frame)) ++i;
    const double t = (frame - k[i].frame) / double(k[i + 1].frame - k[i].frame);
    const LightKey& a = k[i];
    const LightKey& b = k[i + 1];
    const LightKey& a0 = k[i == 0 ? 0 : i - 1];
    const LightKey& b1 = k[std::min(i + 2, k.size() - 1)];
    for (std::size_t j = 0; j < a.lights.size(); ++j) {
      Light l = a.lights[j];
      if (l.type == LightType::Point)
        l.position = catmull_rom(a0.lights[j].position, a.lights[j].position, b.lights[j].position, b1.lights[j].position, t);
      else
        l.direction = slerp(a.lights[j].direction, b.lights[j].direction, t);
      l.falloff_distance = (1 - t) * a.lights[j].falloff_distance + t * b.lights[j].falloff_distance;
      keyed.push_back(l);
    }
  }
  for (Light& l : keyed)  // directions as unit vectors, at the keys as between them
    if (l.type == LightType::Directional) l.direction = glm::normalize(l.direction);
  if (path.all_lights) return keyed;
  std::vector<Light> out = scene_lights;
  if (out.empty()) out.push_back(keyed[0]);
  else out[0] = keyed[0];
  return out;
}

std::vector<int> parse_frame_list(const std::string& text, const std::string& option) {
  if (text.empty()) fail(option, "an empty frame list (give e.g. 1-100, 1-100x5 or 3,7,9-12)");
  std::vector<int> out;
  std::set<int> seen;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t dash = item.find('-'), x = item.find('x');
    int a = 0, b = 0, step = 1;
    if (dash == std::string::npos) {
      if (x != std::string::npos) fail(option, "\"" + item + "\": a step needs a range (A-BxS)");
      a = b = parse_int(item, option, item);
    } else {
      a = parse_int(item.substr(0, dash), option, item);
      const std::string rest = item.substr(dash + 1);
      const std::size_t xr = rest.find('x');
      b = parse_int(rest.substr(0, xr), option, item);
      if (xr != std::string::npos) step = parse_int(rest.substr(xr + 1), option, item);
      if (b < a) fail(option, "\"" + item + "\": the range runs backward (A-B needs A <= B)");
      if (step < 1) fail(option, "\"" + item + "\": the step must be 1 or more");
    }
    if (out.size() + std::size_t((b - a) / step + 1) > kMaxFrames)
      fail(option, "more than " + std::to_string(kMaxFrames) + " frames");
    for (int f = a; f <= b; f += step)
      if (seen.insert(f).second) out.push_back(f);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string frame_file_name(const std::string& pattern, int frame, const std::string& option) {
  const std::filesystem::path p(pattern);
  const std::string name = p.filename().string();
  const std::size_t first = name.find('#');
  if (first == std::string::npos)
    fail(option, "\"" + pattern + "\" has no '#' for the frame number (e.g. frames/shot_####.png)");
  std::string out;
  for (std::size_t i = 0; i < name.size();) {
    if (name[i] != '#') {
      out += name[i++];
      continue;
    }
    std::size_t n = 0;
    while (i + n < name.size() && name[i + n] == '#') ++n;
    std::string digits = std::to_string(frame);
    if (digits.size() < n) digits = std::string(n - digits.size(), '0') + digits;
    out += digits;
    i += n;
  }
  return (p.parent_path() / out).string();
}

}  // namespace mock3d
