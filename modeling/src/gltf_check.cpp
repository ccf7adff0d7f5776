// check_gltf_structure (gltf_check.h).
#include "gltf_check.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "mock3d/core/error.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace mock3d::modeling::detail {
namespace {

std::uint32_t le32(const std::string& b, std::size_t at) {
  std::uint32_t v = 0;
  for (int k = 3; k >= 0; --k) v = (v << 8) | std::uint8_t(b[at + std::size_t(k)]);
  return v;
}

// The bytes a base64 text decodes to (padding and whitespace ignored); -1 when it is not base64.
std::int64_t base64_length(const std::string& text, std::size_t from, std::vector<std::uint8_t>* out) {
  std::int64_t n = 0;
  std::uint32_t acc = 0;
  int bits = 0;
  for (std::size_t i = from; i < text.size(); ++i) {
    const char c = text[i];
    int v;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+' || c == '-') v = 62;
    else if (c == '/' || c == '_') v = 63;
    else if (c == '=' || c == ' ' || c == '\n' || c == '\r') continue;
    else return -1;
    acc = (acc << 6) | std::uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      if (out) out->push_back(std::uint8_t(acc >> bits));
      ++n;
    }
  }
  return n;
}

class Checker {
 public:
  Checker(const std::string& path, json doc, std::vector<std::uint8_t> bin, bool has_bin)
      : path_(path), doc_(std::move(doc)), bin_(std::move(bin)), has_bin_(has_bin) {}

  void run() {
    if (!doc_.is_object()) refuse("", "the JSON is not an object");
    const json& asset = member("asset");
    if (!asset.is_object() || !asset.contains("version") || !asset["version"].is_string() || asset["version"].get<std::string>().rfind("2", 0) != 0)
      refuse("asset.version", "not a glTF 2 file");
    buffers();
    views();
    accessors();
    meshes();
    nodes();
    scenes();
  }

 private:
  const std::string& path_;
  json doc_;
  std::vector<std::uint8_t> bin_;
  bool has_bin_;
  std::vector<std::vector<std::uint8_t>> data_;  ///< each buffer's bytes (at least byteLength)
  std::vector<std::uint64_t> view_length_, view_offset_, view_buffer_, view_stride_;
  std::vector<std::uint64_t> accessor_count_;

  [[noreturn]] void refuse(const std::string& where, const std::string& what) const {
    fail(path_, "glTF " + (where.empty() ? std::string() : where + ": ") + what);
  }
  const json& member(const char* key) const {
    static const json none;
    return doc_.contains(key) ? doc_[key] : none;
  }
  const json& array(const char* key) const {
    const json& a = member(key);
    if (!a.is_null() && !a.is_array()) refuse(key, "is not an array");
    if (a.is_array() && a.size() > 1'000'000) refuse(key, "more than a million entries");
    return a;
  }
  std::uint64_t whole(const json& o, const char* key, const std::string& where, std::uint64_t fallback, bool required) const {
    if (!o.is_object()) refuse(where, "is not an object");
    if (!o.contains(key)) {
      if (required) refuse(where, std::string("\"") + key + "\" is missing");
      return fallback;
    }
    const json& v = o[key];
    if (!v.is_number_integer() || v.get<std::int64_t>() < 0) refuse(where + "." + key, "is not a whole number");
    return v.get<std::uint64_t>();
  }
  std::uint64_t index(const json& o, const char* key, const std::string& where, std::size_t size, bool required) const {
    const std::uint64_t i = whole(o, key, where, std::uint64_t(-1), required);
    if (i != std::uint64_t(-1) && i >= size) refuse(where + "." + key, std::to_string(i) + " names none of the " + std::to_string(size));
    return i;
  }

