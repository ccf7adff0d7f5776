// The mesh type, its fit into the unit cube, rotations, the generated meshes and import through
// assimp (formats, degenerate and non-manifold input, refused files).
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "mock3d/core/error.h"
#include "mock3d/core/mesh.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/meshes.h"
#include "mock3d/modeling/mesh_import.h"
#include "support/mesh_files.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

void expect_vec_near(const glm::dvec3& a, const glm::dvec3& b, double tol, const std::string& what) {
  EXPECT_NEAR(a.x, b.x, tol) << what;
  EXPECT_NEAR(a.y, b.y, tol) << what;
  EXPECT_NEAR(a.z, b.z, tol) << what;
}

TEST(Mesh, FitCentresAndScalesUniformlyIntoTheFrame) {
  Mesh m = data::box({-3, 10, 2}, {1, 12, 2.5});  // 4 x 2 x 0.5, off-centre
  for (const auto& frame : {BakeFrame{100, 100, 0.05}, BakeFrame{200, 100, 0.05}, BakeFrame{64, 128, 0.0}}) {
    const MeshFit fit = fit_to_unit_cube(mesh_bounds(m), frame);
    Mesh f = m;
    apply_fit(f, fit);
    const MeshBounds b = mesh_bounds(f);
    const double s = std::max(frame.width, frame.height);
    const glm::dvec3 extent(frame.width / s, frame.height / s, 1.0);
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(b.min[a], frame.margin - 1e-12) << "axis " << a;
      EXPECT_LE(b.max[a], extent[a] - frame.margin + 1e-12) << "axis " << a;
      EXPECT_NEAR(b.centre()[a], 0.5 * extent[a], 1e-12) << "centred on axis " << a;
    }
    // Uniform: the aspect of the bounds is kept, and the tightest axis touches the margin.
    EXPECT_NEAR(b.size().x / b.size().y, 2.0, 1e-12);
    EXPECT_NEAR(b.size().x / b.size().z, 8.0, 1e-12);
    const double room_x = extent.x - 2 * frame.margin, room_y = extent.y - 2 * frame.margin;
    EXPECT_NEAR(fit.scale, std::min(room_x / 4.0, std::min(room_y / 2.0, (1 - 2 * frame.margin) / 0.5)), 1e-12);
  }
}

TEST(Mesh, FitOfAFlatMeshUsesTheOtherAxesAndAPointIsRefused) {
  Mesh quad;
  quad.positions = {{0, 0, 5}, {2, 0, 5}, {2, 1, 5}, {0, 1, 5}};
  quad.faces = {{0, 1, 2}, {0, 2, 3}};
  const MeshFit fit = fit_to_unit_cube(mesh_bounds(quad), {10, 10, 0.0});
  EXPECT_NEAR(fit.scale, 0.5, 1e-12);
  EXPECT_NEAR(fit.apply({0, 0, 5}).z, 0.5, 1e-12);  // flat in z: at the middle of the cube
  Mesh point;
  point.positions = {{1, 1, 1}, {1, 1, 1}, {1, 1, 1}};
  point.faces = {{0, 1, 2}};
  EXPECT_THROW(fit_to_unit_cube(mesh_bounds(point), {10, 10, 0.0}), Error);
  EXPECT_THROW(fit_to_unit_cube(MeshBounds{}, {10, 10, 0.0}), Error);
}

TEST(Mesh, RotationsAreRightHandedAndZUpTurnsTheFileFrontTowardTheViewer) {
  // About x, +y turns toward +z; about y, +z toward +x; about z, +x toward +y.
  expect_vec_near(axis_rotation('x', 90) * glm::dvec3(0, 1, 0), {0, 0, 1}, 1e-12, "x");
  expect_vec_near(axis_rotation('y', 90) * glm::dvec3(0, 0, 1), {1, 0, 0}, 1e-12, "y");
  expect_vec_near(axis_rotation('z', 90) * glm::dvec3(1, 0, 0), {0, 1, 0}, 1e-12, "z");
  // A Z-up file: its +Z becomes image-up, its -Y (the front in Blender) faces the viewer.
  expect_vec_near(up_axis_to_y(UpAxis::Z) * glm::dvec3(0, 0, 1), {0, 1, 0}, 1e-12, "up");
  expect_vec_near(up_axis_to_y(UpAxis::Z) * glm::dvec3(0, -1, 0), {0, 0, 1}, 1e-12, "front");
  EXPECT_THROW(axis_rotation('w', 10), Error);
}

