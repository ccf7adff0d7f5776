#include "obj_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <climits>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <glm/geometric.hpp>

#include "large_buffer.h"
#include "mock3d/core/error.h"

namespace mock3d::modeling::detail {
namespace {

struct Corner {
  std::int32_t v = 0, n = -1;  // resolved 0-based; n = -1 without a normal
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

class Lines {
 public:
  Lines(std::string_view text, const std::string& path) : p_(text.data()), end_(text.data() + text.size()), path_(path) {}
  // Moves to the next line; false at the end.
  bool next() {
    if (p_ >= end_) return false;
    line_start_ = p_;
    const void* nl = std::memchr(p_, '\n', std::size_t(end_ - p_));
    line_end_ = nl ? static_cast<const char*>(nl) : end_;
    p_ = line_end_ + (nl ? 1 : 0);
    cur_ = line_start_;
    ++number_;
    return true;
  }
  void skip_space() {
    while (cur_ < line_end_ && is_space(*cur_)) ++cur_;
  }
  // The keyword at the start of the line ("" for a blank line); moves past it.
  std::string_view keyword() {
    skip_space();
    const char* s = cur_;
    while (cur_ < line_end_ && !is_space(*cur_)) ++cur_;
    return std::string_view(s, std::size_t(cur_ - s));
  }
  bool at_end() {
    skip_space();
    return cur_ >= line_end_;
  }
  double number(const char* what) {
    skip_space();
    double x = 0.0;
    const char* s = cur_;
    if (s < line_end_ && *s == '+') ++s;  // from_chars takes no leading plus
    const auto r = std::from_chars(s, line_end_, x);
    if (r.ec == std::errc::result_out_of_range) {
      x = std::strtod(std::string(s, std::size_t(line_end_ - s)).c_str(), nullptr);  // an overflow reads as inf
      cur_ = r.ptr;
      return x;
    }
    if (r.ec != std::errc()) error(std::string("cannot read ") + what);
    cur_ = r.ptr;
    return x;
  }
  // One face corner "v", "v/t", "v//n" or "v/t/n" (1-based or negative), resolved against the
  // counts so far; false at the end of the line.
  bool corner(std::int64_t vertices, std::int64_t normals, Corner& c) {
    skip_space();
    if (cur_ >= line_end_) return false;
    auto index = [&](std::int64_t count, const char* what) -> std::int32_t {
      std::int64_t i = 0;
      const auto r = std::from_chars(cur_, line_end_, i);
      if (r.ec != std::errc() || i == 0) error(std::string("cannot read a face's ") + what + " index");
      cur_ = r.ptr;
      const std::int64_t resolved = i > 0 ? i - 1 : count + i;
      if (resolved < 0) error(std::string("face ") + what + " index " + std::to_string(i) + " lies before the first " + what);
      if (resolved >= INT32_MAX) error(std::string("face ") + what + " index " + std::to_string(i) + " is too large");
      return std::int32_t(resolved);
    };
    c.v = index(vertices, "vertex");
    c.n = -1;
    if (cur_ < line_end_ && *cur_ == '/') {
      ++cur_;
      if (cur_ < line_end_ && *cur_ != '/' && !is_space(*cur_)) {  // a texture index: read past it
        std::int64_t t = 0;
        const auto r = std::from_chars(cur_, line_end_, t);
        if (r.ec != std::errc()) error("cannot read a face's texture index");
        cur_ = r.ptr;
      }
      if (cur_ < line_end_ && *cur_ == '/') {
        ++cur_;
        c.n = index(normals, "normal");
      }
    }
    if (cur_ < line_end_ && !is_space(*cur_)) error("unexpected \"" + std::string(1, *cur_) + "\" in a face");
    return true;
  }
  [[noreturn]] void error(const std::string& what) const { fail(path_, "line " + std::to_string(number_) + ": " + what); }
  std::size_t number() const { return number_; }