  void buffers() {
    const json& list = array("buffers");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "buffers[" + std::to_string(i) + "]";
      const std::uint64_t length = whole(list[i], "byteLength", where, 0, true);
      std::vector<std::uint8_t> bytes;
      if (!list[i].contains("uri")) {
        if (i != 0 || !has_bin_) refuse(where, "has no uri and is not a .glb's BIN chunk");
        bytes = bin_;
      } else {
        if (!list[i]["uri"].is_string()) refuse(where + ".uri", "is not a string");
        const std::string uri = list[i]["uri"].get<std::string>();
        if (uri.rfind("data:", 0) == 0) {
          const std::size_t comma = uri.find(";base64,");
          if (comma == std::string::npos) refuse(where + ".uri", "a data URI that is not base64");
          if (base64_length(uri, comma + 8, &bytes) < 0) refuse(where + ".uri", "base64 data with characters base64 does not have");
        } else {
          const fs::path rel(uri);
          if (rel.is_absolute() || uri.find("..") != std::string::npos || uri.find(':') != std::string::npos)
            refuse(where + ".uri", "\"" + uri + "\" is not a file beside the glTF (absolute, .. or a scheme)");
          const fs::path file = fs::path(path_).parent_path() / rel;
          std::error_code ec;
          if (!fs::is_regular_file(file, ec)) refuse(where + ".uri", "\"" + uri + "\" is not a file beside the glTF");
          if (fs::file_size(file, ec) < length) refuse(where + ".uri", "\"" + uri + "\" is shorter than the byteLength " + std::to_string(length));
          std::ifstream in(file, std::ios::binary);
          bytes.resize(std::size_t(length));
          in.read(reinterpret_cast<char*>(bytes.data()), std::streamsize(length));
        }
      }
      if (bytes.size() < length)
        refuse(where, "holds " + std::to_string(bytes.size()) + " bytes, fewer than its byteLength " + std::to_string(length));
      data_.push_back(std::move(bytes));
    }
  }

  void views() {
    const json& list = array("bufferViews");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "bufferViews[" + std::to_string(i) + "]";
      const std::uint64_t b = index(list[i], "buffer", where, data_.size(), true);
      const std::uint64_t offset = whole(list[i], "byteOffset", where, 0, false);
      const std::uint64_t length = whole(list[i], "byteLength", where, 0, true);
      const std::uint64_t stride = whole(list[i], "byteStride", where, 0, false);
      if (stride != 0 && (stride < 4 || stride > 252)) refuse(where + ".byteStride", "must be 4 to 252");
      if (offset > data_[b].size() || length > data_[b].size() - offset)
        refuse(where, "bytes " + std::to_string(offset) + " + " + std::to_string(length) + " run past its buffer of " + std::to_string(data_[b].size()));
      view_buffer_.push_back(b);
      view_offset_.push_back(offset);
      view_length_.push_back(length);
      view_stride_.push_back(stride);
    }
  }

  static int component_bytes(std::uint64_t type) {
    switch (type) {
      case 5120: case 5121: return 1;
      case 5122: case 5123: return 2;
      case 5125: case 5126: return 4;
      default: return 0;
    }
  }
  static int components(const std::string& t) {
    if (t == "SCALAR") return 1;
    if (t == "VEC2") return 2;
    if (t == "VEC3") return 3;
    if (t == "VEC4" || t == "MAT2") return 4;
    if (t == "MAT3") return 9;
    if (t == "MAT4") return 16;
    return 0;
  }

  void accessors() {
    const json& list = array("accessors");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "accessors[" + std::to_string(i) + "]";
      const json& a = list[i];
      const int cb = component_bytes(whole(a, "componentType", where, 0, true));
      if (cb == 0) refuse(where + ".componentType", "is none glTF defines");
      if (!a.contains("type") || !a["type"].is_string() || components(a["type"].get<std::string>()) == 0)
        refuse(where + ".type", "is not SCALAR, VEC2, VEC3, VEC4, MAT2, MAT3 or MAT4");
      const std::uint64_t element = std::uint64_t(cb) * std::uint64_t(components(a["type"].get<std::string>()));
      const std::uint64_t count = whole(a, "count", where, 0, true);
      if (count == 0) refuse(where + ".count", "must be at least 1");
      if (a.contains("sparse")) refuse(where + ".sparse", "sparse accessors are not read");
      const std::uint64_t v = index(a, "bufferView", where, view_length_.size(), false);
      if (v != std::uint64_t(-1)) {
        const std::uint64_t offset = whole(a, "byteOffset", where, 0, false);
        const std::uint64_t stride = view_stride_[v] ? view_stride_[v] : element;
        if (count > view_length_[v] / std::max<std::uint64_t>(stride, 1) + 1 ||
            offset + (count - 1) * stride + element > view_length_[v])
          refuse(where, std::to_string(count) + " elements of " + std::to_string(element) + " bytes from byte " + std::to_string(offset) +
                            " run past its view of " + std::to_string(view_length_[v]) + " bytes");
      }
      accessor_count_.push_back(count);
    }
  }

  // Checks every value of index accessor `a` (a SCALAR of `cb`-byte unsigned integers in a buffer
  // view, checked by the caller) against the primitive's `positions`.
  void check_indices(const json& a, std::uint64_t count, int cb, std::uint64_t positions, const std::string& where) const {
    const std::uint64_t v = a["bufferView"].get<std::uint64_t>();
    const std::uint64_t stride = view_stride_[v] ? view_stride_[v] : std::uint64_t(cb);
    const std::uint64_t start = view_offset_[v] + whole(a, "byteOffset", where, 0, false);
    const std::vector<std::uint8_t>& d = data_[view_buffer_[v]];
    for (std::uint64_t k = 0; k < count; ++k) {
      std::uint64_t x = 0;
      for (int b = cb - 1; b >= 0; --b) x = (x << 8) | d[start + k * stride + std::uint64_t(b)];
      if (x >= positions)
        refuse(where, "index " + std::to_string(x) + " (element " + std::to_string(k) + ") of " + std::to_string(positions) + " positions");
    }
  }

  void meshes() {
    const json& list = array("meshes");
    const json& acc = array("accessors");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "meshes[" + std::to_string(i) + "]";
      if (!list[i].is_object() || !list[i].contains("primitives") || !list[i]["primitives"].is_array())
        refuse(where, "has no primitives array");
      const json& prims = list[i]["primitives"];
      for (std::size_t p = 0; p < prims.size(); ++p) {
        const std::string at = where + ".primitives[" + std::to_string(p) + "]";
        if (!prims[p].is_object() || !prims[p].contains("attributes") || !prims[p]["attributes"].is_object())
          refuse(at, "has no attributes object");
        std::uint64_t positions = 0;
        for (const auto& [name, value] : prims[p]["attributes"].items()) {
          if (!value.is_number_integer() || value.get<std::int64_t>() < 0 || value.get<std::uint64_t>() >= accessor_count_.size())
            refuse(at + ".attributes." + name, "names no accessor");
          if (name == "POSITION") positions = accessor_count_[value.get<std::size_t>()];
        }
        if (positions == 0) refuse(at + ".attributes", "has no POSITION");
        if (prims[p].contains("mode")) {
          const std::uint64_t mode = whole(prims[p], "mode", at, 4, false);
          if (mode > 6) refuse(at + ".mode", "is none glTF defines (0 to 6)");
        }
        const std::uint64_t ix = index(prims[p], "indices", at, accessor_count_.size(), false);
        if (ix == std::uint64_t(-1)) continue;
        const json& a = acc[ix];
        const std::uint64_t type = a["componentType"].get<std::uint64_t>();
        if (a["type"].get<std::string>() != "SCALAR" || (type != 5121 && type != 5123 && type != 5125))
          refuse(at + ".indices", "an index accessor must be a SCALAR of unsigned bytes, shorts or ints");
        if (!a.contains("bufferView")) continue;  // all zero
        check_indices(a, accessor_count_[ix], component_bytes(type), positions, at + ".indices");
      }
    }
  }

  void nodes() {
    const json& list = array("nodes");
    const std::size_t meshes = array("meshes").size();
    std::vector<std::vector<std::uint64_t>> children(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "nodes[" + std::to_string(i) + "]";
      index(list[i], "mesh", where, meshes, false);
      if (list[i].contains("children")) {
        const json& c = list[i]["children"];
        if (!c.is_array()) refuse(where + ".children", "is not an array");
        for (const json& k : c) {
          if (!k.is_number_integer() || k.get<std::int64_t>() < 0 || k.get<std::uint64_t>() >= list.size())
            refuse(where + ".children", "names a node the file does not have");
          children[i].push_back(k.get<std::uint64_t>());
        }
      }
      for (const char* m : {"matrix", "translation", "rotation", "scale"})
        if (list[i].contains(m)) {
          const json& v = list[i][m];
          if (!v.is_array()) refuse(where + "." + m, "is not an array");
          for (const json& x : v)
            if (!x.is_number()) refuse(where + "." + m, "holds a value that is not a number");
        }
    }
    // No node may be its own ancestor: depth-first, iteratively (0 unseen, 1 on the path, 2 done).
    std::vector<int> state(list.size(), 0);
    for (std::size_t root = 0; root < list.size(); ++root) {
      if (state[root]) continue;
      std::vector<std::pair<std::size_t, std::size_t>> stack{{root, 0}};
      state[root] = 1;
      while (!stack.empty()) {
        auto& [n, next] = stack.back();
        if (next < children[n].size()) {
          const std::size_t c = children[n][next++];
          if (state[c] == 1) refuse("nodes[" + std::to_string(c) + "]", "is its own ancestor (a cycle of children)");
          if (state[c] == 0) {
            state[c] = 1;
            stack.push_back({c, 0});
          }
        } else {
          state[n] = 2;
          stack.pop_back();
        }
      }
    }
  }

  void scenes() {
    const json& list = array("scenes");
    const std::size_t nodes = array("nodes").size();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "scenes[" + std::to_string(i) + "]";
      if (!list[i].is_object()) refuse(where, "is not an object");
      if (!list[i].contains("nodes")) continue;
      if (!list[i]["nodes"].is_array()) refuse(where + ".nodes", "is not an array");
      for (const json& k : list[i]["nodes"])
        if (!k.is_number_integer() || k.get<std::int64_t>() < 0 || k.get<std::uint64_t>() >= nodes)
          refuse(where + ".nodes", "names a node the file does not have");
    }
    if (doc_.contains("scene")) index(doc_, "scene", "", list.size(), false);
  }
};

}  // namespace

