#pragma once
// The structure of a glTF 2.0 file (.gltf JSON, or .glb binary) checked before assimp reads it
// (mesh_import.cpp). assimp 5.2 (Debian 12) trusts the sizes and indices a glTF declares, and
// reads whatever file a buffer's uri names (docs/reliability.md). Checked here: a .glb's header
// and chunks; the JSON; every buffer's data (an embedded data: URI decoded to at least its
// byteLength, or a relative file beside the glTF, no "..", that is a regular file of at least
// byteLength; the .glb's own BIN chunk); every buffer view within its buffer; every accessor's
// type and component type, and its elements within its view; every mesh primitive's accessors
// and index values within the positions; every node's mesh and children, without cycles (a
// cyclic node graph would recurse forever); every scene's nodes. Files that are neither pass.
// Errors name the file and the JSON path.
#include <string>

namespace mock3d::modeling::detail {

void check_gltf_structure(const std::string& path);

}  // namespace mock3d::modeling::detail
