// Reading the drawable elements of an SVG file with pugixml: canvas size, shapes converted to
// paths, transform lists composed down the tree, fill/stroke resolved with inheritance, and the
// labels and data attributes the sketch reader classifies elements by.
//
// Conventions: user units are pixels (the canvas is the viewBox, or width x height at 96 px per
// inch). Lengths in geometry attributes may carry an absolute unit (px, pt, pc, mm, cm, in:
// converted at 96 px per inch); percentages and font-relative units are errors. Errors name the
// source, the line, the element and the attribute: "d.svg: line 7: circle: r: ...".
#include "mock3d/modeling/svg_document.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <pugixml.hpp>

#include "mock3d/core/error.h"
#include "mock3d/core/utf8.h"
#include "svg_number.h"

namespace mock3d::modeling {
namespace {

using detail::is_svg_space;
using detail::NumberScan;
using glm::dvec2;

constexpr double kPi = 3.14159265358979323846;
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t(64) << 20;
constexpr int kMaxCanvasSide = 1 << 20;  ///< pixels: a bigger canvas is an error, not an overflow
constexpr int kMaxDepth = 256;           ///< nesting depth of groups (each level copies its ancestors' labels)
constexpr const char* kDataPrefix = "data-mock3d-";

/// Where an error happened: "<source>: line <n>: <element>".
struct Context {
  const std::string& source;
  int line = 0;
  std::string element;

  std::string where(const std::string& attribute = "") const {
    std::string w = source;
    if (line > 0) w += ": line " + std::to_string(line);
    if (!element.empty()) w += ": " + element;
    if (!attribute.empty()) w += ": " + attribute;
    return w;
  }
  [[noreturn]] void error(const std::string& attribute, const std::string& what) const { fail(where(attribute), what); }
};

std::string quoted(const std::string& s) {
  return "\"" + s + "\"";
}

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && is_svg_space(s[b])) ++b;
  while (e > b && is_svg_space(s[e - 1])) --e;
  return s.substr(b, e - b);
}

