#include "mock3d/core/utf8.h"
#include "mock3d/core/openraster.h"

#include <pugixml.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>

#include "mock3d/core/error.h"

namespace mock3d {
namespace {

constexpr std::uint64_t kMaxXmlBytes = 16u << 20;   // stack.xml
constexpr int kMaxStackDepth = 64;                   // nested groups

bool ends_with_png(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s.size() > 4 && s.compare(s.size() - 4, 4, ".png") == 0;
}

// Whole-string integer / number attributes; `fallback` when the attribute is absent.
long integer_attribute(const pugi::xml_node& node, const char* name, long fallback, long lo, long hi,
                       const std::string& where) {
  const pugi::xml_attribute a = node.attribute(name);
  if (!a) return fallback;
  const std::string text = a.value();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE)
    fail(where, std::string("attribute ") + name + "=\"" + text + "\" is not an integer");
  if (v < lo || v > hi)
    fail(where, std::string("attribute ") + name + "=\"" + text + "\" is outside [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
  return v;
}

double number_attribute(const pugi::xml_node& node, const char* name, double fallback, double lo, double hi,
                        const std::string& where) {
  const pugi::xml_attribute a = node.attribute(name);
  if (!a) return fallback;
  const std::string text = a.value();
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    fail(where, std::string("attribute ") + name + "=\"" + text + "\" is not a number");
  if (v < lo || v > hi) fail(where, std::string("attribute ") + name + "=\"" + text + "\" is outside [0, 1]");
  return v;
}

}  // namespace

OraReader::OraReader(const std::string& path, const ImageLimits& limits) : zip_(path), limits_(limits) { parse(); }

OraReader::OraReader(std::vector<std::uint8_t> bytes, const std::string& name, const ImageLimits& limits)
    : zip_(std::move(bytes), name), limits_(limits) {
  parse();
}

std::vector<std::uint8_t> OraReader::member(const std::string& name, std::uint64_t max_bytes) {
  return zip_.read(name, max_bytes);
}

Image OraReader::image(const std::string& member_name, int* bits) {
  // A PNG can deflate at most ~1032:1; its pixels' limit bounds the member's size before inflating.
  const std::uint64_t max_bytes = limits_.max_pixels * 8ull + (64u << 20);
  const std::vector<std::uint8_t> bytes = zip_.read(member_name, max_bytes);
  ImageHeader h;
  Image img = read_image_memory(bytes, path() + ": " + member_name, {ImageRole::Data, limits_}, &h);
  if (h.format != "png") fail(path(), "\"" + member_name + "\": not a PNG image (" + h.format + ")");
  if (bits) *bits = h.bits;
  return img;
}

void OraReader::parse() {
  const std::string& file = zip_.name();
  // The mimetype member comes first, stored, so that the type can be read at a fixed offset.
  const auto& members = zip_.members();
  if (members.empty() || members.front().name != "mimetype")
    fail(file, "not an OpenRaster file: its first member is not \"mimetype\"");
  if (!members.front().stored) fail(file, "mimetype: must be stored without compression (OpenRaster)");
  const std::vector<std::uint8_t> type = zip_.read("mimetype", 256);
  if (std::string(type.begin(), type.end()) != kOraMimetype)
    fail(file, "mimetype: \"" + std::string(type.begin(), type.end()) + "\", not \"" + kOraMimetype + "\"");
  if (zip_.find("stack.xml") < 0) fail(file, "stack.xml: missing (every OpenRaster file has one)");

  const std::vector<std::uint8_t> xml = zip_.read("stack.xml", kMaxXmlBytes);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(xml.data(), xml.size(), pugi::parse_default, pugi::encoding_utf8);
  if (!parsed)
    fail(file, "stack.xml: not well-formed XML at byte " + std::to_string(parsed.offset) + " (" + parsed.description() + ")");
  const pugi::xml_node image = doc.child("image");
  if (!image) fail(file, "stack.xml: no <image> element at the top");
  const std::string where = file + ": stack.xml: <image>";
  document_.width = int(integer_attribute(image, "w", -1, 1, limits_.max_side, where));
  document_.height = int(integer_attribute(image, "h", -1, 1, limits_.max_side, where));
  if (document_.width < 0 || document_.height < 0) fail(where, "needs the canvas size w and h");
  if (std::uint64_t(document_.width) * std::uint64_t(document_.height) > limits_.max_pixels)
    fail(where, "canvas of " + std::to_string(document_.width) + "x" + std::to_string(document_.height) +
                    " is over the limit of " + std::to_string(limits_.max_pixels / 1000000) + " megapixels");
  const pugi::xml_node root = image.child("stack");
  if (!root) fail(where, "holds no <stack>");

  // Depth first in document order gives the top first; reversed at the end.
  std::set<std::string> srcs;
  auto walk = [&](auto&& self, const pugi::xml_node& stack, const std::string& group, int depth) -> void {
    if (depth > kMaxStackDepth) fail(file, "stack.xml: stacks nested deeper than " + std::to_string(kMaxStackDepth));
    for (const pugi::xml_node& node : stack.children()) {
      const std::string kind = node.name();
      const std::string name = as_utf8(node.attribute("name").value());  // XML from elsewhere: maybe not UTF-8
      const std::string at = file + ": stack.xml: <" + kind + (name.empty() ? "" : " name=\"" + name + "\"") + ">";
      if (kind == "stack") {
        self(self, node, group.empty() ? name : (name.empty() ? group : group + "." + name), depth + 1);
      } else if (kind == "layer") {
        if (int(document_.layers.size()) >= kMaxFileLayers)
          fail(file, "stack.xml: more than " + std::to_string(kMaxFileLayers) + " layers");
        OraLayer l;
        l.name = name;
        l.group = group;
        l.src = node.attribute("src").value();
        if (l.src.empty()) fail(at, "has no src");
        if (!ends_with_png(l.src)) fail(at, "src=\"" + l.src + "\": layers are read as PNG members only");
        if (zip_.find(l.src) < 0) fail(at, "src=\"" + l.src + "\": no such member in the archive");
        l.x = int(integer_attribute(node, "x", 0, -limits_.max_side, limits_.max_side, at));
        l.y = int(integer_attribute(node, "y", 0, -limits_.max_side, limits_.max_side, at));
        l.opacity = number_attribute(node, "opacity", 1.0, 0.0, 1.0, at);
        const std::string vis = node.attribute("visibility").value();
        if (!vis.empty() && vis != "visible" && vis != "hidden")
          fail(at, "visibility=\"" + vis + "\": \"visible\" or \"hidden\"");
        l.visible = vis != "hidden";
        document_.layers.push_back(std::move(l));
      }
      // <text>, <filter> and unknown elements: nothing to read (OpenRaster allows them).
    }
  };
  walk(walk, root, "", 0);
  std::reverse(document_.layers.begin(), document_.layers.end());
}

std::vector<std::string> ora_member_names(const std::vector<OraLayerOut>& layers) {
  std::vector<std::string> out;
  std::set<std::string> used;
  for (const OraLayerOut& l : layers) {
    std::string safe;
    for (unsigned char c : l.name) safe += (std::isalnum(c) || c == '.' || c == '-' || c == '_') ? char(c) : '_';
    if (safe.empty() || safe.front() == '.') safe = "layer" + safe;
    std::string name = "data/" + safe + ".png";
    for (int k = 2; used.count(name); ++k) name = "data/" + safe + "-" + std::to_string(k) + ".png";
    used.insert(name);
    out.push_back(name);
  }
  return out;
}

std::string ora_stack_xml(const OraOut& ora, const std::vector<std::string>& members) {
  pugi::xml_document doc;
  auto decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  pugi::xml_node image = doc.append_child("image");
  image.append_attribute("version") = "0.0.5";
  image.append_attribute("w") = ora.width;
  image.append_attribute("h") = ora.height;
  image.append_attribute("xres") = 72;
  image.append_attribute("yres") = 72;
  pugi::xml_node stack = image.append_child("stack");
  for (std::size_t i = 0; i < ora.layers.size(); ++i) {
    const OraLayerOut& l = ora.layers[i];
    pugi::xml_node n = stack.append_child("layer");
    n.append_attribute("name") = l.name.c_str();
    n.append_attribute("src") = members[i].c_str();
    n.append_attribute("x") = l.x;
    n.append_attribute("y") = l.y;
    n.append_attribute("opacity") = "1.0";
    n.append_attribute("visibility") = l.visible ? "visible" : "hidden";
    n.append_attribute("composite-op") = "svg:src-over";
  }
  struct Writer : pugi::xml_writer {
    std::string text;
    void write(const void* data, std::size_t size) override { text.append(static_cast<const char*>(data), size); }
  } writer;
  doc.save(writer, "  ", pugi::format_default, pugi::encoding_utf8);
  return writer.text;
}

void write_openraster(const std::string& path, const OraOut& ora) {
  const std::vector<std::string> members = ora_member_names(ora.layers);
  const std::string xml = ora_stack_xml(ora, members);
  const std::string type = kOraMimetype;
  ZipWriter zip;
  zip.add("mimetype", std::vector<std::uint8_t>(type.begin(), type.end()), false);
  zip.add("stack.xml", std::vector<std::uint8_t>(xml.begin(), xml.end()), true);
  // PNGs are compressed already: stored, they open without a second inflate.
  for (std::size_t i = 0; i < ora.layers.size(); ++i) zip.add(members[i], ora.layers[i].png, false);
  zip.add("mergedimage.png", ora.merged_png, false);
  zip.add("Thumbnails/thumbnail.png", ora.thumbnail_png, false);
  for (const auto& [name, bytes] : ora.extra) zip.add(name, bytes, true);
  zip.write(path);
}

}  // namespace mock3d
