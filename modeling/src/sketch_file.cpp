// Sketch files, SVG drawings and raster line drawings -> Sketch (sketch_file.h).
#include "mock3d/modeling/sketch_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/json_reader.h"
#include "mock3d/core/text_file.h"
#include "svg_number.h"

namespace mock3d::modeling {

namespace {

using mock3d::detail::ObjectReader;
using mock3d::detail::parse_document;
using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

const char* type_name(CurveType t) {
  return t == CurveType::Silhouette ? "silhouette" : t == CurveType::Crease ? "crease" : "diffusion";
}
const char* target_name(DiffusionTarget t) {
  switch (t) {
    case DiffusionTarget::Displacement: return "displacement";
    case DiffusionTarget::Thickness: return "thickness";
    case DiffusionTarget::Colour: return "colour";
    case DiffusionTarget::Gloss: return "gloss";
    case DiffusionTarget::Normal: return "normal";
  }
  return "?";
}
const char* crease_name(CreaseKind k) {
  return k == CreaseKind::Ridge ? "ridge" : k == CreaseKind::Valley ? "valley" : k == CreaseKind::Normals ? "normals" : "fold";
}
const char* profile_name(ThicknessProfile p) {
  return p == ThicknessProfile::Inflate ? "inflate" : p == ThicknessProfile::Constant ? "constant" : "height";
}

// Keys each curve type has (beyond type, path, name), so a key of another type is named as such.
const std::vector<std::string> kSilhouetteKeys = {"rim_tilt", "order", "thickness", "interpolation", "lift"};
const std::vector<std::string> kCreaseKeys = {"kind", "angle", "left", "right", "front", "silhouette"};
const std::vector<std::string> kDiffusionKeys = {"target", "left", "right", "value", "blur", "silhouette"};

const std::vector<std::string>& keys_of(CurveType t) {
  return t == CurveType::Silhouette ? kSilhouetteKeys : t == CurveType::Crease ? kCreaseKeys : kDiffusionKeys;
}

// A key that belongs to another curve type is an error that says so.
void reject_foreign_keys(const json& j, ObjectReader& r, CurveType t) {
  for (CurveType other : {CurveType::Silhouette, CurveType::Crease, CurveType::Diffusion}) {
    if (other == t) continue;
    for (const std::string& k : keys_of(other)) {
      const auto& own = keys_of(t);
      if (std::find(own.begin(), own.end(), k) != own.end()) continue;
      if (j.contains(k))
        r.error(k, std::string("is a key of ") + type_name(other) + " curves, not of " + type_name(t) + " curves");
    }
  }
}

// One side's value of a curve for `target` (channels as target_channels()).
CurveValue parse_value(ObjectReader& r, const std::string& key, DiffusionTarget target) {
  CurveValue v{};
  switch (target) {
    case DiffusionTarget::Displacement: v[0] = r.number(key, 0.0, -1.0, 1.0); break;
    case DiffusionTarget::Thickness:
    case DiffusionTarget::Gloss: v[0] = r.number(key, 0.0, 0.0, 1.0); break;
    case DiffusionTarget::Colour: {
      const glm::dvec4 c = r.colour(key, glm::dvec4(0.0));
      for (int i = 0; i < 4; ++i) v[std::size_t(i)] = c[i];
      break;
    }
    case DiffusionTarget::Normal: {
      double n[2] = {0, 0};
      r.numbers(key, n, 2, -1.0, 1.0);
      if (n[0] * n[0] + n[1] * n[1] > 1.0 + 1e-9)
        r.error(key, "a normal [n0, n1] must have n0^2 + n1^2 <= 1 (it is the normal's image-plane part)");
      v = {n[0], n[1], 0, 0};
      break;
    }
  }
  return v;
}

SketchCurve parse_curve(const json& j, const std::string& file, int index) {
  const std::string where = "curves[" + std::to_string(index) + "]";
  ObjectReader r(j, file, where);
  SketchCurve c;
  r.require("type", "missing: every curve needs a type (\"silhouette\", \"crease\" or \"diffusion\")");
  const std::string type = r.choice("type", "silhouette", {"silhouette", "crease", "diffusion"});
  c.type = type == "silhouette" ? CurveType::Silhouette : type == "crease" ? CurveType::Crease : CurveType::Diffusion;
  r.require("path", "missing: every curve needs a path (SVG path data, e.g. \"M 10 10 L 100 40\")");
  c.path_data = r.string("path", "");
  c.path = parse_svg_path(c.path_data, file + ": " + r.where("path"));
  c.name = r.string("name", "");
  reject_foreign_keys(j, r, c.type);
  c.order = index;
  if (c.type == CurveType::Silhouette) {
    c.rim_tilt_degrees = r.number("rim_tilt", 0.0, 0.0, 89.0);
    c.order = r.number("order", double(index), -1e6, 1e6);
    c.lift = r.number("lift", c.lift, -2.0, 2.0);
    c.interpolation = r.choice("interpolation", "harmonic", {"harmonic", "biharmonic"}) == "harmonic"
                          ? Interpolation::Harmonic
                          : Interpolation::Biharmonic;
    if (const json* t = r.raw("thickness")) {
      if (t->is_number()) {
        c.thickness = ThicknessProfile::Constant;
        c.thickness_value = r.number("thickness", 0.5, 0.0, 1.0);
      } else if (t->is_string()) {
        const std::string p = r.choice("thickness", "inflate", {"inflate", "constant", "height"});
        c.thickness = p == "inflate" ? ThicknessProfile::Inflate : p == "height" ? ThicknessProfile::Height : ThicknessProfile::Constant;
        if (c.thickness == ThicknessProfile::Constant) c.thickness_value = 0.5;
      } else if (t->is_object()) {
        ObjectReader o(*t, file, r.where("thickness"));
        const std::string p = o.choice("profile", "inflate", {"inflate", "constant", "height"});
        c.thickness = p == "inflate" ? ThicknessProfile::Inflate : p == "height" ? ThicknessProfile::Height : ThicknessProfile::Constant;
        c.thickness_value = o.number("value", c.thickness == ThicknessProfile::Constant ? 0.5 : 1.0, 0.0, 1.0);
        o.finish();
      } else {
        r.error("thickness", "must be a number in [0, 1] (constant), \"inflate\", \"constant\", \"height\" or an object "
                             "{\"profile\": ..., \"value\": ...}");
      }
    }
  } else if (c.type == CurveType::Crease) {
    const std::string k = r.choice("kind", "ridge", {"ridge", "valley", "normals", "fold"});
    c.crease = k == "ridge" ? CreaseKind::Ridge : k == "valley" ? CreaseKind::Valley : k == "normals" ? CreaseKind::Normals : CreaseKind::Fold;
    c.silhouette = r.string("silhouette", "");
    if (c.crease == CreaseKind::Ridge || c.crease == CreaseKind::Valley) {
      c.angle_degrees = r.number("angle", 60.0, 0.0, 180.0);
      for (const char* k2 : {"left", "right", "front"})
        if (r.has(k2)) r.error(k2, std::string("is for creases of kind ") + (std::string(k2) == "front" ? "\"fold\"" : "\"normals\"") + ", this one is a " + k);
    } else if (c.crease == CreaseKind::Normals) {
      if (!r.has("left") && !r.has("right")) r.error("left", "missing: a crease of kind \"normals\" needs left and/or right normals [n0, n1]");
      c.target = DiffusionTarget::Normal;
      c.left = parse_value(r, "left", DiffusionTarget::Normal);
      c.right = parse_value(r, "right", DiffusionTarget::Normal);
      if (r.has("angle") || r.has("front")) r.error(r.has("angle") ? "angle" : "front", "is not a key of creases of kind \"normals\"");
    } else {
      c.front = r.choice("front", "left", {"left", "right"}) == "left" ? Side::Left : Side::Right;
      if (r.has("angle") || r.has("left") || r.has("right"))
        r.error(r.has("angle") ? "angle" : r.has("left") ? "left" : "right", "is not a key of creases of kind \"fold\"");
    }
  } else {
    r.require("target", "missing: a diffusion curve needs a target (\"displacement\", \"thickness\", \"colour\", \"gloss\" or \"normal\")");
    const std::string t = r.choice("target", "displacement", {"displacement", "thickness", "colour", "gloss", "normal"});
    c.target = t == "displacement" ? DiffusionTarget::Displacement
               : t == "thickness"  ? DiffusionTarget::Thickness
               : t == "colour"     ? DiffusionTarget::Colour
               : t == "gloss"      ? DiffusionTarget::Gloss
                                   : DiffusionTarget::Normal;
    c.blur = r.number("blur", 0.0, 0.0, 4096.0);
    c.silhouette = r.string("silhouette", "");
    const bool value = r.has("value"), left = r.has("left"), right = r.has("right");
    if (value && (left || right)) r.error("value", "give either value (both sides) or left and right, not both");
    if (!value && !left && !right) r.error("value", "missing: give value (both sides) or left and/or right");
    if (value) c.left = c.right = parse_value(r, "value", c.target);
    else {
      c.left = parse_value(r, "left", c.target);
      c.right = parse_value(r, "right", c.target);
    }
  }
  r.finish();
  return c;
}

std::string dump_object(const json* j, const ObjectReader& r, const std::string& key) {
  if (!j) return "";
  if (!j->is_object()) r.error(key, "must be an object of " + std::string(key == "scene" ? "scene" : "layer") + " keys (docs/scene-format.md)");
  return j->dump();
}

}  // namespace

void validate_sketch(const Sketch& s) {
  const std::string file = s.source.empty() ? std::string("sketch") : s.source;
  if (s.width < 1 || s.height < 1 || s.width > kMaxSketchSide || s.height > kMaxSketchSide)
    fail(file, "size: " + std::to_string(s.width) + " x " + std::to_string(s.height) + " is out of range: 1 to " +
                   std::to_string(kMaxSketchSide) + " pixels per side");
  if (static_cast<long long>(s.width) * s.height > kMaxSketchPixels)
    fail(file, "size: " + std::to_string(s.width) + " x " + std::to_string(s.height) + " is " +
                   std::to_string(static_cast<long long>(s.width) * s.height) + " pixels; the largest canvas is " +
                   std::to_string(kMaxSketchPixels) + " pixels (8192 x 8192)");
  if (s.curves.empty()) fail(file, "curves: the sketch has no curves (add a silhouette, a crease or a diffusion curve)");
  if (!(s.flatten_tolerance >= 1e-4 && s.flatten_tolerance <= 1.0)) fail(file, "solver.curve_tolerance: must be in [0.0001, 1] pixels");
  if (!(s.solver.tolerance > 0 && s.solver.tolerance < 1)) fail(file, "solver.tolerance: must be in (0, 1)");
  if (s.solver.max_iterations < 1) fail(file, "solver.max_iterations: must be at least 1");
  std::set<std::string> silhouettes;
  for (const SketchCurve& c : s.curves)
    if (c.type == CurveType::Silhouette && !c.name.empty()) silhouettes.insert(c.name);
  for (std::size_t i = 0; i < s.curves.size(); ++i) {
    const SketchCurve& c = s.curves[i];
    const std::string where = "curves[" + std::to_string(i) + "]";
    std::vector<Polyline> polylines;
    try {
      polylines = flatten_path(c.path, s.flatten_tolerance);
    } catch (const Error& e) {
      fail(file, where + "." + e.what());  // "path: more than ... segments"
    }
    if (polyline_length(polylines) <= 0)
      fail(file, where + ".path: the path has zero length (it draws nothing)");
    // Rasterising converts coordinates to pixel indices: a point far off the canvas (1e98 from a
    // broken file) is refused rather than overflowed.
    constexpr double kOff = 1 << 20;
    for (const Polyline& pl : polylines)
      for (const glm::dvec2& q : pl.points)
        if (!(q.x >= -kOff && q.x <= s.width + kOff && q.y >= -kOff && q.y <= s.height + kOff))
          fail(file, where + ".path: the point (" + detail::format_number(q.x) + ", " + detail::format_number(q.y) +
                         ") lies more than 1048576 pixels off the " + std::to_string(s.width) + " x " + std::to_string(s.height) +
                         " canvas");
    if (!c.silhouette.empty() && !silhouettes.count(c.silhouette))
      fail(file, where + ".silhouette: no silhouette is named \"" + c.silhouette + "\"");
    auto finite = [](const CurveValue& v) { return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); }); };
    if (!finite(c.left) || !finite(c.right) || !std::isfinite(c.blur) || !std::isfinite(c.order) || !std::isfinite(c.lift))
      fail(file, where + ": a value is not finite");
    if (c.blur < 0) fail(file, where + ".blur: must be >= 0 pixels");
    if (c.type == CurveType::Silhouette && !(c.rim_tilt_degrees >= 0 && c.rim_tilt_degrees < 90))
      fail(file, where + ".rim_tilt: must be in [0, 90) degrees");
  }
}