 private:
  const char* p_;
  const char* end_;
  const char* line_start_ = nullptr;
  const char* line_end_ = nullptr;
  const char* cur_ = nullptr;
  std::size_t number_ = 0;
  const std::string& path_;
};

// Bitwise key of a position, for finding corners at the same place.
struct PositionKey {
  std::uint64_t x, y, z;
  bool operator==(const PositionKey& o) const { return x == o.x && y == o.y && z == o.z; }
};
struct PositionHash {
  std::size_t operator()(const PositionKey& k) const {
    return std::size_t((k.x * 0x9E3779B97F4A7C15ull) ^ (k.y * 0xC2B2AE3D27D4EB4Full) ^ (k.z * 0x165667B19E3779F9ull));
  }
};
PositionKey key_of(const glm::dvec3& p) {
  PositionKey k;
  const double x = p.x == 0.0 ? 0.0 : p.x, y = p.y == 0.0 ? 0.0 : p.y, z = p.z == 0.0 ? 0.0 : p.z;  // -0 is 0
  std::memcpy(&k.x, &x, 8);
  std::memcpy(&k.y, &y, 8);
  std::memcpy(&k.z, &z, 8);
  return k;
}

glm::dvec3 unit_face_normal(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 n = glm::cross(b - a, c - a);
  const double l = glm::length(n);
  return l > 0.0 && std::isfinite(l) ? n / l : glm::dvec3(0.0);
}

}  // namespace

ImportedMesh read_obj(std::string_view text, const std::string& path, const MeshImportOptions& options) {
  // Big arrays in huge pages where the system offers them: in a fresh process first touches of
  // 4 KiB pages cost more than the parsing (large_buffer.h).
  Buffer<glm::dvec3> positions, normals;
  Buffer<Corner> corners;  // three per triangle
  positions.reserve(text.size() / 64);
  corners.reserve(text.size() / 16);
  Lines lines(text, path);
  std::vector<Corner> polygon;
  while (lines.next()) {
    const std::string_view k = lines.keyword();
    if (k == "v") {
      const double x = lines.number("a vertex's x"), y = lines.number("a vertex's y"), z = lines.number("a vertex's z");
      positions.emplace_back(x, y, z);  // a w or a colour after them is not needed
    } else if (k == "vn") {
      const double x = lines.number("a normal's x"), y = lines.number("a normal's y"), z = lines.number("a normal's z");
      normals.emplace_back(x, y, z);
    } else if (k == "f") {
      polygon.clear();
      Corner c;
      while (lines.corner(std::int64_t(positions.size()), std::int64_t(normals.size()), c)) polygon.push_back(c);
      if (polygon.size() < 3) continue;  // a degenerate face: nothing to bake
      if ((corners.size() / 3) + (polygon.size() - 2) > options.max_faces)
        fail(path, "has more than " + std::to_string(options.max_faces) + " faces; decimate it before baking");
      for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {  // a fan from the first corner
        corners.push_back(polygon[0]);
        corners.push_back(polygon[i]);
        corners.push_back(polygon[i + 1]);
      }
    }
    // vt, vp, l, p, o, g, s, usemtl, mtllib, comments and unknown statements: nothing to read.
  }
  if (corners.empty()) fail(path, "contains no triangles (empty, or only points and lines)");
  // Indices may point forward in the file: checked once everything is read.
  for (const Corner& c : corners) {
    if (c.v >= std::int64_t(positions.size()))
      fail(path, "a face uses vertex " + std::to_string(c.v + 1) + " of " + std::to_string(positions.size()));
    if (c.n >= std::int64_t(normals.size()))
      fail(path, "a face uses normal " + std::to_string(c.n + 1) + " of " + std::to_string(normals.size()));
  }

  ImportedMesh out;
  out.submeshes = 1;
  out.file_normals = std::all_of(corners.begin(), corners.end(), [](const Corner& c) { return c.n >= 0; });
  const std::size_t triangles = corners.size() / 3;
  Mesh& m = out.mesh;
  m.positions.reserve(positions.size());
  m.normals.reserve(positions.size());
  m.faces.resize(triangles);
  // Welds corners into vertices: one per (position index, normal), the first normal of each
  // position in an array, the others in a map.
  Buffer<std::uint32_t> first(positions.size(), UINT32_MAX);
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> more;  // position -> further vertices
  auto vertex = [&](std::size_t v, const glm::dvec3& n) {
    std::uint32_t id = first[v];
    if (id == UINT32_MAX) {
      id = first[v] = std::uint32_t(m.positions.size());
      m.positions.push_back(positions[v]);
      m.normals.push_back(n);
      return id;
    }
    if (m.normals[id] == n) return id;
    std::vector<std::uint32_t>& list = more[std::uint32_t(v)];
    for (std::uint32_t other : list)
      if (m.normals[other] == n) return other;
    id = std::uint32_t(m.positions.size());
    m.positions.push_back(positions[v]);
    m.normals.push_back(n);
    list.push_back(id);
    return id;
  };
  if (out.file_normals) {
    for (std::size_t i = 0; i < corners.size(); ++i)
      m.faces[i / 3][i % 3] = vertex(std::size_t(corners[i].v), normals[std::size_t(corners[i].n)]);
    return out;
  }

  // Corners the file gives no normal: the mean unit normal of the faces at the same position
  // within the crease angle of the corner's own face (all of them from 175 degrees, or where more
  // than 256 faces meet).
  Buffer<glm::dvec3> fn(triangles);
  for (std::size_t f = 0; f < triangles; ++f)
    fn[f] = unit_face_normal(positions[std::size_t(corners[3 * f].v)], positions[std::size_t(corners[3 * f + 1].v)],
                             positions[std::size_t(corners[3 * f + 2].v)]);
  std::unordered_map<PositionKey, std::uint32_t, PositionHash> group_of;
  group_of.reserve(positions.size());
  Buffer<std::uint32_t> group(positions.size());
  for (std::size_t v = 0; v < positions.size(); ++v)
    group[v] = group_of.emplace(key_of(positions[v]), std::uint32_t(group_of.size())).first->second;
  // Corners by group (counting sort).
  Buffer<std::uint32_t> start(group_of.size() + 1, 0), order(corners.size());
  for (const Corner& c : corners) ++start[group[std::size_t(c.v)] + 1];
  for (std::size_t g = 0; g < group_of.size(); ++g) start[g + 1] += start[g];
  Buffer<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < corners.size(); ++i) order[fill[group[std::size_t(corners[i].v)]]++] = std::uint32_t(i);
  const double cos_limit = std::cos(options.crease_degrees * std::acos(-1.0) / 180.0);
  const bool creases = options.crease_degrees < 175.0;
  for (std::size_t g = 0; g + 1 < start.size(); ++g) {
    const std::uint32_t b = start[g], e = start[g + 1];
    const bool all = !creases || e - b > 256;
    glm::dvec3 all_sum(0.0);
    if (all)
      for (std::uint32_t i = b; i < e; ++i) all_sum += fn[order[i] / 3];
    for (std::uint32_t i = b; i < e; ++i) {
      const std::uint32_t c = order[i];
      glm::dvec3 n;
      if (corners[c].n >= 0) {
        n = normals[std::size_t(corners[c].n)];
      } else {
        glm::dvec3 sum = all_sum;
        if (!all) {
          const glm::dvec3 own = fn[c / 3];
          for (std::uint32_t j = b; j < e; ++j) {
            const glm::dvec3& other = fn[order[j] / 3];
            if (glm::dot(own, other) >= cos_limit) sum += other;
          }
        }
        const double l = glm::length(sum);
        n = l > 0.0 ? sum / l : glm::dvec3(0.0);
      }
      m.faces[c / 3][c % 3] = vertex(std::size_t(corners[c].v), n);
    }
  }
  return out;
}

}  // namespace mock3d::modeling::detail
