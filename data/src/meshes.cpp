#include "mock3d/data/meshes.h"

#include <cmath>
#include <algorithm>
#include <map>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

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

/// Smooth normals for the vertices from `first_vertex` on: the area-weighted mean of the normals
/// of the faces from `first_face` on that use them.
void smooth_normals(Mesh& m, std::size_t first_vertex, std::size_t first_face) {
  m.normals.resize(m.positions.size(), glm::dvec3(0.0));
  for (std::size_t i = first_vertex; i < m.positions.size(); ++i) m.normals[i] = glm::dvec3(0.0);
  for (std::size_t f = first_face; f < m.faces.size(); ++f) {
    const auto& t = m.faces[f];
    const glm::dvec3 n = glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
    for (std::uint32_t i : t) m.normals[i] += n;
  }
  for (std::size_t i = first_vertex; i < m.positions.size(); ++i)
    if (glm::length(m.normals[i]) > 0.0) m.normals[i] = glm::normalize(m.normals[i]);
}

/// Appends a closed part: `rings` rings of `around` vertices each (ring r, vertex a at
/// ring[r * around + a]), joined ring to ring, each end closed by a fan to its own centre. The
/// part is wound outward whatever the order of the rings, and smooth-shaded.
void add_closed_tube(Mesh& m, const std::vector<glm::dvec3>& ring, int rings, int around) {
  const std::size_t v0 = m.positions.size(), f0 = m.faces.size();
  m.positions.insert(m.positions.end(), ring.begin(), ring.end());
  auto id = [&](int r, int a) { return std::uint32_t(v0 + std::size_t(r) * around + std::size_t((a + around) % around)); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int a = 0; a < around; ++a) {
      m.faces.push_back({id(r, a), id(r, a + 1), id(r + 1, a + 1)});
      m.faces.push_back({id(r, a), id(r + 1, a + 1), id(r + 1, a)});
    }
  for (int end : {0, rings - 1}) {
    glm::dvec3 c(0.0);
    for (int a = 0; a < around; ++a) c += m.positions[id(end, a)];
    const auto ci = std::uint32_t(m.positions.size());
    m.positions.push_back(c / double(around));
    for (int a = 0; a < around; ++a)
      m.faces.push_back(end == 0 ? std::array<std::uint32_t, 3>{ci, id(end, a + 1), id(end, a)}
                                 : std::array<std::uint32_t, 3>{ci, id(end, a), id(end, a + 1)});
  }
  // Signed volume about the part's own centroid, so that the sign does not depend on where it stands.
  glm::dvec3 c(0.0);
  for (std::size_t i = v0; i < m.positions.size(); ++i) c += m.positions[i];
  c /= double(m.positions.size() - v0);
  double vol = 0.0;
  for (std::size_t f = f0; f < m.faces.size(); ++f) {
    const auto& t = m.faces[f];
    vol += glm::dot(m.positions[t[0]] - c, glm::cross(m.positions[t[1]] - c, m.positions[t[2]] - c));
  }
  if (vol < 0.0)
    for (std::size_t f = f0; f < m.faces.size(); ++f) std::swap(m.faces[f][1], m.faces[f][2]);
  smooth_normals(m, v0, f0);
}

/// Catmull-Rom through `p` (ends repeated), `per_span` samples per span, the last point included.
std::vector<glm::dvec2> catmull_rom(const std::vector<glm::dvec2>& p, int per_span) {
  std::vector<glm::dvec2> out;
  const int n = int(p.size());
  for (int i = 0; i + 1 < n; ++i) {
    const glm::dvec2 a = p[std::max(i - 1, 0)], b = p[i], c = p[i + 1], d = p[std::min(i + 2, n - 1)];
    for (int k = 0; k < per_span; ++k) {
      const double t = double(k) / per_span, t2 = t * t, t3 = t2 * t;
      out.push_back(0.5 * ((2.0 * b) + (-a + c) * t + (2.0 * a - 5.0 * b + 4.0 * c - d) * t2 + (-a + 3.0 * b - 3.0 * c + d) * t3));
    }
  }
  out.push_back(p.back());
  return out;
}

/// A tube of `around` vertices per ring swept along the plane curve `centre(s)` (in z = 0),
/// s in [s0, s1], radius radius(s).
template <class Centre, class Radius>
void add_swept_tube(Mesh& m, Centre centre, Radius radius, double s0, double s1, int steps, int around) {
  std::vector<glm::dvec3> ring;
  for (int i = 0; i <= steps; ++i) {
    const double s = s0 + (s1 - s0) * i / steps, e = 1e-4 * (s1 - s0);
    const glm::dvec3 c = centre(s), t = glm::normalize(centre(s + e) - centre(s - e));
    const glm::dvec3 n1(0.0, 0.0, 1.0), n2 = glm::normalize(glm::cross(t, n1));
    for (int a = 0; a < around; ++a) {
      const double th = 2.0 * M_PI * a / around;
      ring.push_back(c + radius(s) * (std::cos(th) * n1 + std::sin(th) * n2));
    }
  }
  add_closed_tube(m, ring, steps + 1, around);
}

}  // namespace

Mesh teapot() {
  Mesh m;
  // The body and lid: a profile (radius, height) turned about the y axis.
  const std::vector<glm::dvec2> profile = {
      {0.02, -0.50}, {0.45, -0.50}, {0.62, -0.46}, {0.74, -0.36}, {0.82, -0.20}, {0.84, -0.04}, {0.80, 0.12},
      {0.70, 0.26},  {0.56, 0.36},  {0.46, 0.41},  {0.47, 0.44},  {0.40, 0.47},  {0.30, 0.52},  {0.18, 0.56},
      {0.09, 0.59},  {0.07, 0.63},  {0.11, 0.67},  {0.10, 0.71},  {0.05, 0.74},  {0.02, 0.75}};
  const std::vector<glm::dvec2> turned = catmull_rom(profile, 6);
  const int around = 72;
  std::vector<glm::dvec3> rings;
  for (const glm::dvec2& p : turned)
    for (int a = 0; a < around; ++a) {
      const double th = 2.0 * M_PI * a / around;
      rings.push_back({p.x * std::cos(th), p.y, p.x * std::sin(th)});
    }
  add_closed_tube(m, rings, int(turned.size()), around);
  // The handle: an arc of a circle on the left, its ends inside the body.
  const glm::dvec3 hc(-0.80, 0.0, 0.0);
  add_swept_tube(
      m, [&](double a) { return hc + 0.32 * glm::dvec3(std::cos(a), std::sin(a), 0.0); }, [](double) { return 0.065; },
      55.0 * M_PI / 180.0, 305.0 * M_PI / 180.0, 48, 24);
  // The spout: a quadratic Bezier from inside the body up to the right, narrowing.
  const glm::dvec3 P0(0.50, -0.18, 0.0), P1(1.08, -0.08, 0.0), P2(1.22, 0.40, 0.0);
  add_swept_tube(
      m, [&](double s) { return (1 - s) * (1 - s) * P0 + 2 * s * (1 - s) * P1 + s * s * P2; },
      [](double s) { return 0.17 - 0.11 * s; }, 0.0, 1.0, 40, 24);
  return m;
}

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
  double r = HUGE_VAL;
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
  if (name == "teapot") return teapot();
  fail("example mesh", "\"" + name + "\" is not one of sphere, torus, box, tower, overhang, blockout, teapot");
}

std::vector<std::string> example_mesh_names() { return {"sphere", "torus", "box", "tower", "overhang", "blockout", "teapot"}; }

}  // namespace mock3d::data
