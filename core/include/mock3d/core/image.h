#pragma once
// mock3d::Image — the one raster type of the library.
//
// Conventions (docs/conventions.md):
//  - float samples, channels interleaved, rows stored top to bottom: pixel (u, v) with u to the
//    right and v downward, row 0 is the top row, exactly as in image files;
//  - `encoding` says what the numbers mean: Data (shape, thickness, displacement maps, never
//    colour-managed), SRGB (colour as stored by paint programs, the default for colour inputs)
//    or Linear (colour in linear light). Conversions are explicit (see colour.h).
//  - a 4th (or, with 2 channels, 2nd) channel is alpha, straight (not premultiplied).
// Views for OpenCV and Eigen that share the pixels live in image_cv.h and image_eigen.h.
#include <cstddef>
#include <vector>

namespace mock3d {

enum class Encoding { Data, SRGB, Linear };

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  Encoding encoding = Encoding::Data;
  std::vector<float> pixels;  ///< width * height * channels samples, interleaved, row 0 on top

  Image() = default;
  /// A width x height image of `channels` samples per pixel, every sample set to `fill`.
  Image(int width, int height, int channels, float fill = 0.0f, Encoding encoding = Encoding::Data);

  bool empty() const { return width == 0 || height == 0 || channels == 0; }
  std::size_t pixel_count() const { return std::size_t(width) * std::size_t(height); }
  std::size_t index(int u, int v, int c = 0) const {
    return (std::size_t(v) * std::size_t(width) + std::size_t(u)) * std::size_t(channels) + std::size_t(c);
  }
  float& at(int u, int v, int c = 0) { return pixels[index(u, v, c)]; }
  float at(int u, int v, int c = 0) const { return pixels[index(u, v, c)]; }
  float* row(int v) { return pixels.data() + index(0, v); }
  const float* row(int v) const { return pixels.data() + index(0, v); }

  /// Sample at a continuous pixel position (pixel centres at integer + 0.5), bilinear, clamped
  /// to the border. Channel c.
  float bilinear(float x, float y, int c) const;
};

/// A copy holding channels [first, first + count) of `image`.
Image extract_channels(const Image& image, int first, int count);

/// True when every sample is finite.
bool all_finite(const Image& image);

/// Bilinear resample to width x height (pixel-centre aligned, scene units preserved).
Image resample(const Image& image, int width, int height);

}  // namespace mock3d
