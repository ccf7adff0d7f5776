// mock3d's OBJ reader against assimp's reading of the same files (modeling/src/obj_reader.h):
// the same triangles, bounds and corner normals, generated ones included, and refusals that name
// the file and the line.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

#include "mock3d/core/error.h"
#include "mock3d/core/mesh.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/meshes.h"
#include "mock3d/modeling/mesh_import.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

modeling::ImportedMesh read(const std::string& path, bool assimp, double crease = 60.0) {
  modeling::MeshImportOptions o;
  o.obj_through_assimp = assimp;
  o.crease_degrees = crease;
  return modeling::import_mesh(path, o);
}

double area(const Mesh& m) {
  double a = 0.0;
  for (const auto& f : m.faces)
    a += 0.5 * glm::length(glm::cross(m.positions[f[1]] - m.positions[f[0]], m.positions[f[2]] - m.positions[f[0]]));
  return a;
}

// Same triangles in the same order, each corner at the same place with the same oriented normal.
void expect_same_triangles(const Mesh& ours, const Mesh& theirs, double normal_tolerance, const std::string& what) {
  ASSERT_EQ(ours.faces.size(), theirs.faces.size()) << what;
  const std::vector<glm::dvec3> na = oriented_corner_normals(ours), nb = oriented_corner_normals(theirs);
  double worst_p = 0.0, worst_n = 0.0;
  for (std::size_t f = 0; f < ours.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      worst_p = std::max(worst_p, glm::length(ours.positions[ours.faces[f][std::size_t(k)]] - theirs.positions[theirs.faces[f][std::size_t(k)]]));
      worst_n = std::max(worst_n, glm::length(na[3 * f + std::size_t(k)] - nb[3 * f + std::size_t(k)]));
    }
  EXPECT_LT(worst_p, 1e-6) << what;  // assimp keeps single precision
  EXPECT_LT(worst_n, normal_tolerance) << what;
}

TEST(ObjReader, AgreesWithAssimpOnMeshesWithAndWithoutNormals) {
  const std::string dir = test::temp_dir();
  Mesh smooth = data::torus(1.0, 0.4, 48, 24);  // with its normals
  Mesh bare = data::example_mesh("teapot");
  bare.normals.clear();  // normals generated, creases kept at 60 degrees
  Mesh box = data::box({-1, -0.5, 0}, {2, 0.5, 0.25});
  box.normals.clear();
  for (const auto& [name, mesh] : {std::pair<std::string, Mesh>{"torus", smooth}, {"teapot", bare}, {"box", box}}) {
    const std::string path = dir + "/" + name + ".obj";
    write_text_file(path, mesh_to_obj(mesh));
    for (double crease : {60.0, 175.0}) {
      SCOPED_TRACE(name + " crease " + std::to_string(crease));
      const modeling::ImportedMesh a = read(path, false, crease), b = read(path, true, crease);
      EXPECT_EQ(a.file_normals, name == "torus");
      expect_same_triangles(a.mesh, b.mesh, 1e-4, name);
      EXPECT_EQ(a.degenerate_removed, b.degenerate_removed);
    }
  }
}

TEST(ObjReader, SmoothsAcrossASeamOfRepeatedPositions) {
  // A cylinder whose seam repeats its vertices (as UV-mapped exports do) and no normals: across
  // the seam the normals are as smooth as anywhere else, as assimp's are.
  const int n = 32;
  std::string obj;
  for (int i = 0; i <= n; ++i)
    for (int z = 0; z < 2; ++z) {
      const double t = 2.0 * std::acos(-1.0) * (i % n == 0 && i ? 0 : i) / n;  // i = n lands on i = 0's place
      obj += "v " + std::to_string(std::cos(t)) + " " + std::to_string(std::sin(t)) + " " + std::to_string(z) + "\n";
    }
  for (int i = 0; i < n; ++i) {
    const int a = 2 * i + 1, b = 2 * i + 2, c = 2 * i + 3, d = 2 * i + 4;
    obj += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
    obj += "f " + std::to_string(a) + " " + std::to_string(d) + " " + std::to_string(b) + "\n";
  }
  const std::string path = test::temp_dir() + "/cyl.obj";
  write_text_file(path, obj);
  const modeling::ImportedMesh ours = read(path, false), theirs = read(path, true);
  EXPECT_EQ(ours.mesh.faces.size(), 2u * n);
  expect_same_triangles(ours.mesh, theirs.mesh, 1e-4, "cylinder");
  // The normals at the seam (x = 1, y = 0) lean no more from the radial direction than anywhere.
  const std::vector<glm::dvec3> nn = oriented_corner_normals(ours.mesh);
  double seam = 0.0, elsewhere = 0.0;
  for (std::size_t f = 0; f < ours.mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 p = ours.mesh.positions[ours.mesh.faces[f][std::size_t(k)]];
      const double lean = 1.0 - std::fabs(glm::dot(nn[3 * f + std::size_t(k)], glm::normalize(glm::dvec3(p.x, p.y, 0.0))));
      (std::fabs(p.y) < 1e-9 && p.x > 0 ? seam : elsewhere) = std::max(std::fabs(p.y) < 1e-9 && p.x > 0 ? seam : elsewhere, lean);
    }
  EXPECT_LT(seam, 2.0 * elsewhere + 1e-12);
  EXPECT_LT(seam, 1e-3);
}