TEST(Mesh, TransformKeepsNormalsPerpendicularToTheSurface) {
  Mesh m = data::box({0, 0, 0}, {1, 1, 1});
  const glm::dmat3 shear(2, 0, 0, 0.5, 1, 0, 0, 0, 3);  // non-uniform: needs the inverse transpose
  transform_mesh(m, shear, {1, 2, 3});
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const glm::dvec3 g = face_normal(m, f);
    for (std::uint32_t i : m.faces[f]) EXPECT_NEAR(glm::dot(m.normals[i], g), 1.0, 1e-12) << "face " << f;
  }
}

TEST(Mesh, DegenerateFacesAreRemovedAndCornerNormalsFollowTheWinding) {
  Mesh m = data::box({0, 0, 0}, {1, 1, 1});
  const std::size_t good = m.faces.size();
  m.positions.push_back({0.5, 0.5, 0.5});
  m.positions.push_back({NAN, 0, 0});
  const auto c = std::uint32_t(m.positions.size() - 2), nan = c + 1;
  m.faces.push_back({0, 0, 1});       // repeated index
  m.faces.push_back({0, 1, 99});      // out of range
  m.faces.push_back({0, nan, 1});     // non-finite vertex
  m.faces.push_back({c, c, c});
  m.positions.push_back({2, 0, 1});  // collinear with vertices 0 = (0, 0, 1) and 1 = (1, 0, 1): zero area
  m.faces.push_back({0, 1, std::uint32_t(m.positions.size() - 1)});
  EXPECT_EQ(remove_degenerate_faces(m), 5u);
  EXPECT_EQ(m.faces.size(), good);

  // Normals stored inverted on one face still come out agreeing with its winding.
  for (std::uint32_t i : m.faces[0]) m.normals[i] = -m.normals[i];
  const std::vector<glm::dvec3> n = oriented_corner_normals(m);
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_GT(glm::dot(n[3 * f + std::size_t(k)], face_normal(m, f)), 0.99) << "face " << f;
}

TEST(GeneratedMeshes, AreClosedOutwardAndTheIcosphereInradiusBoundsItsFaces) {
  for (int level : {0, 2, 4}) {
    const Mesh s = data::icosphere(2.0, level);
    EXPECT_EQ(s.faces.size(), 20u << (2 * level));
    const double rin = data::icosphere_inradius(2.0, level);
    EXPECT_LT(rin, 2.0);
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
      const glm::dvec3 centroid = (s.positions[s.faces[f][0]] + s.positions[s.faces[f][1]] + s.positions[s.faces[f][2]]) / 3.0;
      ASSERT_GT(glm::dot(face_normal(s, f), centroid), 0.0) << "level " << level << " face " << f << " winds inward";
      ASSERT_GE(glm::dot(face_normal(s, f), s.positions[s.faces[f][0]]), rin - 1e-12);
    }
  }
  for (const std::string& name : data::example_mesh_names()) {
    const Mesh m = data::example_mesh(name);
    const glm::dvec3 c = mesh_bounds(m).centre();
    double signed_volume = 0;  // divergence theorem: > 0 for outward winding
    for (const auto& f : m.faces)
      signed_volume += glm::dot(m.positions[f[0]] - c, glm::cross(m.positions[f[1]] - c, m.positions[f[2]] - c)) / 6.0;
    EXPECT_GT(signed_volume, 0.0) << name;
  }
  EXPECT_THROW(data::example_mesh("kettle"), Error);
}

// --- import -------------------------------------------------------------------------------------

using test::gltf_embedded;
using test::ply_ascii;
using test::stl_ascii;

