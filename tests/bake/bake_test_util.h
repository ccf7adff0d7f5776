#pragma once
// Shared code of the mesh bake tests: both bakers behind one call, fitting, and analytic checks.
#include <cmath>
#include <string>

#include "mock3d/core/mesh.h"
#include "mock3d/core/mesh_bake.h"
#include "mock3d/modeling/mesh_raycast.h"
#include "mock3d/render/bake.h"
#include "support/gl_fixture.h"

namespace mock3d::test {

enum class Baker { Gpu, Cpu };
inline const char* baker_name(Baker b) { return b == Baker::Gpu ? "GPU" : "CPU"; }

inline render::MeshBaker& gpu_baker() {
  static render::MeshBaker baker(gl_context());
  gl_context();  // make it current
  return baker;
}

inline BakedMaps bake_with(Baker b, const Mesh& fitted, const BakeOptions& o) {
  return b == Baker::Gpu ? gpu_baker().bake(fitted, o) : modeling::raycast_bake(fitted, o);
}

/// `mesh` fitted into the frame of `o` with `margin`; the fit is returned in `fit` if given.
inline Mesh fitted(Mesh mesh, const BakeOptions& o, double margin = 0.1, MeshFit* fit = nullptr) {
  const MeshFit f = fit_to_unit_cube(mesh_bounds(mesh), {o.width, o.height, margin});
  apply_fit(mesh, f);
  if (fit) *fit = f;
  return mesh;
}

/// Scene position of pixel (u, v)'s centre in a W x H bake frame.
inline glm::dvec2 pixel_centre(int u, int v, int w, int h) {
  const double s = std::max(w, h);
  return {(u + 0.5) / s, (h - (v + 0.5)) / s};
}

inline glm::dvec3 normal_at(const BakedMaps& m, int u, int v) {
  return {m.normal.at(u, v, 0), m.normal.at(u, v, 1), m.normal.at(u, v, 2)};
}

inline double angle_between(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

/// Reverses the winding of every face (and negates the normals) of `mesh`.
inline Mesh inverted(Mesh mesh) {
  for (auto& f : mesh.faces) std::swap(f[1], f[2]);
  for (auto& n : mesh.normals) n = -n;
  return mesh;
}

}  // namespace mock3d::test
