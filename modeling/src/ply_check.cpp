// check_ply_structure (ply_check.h).
#include "ply_check.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <vector>

#include "mock3d/core/error.h"

namespace mock3d::modeling::detail {
namespace {

enum class Kind { Int, UInt, Float };

struct Type {
  int bytes = 0;
  Kind kind = Kind::Int;
};

Type type_of(const std::string& t) {
  if (t == "char" || t == "int8") return {1, Kind::Int};
  if (t == "uchar" || t == "uint8") return {1, Kind::UInt};
  if (t == "short" || t == "int16") return {2, Kind::Int};
  if (t == "ushort" || t == "uint16") return {2, Kind::UInt};
  if (t == "int" || t == "int32") return {4, Kind::Int};
  if (t == "uint" || t == "uint32") return {4, Kind::UInt};
  if (t == "float" || t == "float32") return {4, Kind::Float};
  if (t == "double" || t == "float64") return {8, Kind::Float};
  return {};
}

struct Property {
  std::string name;
  bool list = false;
  Type count, item;  ///< item is the scalar's type when not a list
  bool indices = false;  ///< a face's vertex_indices: checked against the vertex count
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

constexpr std::uint64_t kMaxList = 65536;

// The values of the body, one at a time, as doubles.
class Values {
 public:
  Values(std::vector<char> body, bool ascii, bool big_endian, const std::string& path)
      : body_(std::move(body)), ascii_(ascii), big_(big_endian), path_(path) {}

  /// The next value, of type `t`; `what` names it in errors.
  double next(const Type& t, const std::string& what) {
    return ascii_ ? next_token(t, what) : next_binary(t, what);
  }

 private:
  std::vector<char> body_;
  std::size_t pos_ = 0;
  std::uint64_t index_ = 0;
  bool ascii_, big_;
  const std::string& path_;

  [[noreturn]] void refuse(const std::string& what, const std::string& why) const { fail(path_, "PLY " + what + ": " + why); }

  double next_token(const Type& t, const std::string& what) {
    while (pos_ < body_.size() && std::isspace(static_cast<unsigned char>(body_[pos_]))) ++pos_;
    if (pos_ >= body_.size()) refuse(what, "the file ends before it (truncated file)");
    const std::size_t start = pos_;
    while (pos_ < body_.size() && !std::isspace(static_cast<unsigned char>(body_[pos_]))) ++pos_;
    ++index_;
    const char* b = body_.data() + start;
    const char* e = body_.data() + pos_;
    if (b < e && *b == '+') ++b;
    double v = 0;
    const auto r = std::from_chars(b, e, v);
    if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v))
      refuse(what, "\"" + std::string(body_.data() + start, std::min<std::size_t>(pos_ - start, 32)) + "\" (value " +
                       std::to_string(index_) + ") is not a finite number");
    if (t.kind != Kind::Float && v != std::floor(v)) refuse(what, "\"" + std::string(body_.data() + start, pos_ - start) + "\" is not a whole number");
    return v;
  }

  double next_binary(const Type& t, const std::string& what) {
    if (body_.size() - pos_ < std::size_t(t.bytes)) refuse(what, "the file ends before it (truncated file)");
    std::uint8_t b[8];
    for (int k = 0; k < t.bytes; ++k) b[k] = std::uint8_t(body_[pos_ + std::size_t(big_ ? t.bytes - 1 - k : k)]);
    pos_ += std::size_t(t.bytes);
    std::uint64_t u = 0;
    for (int k = t.bytes - 1; k >= 0; --k) u = (u << 8) | b[k];
    if (t.kind == Kind::Float) {
      double v;
      if (t.bytes == 4) {
        float f;
        const std::uint32_t u32 = std::uint32_t(u);
        std::memcpy(&f, &u32, 4);
        v = double(f);
      } else {
        std::memcpy(&v, &u, 8);
      }
      if (!std::isfinite(v)) refuse(what, "is not a finite number");
      return v;
    }
    if (t.kind == Kind::UInt) return double(u);
    const std::uint64_t sign = std::uint64_t(1) << (8 * t.bytes - 1);
    return (u & sign) ? double(std::int64_t(u) - std::int64_t(sign) - std::int64_t(sign)) : double(u);
  }
};

}  // namespace

