#pragma once
// mock3d's own Wavefront OBJ reader (mesh_import.cpp uses it for .obj files): one pass over the
// file in memory, numbers by std::from_chars, vertices welded by their (position, normal) index
// pairs, polygons fan-triangulated, points and lines dropped. Corners the file gives no normal get
// one as assimp's GenSmoothNormals makes it: the mean of the unit normals of the faces at the same
// position (by value, so a seam of repeated vertices stays smooth) within the crease angle of the
// corner's own face.
#include <string>
#include <string_view>

#include "mock3d/modeling/mesh_import.h"

namespace mock3d::modeling::detail {

/// Reads the OBJ text `text` of the file `path` (named in errors, with the line).
ImportedMesh read_obj(std::string_view text, const std::string& path, const MeshImportOptions& options);

}  // namespace mock3d::modeling::detail