void check_gltf_structure(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  std::error_code ec;
  std::string bytes(std::size_t(fs::file_size(path, ec)), '\0');
  std::ifstream in(path, std::ios::binary);
  if (ec || !in.read(bytes.data(), std::streamsize(bytes.size()))) fail(path, "cannot read the file");
  const bool glb = bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0;
  if (!glb && ext != ".gltf" && ext != ".glb") return;
  std::string text;
  std::vector<std::uint8_t> bin;
  bool has_bin = false;
  if (glb || ext == ".glb") {
    if (bytes.size() < 20 || !glb) fail(path, "glTF binary: shorter than its header, or no \"glTF\" magic");
    if (le32(bytes, 4) != 2) fail(path, "glTF binary: version " + std::to_string(le32(bytes, 4)) + " (2 is read)");
    if (le32(bytes, 8) != bytes.size())
      fail(path, "glTF binary: the header says " + std::to_string(le32(bytes, 8)) + " bytes, the file has " + std::to_string(bytes.size()));
    std::size_t at = 12;
    for (int chunk = 0; at < bytes.size(); ++chunk) {
      if (bytes.size() - at < 8) fail(path, "glTF binary: a chunk header cut short at byte " + std::to_string(at));
      const std::uint32_t length = le32(bytes, at), type = le32(bytes, at + 4);
      if (length > bytes.size() - at - 8) fail(path, "glTF binary: chunk " + std::to_string(chunk) + " runs past the file");
      if (chunk == 0 && type != 0x4e4f534a) fail(path, "glTF binary: the first chunk is not JSON");
      if (chunk == 0) text = bytes.substr(at + 8, length);
      if (chunk == 1 && type == 0x004e4942) {
        bin.assign(bytes.begin() + std::ptrdiff_t(at + 8), bytes.begin() + std::ptrdiff_t(at + 8 + length));
        has_bin = true;
      }
      at += 8 + std::size_t(length);
    }
    if (text.empty()) fail(path, "glTF binary without its JSON chunk");
  } else {
    text = bytes;
  }
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {
    std::string what = e.what();
    const std::size_t close = what.find("] ");
    fail(path, "glTF: not valid JSON: " + (close == std::string::npos ? what : what.substr(close + 2)));
  }
  Checker(path, std::move(doc), std::move(bin), has_bin).run();
}

}  // namespace mock3d::modeling::detail
