#include "mock3d/data/meshes.h"

#include <cmath>
#include <algorithm>
#include <map>
#include <utility>

#include <glm/geometric.hpp>

#include "mock3d/core/error.h"

namespace mock3d::data {
namespace {

using Face = std::array<std::uint32_t, 3>;

void add_quad(Mesh& m, const glm::dvec3& c, const glm::dvec3& u, const glm::dvec3& v) {
  const glm::dvec3 n = glm::normalize(glm::cross(u, v));
  const auto b = std::uint32_t(m.positions.size());
  for (const glm::dvec3& p : {c - u - v, c + u - v, c + u + v, c - u + v}) {
    m.positions.push_back(p);
    m.normals.push_back(n);
  }
  m.faces.push_back({b, b + 1, b + 2});
  m.faces.push_back({b, b + 2, b + 3});
}

void add_box(Mesh& m, const glm::dvec3& lo, const glm::dvec3& hi) {
  const glm::dvec3 c = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  const glm::dvec3 X(h.x, 0, 0), Y(0, h.y, 0), Z(0, 0, h.z);
  add_quad(m, c + Z, X, Y);   // +z: x cross y = z
  add_quad(m, c - Z, Y, X);   // -z
  add_quad(m, c + X, Y, Z);   // +x
  add_quad(m, c - X, Z, Y);   // -x
  add_quad(m, c + Y, Z, X);   // +y
  add_quad(m, c - Y, X, Z);   // -y
}

Mesh icosahedron() {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Mesh m;
  const double v[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (const auto& p : v) m.positions.push_back(glm::normalize(glm::dvec3(p[0], p[1], p[2])));
  m.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  return m;
}

void subdivide(Mesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
  auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
    const auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    const auto i = std::uint32_t(m.positions.size());
    m.positions.push_back(glm::normalize(m.positions[a] + m.positions[b]));
    mid[key] = i;
    return i;
  };
  std::vector<Face> faces;
  faces.reserve(m.faces.size() * 4);
  for (const Face& f : m.faces) {
    const std::uint32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
    faces.push_back({f[0], a, c});
    faces.push_back({f[1], b, a});
    faces.push_back({f[2], c, b});
    faces.push_back({a, b, c});
  }
  m.faces = std::move(faces);
}

}  // namespace

Mesh icosphere(double radius, int subdivisions, const glm::dvec3& centre) {
  if (subdivisions < 0 || subdivisions > 8) fail("icosphere", "subdivisions must be 0 to 8");
  Mesh m = icosahedron();
  for (int i = 0; i < subdivisions; ++i) subdivide(m);
  m.normals = m.positions;  // unit sphere: the position is the normal
  for (glm::dvec3& p : m.positions) p = centre + radius * p;
  return m;
}

double icosphere_inradius(double radius, int subdivisions) {
  const Mesh m = icosphere(1.0, subdivisions);
  double r = INFINITY;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const glm::dvec3 n = face_normal(m, f);
    r = std::min(r, std::abs(glm::dot(n, m.positions[m.faces[f][0]])));
  }
  return radius * r;
}

Mesh torus(double R, double r, int major, int minor) {
  if (major < 3 || minor < 3) fail("torus", "needs at least 3 segments each way");
  Mesh m;
  for (int i = 0; i < major; ++i)
    for (int j = 0; j < minor; ++j) {
      const double a = 2 * M_PI * i / major, b = 2 * M_PI * j / minor;
      const glm::dvec3 n(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b));
      m.positions.push_back(glm::dvec3(R * std::cos(a), R * std::sin(a), 0.0) + r * n);
      m.normals.push_back(n);
    }
  auto id = [&](int i, int j) { return std::uint32_t((i % major) * minor + (j % minor)); };
  for (int i = 0; i < major; ++i)
    for (int j = 0; j < minor; ++j) {
      // Around the ring (+a) then around the tube (+b): (d/da) x (d/db) points outward.
      m.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

Mesh box(const glm::dvec3& lo, const glm::dvec3& hi) {
  Mesh m;
  add_box(m, lo, hi);
  return m;
}

Mesh example_mesh(const std::string& name) {
  if (name == "sphere") return icosphere(1.0, 5);
  if (name == "torus") return torus(1.0, 0.4, 96, 48);
  if (name == "box") return box({-1, -0.6, -0.4}, {1, 0.6, 0.4});
  Mesh m = box({-1, -1, 0}, {1, 1, 0.1});  // the base plate the others stand on (z up toward the viewer)
  if (name == "tower") {
    append_mesh(m, box({0.1, -0.15, 0.1}, {0.4, 0.15, 0.9}));
    return m;
  }
  if (name == "overhang") {
    append_mesh(m, box({-0.5, -0.5, 0.4}, {0.5, 0.5, 0.5}));
    return m;
  }
  if (name == "blockout") {
    append_mesh(m, box({-0.85, 0.35, 0.1}, {-0.5, 0.7, 0.8}));     // tower
    append_mesh(m, box({0.05, 0.3, 0.1}, {0.2, 0.8, 0.35}));       // pillars of an arch
    append_mesh(m, box({0.65, 0.3, 0.1}, {0.8, 0.8, 0.35}));
    append_mesh(m, box({-0.05, 0.25, 0.35}, {0.9, 0.85, 0.45}));   // the arch's slab, over the base
    append_mesh(m, icosphere(0.3, 4, {-0.35, -0.45, 0.4}));
    append_mesh(m, torus(0.22, 0.08, 64, 24));                      // a ring lying on the base
    for (std::size_t i = m.positions.size() - 64 * 24; i < m.positions.size(); ++i) m.positions[i] += glm::dvec3(0.5, -0.45, 0.18);
    return m;
  }
  fail("example mesh", "\"" + name + "\" is not one of sphere, torus, box, tower, overhang, blockout");
}

std::vector<std::string> example_mesh_names() { return {"sphere", "torus", "box", "tower", "overhang", "blockout"}; }

}  // namespace mock3d::data
