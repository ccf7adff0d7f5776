#pragma once
// A minimal Photoshop document writer (the layered examples and the tests), written from Adobe's file format
// specification: RGB(A) layers with raw (uncompressed) channel data, big-endian throughout.
// 8-bit documents keep their layer records in the "Layer and Mask Information" section; 16- and
// 32-bit documents store them as Photoshop does, in an "Lr16" / "Lr32" additional layer block.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace mock3d::data {

struct PsdLayer {
  std::string name;
  int left = 0, top = 0, width = 0, height = 0;
  std::vector<float> rgba;  ///< width * height * 4 in [0, 1]
};

class PsdBytes {
 public:
  std::vector<std::uint8_t> b;
  void u8(std::uint32_t v) { b.push_back(std::uint8_t(v)); }
  void u16(std::uint32_t v) { u8(v >> 8), u8(v); }
  void u32(std::uint32_t v) { u16(v >> 16), u16(v & 0xffff); }
  void text(const char* s) { b.insert(b.end(), s, s + std::strlen(s)); }
  void bytes(const std::vector<std::uint8_t>& o) { b.insert(b.end(), o.begin(), o.end()); }
  void sample(float x, int depth) {
    x = x < 0 ? 0 : (x > 1 ? 1 : x);
    if (depth == 8) u8(std::uint32_t(x * 255.0f + 0.5f));
    else if (depth == 16) u16(std::uint32_t(x * 65535.0f + 0.5f));
    else {
      std::uint32_t bits;
      std::memcpy(&bits, &x, 4);
      u32(bits);
    }
  }
};

/// Writes `layers` (bottom first) and a merged image of width x height (the layers composited with
/// "normal" over transparency, as straight RGBA) to `path` at `depth` 8, 16 or 32 bits.
inline void write_psd(const std::string& path, int width, int height, const std::vector<PsdLayer>& layers,
                      const std::vector<float>& merged_rgba, int depth = 8) {
  const int bps = depth / 8;
  PsdBytes f;
  f.text("8BPS");
  f.u16(1);
  for (int i = 0; i < 6; ++i) f.u8(0);
  f.u16(4);  // channels of the merged image: RGBA
  f.u32(std::uint32_t(height));
  f.u32(std::uint32_t(width));
  f.u16(std::uint32_t(depth));
  f.u16(3);  // RGB colour mode
  f.u32(0);  // colour mode data
  f.u32(0);  // image resources

  // Layer info: the count, the records, then each layer's channel data.
  PsdBytes info;
  info.u16(std::uint32_t(std::int16_t(-int(layers.size()))) & 0xffff);  // negative: merged alpha is transparency
  const int ids[4] = {-1, 0, 1, 2};  // alpha, red, green, blue
  for (const PsdLayer& l : layers) {
    info.u32(std::uint32_t(l.top));
    info.u32(std::uint32_t(l.left));
    info.u32(std::uint32_t(l.top + l.height));
    info.u32(std::uint32_t(l.left + l.width));
    info.u16(4);
    for (int id : ids) {
      info.u16(std::uint32_t(std::int16_t(id)) & 0xffff);
      info.u32(std::uint32_t(2 + l.width * l.height * bps));
    }
    info.text("8BIM");
    info.text("norm");
    info.u8(255);  // opacity
    info.u8(0);    // clipping
    info.u8(0);    // flags
    info.u8(0);    // filler
    PsdBytes extra;
    extra.u32(0);  // layer mask data
    extra.u32(0);  // blending ranges
    std::size_t n = l.name.size() > 255 ? 255 : l.name.size();
    extra.u8(std::uint32_t(n));
    for (std::size_t i = 0; i < n; ++i) extra.u8(std::uint8_t(l.name[i]));
    while ((n + 1) % 4) extra.u8(0), ++n;  // Pascal string padded to a multiple of 4
    info.u32(std::uint32_t(extra.b.size()));
    info.bytes(extra.b);
  }
  for (const PsdLayer& l : layers)
    for (int id : ids) {
      const int c = id < 0 ? 3 : id;
      info.u16(0);  // raw
      for (int p = 0; p < l.width * l.height; ++p) info.sample(l.rgba[std::size_t(p) * 4 + std::size_t(c)], depth);
    }
  if (info.b.size() % 2) info.u8(0);
  if (depth != 8)
    while (info.b.size() % 4) info.u8(0);  // additional layer blocks are padded to 4 bytes

  PsdBytes section;
  if (depth == 8) {
    section.u32(std::uint32_t(info.b.size()));
    section.bytes(info.b);
    section.u32(0);  // global layer mask info
  } else {
    section.u32(0);  // no layer info here: it follows in the additional block
    section.u32(0);  // global layer mask info
    section.text("8BIM");
    section.text(depth == 16 ? "Lr16" : "Lr32");
    section.u32(std::uint32_t(info.b.size()));
    section.bytes(info.b);
  }
  f.u32(std::uint32_t(section.b.size()));
  f.bytes(section.b);

  // The merged image, planar: R, G, B, A.
  f.u16(0);
  for (int c = 0; c < 4; ++c)
    for (int p = 0; p < width * height; ++p) f.sample(merged_rgba[std::size_t(p) * 4 + std::size_t(c)], depth);

  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(f.b.data()), std::streamsize(f.b.size()));
}

}  // namespace mock3d::data