Sketch parse_sketch(const std::string& text, const std::string& source) {
  const json doc = parse_document(text, source);
  ObjectReader r(doc, source, "");
  r.require("format", std::string("missing: a sketch file starts with \"format\": \"") + kSketchFormat + "\"");
  const std::string format = r.string("format", "");
  if (format != kSketchFormat)
    r.error("format", "\"" + format + "\" is not \"" + kSketchFormat + "\"" +
                          (format.rfind("mock3d-scene", 0) == 0 ? " (this is a scene: use mock3d render)" : ""));
  Sketch s;
  s.source = source;
  s.width = s.height = 512;
  if (const json* size = r.raw("size")) {
    if (!size->is_array() || size->size() != 2 || !(*size)[0].is_number_integer() || !(*size)[1].is_number_integer())
      r.error("size", "must be [width, height] in pixels, two integers");
    const long long w = (*size)[0].get<long long>(), h = (*size)[1].get<long long>();
    if (w < 1 || h < 1 || w > kMaxSketchSide || h > kMaxSketchSide)
      r.error("size", std::to_string(w) + " x " + std::to_string(h) + " is out of range: 1 to " + std::to_string(kMaxSketchSide) +
                          " pixels per side");
    if (w * h > kMaxSketchPixels)
      r.error("size", std::to_string(w) + " x " + std::to_string(h) + " = " + std::to_string(w * h) +
                          " pixels; the largest canvas is " + std::to_string(kMaxSketchPixels) + " pixels (8192 x 8192)");
    s.width = int(w);
    s.height = int(h);
  }
  s.default_thickness = r.number("thickness", s.default_thickness, 0.0, 1.0);
  if (const json* so = r.raw("solver")) {
    ObjectReader o(*so, source, "solver");
    s.solver.tolerance = o.number("tolerance", s.solver.tolerance, 1e-12, 0.5);
    s.solver.max_iterations = o.integer("max_iterations", s.solver.max_iterations, 1, 100000);
    s.flatten_tolerance = o.number("curve_tolerance", s.flatten_tolerance, 1e-4, 1.0);
    o.finish();
  }
  s.scene_keys = dump_object(r.raw("scene"), r, "scene");
  s.layer_keys = dump_object(r.raw("layer"), r, "layer");
  r.require("curves", "missing: a sketch needs a list of curves");
  const json* curves = r.raw("curves");
  if (!curves->is_array()) r.error("curves", "must be a list of curves");
  if (curves->empty()) r.error("curves", "the list is empty: add a silhouette, a crease or a diffusion curve");
  for (std::size_t i = 0; i < curves->size(); ++i) s.curves.push_back(parse_curve((*curves)[i], source, int(i)));
  r.finish();
  validate_sketch(s);
  return s;
}