// The refusal importing `path` gives ("" and a test failure when it is accepted).
std::string import_refusal(const std::string& path) {
  try {
    modeling::import_mesh(path);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " was accepted";
  return "";
}

// Each text written to DIR/badK.EXT must be refused, naming the file first and saying `why`.
void expect_file_refusals(const std::string& dir, const std::string& ext,
                          const std::vector<std::pair<std::string, std::string>>& cases) {
  int k = 0;
  for (const auto& [text, why] : cases) {
    const std::string path = dir + "/bad" + std::to_string(k++) + ext;
    write_text_file(path, text);
    const std::string m = import_refusal(path);
    EXPECT_NE(m.find(why), std::string::npos) << m;
    EXPECT_EQ(m.rfind(path, 0), 0u) << m;
  }
}

TEST(MeshImport, ObjPlyStlAndGltfOfOneMeshAgree) {
  const std::string dir = test::temp_dir();
  const Mesh box = data::box({-1, -0.5, 0}, {2, 0.5, 0.25});
  const std::vector<std::pair<std::string, std::string>> files = {
      {"box.obj", mesh_to_obj(box)}, {"box.ply", ply_ascii(box)}, {"box.stl", stl_ascii(box)}, {"box.gltf", gltf_embedded(box)}};
  for (const auto& [name, text] : files) {
    write_text_file(dir + "/" + name, text);
    const modeling::ImportedMesh in = modeling::import_mesh(dir + "/" + name);
    EXPECT_EQ(in.mesh.faces.size(), 12u) << name;
    const MeshBounds b = mesh_bounds(in.mesh);
    expect_vec_near(b.min, {-1, -0.5, 0}, 1e-5, name);
    expect_vec_near(b.max, {2, 0.5, 0.25}, 1e-5, name);
    // Where the file has no normals the generated ones keep the box's faces flat (crease angle).
    const std::vector<glm::dvec3> n = oriented_corner_normals(in.mesh);
    for (std::size_t f = 0; f < in.mesh.faces.size(); ++f)
      for (int k = 0; k < 3; ++k)
        ASSERT_NEAR(glm::dot(n[3 * f + std::size_t(k)], face_normal(in.mesh, f)), 1.0, 1e-4) << name << " face " << f;
  }
}

TEST(MeshImport, DegenerateAndNonManifoldInputIsTolerated) {
  const std::string dir = test::temp_dir();
  // Two triangles sharing an edge, a third "fin" on the same edge (non-manifold), an exact
  // duplicate, a zero-area sliver, and a line element.
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0.5 0.5 1\nv 2 0 0\n"
      "f 1 2 3\nf 2 4 3\nf 2 3 5\nf 1 2 3\nf 1 2 6\nl 1 4\n";
  write_text_file(dir + "/bad.obj", obj);
  const modeling::ImportedMesh in = modeling::import_mesh(dir + "/bad.obj");
  EXPECT_EQ(in.mesh.faces.size(), 4u);  // the sliver dropped, the rest kept
  EXPECT_GE(in.degenerate_removed, 1u);
}

TEST(MeshImport, MissingEmptyUnreadableAndFacelessFilesAreRefusedNamingTheFile) {
  const std::string dir = test::temp_dir();
  write_text_file(dir + "/empty.obj", "");
  write_text_file(dir + "/garbage.glb", "this is not a binary glTF file at all");
  write_text_file(dir + "/points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  write_text_file(dir + "/flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  const std::vector<std::pair<std::string, std::string>> cases = {{dir + "/missing.obj", "no such file"},
                                                                  {dir + "/empty.obj", "empty"},
                                                                  {dir + "/garbage.glb", "glTF binary: shorter than its header, or no \"glTF\" magic"},
                                                                  {dir + "/points.obj", "no triangles"},
                                                                  {dir + "/flat.obj", ""}};
  for (const auto& [path, why] : cases) {
    try {
      modeling::import_mesh(path);
      ADD_FAILURE() << path << " was accepted";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;  // names the file first
      EXPECT_NE(msg.find(why), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
    }
  }
}

// PLY files are walked before assimp reads them (modeling/src/ply_check.h): assimp 5.2 loops
// forever on an ASCII value that is not a number and reads past its buffers on a binary face
// indexing a vertex the file lacks (both found by the mesh fuzzer).
TEST(MeshImport, MalformedPlyFilesAreRefusedBeforeAssimpReadsThem) {
  const std::string dir = test::temp_dir();
  const Mesh box = data::box({-1, -0.5, 0}, {2, 0.5, 0.25});
  std::string bad_number = ply_ascii(box);
  bad_number.replace(bad_number.find("end_header\n") + 11 + 5, 1, "solid");  // inside the first vertex
  std::string bad_index = ply_ascii(box);
  bad_index.replace(bad_index.rfind("3 "), 2, "3 99 ");
  std::string binary = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) binary.append(reinterpret_cast<const char*>(&v), 4);
  const std::int32_t face[3] = {0, 1, 3};
  binary += char(3);
  binary.append(reinterpret_cast<const char*>(face), 12);
  std::string many = ply_ascii(box);
  many.replace(many.find("element face 12"), 15, "element face 4000000000");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {bad_number, "is not a finite number"},
      {bad_index, "PLY face "},
      {binary, "PLY face 0 vertex_indices: vertex 3 of 3"},
      {many, "PLY element face declares 4000000000 entries, more than the file's"},
      {"plyply\nformat ascii 1.0\nend_header\n", "line 1: a PLY file starts with the line \"ply\""},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
       "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0\n",
       "PLY face 0 vertex_indices: a face of 0 vertices (at least 3)"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "PLY header without end_header"},
      {"ply\nformat ascii 1.0\nend_header\n", "PLY file without triangles: it needs a vertex element of 3 or more and a face element of 1 or more (no vertex element, no face element)"}};
  expect_file_refusals(dir, ".ply", cases);
  // What the fuzzer found, and a valid binary PLY, which still reads.
  EXPECT_THROW(modeling::import_mesh(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/mesh/ply_assimp_hang.ply"), Error);
  std::string good = binary;
  good[good.size() - 4] = 2;
  write_text_file(dir + "/good.ply", good);
  EXPECT_EQ(modeling::import_mesh(dir + "/good.ply").mesh.faces.size(), 1u);
}

// STL files are walked before assimp reads them (modeling/src/stl_check.h): assimp 5.2 reads a
// token that is not a number as 0 and takes facets of any number of vertices.
TEST(MeshImport, MalformedStlFilesAreRefusedWithTheirLine) {
  const std::string dir = test::temp_dir();
  const std::string facet = "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\n";
  const std::string good = "solid s\n" + facet + facet + "endsolid s\n";
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    t.replace(t.rfind(from), from.size(), to);  // in the second facet, lines 9-15
    return t;
  };
  std::string short_binary(84, '\0');
  short_binary[80] = 2;  // two triangles declared, 184 bytes, and 66 given
  short_binary += std::string(66, '\1');
  const std::vector<std::pair<std::string, std::string>> cases = {
      {with("  vertex 0 1 0\n", ""), "line 13: STL expected \"vertex\" after facet 2's vertex 2, found \"endloop\""},
      {with(" endloop", "  vertex 1 1 0\n endloop"), "line 13: STL facet 2 has more than 3 vertices"},
      {with("vertex 1 0 0", "vertex 1 abc 0"), "line 12: STL facet 2 vertex 2 y is \"abc\", not a number"},
      {with("vertex 1 0 0", "vertex 1 0.5.5 0"), "line 12: STL facet 2 vertex 2 y is \"0.5.5\", not a number"},
      {with("normal 0 0 1", "normal 0 0"), "line 10: STL facet 2 normal z is \"outer\", not a number"},
      {good.substr(0, good.rfind("endsolid")) + "facet normal 0 0 1\n", "line 17: STL expected \"outer\" after facet 3's normal, found the end of the file"},
      {"solid empty\nendsolid empty\n", "line 2: STL solid without facets"},
      {"solid empty\n", "line 2: STL solid without facets"},
      {good + "garbage\n", "line 17: STL expected \"solid\" after \"endsolid\", found \"garbage\""},
      {short_binary, "binary STL: its header declares 2 triangles, 184 bytes, and the file has 150 (cut short or corrupt)"},
      {"12345", "binary STL shorter than its 84-byte header (5 bytes)"}};
  expect_file_refusals(dir, ".stl", cases);
  // What STL allows still reads: no endsolid at the end, two solids, signs and exponents, CRLF
  // line ends, a UTF-8 name, and a binary file whose header starts with "solid".
  std::string crlf = "solid W\xc3\xbcrfel\r\n" + facet + "endsolid\r\n";
  for (std::size_t at = 0; (at = crlf.find('\n', at)) != std::string::npos; at += 2)
    if (crlf[at - 1] != '\r') crlf.insert(at, "\r");
  std::string binary = "solid exported as binary";
  binary.resize(80, ' ');
  binary += std::string("\1\0\0\0", 4);
  for (float v : {0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) binary.append(reinterpret_cast<const char*>(&v), 4);
  binary += std::string(2, '\0');
  const std::vector<std::pair<std::string, std::size_t>> fine = {
      {"solid s\n" + facet, 1},
      {good + "solid t\n" + facet + "endsolid t\n", 3},
      {with("vertex 1 0 0", "vertex +1.0e+0 -0 0.0E0"), 2},
      {crlf, 1},
      {binary, 1}};
  for (const auto& [text, faces] : fine) {
    write_text_file(dir + "/good.stl", text);
    EXPECT_EQ(modeling::import_mesh(dir + "/good.stl").mesh.faces.size(), faces) << text;
  }
}

TEST(MeshImport, CoordinatesThatAreNotFiniteOrBeyondAnyModelAreRefused) {
  // Found by the mesh fuzzer: assimp's STL reader passes "nan" and "inf" through.
  const std::string dir = test::temp_dir();
  const std::string stl = "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 VALUE 0\nendloop\nendfacet\nendsolid s\n";
  for (const auto& [value, why] : std::vector<std::pair<std::string, std::string>>{
           {"nan", "has the coordinate nan (a corrupt file?)"}, {"1e20", "beyond 1e15 (a corrupt file?)"}, {"1e300", "has the coordinate inf (a corrupt file?)"}}) {
    std::string text = stl;
    text.replace(text.find("VALUE"), 5, value);
    write_text_file(dir + "/s.stl", text);
    const std::string m = import_refusal(dir + "/s.stl");
    EXPECT_NE(m.find(why), std::string::npos) << value << ": " << m;
  }
  write_text_file(dir + "/s.obj", "v 0 0 0\nv 1 0 0\nv 0 1e300 0\nf 1 2 3\n");
  EXPECT_THROW(modeling::import_mesh(dir + "/s.obj"), Error);
  EXPECT_THROW(modeling::import_mesh(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/mesh/stl_non_finite_coordinate.stl"), Error);
}

// glTF files are walked before assimp reads them (modeling/src/gltf_check.h): assimp 5.2 trusts
// their sizes and indices and reads whatever file a buffer's uri names.
TEST(MeshImport, GltfFilesWithSizesIndicesOrFilesTheyDoNotHaveAreRefused) {
  const std::string dir = test::temp_dir();
  const Mesh box = data::box({-1, -0.5, 0}, {2, 0.5, 0.25});
  const std::string good = gltf_embedded(box);
  write_text_file(dir + "/good.gltf", good);
  EXPECT_EQ(modeling::import_mesh(dir + "/good.gltf").mesh.faces.size(), 12u);
  auto edited = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const std::size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? t : t.replace(at, from.size(), to);
  };
  const std::string uri_start = "\"uri\":\"data:application/octet-stream;base64,";
  const std::size_t u0 = good.find(uri_start), u1 = good.find('"', u0 + uri_start.size());
  std::string outside = good;
  outside.replace(u0, u1 - u0 + 1, "\"uri\":\"/etc/passwd\"");
  std::string cyclic = edited("\"nodes\":[{\"mesh\":0}]", "\"nodes\":[{\"mesh\":0,\"children\":[1]},{\"children\":[0]}]");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {outside, "glTF buffers[0].uri: \"/etc/passwd\" is not a file beside the glTF (absolute, .. or a scheme)"},
      {edited("\"count\":24", "\"count\":2400"), "glTF accessors[0]: 2400 elements of 12 bytes from byte 0 run past its view of 288 bytes"},
      {edited("\"byteLength\":432", "\"byteLength\":4320"), "glTF buffers[0]: holds 432 bytes, fewer than its byteLength 4320"},
      {edited("\"componentType\":5125", "\"componentType\":5126"), "glTF meshes[0].primitives[0].indices: an index accessor must be a SCALAR"},
      {cyclic, "glTF nodes[0]: is its own ancestor (a cycle of children)"},
      {edited("\"mesh\":0", "\"mesh\":3"), "glTF nodes[0].mesh: 3 names none of the 1"}};
  expect_file_refusals(dir, ".gltf", cases);
  // An index past the positions, in the buffer's own bytes.
  Mesh past = box;
  past.faces[3][2] = 99;
  write_text_file(dir + "/past.gltf", gltf_embedded(past));
  const std::string m = import_refusal(dir + "/past.gltf");
  EXPECT_NE(m.find("glTF meshes[0].primitives[0].indices: index 99 (element 11) of 24 positions"), std::string::npos) << m;
}

}  // namespace
}  // namespace mock3d
