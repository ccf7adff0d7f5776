#include "mock3d/capture/red_green.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "mock3d/core/error.h"
#include "mock3d/core/image_cv.h"

namespace mock3d::capture {
namespace {

std::pair<float, float> robust_range(std::vector<float> v) {
  if (v.empty()) return {0.0f, 1.0f};
  const std::size_t lo = v.size() / 100, hi = v.size() - 1 - v.size() / 100;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(lo), v.end());
  const float a = v[lo];
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(hi), v.end());
  const float b = v[hi];
  return {a, b > a ? b : a + 1e-6f};
}

}  // namespace

Image shape_from_red_green(const Image& photo, const RedGreenOptions& o) {
  if (photo.channels < 3) fail("red/green photo", "needs at least 3 channels (RGB)");
  cv::Mat mask(photo.height, photo.width, CV_8U);
  for (int v = 0; v < photo.height; ++v)
    for (int u = 0; u < photo.width; ++u) {
      float d2 = 0;
      for (int c = 0; c < 3; ++c) {
        const float d = photo.at(u, v, c) - o.key_colour[std::size_t(c)];
        d2 += d * d;
      }
      mask.at<unsigned char>(v, u) = std::sqrt(d2) > o.key_tolerance ? 255 : 0;
    }
  if (o.cleanup_radius > 0) {
    const int k = 2 * o.cleanup_radius + 1;
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, cv::getStructuringElement(cv::MORPH_ELLIPSE, {k, k}));
  }
  std::vector<float> reds, greens;
  for (int v = 0; v < photo.height; ++v)
    for (int u = 0; u < photo.width; ++u)
      if (mask.at<unsigned char>(v, u)) {
        reds.push_back(photo.at(u, v, 0));
        greens.push_back(photo.at(u, v, 1));
      }
  if (reds.empty()) fail("red/green photo", "no object left after removing the key colour (check key_colour/key_tolerance)");
  const auto [r0, r1] = robust_range(reds);
  const auto [g0, g1] = robust_range(greens);
  Image out(photo.width, photo.height, 4);
  for (int v = 0; v < photo.height; ++v)
    for (int u = 0; u < photo.width; ++u) {
      const bool in = mask.at<unsigned char>(v, u) != 0;
      float n0 = std::clamp(2.0f * (photo.at(u, v, 0) - r0) / (r1 - r0) - 1.0f, -1.0f, 1.0f);
      const float n1 = std::clamp(2.0f * (photo.at(u, v, 1) - g0) / (g1 - g0) - 1.0f, -1.0f, 1.0f);
      if (o.red_from_left) n0 = -n0;
      out.at(u, v, 0) = in ? 0.5f * (n0 + 1.0f) : 0.5f;
      out.at(u, v, 1) = in ? 0.5f * (n1 + 1.0f) : 0.5f;
      out.at(u, v, 2) = in ? o.thickness : 0.0f;
      out.at(u, v, 3) = in ? 1.0f : 0.0f;
    }
  return out;
}

}  // namespace mock3d::capture
