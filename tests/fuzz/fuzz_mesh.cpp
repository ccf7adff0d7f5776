// Fuzz harness: mesh import (mesh_import.h) as `mock3d bake` runs it: OBJ by mock3d's own reader,
// PLY, STL and glTF through assimp (picked by the input's first bytes), then the bounds, the fit
// into the bake's frame and the fit applied.
// Property: every coordinate and normal is finite, every triangle's corners index the vertices,
// and the fit is finite.
#include <cmath>
#include <cstring>

#include "fuzz_support.h"
#include "mock3d/modeling/mesh_import.h"

namespace {

std::string mesh_extension(const std::uint8_t* d, std::size_t n) {
  auto starts = [&](const char* s) { return n >= std::strlen(s) && std::memcmp(d, s, std::strlen(s)) == 0; };
  if (starts("ply")) return ".ply";
  if (starts("solid")) return ".stl";
  if (starts("glTF")) return ".glb";
  if (starts("{")) return ".gltf";
  if (n >= 84) {  // a binary STL: an 80-byte header, a triangle count, 50 bytes per triangle
    std::uint32_t count = 0;
    std::memcpy(&count, d + 80, 4);
    if (84 + 50ull * count == n) return ".stl";
  }
  return ".obj";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mock3d;
  const std::string path = fuzz::scratch_file(mesh_extension(data, size), data, size);
  fuzz::refusals_only([&] {
    modeling::MeshImportOptions o;
    o.max_faces = 1'000'000;
    modeling::ImportedMesh in = modeling::import_mesh(path, o);
    const Mesh& m = in.mesh;
    auto finite3 = [](const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    for (const glm::dvec3& p : m.positions)
      if (!finite3(p)) fuzz::finding("a non-finite coordinate came through");
    for (const glm::dvec3& n : m.normals)
      if (!finite3(n)) fuzz::finding("a non-finite normal came through");
    for (const auto& f : m.faces)
      for (int k = 0; k < 3; ++k)
        if (f[std::size_t(k)] >= m.positions.size()) fuzz::finding("a face indexes past the vertices");
    if (!m.normals.empty() && m.normals.size() != m.positions.size()) fuzz::finding("normals for another number of vertices");
    const MeshFit fit = fit_to_unit_cube(mesh_bounds(m), {64, 64, 0.05});
    if (!std::isfinite(fit.scale) || !finite3(fit.offset)) fuzz::finding("the fit of a mesh is not finite");
    apply_fit(in.mesh, fit);
  });
  return 0;
}
