#include "variable_blur.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace mock3d::modeling::detail {

namespace {

// Gaussian of sigma over the mask: blur(plane * mask) / blur(mask).
cv::Mat masked_gaussian(const cv::Mat& plane, const cv::Mat& mask, const cv::Mat& blurred_mask, double sigma) {
  const int k = 2 * int(std::ceil(3.0 * sigma)) + 1;
  cv::Mat num;
  cv::GaussianBlur(plane.mul(mask), num, cv::Size(k, k), sigma, sigma, cv::BORDER_REFLECT);
  cv::Mat out;
  cv::divide(num, cv::max(blurred_mask, 1e-12), out);
  return out;
}

}  // namespace

void variable_blur(std::vector<std::vector<float>>& planes, int w, int h, const std::vector<float>& mask_in,
                   const std::vector<float>& width) {
  const std::size_t n = std::size_t(w) * std::size_t(h);
  float lo = INFINITY, hi = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (mask_in[i] > 0) {
      lo = std::min(lo, width[i]);
      hi = std::max(hi, width[i]);
    }
  if (!(hi > 0)) return;
  cv::Mat mask(h, w, CV_32F);
  for (std::size_t i = 0; i < n; ++i) mask.ptr<float>()[i] = mask_in[i] > 0 ? 1.0f : 0.0f;
  // The ladder of widths realised exactly: a constant width is one level.
  std::vector<double> levels;
  if (hi - lo <= 1e-6f * hi) {
    levels = {double(hi)};
  } else {
    levels.push_back(0.0);
    for (double x = 0.5; x < double(hi) * 1.0001; x *= std::sqrt(2.0)) levels.push_back(x);
    if (levels.back() < double(hi)) levels.push_back(double(hi));
  }
  std::vector<cv::Mat> blurred_masks(levels.size());
  for (std::size_t l = 0; l < levels.size(); ++l)
    if (levels[l] > 0) {
      const double sigma = levels[l] / kRiseWidthPerSigma;
      const int k = 2 * int(std::ceil(3.0 * sigma)) + 1;
      cv::GaussianBlur(mask, blurred_masks[l], cv::Size(k, k), sigma, sigma, cv::BORDER_REFLECT);
    }
  for (auto& plane_data : planes) {
    cv::Mat plane(h, w, CV_32F, plane_data.data());
    std::vector<cv::Mat> at(levels.size());
    for (std::size_t l = 0; l < levels.size(); ++l)
      at[l] = levels[l] > 0 ? masked_gaussian(plane, mask, blurred_masks[l], levels[l] / kRiseWidthPerSigma) : plane.clone();
    for (std::size_t i = 0; i < n; ++i) {
      if (!(mask_in[i] > 0)) continue;
      const double x = width[i];
      if (levels.size() == 1) {
        plane_data[i] = at[0].ptr<float>()[i];
        continue;
      }
      std::size_t l = 0;
      while (l + 2 < levels.size() && levels[l + 1] <= x) ++l;
      const double f = std::clamp((x - levels[l]) / (levels[l + 1] - levels[l]), 0.0, 1.0);
      plane_data[i] = float((1 - f) * double(at[l].ptr<float>()[i]) + f * double(at[l + 1].ptr<float>()[i]));
    }
  }
}

}  // namespace mock3d::modeling::detail
