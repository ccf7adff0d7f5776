#include "mock3d/modeling/mesh_import.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "mock3d/core/error.h"
#include "large_buffer.h"
#include "obj_reader.h"
#include "gltf_check.h"
#include "ply_check.h"
#include "stl_check.h"

namespace mock3d::modeling {
namespace {

constexpr unsigned kImportFlags = aiProcess_Triangulate | aiProcess_PreTransformVertices |
                                  aiProcess_JoinIdenticalVertices | aiProcess_GenSmoothNormals |
                                  aiProcess_SortByPType | aiProcess_ValidateDataStructure;

// Appends the triangles of one assimp mesh; returns whether it carried normals.
bool append_triangles(const aiMesh& in, Mesh& out) {
  const auto base = std::uint32_t(out.positions.size());
  const bool normals = in.HasNormals();
  for (unsigned i = 0; i < in.mNumVertices; ++i) {
    const aiVector3D& p = in.mVertices[i];
    out.positions.emplace_back(p.x, p.y, p.z);
    if (normals) {
      const aiVector3D& n = in.mNormals[i];
      out.normals.emplace_back(n.x, n.y, n.z);
    } else {
      out.normals.emplace_back(0.0, 0.0, 0.0);  // oriented_corner_normals falls back to the face normal
    }
  }
  for (unsigned f = 0; f < in.mNumFaces; ++f) {
    const aiFace& face = in.mFaces[f];
    if (face.mNumIndices != 3) continue;  // points and lines (SortByPType keeps them apart)
    out.faces.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
  }
  return normals;
}

bool is_obj(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".obj";
}

/// Coordinates past this are no model's (a corrupt file's 1e300): refused, since a bake frame
/// fitted around them would overflow.
constexpr double kMaxCoordinate = 1e15;

// The coordinates a file gave (its own reader's or assimp's) must be finite and within
// kMaxCoordinate; normals that are not finite are dropped (the bakers then use face normals).
void check_coordinates(ImportedMesh& in, const std::string& path) {
  for (std::size_t i = 0; i < in.mesh.positions.size(); ++i) {
    const glm::dvec3& p = in.mesh.positions[i];
    for (int a = 0; a < 3; ++a)
      if (!(std::abs(p[a]) <= kMaxCoordinate))
        fail(path, "vertex " + std::to_string(i + 1) + " has the coordinate " + std::to_string(p[a]) +
                       (std::isfinite(p[a]) ? ", beyond 1e15 (a corrupt file?)" : " (a corrupt file?)"));
  }
  for (const glm::dvec3& n : in.mesh.normals)
    if (!(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z))) {
      in.mesh.normals.clear();
      in.file_normals = false;
      break;
    }
}

}  // namespace

ImportedMesh import_mesh(const std::string& path, const MeshImportOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a folder, not a mesh file");
  if (std::filesystem::file_size(path, ec) == 0) fail(path, "empty file (no mesh in it)");
  if (!(options.crease_degrees >= 0.0 && options.crease_degrees <= 175.0))
    fail(path, "crease angle must be in [0, 175] degrees");

  if (is_obj(path) && !options.obj_through_assimp) {
    // Our own reader: assimp's OBJ import and post-processing cost ~16x the bake of the mesh.
    std::ifstream in(path, std::ios::binary);
    detail::Buffer<char> text(std::size_t(std::filesystem::file_size(path, ec)));
    if (ec || !in.read(text.data(), std::streamsize(text.size()))) fail(path, "cannot read the file");
    ImportedMesh result = detail::read_obj(std::string_view(text.data(), text.size()), path, options);
    check_coordinates(result, path);
    result.degenerate_removed = remove_degenerate_faces(result.mesh);
    if (result.mesh.faces.empty()) fail(path, "every triangle in it is degenerate (zero area)");
    return result;
  }

  detail::check_ply_structure(path);  // by content: assimp picks PLY by the file's first bytes too
  detail::check_gltf_structure(path);
  detail::check_stl_structure(path);
  Assimp::Importer importer;
  importer.SetPropertyFloat(AI_CONFIG_PP_GSN_MAX_SMOOTHING_ANGLE, float(options.crease_degrees));
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(path, kImportFlags);
  if (!scene) {
    std::string why = importer.GetErrorString();
    while (!why.empty() && (why.back() == '\n' || why.back() == '\r')) why.pop_back();
    if (why.find("contains no faces") != std::string::npos) fail(path, "contains no triangles (only points or lines)");
    const bool format = why.find("suitable reader") != std::string::npos;
    fail(path, "cannot read it as a mesh (" + (why.empty() ? std::string("unknown reason") : why) + ")" +
                   (format ? "; readable formats: " + mesh_import_extensions() : std::string()));
  }

  ImportedMesh result;
  result.file_normals = true;
  std::size_t total = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    if (!mesh || !(mesh->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    total += mesh->mNumFaces;
    if (total > options.max_faces)
      fail(path, "has more than " + std::to_string(options.max_faces) + " faces; decimate it before baking");
    result.file_normals = append_triangles(*mesh, result.mesh) && result.file_normals;
    ++result.submeshes;
  }
  if (result.submeshes == 0) result.file_normals = false;
  check_coordinates(result, path);
  result.degenerate_removed = remove_degenerate_faces(result.mesh);
  if (result.mesh.faces.empty())
    fail(path, result.degenerate_removed > 0 ? "every triangle in it is degenerate (zero area)"
                                             : "contains no triangles (empty, or only points and lines)");
  return result;
}

std::string mesh_import_extensions() {
  Assimp::Importer importer;
  std::string list;
  importer.GetExtensionList(list);
  return list;
}

}  // namespace mock3d::modeling
