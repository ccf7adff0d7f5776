#include "mock3d/core/colour.h"

#include <cmath>

#include "mock3d/core/error.h"

namespace mock3d {

float srgb_to_linear(float e) {
  const float a = std::fabs(e);
  const float l = a <= 0.04045f ? a / 12.92f : std::pow((a + 0.055f) / 1.055f, 2.4f);
  return std::copysign(l, e);
}

float linear_to_srgb(float l) {
  const float a = std::fabs(l);
  const float e = a <= 0.0031308f ? a * 12.92f : 1.055f * std::pow(a, 1.0f / 2.4f) - 0.055f;
  return std::copysign(e, l);
}

void convert_encoding(Image& image, Encoding target) {
  if (image.encoding == Encoding::Data || target == Encoding::Data)
    fail("convert_encoding", "data images (shape, thickness, displacement) are not colour and are never converted");
  if (image.encoding == target) return;
  const int colour_channels = image.channels == 4 ? 3 : (image.channels == 2 ? 1 : image.channels);
  const bool to_linear = target == Encoding::Linear;
  for (std::size_t p = 0; p < image.pixel_count(); ++p)
    for (int c = 0; c < colour_channels; ++c) {
      float& x = image.pixels[p * std::size_t(image.channels) + std::size_t(c)];
      x = to_linear ? srgb_to_linear(x) : linear_to_srgb(x);
    }
  image.encoding = target;
}

}  // namespace mock3d
