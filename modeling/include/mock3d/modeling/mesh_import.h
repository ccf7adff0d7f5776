#pragma once
// Reading 3D meshes for baking (SPEC §9): OBJ by mock3d's own reader, PLY, STL, glTF 2 (.gltf/.glb),
// FBX, COLLADA, 3DS and the other formats assimp reads through assimp. Every sub-mesh of the file is merged into one
// mesh with its node transform applied; polygons are triangulated; points and lines are dropped;
// degenerate faces are removed; duplicated and non-manifold faces are kept (bakers do not care).
// Coordinates are returned as stored (the file's own units and up axis; see mesh.h for
// up_axis_to_y and fit_to_unit_cube, which come next).
#include <cstddef>
#include <string>

#include "mock3d/core/mesh.h"

namespace mock3d::modeling {

struct MeshImportOptions {
  /// Where the file has no normals, smooth vertex normals are generated across edges whose faces
  /// meet at less than this angle (degrees); sharper edges stay creased (a box keeps flat faces).
  double crease_degrees = 60.0;
  std::size_t max_faces = 50'000'000;  ///< larger files are refused before baking
  /// .obj files are read by mock3d's own reader (obj_reader.h: ~16x faster than assimp's import
  /// and post-processing); true reads them through assimp like the other formats (for comparison).
  bool obj_through_assimp = false;
};

struct ImportedMesh {
  Mesh mesh;
  std::size_t submeshes = 0;            ///< triangle sub-meshes merged
  std::size_t degenerate_removed = 0;   ///< faces dropped by remove_degenerate_faces
  /// OBJ: true when the file gives every corner its normal. Other formats (assimp): true when the
  /// meshes carry normals after import, generated ones included.
  bool file_normals = false;
};

/// Reads `path`. Errors name the file: missing, unreadable or of an unknown format (assimp's
/// reason), without any triangle (empty, only points or lines), or over max_faces.
ImportedMesh import_mesh(const std::string& path, const MeshImportOptions& options = {});

/// The file extensions assimp reads here, e.g. "*.3ds;*.obj;...".
std::string mesh_import_extensions();

}  // namespace mock3d::modeling