Sketch load_sketch(const std::string& path) { return parse_sketch(read_text_file(path), path); }  // at most 64 MiB

std::string sketch_to_json(const Sketch& s) {
  json doc;
  doc["format"] = kSketchFormat;
  doc["size"] = {s.width, s.height};
  doc["thickness"] = s.default_thickness;
  doc["solver"] = {{"tolerance", s.solver.tolerance}, {"max_iterations", s.solver.max_iterations}, {"curve_tolerance", s.flatten_tolerance}};
  if (!s.scene_keys.empty()) doc["scene"] = json::parse(s.scene_keys);
  if (!s.layer_keys.empty()) doc["layer"] = json::parse(s.layer_keys);
  json curves = json::array();
  for (std::size_t i = 0; i < s.curves.size(); ++i) {
    const SketchCurve& c = s.curves[i];
    json j;
    j["type"] = type_name(c.type);
    if (!c.name.empty()) j["name"] = c.name;
    j["path"] = c.path_data.empty() ? to_svg_path_data(c.path) : c.path_data;
    auto value = [&](const CurveValue& v, DiffusionTarget t) -> json {
      switch (target_channels(t)) {
        case 1: return v[0];
        case 2: return json::array({v[0], v[1]});
        default: return json::array({v[0], v[1], v[2], v[3]});
      }
    };
    if (c.type == CurveType::Silhouette) {
      j["rim_tilt"] = c.rim_tilt_degrees;
      j["order"] = c.order;
      j["thickness"] = {{"profile", profile_name(c.thickness)}, {"value", c.thickness_value}};
      j["interpolation"] = c.interpolation == Interpolation::Harmonic ? "harmonic" : "biharmonic";
      j["lift"] = c.lift;
    } else if (c.type == CurveType::Crease) {
      j["kind"] = crease_name(c.crease);
      if (!c.silhouette.empty()) j["silhouette"] = c.silhouette;
      if (c.crease == CreaseKind::Ridge || c.crease == CreaseKind::Valley) j["angle"] = c.angle_degrees;
      if (c.crease == CreaseKind::Normals) {
        j["left"] = value(c.left, DiffusionTarget::Normal);
        j["right"] = value(c.right, DiffusionTarget::Normal);
      }
      if (c.crease == CreaseKind::Fold) j["front"] = c.front == Side::Left ? "left" : "right";
    } else {
      j["target"] = target_name(c.target);
      if (!c.silhouette.empty()) j["silhouette"] = c.silhouette;
      j["left"] = value(c.left, c.target);
      j["right"] = value(c.right, c.target);
      j["blur"] = c.blur;
    }
    curves.push_back(j);
  }
  doc["curves"] = curves;
  return doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";  // text is UTF-8 already; never throw
}

