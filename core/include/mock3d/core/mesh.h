#pragma once
// mock3d::Mesh — a plain indexed triangle mesh, and the geometry a baker needs before it
// rasterises one: bounds, clean-up, per-corner normals, rotations and the fit into the unit cube.
//
// Conventions (docs/baking.md): a mesh file is read Y up (OBJ, glTF, FBX as exported by Blender's
// defaults), with its +Z facing the viewer; scene space is x right, y up, z toward the viewer and
// the camera looks along -z. After fit_to_unit_cube() a mesh lies in the bake frame
// x in [0, W/S], y in [0, H/S], z in [0, 1] (S = max(W, H)); z = 0 is the back of the cube.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace mock3d {

struct Mesh {
  std::vector<glm::dvec3> positions;
  /// Per-vertex shading normals, one per position, or empty (then face normals are used).
  /// Their sign does not matter to the bakers: each corner is oriented like its face's winding.
  std::vector<glm::dvec3> normals;
  /// Triangles as indices into positions. The winding (counter-clockwise seen from outside for
  /// a well-made mesh) is not trusted either: bakers orient every face toward the viewer.
  std::vector<std::array<std::uint32_t, 3>> faces;

  bool empty() const { return faces.empty(); }
};

/// Axis-aligned bounds of the vertices that faces use (unused vertices do not count).
struct MeshBounds {
  glm::dvec3 min{0.0}, max{0.0};
  bool valid = false;  ///< false for a mesh without faces
  glm::dvec3 size() const { return max - min; }
  glm::dvec3 centre() const { return 0.5 * (min + max); }
};
MeshBounds mesh_bounds(const Mesh& mesh);

/// Removes faces with an index out of range, a repeated index, a non-finite vertex or zero area
/// (|cross| <= 1e-14 |longest edge|^2). Returns how many were removed. Shared, duplicated and
/// non-manifold faces are kept: the bakers do not need a manifold.
std::size_t remove_degenerate_faces(Mesh& mesh);

/// Unit normal of face `f` from its winding (right-hand rule), (0, 0, 0) for a degenerate face.
glm::dvec3 face_normal(const Mesh& mesh, std::size_t f);

/// The shading normal of each face corner, corner k of face f at index 3 f + k: the vertex normal,
/// negated where it points against the face's winding normal, or the face normal where the mesh
/// has no normals or the vertex normal is zero or non-finite. Unit length (zero for degenerate faces).
std::vector<glm::dvec3> oriented_corner_normals(const Mesh& mesh);

/// p' = linear p + offset for every vertex; normals by the inverse transpose, renormalised.
void transform_mesh(Mesh& mesh, const glm::dmat3& linear, const glm::dvec3& offset);

/// Right-handed rotation by `degrees` about scene axis 'x', 'y' or 'z' (positive turns y toward
/// z about x, z toward x about y, x toward y about z). Error for another axis.
glm::dmat3 axis_rotation(char axis, double degrees);

/// The up axis a mesh file was authored with. ZUp maps (x, y, z) to (x, z, -y): the file's +Z
/// becomes image-up and its -Y (Blender's front) faces the viewer.
enum class UpAxis { Y, Z };
glm::dmat3 up_axis_to_y(UpAxis up);

/// The bake frame of a W x H output: x in [0, W/S], y in [0, H/S], z in [0, 1] (scene units).
struct BakeFrame {
  int width = 512, height = 512;
  double margin = 0.05;  ///< scene units kept free on every side of the frame (and of z)
};

/// A uniform scale and an offset, p' = scale p + offset.
struct MeshFit {
  double scale = 1.0;
  glm::dvec3 offset{0.0};
  glm::dvec3 apply(const glm::dvec3& p) const { return scale * p + offset; }
};

/// The fit that scales `bounds` uniformly (aspect kept) to the largest size that leaves `margin`
/// free in x, y and z of `frame`, centred in all three axes. Axes where the bounds are flat do not
/// limit the scale. Error ("mesh has no extent") when all three are flat or bounds are invalid.
MeshFit fit_to_unit_cube(const MeshBounds& bounds, const BakeFrame& frame);

/// Applies `fit` to every vertex (normals unchanged: the scale is uniform).
void apply_fit(Mesh& mesh, const MeshFit& fit);

/// Appends `other` to `mesh` (indices shifted). Normals are kept only if both have them.
void append_mesh(Mesh& mesh, const Mesh& other);

/// The mesh as Wavefront OBJ text (v, vn when there are normals, f with 1-based indices).
std::string mesh_to_obj(const Mesh& mesh);

}  // namespace mock3d
