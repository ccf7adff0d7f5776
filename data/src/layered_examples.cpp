#include "mock3d/data/layered_examples.h"

#include <algorithm>
#include <filesystem>

#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/openraster.h"
#include "mock3d/core/zip_archive.h"
#include "mock3d/data/examples.h"
#include "mock3d/data/psd_file.h"

namespace fs = std::filesystem;

namespace mock3d::data {
namespace {

constexpr int kW = 320, kH = 256;

struct Painted {
  std::string name;   // "apple.shape", ...
  std::string group;  // in the OpenRaster file: the group it sits in ("" for none)
  std::string short_name;
  bool visible = true;
  int x = 0, y = 0;
  Image image;        // cropped to what it covers
};

// The bounding box of alpha > 0 (channel 3) of a canvas-sized RGBA image.
std::array<int, 4> coverage_box(const Image& img) {
  int x0 = img.width, y0 = img.height, x1 = -1, y1 = -1;
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u)
      if (img.at(u, v, 3) > 0.0f) x0 = std::min(x0, u), y0 = std::min(y0, v), x1 = std::max(x1, u), y1 = std::max(y1, v);
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

Image crop(const Image& img, const std::array<int, 4>& r) {
  Image out(r[2], r[3], img.channels, 0.0f, img.encoding);
  for (int v = 0; v < r[3]; ++v)
    for (int u = 0; u < r[2]; ++u)
      for (int c = 0; c < img.channels; ++c) out.at(u, v, c) = img.at(r[0] + u, r[1] + v, c);
  return out;
}

// Colour painted inside a silhouette: the wash where the shape's alpha is, transparent elsewhere.
Image inside(Image colour, const Image& shape) {
  for (int v = 0; v < colour.height; ++v)
    for (int u = 0; u < colour.width; ++u) colour.at(u, v, 3) = shape.at(u, v, 3);
  return colour;
}

// Straight-alpha "over" of a cropped layer onto a canvas-sized RGBA image.
void over(Image& canvas, const Painted& p) {
  for (int v = 0; v < p.image.height; ++v)
    for (int u = 0; u < p.image.width; ++u) {
      const int cu = p.x + u, cv = p.y + v;
      if (cu < 0 || cv < 0 || cu >= canvas.width || cv >= canvas.height) continue;
      const float a = p.image.at(u, v, 3), b = canvas.at(cu, cv, 3);
      const float out = a + b * (1.0f - a);
      for (int c = 0; c < 3; ++c)
        canvas.at(cu, cv, c) = out > 0 ? (p.image.at(u, v, c) * a + canvas.at(cu, cv, c) * b * (1.0f - a)) / out : 0.0f;
      canvas.at(cu, cv, 3) = out;
    }
}

std::vector<Painted> paint_still_life() {
  std::vector<Painted> layers;  // bottom first
  auto add = [&](const std::string& name, const std::string& group, const std::string& short_name, bool visible,
                 const Image& canvas_sized) {
    const std::array<int, 4> r = coverage_box(canvas_sized);
    layers.push_back({name, group, short_name, visible, r[0], r[1], crop(canvas_sized, r)});
  };
  Image bg = background_image(kW, kH);
  layers.push_back({"background", "", "background", true, 0, 0, bg});

  const Image bottle_shape = rasterise_shape(bottle(), kW, kH, {0.66, 0.4}, 2);
  const float bottle_dark[3] = {0.10f, 0.22f, 0.12f}, bottle_dark2[3] = {0.16f, 0.30f, 0.14f};
  const float bottle_light[3] = {0.78f, 0.86f, 0.42f}, bottle_light2[3] = {0.92f, 0.95f, 0.60f};
  add("bottle.shape", "bottle", "shape", false, bottle_shape);
  add("bottle.dark", "bottle", "dark", true, inside(painted_image(kW, kH, bottle_dark, bottle_dark2, 11u), bottle_shape));
  add("bottle.light", "bottle", "light", false, inside(painted_image(kW, kH, bottle_light, bottle_light2, 12u), bottle_shape));

  const Image apple = rasterise_shape(sphere(0.14), kW, kH, {0.34, 0.3}, 2);
  const float apple_dark[3] = {0.28f, 0.03f, 0.05f}, apple_dark2[3] = {0.40f, 0.06f, 0.08f};
  const float apple_light[3] = {0.95f, 0.35f, 0.28f}, apple_light2[3] = {1.0f, 0.62f, 0.45f};
  add("apple.shape", "", "apple.shape", false, apple);
  add("apple.dark", "", "apple.dark", true, inside(painted_image(kW, kH, apple_dark, apple_dark2, 21u), apple));
  add("apple.light", "", "apple.light", false, inside(painted_image(kW, kH, apple_light, apple_light2, 22u), apple));

  // A pencil sketch on top that belongs to no scene layer (import leaves it out and says so).
  Image sketch(kW, kH, 4, 0.0f, Encoding::SRGB);
  for (int u = 20; u < 300; ++u) sketch.at(u, 236, 3) = 0.6f;
  add("sketch", "", "sketch", false, sketch);
  return layers;
}

Image merged_of(const std::vector<Painted>& layers) {
  Image canvas(kW, kH, 4, 0.0f, Encoding::SRGB);
  for (const Painted& p : layers)
    if (p.visible) over(canvas, p);
  return canvas;
}

// The OpenRaster file the way Krita writes it: mimetype, stack.xml, data/layerN.png, the thumbnail
// and the merged image; the bottle's layers inside a group named "bottle".
void write_ora(const std::string& path, const std::vector<Painted>& layers, const Image& merged) {
  std::string xml = "<?xml version='1.0' encoding='UTF-8'?>\n<image w=\"" + std::to_string(kW) + "\" h=\"" + std::to_string(kH) +
                    "\" xres=\"300\" yres=\"300\" version=\"0.0.5\">\n <stack>\n";
  ZipWriter zip;
  zip.add("mimetype", std::vector<std::uint8_t>(kOraMimetype, kOraMimetype + std::string(kOraMimetype).size()), false);
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> pngs;
  std::string open_group;
  for (std::size_t k = layers.size(); k-- > 0;) {  // top first
    const Painted& p = layers[k];
    if (p.group != open_group) {
      if (!open_group.empty()) xml += "  </stack>\n";
      if (!p.group.empty()) xml += "  <stack name=\"" + p.group + "\" visibility=\"visible\" opacity=\"1\" composite-op=\"svg:src-over\" isolation=\"isolate\" x=\"0\" y=\"0\">\n";
      open_group = p.group;
    }
    const std::string src = "data/layer" + std::to_string(k + 1) + ".png";
    xml += std::string(p.group.empty() ? "  " : "   ") + "<layer name=\"" + p.short_name + "\" src=\"" + src + "\" x=\"" +
           std::to_string(p.x) + "\" y=\"" + std::to_string(p.y) + "\" visibility=\"" + (p.visible ? "visible" : "hidden") +
           "\" opacity=\"1\" composite-op=\"svg:src-over\" selected=\"false\"/>\n";
    pngs.push_back({src, encode_png(p.image, 8)});
  }
  if (!open_group.empty()) xml += "  </stack>\n";
  xml += " </stack>\n</image>\n";
  zip.add("stack.xml", std::vector<std::uint8_t>(xml.begin(), xml.end()), true);
  for (auto& [name, bytes] : pngs) zip.add(name, std::move(bytes), true);
  zip.add("Thumbnails/thumbnail.png", encode_png(resample(merged, 256, 205), 8), true);
  zip.add("mergedimage.png", encode_png(merged, 8), true);
  zip.write(path);
}

void write_psd_file(const std::string& path, const std::vector<Painted>& layers, const Image& merged) {
  std::vector<PsdLayer> psd;
  for (const Painted& p : layers) {
    PsdLayer l{p.name, p.x, p.y, p.image.width, p.image.height, {}};
    for (int v = 0; v < p.image.height; ++v)
      for (int u = 0; u < p.image.width; ++u)
        for (int c = 0; c < 4; ++c) l.rgba.push_back(p.image.channels == 4 ? p.image.at(u, v, c) : 1.0f);
    psd.push_back(std::move(l));
  }
  write_psd(path, kW, kH, psd, merged.pixels, 8);
}

}  // namespace

LayeredExample write_layered_examples(const std::string& dir) {
  const fs::path folder = fs::path(dir) / "layered";
  fs::create_directories(folder);
  const std::vector<Painted> layers = paint_still_life();
  const Image merged = merged_of(layers);
  LayeredExample e;
  e.ora = (folder / "still_life.ora").string();
  e.psd = (folder / "still_life.psd").string();
  e.width = kW;
  e.height = kH;
  for (const Painted& p : layers) e.rects.push_back({p.name, {p.x, p.y, p.image.width, p.image.height}});
  write_ora(e.ora, layers, merged);
  write_psd_file(e.psd, layers, merged);
  return e;
}

}  // namespace mock3d::data