void check_ply_structure(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[3] = {};
  in.read(magic, 3);
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (std::string(magic, 3) != "ply" && ext != ".ply") return;
  in.clear();
  in.seekg(0);
  std::string line, format;
  std::vector<Element> elements;
  bool ended = false;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = "line " + std::to_string(n);
    if (n > 10000 || line.size() > 4096) fail(path, where + ": PLY header longer than any mesh needs (corrupt file)");
    if (n == 1) {
      if (line != "ply") fail(path, "line 1: a PLY file starts with the line \"ply\"");
      continue;
    }
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "end_header") {
      ended = true;
      break;
    }
    if (key == "comment" || key == "obj_info" || key.empty()) continue;
    if (key == "format") {
      std::string version;
      words >> format >> version;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        fail(path, where + ": PLY format \"" + format + "\" is not ascii, binary_little_endian or binary_big_endian");
    } else if (key == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      if (e.name.empty() || count.empty() || count.find_first_not_of("0123456789") != std::string::npos || count.size() > 10)
        fail(path, where + ": PLY element needs a name and a count");
      e.count = std::stoull(count);
      elements.push_back(e);
    } else if (key == "property") {
      if (elements.empty()) fail(path, where + ": PLY property before any element");
      std::string type;
      words >> type;
      Property p;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type >> p.name;
        p.list = true;
        p.count = type_of(count_type);
        p.item = type_of(item_type);
        if (p.count.bytes == 0 || p.count.kind == Kind::Float || p.item.bytes == 0)
          fail(path, where + ": PLY list of types \"" + count_type + "\" and \"" + item_type + "\"");
      } else {
        words >> p.name;
        p.item = type_of(type);
        if (p.item.bytes == 0) fail(path, where + ": PLY property type \"" + type + "\" is none PLY defines");
      }
      p.indices = elements.back().name == "face" && p.list && (p.name == "vertex_indices" || p.name == "vertex_index");
      elements.back().properties.push_back(p);
    } else {
      fail(path, where + ": \"" + key + "\" is no PLY header keyword");
    }
  }
  if (!ended) fail(path, "PLY header without end_header (truncated file)");
  if (format.empty()) fail(path, "PLY header without a format line");
  // assimp 5.2 hangs on a PLY without a vertex or a face element: nothing to bake anyway.
  auto count_of = [&](const std::string& name) -> std::int64_t {
    for (const Element& e : elements)
      if (e.name == name) return std::int64_t(e.count);
    return -1;
  };
  if (count_of("vertex") < 3 || count_of("face") < 1)
    fail(path, "PLY file without triangles: it needs a vertex element of 3 or more and a face element of 1 or more (" +
                   (count_of("vertex") < 0 ? std::string("no vertex element") : std::to_string(count_of("vertex")) + " vertices") + ", " +
                   (count_of("face") < 0 ? std::string("no face element") : std::to_string(count_of("face")) + " faces") + ")");
  const std::uint64_t size = std::filesystem::file_size(path);
  const std::uint64_t at = std::uint64_t(in.tellg());
  // Every element takes at least a byte (binary) or two characters (ASCII) per property.
  std::uint64_t vertices = 0;
  for (const Element& e : elements) {
    if (!e.properties.empty() && e.count > (size - at) / e.properties.size())
      fail(path, "PLY element " + e.name + " declares " + std::to_string(e.count) + " entries, more than the file's " +
                     std::to_string(size - at) + " bytes after the header can hold");
    if (e.name == "vertex") vertices = e.count;
  }
  std::vector<char> body(std::size_t(size - at));
  in.read(body.data(), std::streamsize(body.size()));
  Values values(std::move(body), format == "ascii", format == "binary_big_endian", path);
  for (const Element& e : elements)
    for (std::uint64_t i = 0; i < e.count; ++i)
      for (const Property& p : e.properties) {
        const std::string what = e.name + " " + std::to_string(i) + " " + p.name;
        if (!p.list) {
          values.next(p.item, what);
          continue;
        }
        const double n = values.next(p.count, what + " (its length)");
        if (n < 0 || n > double(kMaxList)) fail(path, "PLY " + what + ": a list of " + std::to_string(std::int64_t(n)) + " items");
        // assimp 5.2's triangulation aborts (an assertion) on a face of no vertices.
        if (p.indices && n < 3) fail(path, "PLY " + what + ": a face of " + std::to_string(std::int64_t(n)) + " vertices (at least 3)");
        for (std::uint64_t k = 0; k < std::uint64_t(n); ++k) {
          const double v = values.next(p.item, what);
          if (p.indices && !(v >= 0 && v < double(vertices)))
            fail(path, "PLY " + what + ": vertex " + std::to_string(std::int64_t(v)) + " of " + std::to_string(vertices));
        }
      }
}

}  // namespace mock3d::modeling::detail
