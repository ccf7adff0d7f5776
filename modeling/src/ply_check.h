#pragma once
// The structure of a PLY file checked before assimp reads it (mesh_import.cpp). assimp 5.2's PLY
// reader (Debian 12) loops forever on an ASCII body with a token that is not a number, reads past
// its buffers on a binary face that indexes a vertex the file lacks, and sizes its arrays by the
// counts the header declares (docs/reliability.md). So the whole file is walked first: the header
// (a first line "ply", a format, elements with counts, properties of PLY's types, end_header),
// then every value of every element, ASCII or binary: each a number of its type (finite, for
// floats), each list's length at most 65536, every face of 3 vertices or more (assimp's triangulation
// asserts on an empty one) and its vertex indices within the vertex element. Files that do not start with "ply" pass unless named .ply. Errors name the file and
// the header line or the element and value.
#include <string>

namespace mock3d::modeling::detail {

void check_ply_structure(const std::string& path);

}  // namespace mock3d::modeling::detail
