#include "mock3d/core/image.h"

#include <algorithm>
#include <cmath>

#include "mock3d/core/error.h"

namespace mock3d {

Image::Image(int w, int h, int c, float fill, Encoding enc)
    : width(w), height(h), channels(c), encoding(enc) {
  if (w < 0 || h < 0 || c < 0) fail("Image", "negative size");
  pixels.assign(std::size_t(w) * std::size_t(h) * std::size_t(c), fill);
}

float Image::bilinear(float x, float y, int c) const {
  // Pixel centres sit at integer + 0.5.
  const float fx = std::clamp(x - 0.5f, 0.0f, float(width - 1));
  const float fy = std::clamp(y - 0.5f, 0.0f, float(height - 1));
  const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
  const int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
  const float tx = fx - float(x0), ty = fy - float(y0);
  const float a = at(x0, y0, c) * (1.0f - tx) + at(x1, y0, c) * tx;
  const float b = at(x0, y1, c) * (1.0f - tx) + at(x1, y1, c) * tx;
  return a * (1.0f - ty) + b * ty;
}

Image extract_channels(const Image& image, int first, int count) {
  if (first < 0 || count < 0 || first + count > image.channels) fail("extract_channels", "channel range out of bounds");
  Image out(image.width, image.height, count, 0.0f, image.encoding);
  for (std::size_t p = 0; p < image.pixel_count(); ++p)
    for (int c = 0; c < count; ++c) out.pixels[p * std::size_t(count) + std::size_t(c)] =
        image.pixels[p * std::size_t(image.channels) + std::size_t(first + c)];
  return out;
}

bool all_finite(const Image& image) {
  return std::all_of(image.pixels.begin(), image.pixels.end(), [](float x) { return std::isfinite(x); });
}

Image resample(const Image& image, int width, int height) {
  if (width <= 0 || height <= 0) fail("resample", "target size must be positive");
  if (image.empty()) fail("resample", "empty image");
  Image out(width, height, image.channels, 0.0f, image.encoding);
  const float sx = float(image.width) / float(width), sy = float(image.height) / float(height);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      for (int c = 0; c < image.channels; ++c)
        out.at(u, v, c) = image.bilinear((float(u) + 0.5f) * sx, (float(v) + 0.5f) * sy, c);
  return out;
}

}  // namespace mock3d
