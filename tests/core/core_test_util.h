#pragma once
// Helpers for core's tests: checking one-line Errors, reading files as bytes, hand-made image
// files (PNG chunks, a minimal PSD) for formats or headers OpenImageIO will not write.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <string>
#include <vector>

#include "mock3d/core/error.h"
#include "mock3d/core/image.h"

namespace mock3d::test {

/// Runs `f`, expects a mock3d::Error whose message is one line containing every `part`, and
/// returns the message ("" and a test failure when nothing was thrown).
template <typename F>
std::string expect_error(F&& f, std::initializer_list<std::string> parts) {
  std::string message;
  try {
    f();
    ADD_FAILURE() << "expected a mock3d::Error, nothing was thrown";
    return {};
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
  for (const std::string& p : parts)
    EXPECT_NE(message.find(p), std::string::npos) << "\"" << p << "\" missing in: " << message;
  return message;
}

inline std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

/// Names of the files in `dir` (not recursive), sorted.
inline std::vector<std::string> list_dir(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

inline void put_be(std::vector<std::uint8_t>& b, std::uint64_t x, int bytes) {
  for (int i = bytes - 1; i >= 0; --i) b.push_back(std::uint8_t(x >> (8 * i)));
}

/// CRC-32 (ISO 3309, as PNG uses it) of `data`.
inline std::uint32_t crc32(const std::uint8_t* data, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= data[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

/// Appends a PNG chunk (length, type, data, CRC) to `png`.
inline void append_png_chunk(std::vector<std::uint8_t>& png, const std::string& type,
                             const std::vector<std::uint8_t>& data) {
  put_be(png, data.size(), 4);
  std::vector<std::uint8_t> body(type.begin(), type.end());
  body.insert(body.end(), data.begin(), data.end());
  png.insert(png.end(), body.begin(), body.end());
  put_be(png, crc32(body.data(), body.size()), 4);
}

/// A syntactically valid PNG whose IHDR declares width x height at `bit_depth` bits, colour type
/// `colour_type` (2 = RGB, 6 = RGBA), followed by one tiny IDAT and IEND. Its pixels cannot be
/// decoded (the IDAT is far too short): only its header is meant to be read.
inline std::vector<std::uint8_t> png_with_header(std::uint32_t width, std::uint32_t height, int bit_depth,
                                                 int colour_type) {
  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> ihdr;
  put_be(ihdr, width, 4);
  put_be(ihdr, height, 4);
  ihdr.insert(ihdr.end(), {std::uint8_t(bit_depth), std::uint8_t(colour_type), 0, 0, 0});
  append_png_chunk(png, "IHDR", ihdr);
  append_png_chunk(png, "IDAT", {0x78, 0x9C, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01});  // zlib of nothing
  append_png_chunk(png, "IEND", {});
  return png;
}

/// The chunk types of a PNG file, in order ("IHDR", "sRGB", ...); empty if not a PNG.
inline std::vector<std::string> png_chunk_types(const std::vector<std::uint8_t>& png) {
  std::vector<std::string> types;
  if (png.size() < 8 || png[1] != 'P' || png[2] != 'N' || png[3] != 'G') return types;
  std::size_t at = 8;
  while (at + 8 <= png.size()) {
    const std::size_t len = (std::size_t(png[at]) << 24) | (std::size_t(png[at + 1]) << 16) |
                            (std::size_t(png[at + 2]) << 8) | std::size_t(png[at + 3]);
    types.emplace_back(png.begin() + std::ptrdiff_t(at + 4), png.begin() + std::ptrdiff_t(at + 8));
    at += 12 + len;
  }
  return types;
}

inline std::uint8_t to_u8(float x) {
  return std::uint8_t(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f));
}

/// A minimal 8-bit RGB PSD (Photoshop) file of `image` (3 channels, or 4 with straight alpha;
/// samples in [0, 1]), after Adobe's "Photoshop File Formats Specification", raw (uncompressed)
/// channels throughout. With 3 channels: header, empty sections, the merged image. With 4: one
/// full-canvas layer holding the image, and a merged image that is, as Photoshop writes it,
/// matted against white with its alpha as a 4th channel (layer count -1 says so).
inline std::vector<std::uint8_t> minimal_psd(const Image& image) {
  const int w = image.width, h = image.height;
  const bool alpha = image.channels == 4;
  std::vector<std::uint8_t> b = {'8', 'B', 'P', 'S'};
  put_be(b, 1, 2);  // version
  put_be(b, 0, 6);  // reserved
  put_be(b, std::uint64_t(image.channels), 2);
  put_be(b, std::uint64_t(h), 4);
  put_be(b, std::uint64_t(w), 4);
  put_be(b, 8, 2);  // bits per channel
  put_be(b, 3, 2);  // colour mode: RGB
  put_be(b, 0, 4);  // colour mode data length
  put_be(b, 0, 4);  // image resources length
  if (!alpha) {
    put_be(b, 0, 4);  // layer and mask information length
  } else {
    const std::uint64_t plane = std::uint64_t(w) * std::uint64_t(h);
    std::vector<std::uint8_t> info;  // layer info, after its length
    put_be(info, 0xFFFF, 2);         // layer count -1: the merged image's 4th channel is its alpha
    for (int edge : {0, 0, h, w}) put_be(info, std::uint64_t(edge), 4);  // top, left, bottom, right
    put_be(info, 4, 2);
    for (int id : {0xFFFF, 0, 1, 2}) {  // transparency (-1), R, G, B
      put_be(info, std::uint64_t(id), 2);
      put_be(info, 2 + plane, 4);
    }
    info.insert(info.end(), {'8', 'B', 'I', 'M', 'n', 'o', 'r', 'm', 255, 0, 0, 0});
    put_be(info, 12, 4);  // extra data: no mask, no blending ranges, empty name padded to 4
    put_be(info, 0, 4);
    put_be(info, 0, 4);
    put_be(info, 0, 4);
    for (int c : {3, 0, 1, 2}) {
      put_be(info, 0, 2);  // raw
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) info.push_back(to_u8(image.at(u, v, c)));
    }
    if (info.size() % 2) info.push_back(0);
    put_be(b, 4 + info.size() + 4, 4);  // layer and mask information length
    put_be(b, info.size(), 4);
    b.insert(b.end(), info.begin(), info.end());
    put_be(b, 0, 4);  // global layer mask info length
  }
  put_be(b, 0, 2);  // image data: raw
  for (int c = 0; c < image.channels; ++c)
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const float a = alpha ? image.at(u, v, 3) : 1.0f;
        const float x = image.at(u, v, c);
        b.push_back(to_u8(c == 3 ? x : a * x + (1.0f - a)));  // matted against white
      }
  return b;
}

}  // namespace mock3d::test
