#include "mock3d/core/mesh.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "mock3d/core/error.h"

namespace mock3d {
namespace {

bool finite(const glm::dvec3& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }

glm::dvec3 unit_or_zero(const glm::dvec3& v) {
  const double len = glm::length(v);
  return (len > 0.0 && std::isfinite(len)) ? v / len : glm::dvec3(0.0);
}

}  // namespace

MeshBounds mesh_bounds(const Mesh& mesh) {
  MeshBounds b;
  for (const auto& f : mesh.faces)
    for (std::uint32_t i : f) {
      const glm::dvec3& p = mesh.positions[i];
      if (!b.valid) {
        b.min = b.max = p;
        b.valid = true;
      }
      b.min = glm::min(b.min, p);
      b.max = glm::max(b.max, p);
    }
  return b;
}

std::size_t remove_degenerate_faces(Mesh& mesh) {
  const std::size_t n = mesh.positions.size(), before = mesh.faces.size();
  auto bad = [&](const std::array<std::uint32_t, 3>& f) {
    if (f[0] >= n || f[1] >= n || f[2] >= n) return true;
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) return true;
    const glm::dvec3 &a = mesh.positions[f[0]], &b = mesh.positions[f[1]], &c = mesh.positions[f[2]];
    if (!finite(a) || !finite(b) || !finite(c)) return true;
    const double longest = std::max({glm::length(b - a), glm::length(c - b), glm::length(a - c)});
    return glm::length(glm::cross(b - a, c - a)) <= 1e-14 * longest * longest;
  };
  mesh.faces.erase(std::remove_if(mesh.faces.begin(), mesh.faces.end(), bad), mesh.faces.end());
  return before - mesh.faces.size();
}

glm::dvec3 face_normal(const Mesh& mesh, std::size_t f) {
  const auto& t = mesh.faces[f];
  const glm::dvec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
  return unit_or_zero(glm::cross(b - a, c - a));
}

std::vector<glm::dvec3> oriented_corner_normals(const Mesh& mesh) {
  const bool has_normals = mesh.normals.size() == mesh.positions.size();
  std::vector<glm::dvec3> out(mesh.faces.size() * 3);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const glm::dvec3 g = face_normal(mesh, f);
    for (int k = 0; k < 3; ++k) {
      glm::dvec3 n = has_normals ? unit_or_zero(mesh.normals[mesh.faces[f][std::size_t(k)]]) : glm::dvec3(0.0);
      if (n == glm::dvec3(0.0)) n = g;
      if (glm::dot(n, g) < 0.0) n = -n;
      out[3 * f + std::size_t(k)] = n;
    }
  }
  return out;
}

void transform_mesh(Mesh& mesh, const glm::dmat3& linear, const glm::dvec3& offset) {
  for (glm::dvec3& p : mesh.positions) p = linear * p + offset;
  const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(linear));
  for (glm::dvec3& n : mesh.normals) n = unit_or_zero(normal_matrix * n);
}

glm::dmat3 axis_rotation(char axis, double degrees) {
  const double a = degrees * M_PI / 180.0, c = std::cos(a), s = std::sin(a);
  // glm matrices are column-major: m[column][row].
  switch (axis) {
    case 'x': case 'X': return glm::dmat3(1, 0, 0, 0, c, s, 0, -s, c);
    case 'y': case 'Y': return glm::dmat3(c, 0, -s, 0, 1, 0, s, 0, c);
    case 'z': case 'Z': return glm::dmat3(c, s, 0, -s, c, 0, 0, 0, 1);
    default: fail("rotation", std::string("\"") + axis + "\" is not an axis (x, y or z)");
  }
}

glm::dmat3 up_axis_to_y(UpAxis up) {
  // ZUp: (x, y, z) -> (x, z, -y), a rotation by -90 degrees about x.
  return up == UpAxis::Z ? axis_rotation('x', -90.0) : glm::dmat3(1.0);
}

MeshFit fit_to_unit_cube(const MeshBounds& bounds, const BakeFrame& frame) {
  if (frame.width < 1 || frame.height < 1) fail("bake frame", "width and height must be at least 1 pixel");
  if (!(frame.margin >= 0.0 && frame.margin < 0.5)) fail("bake frame", "margin must be in [0, 0.5) scene units");
  if (!bounds.valid) fail("mesh", "has no faces");
  const double s = double(std::max(frame.width, frame.height));
  const glm::dvec3 extent(frame.width / s, frame.height / s, 1.0);
  const glm::dvec3 size = bounds.size();
  const double flat = 1e-12 * std::max({size.x, size.y, size.z});
  double scale = HUGE_VAL;
  for (int a = 0; a < 3; ++a) {
    const double room = extent[a] - 2.0 * frame.margin;
    if (room <= 0.0) fail("bake frame", "the margin leaves no room on axis " + std::string(1, "xyz"[a]));
    if (size[a] > flat && size[a] > 0.0) scale = std::min(scale, room / size[a]);
  }
  if (!std::isfinite(scale)) fail("mesh", "has no extent (all its vertices coincide)");
  MeshFit fit;
  fit.scale = scale;
  fit.offset = 0.5 * extent - scale * bounds.centre();
  return fit;
}

void apply_fit(Mesh& mesh, const MeshFit& fit) {
  for (glm::dvec3& p : mesh.positions) p = fit.apply(p);
}

void append_mesh(Mesh& mesh, const Mesh& other) {
  const bool keep_normals = (mesh.positions.empty() || mesh.normals.size() == mesh.positions.size()) &&
                            other.normals.size() == other.positions.size();
  const auto base = std::uint32_t(mesh.positions.size());
  mesh.positions.insert(mesh.positions.end(), other.positions.begin(), other.positions.end());
  if (keep_normals) mesh.normals.insert(mesh.normals.end(), other.normals.begin(), other.normals.end());
  else mesh.normals.clear();
  for (const auto& f : other.faces) mesh.faces.push_back({f[0] + base, f[1] + base, f[2] + base});
}

std::string mesh_to_obj(const Mesh& mesh) {
  std::ostringstream s;
  s.precision(9);
  const bool normals = mesh.normals.size() == mesh.positions.size() && !mesh.normals.empty();
  for (const glm::dvec3& p : mesh.positions) s << "v " << p.x << ' ' << p.y << ' ' << p.z << '\n';
  if (normals)
    for (const glm::dvec3& n : mesh.normals) s << "vn " << n.x << ' ' << n.y << ' ' << n.z << '\n';
  for (const auto& f : mesh.faces) {
    s << 'f';
    for (std::uint32_t i : f) {
      s << ' ' << (i + 1);
      if (normals) s << "//" << (i + 1);
    }
    s << '\n';
  }
  return s.str();
}

}  // namespace mock3d