void save_sketch(const Sketch& s, const std::string& path) { write_text_file(path, sketch_to_json(s)); }

// --- SVG drawings -------------------------------------------------------------------------------

namespace {

// The exact image of a path under an affine map: control points map through it; an arc's
// ellipse maps to another ellipse (radii and rotation from the singular values of A R diag(rx,
// ry)); a reflection reverses the sweep.
Path transform_path(const Path& path, const Affine2& m) {
  Path out = path;
  const double det = m.a * m.d - m.b * m.c;
  for (Subpath& sp : out.subpaths) {
    sp.start = m.apply(sp.start);
    for (PathSegment& seg : sp.segments) {
      seg.c1 = m.apply(seg.c1);
      seg.c2 = m.apply(seg.c2);
      seg.end = m.apply(seg.end);
      if (seg.kind != PathSegment::Kind::Arc) continue;
      const double phi = seg.rotation_degrees * kPi / 180.0, cp = std::cos(phi), sp_ = std::sin(phi);
      // E = A * R(phi) * diag(rx, ry), columns e1, e2.
      const double e11 = (m.a * cp + m.c * sp_) * seg.rx, e21 = (m.b * cp + m.d * sp_) * seg.rx;
      const double e12 = (-m.a * sp_ + m.c * cp) * seg.ry, e22 = (-m.b * sp_ + m.d * cp) * seg.ry;
      // Singular values and left singular vectors of the 2x2 E via E E^T.
      const double p = e11 * e11 + e12 * e12, q = e11 * e21 + e12 * e22, r = e21 * e21 + e22 * e22;
      const double mean = 0.5 * (p + r), dev = std::sqrt(0.25 * (p - r) * (p - r) + q * q);
      const double l1 = mean + dev, l2 = std::max(mean - dev, 0.0);
      const double angle = 0.5 * std::atan2(2.0 * q, p - r);
      seg.rx = std::sqrt(l1);
      seg.ry = std::sqrt(l2);
      seg.rotation_degrees = angle * 180.0 / kPi;
      if (det < 0) seg.sweep = !seg.sweep;
    }
  }
  return out;
}

std::string lower(std::string s) {
  for (char& ch : s) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

bool starts_with_type(const std::string& text, std::string& type) {
  const std::string t = lower(text);
  for (const char* name : {"silhouette", "crease", "diffusion"})
    if (t.rfind(name, 0) == 0) {
      type = name;
      return true;
    }
  return false;
}

bool class_has_type(const std::string& classes, std::string& type) {
  std::istringstream in(classes);
  std::string token;
  while (in >> token)
    for (const char* name : {"silhouette", "crease", "diffusion"})
      if (lower(token) == std::string("mock3d-") + name) {
        type = name;
        return true;
      }
  return false;
}

// The curve type of an element: the attribute rule of docs/sketch-format.md.
std::string element_type(const SvgElement& e, bool closed) {
  std::string type;
  for (const auto& [k, v] : e.data)
    if (k == "type") return v;
  if (class_has_type(e.classes, type)) return type;
  if (starts_with_type(e.label, type) || starts_with_type(e.id, type)) return type;
  for (std::size_t i = 0; i < std::max({e.ancestor_classes.size(), e.ancestor_labels.size(), e.ancestor_ids.size()}); ++i) {
    if (i < e.ancestor_classes.size() && class_has_type(e.ancestor_classes[i], type)) return type;
    if (i < e.ancestor_labels.size() && starts_with_type(e.ancestor_labels[i], type)) return type;
    if (i < e.ancestor_ids.size() && starts_with_type(e.ancestor_ids[i], type)) return type;
  }
  return closed && e.fill != "none" ? "silhouette" : "crease";
}

// A data-mock3d-* value: JSON where it parses (numbers, arrays, quoted strings, objects), else
// the text as a string ("displacement", "#ff8800").
json attribute_value(const std::string& text) {
  try {
    return json::parse(text);
  } catch (const json::parse_error&) {
    return text;
  }
}

}  // namespace

Sketch scaled_sketch(const Sketch& sketch, double factor) {
  if (!(factor > 0) || !std::isfinite(factor)) fail("scaled_sketch", "the factor must be a positive number");
  Sketch s = sketch;
  s.width = std::max(1, int(std::lround(sketch.width * factor)));
  s.height = std::max(1, int(std::lround(sketch.height * factor)));
  Affine2 m;
  m.a = double(s.width) / sketch.width;
  m.d = double(s.height) / sketch.height;
  for (SketchCurve& c : s.curves) {
    c.path = transform_path(c.path, m);
    c.path_data = to_svg_path_data(c.path);
    c.blur *= factor;
  }
  return s;
}

Sketch sketch_from_svg(const SvgDocument& svg, const std::string& source) {
  Sketch s;
  s.source = source;
  s.width = svg.width;
  s.height = svg.height;
  if (s.width > kMaxSketchSide || s.height > kMaxSketchSide || static_cast<long long>(s.width) * s.height > kMaxSketchPixels)
    fail(source, "the drawing's canvas is " + std::to_string(s.width) + " x " + std::to_string(s.height) +
                     " pixels; a sketch is at most " + std::to_string(kMaxSketchSide) + " a side and " +
                     std::to_string(kMaxSketchPixels) + " pixels in all (scale its viewBox down)");
  int index = 0;
  for (const SvgElement& e : svg.elements) {
    const Path canvas_path = transform_path(e.path, e.to_canvas);
    if (polyline_length(flatten_path(canvas_path, s.flatten_tolerance)) <= 0) continue;  // draws nothing
    bool closed = !canvas_path.subpaths.empty();
    for (const Subpath& sp : canvas_path.subpaths) closed = closed && sp.closed;
    json j;
    for (const auto& [k, v] : e.data)
      if (k != "type") j[k] = attribute_value(v);
    j["type"] = element_type(e, closed);
    j["path"] = to_svg_path_data(canvas_path);
    if (!j.contains("name") && (!e.label.empty() || !e.id.empty())) j["name"] = e.label.empty() ? e.id : e.label;
    const std::string where = source + ": line " + std::to_string(e.line) + ": <" + e.element +
                              (e.id.empty() ? std::string() : " id=\"" + e.id + "\"") + ">";
    SketchCurve c = parse_curve(j, where, index);
    if (c.type == CurveType::Silhouette && !j.contains("order")) c.order = index;
    s.curves.push_back(std::move(c));
    ++index;
  }
  if (s.curves.empty())
    fail(source, "no drawable element (path, circle, ellipse, rect, line, polygon, polyline) with a visible length");
  // Names must be unique for silhouette references to mean anything: later duplicates lose theirs.
  std::set<std::string> seen;
  for (SketchCurve& c : s.curves) {
    if (c.type != CurveType::Silhouette || c.name.empty()) continue;
    if (!seen.insert(c.name).second) c.name.clear();
  }
  validate_sketch(s);
  return s;
}

// --- Raster line drawings -----------------------------------------------------------------------

namespace {

// A closed polyline as a smooth closed path through its points (Catmull-Rom as cubic Béziers), so
// the outline's tangents turn continuously instead of jumping at every traced point.
Path smooth_closed_path(const Polyline& pl) {
  Path path;
  const std::size_t n = pl.points.size();
  if (n < 3) return path;
  Subpath sp;
  sp.start = pl.points[0];
  sp.closed = true;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 p0 = pl.points[(i + n - 1) % n], p1 = pl.points[i], p2 = pl.points[(i + 1) % n],
                     p3 = pl.points[(i + 2) % n];
    PathSegment seg;
    seg.kind = PathSegment::Kind::Cubic;
    seg.c1 = p1 + (p2 - p0) / 6.0;
    seg.c2 = p2 - (p3 - p1) / 6.0;
    seg.end = p2;
    sp.segments.push_back(seg);
  }
  path.subpaths.push_back(sp);
  return path;
}

}  // namespace