TEST(ObjReader, ReadsWhatExportersWrite) {
  // Polygons, v/t/n and v//n corners, negative indices, CRLF, tabs, comments, groups, materials,
  // smoothing groups, a line and a point element, texture coordinates and a w coordinate.
  const std::string obj =
      "# exported\r\nmtllib a.mtl\r\no thing\r\ng part\r\nusemtl red\r\ns 1\r\n"
      "v 0 0 0 1\r\nv 1 0 0\r\nv\t1 1 0\r\nv 0 1 0\r\nv 0.5 0.5 +1e0\r\n"
      "vt 0 0\r\nvt 1 0\r\nvt 1 1\r\nvn 0 0 1\r\nvn 0 0 -1\r\n"
      "f 1/1/1 2/2/1 3/3/1 4/1/1\r\n"   // a quad: two triangles
      "f -5//2 -4//2 -1//2\r\n"         // negative indices: 1 2 5
      "f 2 3 5 4 1\r\n"                 // a pentagon: three triangles, no normals
      "l 1 2\r\np 3\r\n";
  const std::string path = test::temp_dir() + "/x.obj";
  write_text_file(path, obj);
  const modeling::ImportedMesh ours = read(path, false), theirs = read(path, true);
  EXPECT_EQ(ours.mesh.faces.size(), 6u);
  EXPECT_EQ(theirs.mesh.faces.size(), 6u);
  EXPECT_FALSE(ours.file_normals);  // the pentagon has none
  EXPECT_NEAR(area(ours.mesh), area(theirs.mesh), 1e-6);
  const MeshBounds b = mesh_bounds(ours.mesh);
  EXPECT_EQ(b.max, glm::dvec3(1, 1, 1));
  EXPECT_EQ(b.min, glm::dvec3(0, 0, 0));
  // The quad's corners keep the file's normal (0, 0, 1), the negative-index face its (0, 0, -1).
  EXPECT_EQ(ours.mesh.normals[ours.mesh.faces[0][0]], glm::dvec3(0, 0, 1));
  EXPECT_EQ(ours.mesh.normals[ours.mesh.faces[2][2]], glm::dvec3(0, 0, -1));
}

TEST(ObjReader, RefusesBadFilesNamingTheLine) {
  const std::string dir = test::temp_dir();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"v 0 0 0\nv 1 0 0\nv 0 1\nf 1 2 3\n", "line 3: cannot read a vertex's z"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", "line 4: cannot read a face's vertex index"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "line 4: cannot read a face's vertex index"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n", "line 4: face vertex index -4 lies before the first vertex"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "a face uses vertex 9 of 3"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n", "a face uses normal 1 of 0"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3;\n", "line 4: unexpected \";\" in a face"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n", "contains no triangles (empty, or only points and lines)"},
  };
  int k = 0;
  for (const auto& [text, why] : cases) {
    const std::string path = dir + "/bad" + std::to_string(k++) + ".obj";
    write_text_file(path, text);
    try {
      read(path, false);
      ADD_FAILURE() << text << " was accepted";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), path + ": " + why);
    }
  }
  modeling::MeshImportOptions few;
  few.max_faces = 1;
  write_text_file(dir + "/two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n");
  try {
    modeling::import_mesh(dir + "/two.obj", few);
    ADD_FAILURE() << "over max_faces accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than 1 faces"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mock3d
