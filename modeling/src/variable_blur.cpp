#include "variable_blur.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace mock3d::modeling::detail {

namespace {

// A Gaussian of sigma: OpenCV's separable kernel up to sigma 3. Above that three box filters
// (whose cost does not grow with sigma) and a small Gaussian for the variance the odd box widths
// leave: their sum's 10-90 % rise is 2.626 of its standard deviation (a Gaussian's 2.563), so the
// variance is chosen to give the Gaussian's rise, which is what a curve's `blur` promises.
cv::Mat gaussian_kernel(const cv::Mat& in, double sigma) {
  cv::Mat out;
  const int k = 2 * int(std::ceil(3.0 * sigma)) + 1;
  cv::GaussianBlur(in, out, cv::Size(k, k), sigma, sigma, cv::BORDER_REFLECT);
  return out;
}

cv::Mat gaussian(const cv::Mat& in, double sigma) {
  if (sigma <= 3.0) return gaussian_kernel(in, sigma);
  // m boxes of odd width wl and 3 - m of wl + 2 (variance (w^2 - 1)/12 each), at most var.
  const double matched = sigma * kRiseWidthPerSigma / 2.626;
  const double var = matched * matched;
  int wl = int(std::floor(std::sqrt(4.0 * var + 1.0)));
  if (wl % 2 == 0) --wl;
  const int wu = wl + 2;
  auto box_var = [&](int m) { return (m * (wl * wl - 1.0) + (3 - m) * (wu * wu - 1.0)) / 12.0; };
  int m = 0;
  while (m < 3 && box_var(m) > var) ++m;
  cv::Mat out = in.clone();
  for (int i = 0; i < 3; ++i) {
    const int w = i < m ? wl : wu;
    cv::blur(out, out, cv::Size(w, w), cv::Point(-1, -1), cv::BORDER_REFLECT);
  }
  const double rest = var - box_var(m);
  return rest > 1e-6 ? gaussian_kernel(out, std::sqrt(rest)) : out;
}

}  // namespace

void variable_blur(std::vector<std::vector<float>>& planes, int w, int h, const std::vector<float>& mask_in,
                   const std::vector<float>& width) {
  const std::size_t n = std::size_t(w) * std::size_t(h);
  const int k = int(planes.size());
  if (k == 0 || k > 4) return;
  float lo = INFINITY, hi = 0;
  bool full = true;
  for (std::size_t i = 0; i < n; ++i)
    if (mask_in[i] > 0) {
      lo = std::min(lo, width[i]);
      hi = std::max(hi, width[i]);
    } else {
      full = false;
    }
  if (!(hi > 0)) return;
  // The planes side by side in one k-channel image (OpenCV filters its channels together), each
  // multiplied by the mask; a full mask needs no normalisation.
  cv::Mat mask(h, w, CV_32F), stacked(h, w, CV_32FC(k));
  for (std::size_t i = 0; i < n; ++i) {
    const float m = mask_in[i] > 0 ? 1.0f : 0.0f;
    mask.ptr<float>()[i] = m;
    for (int c = 0; c < k; ++c) stacked.ptr<float>()[i * std::size_t(k) + std::size_t(c)] = m * planes[std::size_t(c)][i];
  }
  // The ladder of widths realised exactly: a constant width is one level.
  std::vector<double> levels;
  if (hi - lo <= 1e-6f * hi) {
    levels = {double(hi)};
  } else {
    levels.push_back(0.0);
    for (double x = 0.5; x < double(hi) * 1.0001; x *= std::sqrt(2.0)) levels.push_back(x);
    if (levels.back() < double(hi)) levels.push_back(double(hi));
  }
  std::vector<cv::Mat> at(levels.size()), norm(levels.size());
  for (std::size_t l = 0; l < levels.size(); ++l) {
    if (levels[l] == 0) continue;
    const double sigma = levels[l] / kRiseWidthPerSigma;
    at[l] = gaussian(stacked, sigma);
    if (!full) norm[l] = gaussian(mask, sigma);
  }
  auto sample = [&](std::size_t l, std::size_t i, int c) {
    if (levels[l] == 0) return double(planes[std::size_t(c)][i]);
    const double v = double(at[l].ptr<float>()[i * std::size_t(k) + std::size_t(c)]);
    return full ? v : v / std::max(double(norm[l].ptr<float>()[i]), 1e-12);
  };
  std::vector<std::vector<float>> out = planes;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(mask_in[i] > 0)) continue;
    std::size_t l = 0;
    double f = 0;
    if (levels.size() > 1) {
      const double x = double(width[i]);
      while (l + 2 < levels.size() && levels[l + 1] <= x) ++l;
      f = std::clamp((x - levels[l]) / (levels[l + 1] - levels[l]), 0.0, 1.0);
    }
    for (int c = 0; c < k; ++c)
      out[std::size_t(c)][i] = float(f == 0 ? sample(l, i, c) : (1 - f) * sample(l, i, c) + f * sample(l + 1, i, c));
  }
  planes = std::move(out);
}

}  // namespace mock3d::modeling::detail