Sketch sketch_from_line_drawing(const LineDrawing& d, const std::string& source) {
  Sketch s;
  s.source = source;
  s.width = d.width;
  s.height = d.height;
  for (std::size_t i = 0; i < d.regions.size(); ++i) {
    const DrawingRegion& region = d.regions[i];
    SketchCurve c;
    c.type = CurveType::Silhouette;
    c.name = "region " + std::to_string(i + 1);
    c.path = smooth_closed_path(region.outline);
    if (c.path.subpaths.empty()) continue;
    c.path_data = to_svg_path_data(c.path);
    // Nested regions in front of the one they lie in; siblings by size, the larger behind.
    c.order = region.depth * 1e5 + double(i) * 1e-3 - 1e-9 * region.area;
    s.curves.push_back(std::move(c));
  }
  if (s.curves.empty()) fail(source, "no closed region: draw closed outlines");
  validate_sketch(s);
  return s;
}

Sketch read_sketch_input(const std::string& path, const SketchInputOptions& options) {
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".json") return load_sketch(path);
  if (ext == ".svg") return sketch_from_svg(read_svg_document(path), path);
  const ImageHeader header = probe_image(path);
  if (header.width > kMaxSketchSide || header.height > kMaxSketchSide ||
      static_cast<long long>(header.width) * header.height > kMaxSketchPixels)
    fail(path, "the drawing is " + std::to_string(header.width) + " x " + std::to_string(header.height) +
                   " pixels; a sketch is at most " + std::to_string(kMaxSketchSide) + " a side and " +
                   std::to_string(kMaxSketchPixels) + " pixels in all");
  ReadOptions ro;
  ro.role = ImageRole::Colour;
  const Image drawing = read_image(path, ro);
  return sketch_from_line_drawing(trace_line_drawing(drawing, options.drawing, path), path);
}

}  // namespace mock3d::modeling