/// The name without a namespace prefix: "svg:path" -> "path".
std::string local_name(const char* qualified) {
  const std::string name(qualified);
  const std::size_t colon = name.rfind(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

/// 1-based line numbers of byte offsets into the text.
class LineIndex {
 public:
  explicit LineIndex(const std::string& text) {
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') newlines_.push_back(i);
  }
  int line_of(std::ptrdiff_t offset) const {
    if (offset < 0) return 0;
    return int(std::lower_bound(newlines_.begin(), newlines_.end(), std::size_t(offset)) - newlines_.begin()) + 1;
  }

 private:
  std::vector<std::size_t> newlines_;
};

// ---------------------------------------------------------------------------------------------
// Numbers, lengths and number lists

/// Pixels per unit for the absolute CSS units (96 px per inch); 0 for an unknown unit.
double unit_scale(const std::string& unit) {
  if (unit.empty() || unit == "px") return 1.0;
  if (unit == "pt") return 96.0 / 72.0;
  if (unit == "pc") return 16.0;
  if (unit == "mm") return 96.0 / 25.4;
  if (unit == "cm") return 96.0 / 2.54;
  if (unit == "in") return 96.0;
  return 0.0;
}

/// A length attribute: a number with an optional absolute unit, converted to pixels.
double parse_length(const Context& ctx, const std::string& attribute, const std::string& raw) {
  const std::string text = trim(raw);
  std::size_t pos = 0;
  double value = 0.0;
  const NumberScan scan = detail::scan_number(text, pos, value);
  if (scan == NumberScan::OutOfRange) ctx.error(attribute, quoted(raw) + " is out of range");
  if (scan != NumberScan::Ok) ctx.error(attribute, quoted(raw) + " is not a number");
  const std::string unit = text.substr(pos);
  if (unit == "%")
    ctx.error(attribute,
              quoted(raw) + " is a percentage; only absolute lengths are supported (px, pt, pc, mm, cm, in)");
  const double scale = unit_scale(unit);
  if (scale == 0.0) {
    const bool letters = std::all_of(unit.begin(), unit.end(), [](char c) { return std::isalpha((unsigned char)c); });
    ctx.error(attribute, letters ? quoted(raw) + ": unknown unit " + quoted(unit) + " (use px, pt, pc, mm, cm or in)"
                                 : quoted(raw) + " is not a number");
  }
  const double px = value * scale;
  if (!std::isfinite(px)) ctx.error(attribute, quoted(raw) + " is out of range");
  return px;
}

/// The attribute's length in pixels, `fallback` when it is missing or empty (or "auto").
double length_attribute(const pugi::xml_node& node, const Context& ctx, const char* name, double fallback,
                        bool non_negative = false) {
  const pugi::xml_attribute a = node.attribute(name);
  if (!a || trim(a.value()).empty() || trim(a.value()) == "auto") return fallback;
  const double v = parse_length(ctx, name, a.value());
  if (non_negative && v < 0.0) ctx.error(name, quoted(a.value()) + " is negative");
  return v;
}

/// A list of numbers separated by white space and/or one comma (viewBox, points).
std::vector<double> parse_number_list(const Context& ctx, const std::string& attribute, const std::string& text) {
  std::vector<double> values;
  std::size_t pos = 0;
  auto skip_space = [&] {
    while (pos < text.size() && is_svg_space(text[pos])) ++pos;
  };
  skip_space();
  while (pos < text.size()) {
    if (!values.empty() && text[pos] == ',') {
      ++pos;
      skip_space();
    }
    double v = 0.0;
    const std::size_t at = pos;
    const NumberScan scan = detail::scan_number(text, pos, v);
    if (scan != NumberScan::Ok)
      ctx.error(attribute, quoted(text) +
                               (scan == NumberScan::OutOfRange ? ": number out of range" : ": expected a number") +
                               " at character " + std::to_string(at + 1));
    values.push_back(v);
    skip_space();
  }
  return values;
}

// ---------------------------------------------------------------------------------------------
// Transform lists (SVG 1.1 §7.6)

Affine2 translation(double x, double y) {
  return {1, 0, 0, 1, x, y};
}
Affine2 rotation_degrees(double degrees) {
  const double r = degrees * kPi / 180.0, c = std::cos(r), s = std::sin(r);
  return {c, s, -s, c, 0, 0};
}

/// One transform function from its name and arguments; false when the argument count is wrong.
bool transform_function(const std::string& name, const std::vector<double>& v, Affine2& out) {
  const std::size_t n = v.size();
  if (name == "matrix" && n == 6)
    out = {v[0], v[1], v[2], v[3], v[4], v[5]};
  else if (name == "translate" && (n == 1 || n == 2))
    out = translation(v[0], n == 2 ? v[1] : 0.0);
  else if (name == "scale" && (n == 1 || n == 2))
    out = {v[0], 0, 0, n == 2 ? v[1] : v[0], 0, 0};
  else if (name == "rotate" && n == 1)
    out = rotation_degrees(v[0]);
  else if (name == "rotate" && n == 3)
    out = translation(v[1], v[2]) * rotation_degrees(v[0]) * translation(-v[1], -v[2]);
  else if (name == "skewX" && n == 1)
    out = {1, 0, std::tan(v[0] * kPi / 180.0), 1, 0, 0};
  else if (name == "skewY" && n == 1)
    out = {1, std::tan(v[0] * kPi / 180.0), 0, 1, 0, 0};
  else
    return false;
  return true;
}

const char* expected_arguments(const std::string& name) {
  if (name == "matrix") return "6 numbers";
  if (name == "translate" || name == "scale") return "1 or 2 numbers";
  if (name == "rotate") return "1 or 3 numbers (angle, or angle cx cy)";
  return "1 number";
}

/// Parses a transform list; "A B" maps a point by B first, then A (the product A * B).
Affine2 parse_transform(const Context& ctx, const std::string& text) {
  std::size_t pos = 0;
  auto skip_space = [&] {
    while (pos < text.size() && is_svg_space(text[pos])) ++pos;
  };
  auto bad = [&](std::size_t at, const std::string& what) {
    ctx.error("transform", what + " at character " + std::to_string(at + 1) + " of " + quoted(text));
  };
  Affine2 result;
  skip_space();
  while (pos < text.size()) {
    const std::size_t name_at = pos;
    while (pos < text.size() && std::isalpha((unsigned char)text[pos])) ++pos;
    const std::string name = text.substr(name_at, pos - name_at);
    if (name.empty()) bad(name_at, "expected a transform name, found " + detail::describe_char(text[name_at]));
    if (name != "matrix" && name != "translate" && name != "scale" && name != "rotate" && name != "skewX" &&
        name != "skewY")
      bad(name_at, "unknown transform " + quoted(name));
    skip_space();
    if (pos >= text.size() || text[pos] != '(') bad(pos, "expected '(' after " + name);
    ++pos;
    std::vector<double> args;
    while (true) {
      skip_space();
      if (!args.empty() && pos < text.size() && text[pos] == ',') {
        ++pos;
        skip_space();
      } else if (pos < text.size() && text[pos] == ')') {
        break;
      }
      double v = 0.0;
      const std::size_t at = pos;
      const NumberScan scan = detail::scan_number(text, pos, v);
      if (scan == NumberScan::OutOfRange) bad(at, "number out of range");
      if (scan != NumberScan::Ok)
        bad(at, pos >= text.size() ? std::string("expected a number or ')', found the end")
                                   : "expected a number or ')', found " + detail::describe_char(text[at]));
      args.push_back(v);
    }
    ++pos;  // ')'
    Affine2 t;
    if (!transform_function(name, args, t))
      bad(name_at, name + " takes " + expected_arguments(name) + ", not " + std::to_string(args.size()));
    result = result * t;
    skip_space();
    if (pos < text.size() && text[pos] == ',') ++pos;
    skip_space();
  }
  for (const double v : {result.a, result.b, result.c, result.d, result.e, result.f})
    if (!std::isfinite(v)) ctx.error("transform", quoted(text) + " is not finite");
  return result;
}

// ---------------------------------------------------------------------------------------------
// Presentation: style declarations and attributes

/// The value of `property` in a CSS declaration list ("fill:red; stroke:none"), "" when absent;
/// the last declaration wins and "!important" is dropped.
std::string style_property(const std::string& style, const std::string& property) {
  std::string found;
  std::size_t begin = 0;
  while (begin <= style.size()) {
    std::size_t end = style.find(';', begin);
    if (end == std::string::npos) end = style.size();
    const std::string declaration = style.substr(begin, end - begin);
    const std::size_t colon = declaration.find(':');
    if (colon != std::string::npos && trim(declaration.substr(0, colon)) == property) {
      std::string value = trim(declaration.substr(colon + 1));
      const std::size_t bang = value.find("!important");
      if (bang != std::string::npos) value = trim(value.substr(0, bang));
      found = value;
    }
    begin = end + 1;
  }
  return found;
}

/// A presentation property of `node`: its style attribute's declaration wins over the attribute
/// of that name; "" when neither sets it.
std::string presentation(const pugi::xml_node& node, const char* property) {
  const std::string from_style = style_property(node.attribute("style").value(), property);
  if (!from_style.empty()) return from_style;
  return trim(node.attribute(property).value());
}

bool is_hidden(const pugi::xml_node& node) {
  return presentation(node, "display") == "none";
}

/// The resolved paint: the node's own unless unset or "inherit", else the inherited one.
std::string resolve_paint(const pugi::xml_node& node, const char* property, const std::string& inherited) {
  const std::string own = presentation(node, property);
  return own.empty() || own == "inherit" ? inherited : own;
}

bool is_skipped_container(const std::string& name) {
  static const char* const kSkipped[] = {"defs", "clipPath", "mask", "symbol", "pattern", "marker", "metadata"};
  return std::any_of(std::begin(kSkipped), std::end(kSkipped), [&](const char* s) { return name == s; });
}

bool is_group(const std::string& name) {
  return name == "g" || name == "a" || name == "switch";
}

// ---------------------------------------------------------------------------------------------
// Shapes as paths (SVG 2 §10: each shape's equivalent path, starting point and direction)

class PathBuilder {
 public:
  void move(double x, double y) {
    path_.subpaths.push_back(Subpath{{x, y}, {}, false});
    current_ = {x, y};
  }
  void line(double x, double y) {
    PathSegment s;
    s.end = {x, y};
    push(s);
  }
  /// An elliptical arc with sweep 1 (the positive angle direction: clockwise on the y-down canvas).
  void arc(double rx, double ry, double x, double y) {
    PathSegment s;
    s.kind = PathSegment::Kind::Arc;
    s.rx = rx;
    s.ry = ry;
    s.sweep = true;
    s.end = {x, y};
    push(s);
  }
  void close() { path_.subpaths.back().closed = true; }
  Path take() { return std::move(path_); }

 private:
  Path path_;
  dvec2 current_{0.0};
  void push(const PathSegment& s) {
    path_.subpaths.back().segments.push_back(s);
    current_ = s.end;
  }
};

/// A full ellipse from (cx + rx, cy) in the positive angle direction, as two half arcs or four
/// quarter arcs (end points on the axes, written exactly).
Path ellipse_path(double cx, double cy, double rx, double ry, bool halves) {
  PathBuilder b;
  b.move(cx + rx, cy);
  if (halves) {
    b.arc(rx, ry, cx - rx, cy);
  } else {
    b.arc(rx, ry, cx, cy + ry);
    b.arc(rx, ry, cx - rx, cy);
    b.arc(rx, ry, cx, cy - ry);
  }
  b.arc(rx, ry, cx + rx, cy);
  b.close();
  return b.take();
}

/// A rectangle with corner radii (already resolved and clamped), clockwise from (x + rx, y).
Path rect_path(double x, double y, double w, double h, double rx, double ry) {
  PathBuilder b;
  if (rx <= 0.0 || ry <= 0.0) {
    b.move(x, y);
    b.line(x + w, y);
    b.line(x + w, y + h);
    b.line(x, y + h);
    b.close();
    return b.take();
  }
  b.move(x + rx, y);
  if (w > 2.0 * rx) b.line(x + w - rx, y);
  b.arc(rx, ry, x + w, y + ry);
  if (h > 2.0 * ry) b.line(x + w, y + h - ry);
  b.arc(rx, ry, x + w - rx, y + h);
  if (w > 2.0 * rx) b.line(x + rx, y + h);
  b.arc(rx, ry, x, y + h - ry);
  if (h > 2.0 * ry) b.line(x, y + ry);
  b.arc(rx, ry, x + rx, y);
  b.close();
  return b.take();
}

/// The element's geometry in user units; false when it draws nothing (zero size, no d, fewer
/// than two points) or is not a shape.
bool element_path(const pugi::xml_node& node, const Context& ctx, Path& out) {
  const std::string& name = ctx.element;
  auto len = [&](const char* attribute, double fallback = 0.0) {
    return length_attribute(node, ctx, attribute, fallback);
  };
  auto size = [&](const char* attribute, double fallback = 0.0) {
    return length_attribute(node, ctx, attribute, fallback, true);
  };
  if (name == "path") {
    out = parse_svg_path(node.attribute("d").value(), ctx.where("d"));
    return !out.subpaths.empty();
  }
  if (name == "circle") {
    const double cx = len("cx"), cy = len("cy"), r = size("r");
    if (r <= 0.0) return false;
    out = ellipse_path(cx, cy, r, r, true);
    return true;
  }
  if (name == "ellipse") {
    const double cx = len("cx"), cy = len("cy");
    double rx = size("rx", -1.0), ry = size("ry", -1.0);
    if (rx < 0.0) rx = ry;  // SVG 2 "auto": the other radius
    if (ry < 0.0) ry = rx;
    if (rx <= 0.0 || ry <= 0.0) return false;
    out = ellipse_path(cx, cy, rx, ry, false);
    return true;
  }
  if (name == "rect") {
    const double x = len("x"), y = len("y"), w = size("width"), h = size("height");
    double rx = size("rx", -1.0), ry = size("ry", -1.0);
    if (rx < 0.0) rx = ry < 0.0 ? 0.0 : ry;  // one radius given: the other equals it
    if (ry < 0.0) ry = rx;
    if (w <= 0.0 || h <= 0.0) return false;
    out = rect_path(x, y, w, h, std::min(rx, 0.5 * w), std::min(ry, 0.5 * h));
    return true;
  }
  if (name == "line") {
    PathBuilder b;
    b.move(len("x1"), len("y1"));
    b.line(len("x2"), len("y2"));
    out = b.take();
    return true;
  }
  if (name == "polygon" || name == "polyline") {
    const std::vector<double> v = parse_number_list(ctx, "points", node.attribute("points").value());
    if (v.size() % 2 != 0)
      ctx.error("points", "odd number of coordinates (" + std::to_string(v.size()) + "); points are x,y pairs");
    if (v.size() < 4) return false;
    PathBuilder b;
    b.move(v[0], v[1]);
    for (std::size_t i = 2; i + 1 < v.size(); i += 2) b.line(v[i], v[i + 1]);
    if (name == "polygon") b.close();
    out = b.take();
    return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// The canvas and the walk

void read_canvas(const pugi::xml_node& root, const Context& ctx, SvgDocument& doc) {
  auto side = [&](const std::string& attribute, double value) {
    if (!(value > 0.0)) ctx.error(attribute, "the canvas size must be positive, not " + detail::format_number(value));
    if (value > kMaxCanvasSide)
      ctx.error(attribute, detail::format_number(value) + " pixels exceeds the limit of " +
                               std::to_string(kMaxCanvasSide) + " pixels per side");
    return std::max(1, int(std::lround(value)));
  };
  const pugi::xml_attribute view_box = root.attribute("viewBox");
  if (view_box && !trim(view_box.value()).empty()) {
    const std::vector<double> v = parse_number_list(ctx, "viewBox", view_box.value());
    if (v.size() != 4) ctx.error("viewBox", quoted(view_box.value()) + " is not 4 numbers (min-x min-y width height)");
    doc.width = side("viewBox", v[2]);
    doc.height = side("viewBox", v[3]);
    doc.view_transform = translation(-v[0], -v[1]);
    return;
  }
  for (const char* attribute : {"width", "height"}) {
    const pugi::xml_attribute a = root.attribute(attribute);
    if (!a || trim(a.value()).empty())
      ctx.error(attribute, "missing: the <svg> needs a viewBox, or a width and a height, to give the canvas size");
    const int px = side(attribute, parse_length(ctx, attribute, a.value()));
    (attribute[0] == 'w' ? doc.width : doc.height) = px;
  }
}

/// What a group hands down to its children.
struct Inherited {
  Affine2 transform;  ///< to canvas pixels
  std::string fill = "black", stroke = "none";
  std::vector<std::string> labels, ids, classes;          ///< ancestor groups, nearest first
  std::vector<std::pair<std::string, std::string>> data;  ///< data-mock3d-*, nearest first
};

/// The node's own data-mock3d-* attributes followed by the inherited ones it does not redefine.
std::vector<std::pair<std::string, std::string>> merged_data(
    const pugi::xml_node& node, const std::vector<std::pair<std::string, std::string>>& inherited) {
  std::vector<std::pair<std::string, std::string>> data;
  auto defined = [&](const std::string& key) {
    return std::any_of(data.begin(), data.end(), [&](const auto& kv) { return kv.first == key; });
  };
  const std::size_t prefix = std::char_traits<char>::length(kDataPrefix);
  for (const pugi::xml_attribute& a : node.attributes()) {
    const std::string name = a.name();
    if (name.size() > prefix && name.compare(0, prefix, kDataPrefix) == 0 && !defined(name.substr(prefix)))
      data.emplace_back(name.substr(prefix), a.value());
  }
  for (const auto& kv : inherited)
    if (!defined(kv.first)) data.push_back(kv);
  return data;
}

/// The node's own transform attribute (identity when none).
Affine2 own_transform(const pugi::xml_node& node, const Context& ctx) {
  const pugi::xml_attribute a = node.attribute("transform");
  return a ? parse_transform(ctx, a.value()) : Affine2{};
}

/// The state a group or the root passes to its children.
Inherited inherit(const pugi::xml_node& node, const Context& ctx, const Inherited& parent, bool is_root) {
  Inherited s;
  s.transform = parent.transform * own_transform(node, ctx);
  s.fill = resolve_paint(node, "fill", parent.fill);
  s.stroke = resolve_paint(node, "stroke", parent.stroke);
  s.data = merged_data(node, parent.data);
  s.labels = parent.labels;
  s.ids = parent.ids;
  s.classes = parent.classes;
  if (!is_root) {
    s.labels.insert(s.labels.begin(), node.attribute("inkscape:label").value());
    s.ids.insert(s.ids.begin(), as_utf8(node.attribute("id").value()));
    s.classes.insert(s.classes.begin(), node.attribute("class").value());
  }
  return s;
}

class Walker {
 public:
  Walker(const std::string& source, const LineIndex& lines, SvgDocument& doc)
      : source_(source), lines_(lines), doc_(doc) {}

  /// Visits the children of `root` depth first in document order (painting order), with an explicit
  /// stack so that deep nesting cannot overflow the call stack.
  void walk(const pugi::xml_node& root, Inherited state) {
    struct Frame {
      pugi::xml_node next;  ///< the next child to visit
      Inherited state;
    };
    std::vector<Frame> stack;
    stack.push_back({root.first_child(), std::move(state)});
    while (!stack.empty()) {
      const pugi::xml_node node = stack.back().next;
      if (!node) {
        stack.pop_back();
        continue;
      }
      stack.back().next = node.next_sibling();
      if (node.type() != pugi::node_element) continue;
      const std::string name = local_name(node.name());
      if (is_skipped_container(name) || is_hidden(node)) continue;
      const Context ctx{source_, lines_.line_of(node.offset_debug()), name};
      if (!is_group(name)) {
        add_shape(node, ctx, stack.back().state);
        continue;
      }
      if (int(stack.size()) > kMaxDepth)
        ctx.error("", "groups are nested more than " + std::to_string(kMaxDepth) + " deep");
      Inherited inner = inherit(node, ctx, stack.back().state, false);
      stack.push_back({node.first_child(), std::move(inner)});
    }
  }

 private:
  const std::string& source_;
  const LineIndex& lines_;
  SvgDocument& doc_;

  void add_shape(const pugi::xml_node& node, const Context& ctx, const Inherited& state) {
    SvgElement e;
    if (!element_path(node, ctx, e.path)) return;
    e.element = ctx.element;
    e.id = as_utf8(node.attribute("id").value());
    e.label = node.attribute("inkscape:label").value();
    e.classes = node.attribute("class").value();
    e.ancestor_labels = state.labels;
    e.ancestor_ids = state.ids;
    e.ancestor_classes = state.classes;
    e.data = merged_data(node, state.data);
    e.fill = resolve_paint(node, "fill", state.fill);
    e.stroke = resolve_paint(node, "stroke", state.stroke);
    e.to_canvas = state.transform * own_transform(node, ctx);
    e.line = ctx.line;
    doc_.elements.push_back(std::move(e));
  }
};

}  // namespace

SvgDocument parse_svg_document(const std::string& text, const std::string& source) {
  const LineIndex lines(text);
  if (text.size() >= 2 && (unsigned char)text[0] == 0x1f && (unsigned char)text[1] == 0x8b)
    fail(source, "is a compressed SVG (.svgz, gzip); decompress it first (gunzip -S .svgz)");
  pugi::xml_document xml;
  const pugi::xml_parse_result parsed = xml.load_buffer(text.data(), text.size(), pugi::parse_default);
  if (parsed.status == pugi::status_no_document_element) fail(source, "not an SVG file: no XML element in it");
  if (!parsed) {
    std::string why = parsed.description();
    if (!why.empty()) why[0] = char(std::tolower((unsigned char)why[0]));
    fail(source + ": line " + std::to_string(lines.line_of(parsed.offset)), "not valid XML: " + why);
  }
  const pugi::xml_node root = xml.document_element();
  if (!root) fail(source, "not an SVG file: no XML element in it");
  const Context ctx{source, lines.line_of(root.offset_debug()), local_name(root.name())};
  if (ctx.element != "svg")
    fail(ctx.where(""), "not an SVG file: the root element is <" + std::string(root.name()) + ">, not <svg>");

  SvgDocument doc;
  read_canvas(root, ctx, doc);
  if (is_hidden(root)) return doc;
  Inherited top;
  top.transform = doc.view_transform;
  Walker(source, lines, doc).walk(root, inherit(root, ctx, top, true));
  return doc;
}

SvgDocument read_svg_document(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "no such file");
  if (fs::is_directory(path, ec)) fail(path, "is a folder, not an SVG file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) fail(path, "cannot read it (" + ec.message() + ")");
  if (size > kMaxFileBytes)
    fail(path, std::to_string(size) + " bytes exceeds the limit of 64 MiB for SVG files; refused before reading");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open it for reading");
  std::string text(std::size_t(size), '\0');
  in.read(text.data(), std::streamsize(size));
  if (in.bad() || std::uintmax_t(in.gcount()) != size) fail(path, "cannot read it (short read)");
  return parse_svg_document(text, path);
}

}  // namespace mock3d::modeling
