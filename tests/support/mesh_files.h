#pragma once
// Mesh files written byte by byte from the formats' specifications (PLY, STL, glTF 2.0), for the
// import tests and the mesh fuzzer's seeds (tests/fuzz/make_seeds.cpp): independent of assimp and
// of mock3d's own OBJ writer.
#include <cstdint>
#include <string>

#include <glm/glm.hpp>

#include "mock3d/core/mesh.h"

namespace mock3d::test {

template <class T>
void append_bytes(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

inline std::string ply_header(const Mesh& m, const char* format) {
  return std::string("ply\nformat ") + format + " 1.0\nelement vertex " + std::to_string(m.positions.size()) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(m.faces.size()) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

inline std::string ply_ascii(const Mesh& m) {
  std::string s = ply_header(m, "ascii");
  for (const auto& p : m.positions) s += std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
  for (const auto& f : m.faces) s += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  return s;
}

/// Little-endian on the machines mock3d builds for (x86-64, arm64).
inline std::string ply_binary(const Mesh& m) {
  std::string s = ply_header(m, "binary_little_endian");
  for (const auto& p : m.positions) append_bytes(s, float(p.x)), append_bytes(s, float(p.y)), append_bytes(s, float(p.z));
  for (const auto& f : m.faces)
    append_bytes(s, std::uint8_t(3)), append_bytes(s, std::int32_t(f[0])), append_bytes(s, std::int32_t(f[1])),
        append_bytes(s, std::int32_t(f[2]));
  return s;
}

inline std::string stl_ascii(const Mesh& m) {
  std::string s = "solid generated\n";
  for (std::size_t i = 0; i < m.faces.size(); ++i) {
    const glm::dvec3 n = face_normal(m, i);
    s += "facet normal " + std::to_string(n.x) + " " + std::to_string(n.y) + " " + std::to_string(n.z) + "\nouter loop\n";
    for (std::uint32_t k : m.faces[i])
      s += "vertex " + std::to_string(m.positions[k].x) + " " + std::to_string(m.positions[k].y) + " " +
           std::to_string(m.positions[k].z) + "\n";
    s += "endloop\nendfacet\n";
  }
  return s + "endsolid generated\n";
}

/// An 80-byte header, the triangle count, then per triangle its normal, corners and 2 spare bytes.
inline std::string stl_binary(const Mesh& m) {
  std::string s(80, ' ');
  append_bytes(s, std::uint32_t(m.faces.size()));
  for (std::size_t i = 0; i < m.faces.size(); ++i) {
    const glm::dvec3 n = face_normal(m, i);
    append_bytes(s, float(n.x)), append_bytes(s, float(n.y)), append_bytes(s, float(n.z));
    for (std::uint32_t k : m.faces[i])
      append_bytes(s, float(m.positions[k].x)), append_bytes(s, float(m.positions[k].y)), append_bytes(s, float(m.positions[k].z));
    append_bytes(s, std::uint16_t(0));
  }
  return s;
}

inline std::string base64(const std::string& bytes) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    unsigned v = unsigned(std::uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) v |= unsigned(std::uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) v |= std::uint8_t(bytes[i + 2]);
    out += t[v >> 18];
    out += t[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? t[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? t[v & 63] : '=';
  }
  return out;
}

/// glTF 2.0 JSON for `m`: positions (float) then indices (uint32) in one buffer, which `buffer`
/// receives; embedded as a data URI, or (`embedded` false) left without a uri, as a .glb's BIN chunk.
inline std::string gltf_json(const Mesh& m, std::string& buffer, bool embedded) {
  buffer.clear();
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const auto& p : m.positions) {
    append_bytes(buffer, float(p.x)), append_bytes(buffer, float(p.y)), append_bytes(buffer, float(p.z));
    lo = glm::min(lo, glm::vec3(p));
    hi = glm::max(hi, glm::vec3(p));
  }
  const std::size_t index_offset = buffer.size();
  for (const auto& f : m.faces) append_bytes(buffer, f[0]), append_bytes(buffer, f[1]), append_bytes(buffer, f[2]);
  auto num = [](double x) { return std::to_string(x); };
  const std::string uri = embedded ? ",\"uri\":\"data:application/octet-stream;base64," + base64(buffer) + "\"" : "";
  return std::string("{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],") +
         "\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":0},\"indices\":1}]}]," + "\"buffers\":[{\"byteLength\":" +
         std::to_string(buffer.size()) + uri + "}]," + "\"bufferViews\":[{\"buffer\":0,\"byteOffset\":0,\"byteLength\":" +
         std::to_string(index_offset) + "},{\"buffer\":0,\"byteOffset\":" + std::to_string(index_offset) + ",\"byteLength\":" +
         std::to_string(buffer.size() - index_offset) + "}]," + "\"accessors\":[{\"bufferView\":0,\"componentType\":5126,\"count\":" +
         std::to_string(m.positions.size()) + ",\"type\":\"VEC3\",\"min\":[" + num(lo.x) + "," + num(lo.y) + "," + num(lo.z) +
         "],\"max\":[" + num(hi.x) + "," + num(hi.y) + "," + num(hi.z) + "]}," +
         "{\"bufferView\":1,\"componentType\":5125,\"count\":" + std::to_string(m.faces.size() * 3) + ",\"type\":\"SCALAR\"}]}";
}

/// A .gltf file with its buffer embedded.
inline std::string gltf_embedded(const Mesh& m) {
  std::string buffer;
  return gltf_json(m, buffer, true);
}

/// A .glb: the 12-byte header, the JSON chunk and the BIN chunk, each padded to 4 bytes.
inline std::string glb(const Mesh& m) {
  std::string buffer;
  std::string json = gltf_json(m, buffer, false);
  while (json.size() % 4) json += ' ';
  while (buffer.size() % 4) buffer += '\0';
  std::string s = "glTF";
  append_bytes(s, std::uint32_t(2));
  append_bytes(s, std::uint32_t(12 + 8 + json.size() + 8 + buffer.size()));
  append_bytes(s, std::uint32_t(json.size()));
  s += "JSON" + json;
  append_bytes(s, std::uint32_t(buffer.size()));
  s += std::string("BIN\0", 4) + buffer;
  return s;
}

}  // namespace mock3d::test
