// Keying a capture photo against its backdrop (foreground.h).
//
// Conventions: colours are the photo's encoded values in [0, 1] (channels 0..2 = R, G, B; a 4th
// channel is ignored). Steps: the RGB box key, small islands removed and small holes filled
// (connected components, never a morphological opening, which would erode the silhouette),
// optionally GrabCut, then the outer ring of pixels decided at half coverage. Masks are CV_8U with 255 on the object
// while working, returned as a 1-channel Data image of 0/1. Object components are 8-connected, background components
// 4-connected (the two are each other's complement without leaks through diagonals).
#include "mock3d/capture/foreground.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mock3d/core/colour.h"
#include "mock3d/core/error.h"

namespace mock3d::capture {
namespace {

constexpr unsigned char kObject = 255;

std::string hex_colour(const std::array<double, 3>& c) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", int(std::lround(std::clamp(c[0], 0.0, 1.0) * 255)),
                int(std::lround(std::clamp(c[1], 0.0, 1.0) * 255)), int(std::lround(std::clamp(c[2], 0.0, 1.0) * 255)));
  return buf;
}

void require_rgb(const Image& photo, const std::string& source) {
  if (photo.empty()) fail(source, "the photo is empty");
  if (photo.channels < 3)
    fail(source, "needs an RGB photo (3 or 4 channels), got " + std::to_string(photo.channels) + " channel(s)");
}

/// 255 where some channel lies farther than `tolerance` from the key (the RGB box), else 0.
cv::Mat key_mask(const Image& photo, const std::array<double, 3>& key, double tolerance) {
  cv::Mat mask(photo.height, photo.width, CV_8U);
  for (int v = 0; v < photo.height; ++v) {
    const float* p = photo.row(v);
    unsigned char* m = mask.ptr<unsigned char>(v);
    for (int u = 0; u < photo.width; ++u, p += photo.channels) {
      bool background = true;
      for (int c = 0; c < 3; ++c) background = background && std::fabs(double(p[c]) - key[std::size_t(c)]) <= tolerance;
      m[u] = background ? 0 : kObject;
    }
  }
  return mask;
}

/// Removes 8-connected object islands smaller than `min_area` (never the largest); returns how many.
int remove_small_islands(cv::Mat& mask, int min_area) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  int largest = 0, largest_area = 0;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) > largest_area) {
      largest = i;
      largest_area = stats.at<int>(i, cv::CC_STAT_AREA);
    }
  std::vector<unsigned char> drop(std::size_t(std::max(n, 1)), 0);
  int removed = 0;
  for (int i = 1; i < n; ++i)
    if (i != largest && stats.at<int>(i, cv::CC_STAT_AREA) < min_area) {
      drop[std::size_t(i)] = 1;
      ++removed;
    }
  if (removed == 0) return 0;
  for (int v = 0; v < mask.rows; ++v) {
    const int* l = labels.ptr<int>(v);
    unsigned char* m = mask.ptr<unsigned char>(v);
    for (int u = 0; u < mask.cols; ++u)
      if (drop[std::size_t(l[u])]) m[u] = 0;
  }
  return removed;
}

bool touches_border(const cv::Mat& stats, int i, int width, int height) {
  const int x = stats.at<int>(i, cv::CC_STAT_LEFT), y = stats.at<int>(i, cv::CC_STAT_TOP);
  return x == 0 || y == 0 || x + stats.at<int>(i, cv::CC_STAT_WIDTH) == width ||
         y + stats.at<int>(i, cv::CC_STAT_HEIGHT) == height;
}

/// Fills 4-connected background holes smaller than `min_area` that do not reach the image
/// border (the backdrop always does); returns how many.
int fill_small_holes(cv::Mat& mask, int min_area) {
  cv::Mat background = mask == 0, labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(background, labels, stats, centroids, 4, CV_32S);
  std::vector<unsigned char> fill(std::size_t(std::max(n, 1)), 0);
  int filled = 0;
  for (int i = 1; i < n; ++i)
    if (stats.at<int>(i, cv::CC_STAT_AREA) < min_area && !touches_border(stats, i, mask.cols, mask.rows)) {
      fill[std::size_t(i)] = 1;
      ++filled;
    }
  if (filled == 0) return 0;
  for (int v = 0; v < mask.rows; ++v) {
    const int* l = labels.ptr<int>(v);
    unsigned char* m = mask.ptr<unsigned char>(v);
    for (int u = 0; u < mask.cols; ++u)
      if (fill[std::size_t(l[u])]) m[u] = kObject;
  }
  return filled;
}

cv::Mat to_bgr8(const Image& photo) {
  cv::Mat out(photo.height, photo.width, CV_8UC3);
  for (int v = 0; v < photo.height; ++v) {
    const float* p = photo.row(v);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < photo.width; ++u, p += photo.channels)
      for (int c = 0; c < 3; ++c)
        o[u][2 - c] = static_cast<unsigned char>(std::lround(std::clamp(double(p[c]), 0.0, 1.0) * 255.0));
  }
  return out;
}

/// GrabCut started from the keyed mask: sure object / background farther than `band` pixels from
/// the keyed edge, probable object / background within it.
void refine_with_grabcut(const Image& photo, cv::Mat& mask) {
  const int band = std::clamp(std::min(photo.width, photo.height) / 100, 3, 10);
  cv::Mat inside, outside;
  cv::distanceTransform(mask, inside, cv::DIST_L2, 3);
  cv::distanceTransform(mask == 0, outside, cv::DIST_L2, 3);
  cv::Mat gc(mask.size(), CV_8U);
  int sure_object = 0, sure_background = 0;
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      const bool object = mask.at<unsigned char>(v, u) != 0;
      const float d = object ? inside.at<float>(v, u) : outside.at<float>(v, u);
      unsigned char label = 0;
      if (object)
        label = d > float(band) ? cv::GC_FGD : cv::GC_PR_FGD;
      else
        label = d > float(band) ? cv::GC_BGD : cv::GC_PR_BGD;
      sure_object += label == cv::GC_FGD;
      sure_background += label == cv::GC_BGD;
      gc.at<unsigned char>(v, u) = label;
    }
  if (sure_object == 0 || sure_background == 0) return;  // too thin to model either side: keep the key's mask
  cv::Mat bgd_model, fgd_model;
  cv::grabCut(to_bgr8(photo), gc, cv::Rect(), bgd_model, fgd_model, 4, cv::GC_INIT_WITH_MASK);
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      const unsigned char g = gc.at<unsigned char>(v, u);
      mask.at<unsigned char>(v, u) = (g == cv::GC_FGD || g == cv::GC_PR_FGD) ? kObject : 0;
    }
}

std::array<double, 3> linear_rgb(const Image& photo, int u, int v) {
  return {double(srgb_to_linear(photo.at(u, v, 0))), double(srgb_to_linear(photo.at(u, v, 1))),
          double(srgb_to_linear(photo.at(u, v, 2)))};
}

/// The mean linear colour of the object pixels at least 2.5 px inside the mask within 3 px of
/// (u, v); false where there are none.
bool inner_colour(const Image& photo, const cv::Mat& inside, int u, int v, std::array<double, 3>& out) {
  out = {0, 0, 0};
  int n = 0;
  for (int y = std::max(0, v - 3); y <= std::min(photo.height - 1, v + 3); ++y)
    for (int x = std::max(0, u - 3); x <= std::min(photo.width - 1, u + 3); ++x) {
      if (inside.at<float>(y, x) < 2.5f) continue;
      const std::array<double, 3> c = linear_rgb(photo, x, y);
      for (std::size_t k = 0; k < 3; ++k) out[k] += c[k];
      ++n;
    }
  for (double& c : out) c /= std::max(n, 1);
  return n > 0;
}

/// Decides the mask's outer ring at half coverage. The RGB box marks a pixel object as soon as a
/// few percent of it is, which grows the silhouette by about half a pixel; an object pixel next
/// to the background stays object only when its colour lies at least halfway from the key to the
/// object's colour just inside (in linear light, sRGB assumed: a lens mixes light, not codes).
void settle_edge_pixels(const Image& photo, cv::Mat& mask, const std::array<double, 3>& key) {
  cv::Mat inside;
  cv::distanceTransform(mask, inside, cv::DIST_L2, 3);
  std::array<double, 3> k{};
  for (std::size_t c = 0; c < 3; ++c) k[c] = double(srgb_to_linear(float(key[c])));
  std::vector<cv::Point> drop;
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      if (!mask.at<unsigned char>(v, u) || inside.at<float>(v, u) > 1.5f) continue;
      std::array<double, 3> s{};
      if (!inner_colour(photo, inside, u, v, s)) continue;
      const std::array<double, 3> p = linear_rgb(photo, u, v);
      double num = 0, den = 0;
      for (std::size_t c = 0; c < 3; ++c) {
        num += (p[c] - k[c]) * (s[c] - k[c]);
        den += (s[c] - k[c]) * (s[c] - k[c]);
      }
      if (den > 0.05 * 0.05 && num < 0.5 * den) drop.push_back({u, v});
    }
  for (const cv::Point& p : drop) mask.at<unsigned char>(p) = 0;
}

Image to_image(const cv::Mat& mask) {
  Image out(mask.cols, mask.rows, 1);
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) out.at(u, v) = mask.at<unsigned char>(v, u) ? 1.0f : 0.0f;
  return out;
}

bool parse_byte(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (*end != '\0' || !std::isfinite(x) || x < 0 || x > 255) return false;
  out = x / 255.0;
  return true;
}

bool parse_hex(const std::string& s, std::array<double, 3>& key) {
  if (s.size() != 7 || s[0] != '#') return false;
  for (std::size_t i = 1; i < 7; ++i)
    if (!std::isxdigit(static_cast<unsigned char>(s[i]))) return false;
  for (std::size_t c = 0; c < 3; ++c) key[c] = double(std::stoi(s.substr(1 + 2 * c, 2), nullptr, 16)) / 255.0;
  return true;
}

bool parse_triple(const std::string& s, std::array<double, 3>& key) {
  std::array<double, 3> k{};
  std::size_t start = 0;
  for (std::size_t c = 0; c < 3; ++c) {
    const std::size_t comma = s.find(',', start);
    if ((c < 2) != (comma != std::string::npos)) return false;
    if (!parse_byte(s.substr(start, c < 2 ? comma - start : std::string::npos), k[c])) return false;
    start = comma + 1;
  }
  key = k;
  return true;
}

}  // namespace

std::array<double, 3> border_key(const Image& photo) {
  std::array<std::vector<float>, 3> samples;
  const int frame = 2;
  for (int v = 0; v < photo.height; ++v)
    for (int u = 0; u < photo.width; ++u) {
      const bool on_frame = u < frame || v < frame || u >= photo.width - frame || v >= photo.height - frame;
      if (!on_frame) continue;
      for (int c = 0; c < std::min(photo.channels, 3); ++c) samples[std::size_t(c)].push_back(photo.at(u, v, c));
    }
  std::array<double, 3> key{};
  for (std::size_t c = 0; c < 3; ++c) {
    std::vector<float>& s = samples[c];
    if (s.empty()) continue;
    const auto mid = s.begin() + std::ptrdiff_t(s.size() / 2);
    std::nth_element(s.begin(), mid, s.end());
    key[c] = double(*mid);
  }
  return key;
}

Foreground find_foreground(const Image& photo, const KeyOptions& options, const std::string& source) {
  require_rgb(photo, source);
  Foreground out;
  out.key = options.auto_key ? border_key(photo) : options.key;
  cv::Mat mask = key_mask(photo, out.key, options.tolerance);
  const int object_pixels = cv::countNonZero(mask);
  if (object_pixels == int(photo.pixel_count()))
    fail(source, "nothing keyed: no pixel lies within the tolerance of the key colour " + hex_colour(out.key) +
                     " (the border is not the key colour; check --key / --key-tolerance)");
  if (object_pixels == 0)
    fail(source, "no object left: the key colour " + hex_colour(out.key) +
                     " covers everything (check --key / --key-tolerance)");
  const int min_area = std::max(16, int(std::ceil(0.0005 * double(photo.pixel_count()))));
  out.specks_removed = remove_small_islands(mask, min_area) + fill_small_holes(mask, min_area);
  if (options.grabcut) {
    refine_with_grabcut(photo, mask);
    out.specks_removed += remove_small_islands(mask, min_area) + fill_small_holes(mask, min_area);
  }
  settle_edge_pixels(photo, mask, out.key);
  if (cv::countNonZero(mask) == 0)
    fail(source, "no object left after cleaning up the mask (check --key / --key-tolerance)");
  out.mask = to_image(mask);
  return out;
}

void parse_key(const std::string& text, KeyOptions& options, const std::string& where) {
  std::string s;
  for (char ch : text)
    if (!std::isspace(static_cast<unsigned char>(ch))) s += char(std::tolower(static_cast<unsigned char>(ch)));
  if (s == "auto") {
    options.auto_key = true;
    return;
  }
  std::array<double, 3> key{};
  if (parse_hex(s, key) || parse_triple(s, key)) {
    options.auto_key = false;
    options.key = key;
    return;
  }
  fail(where, "\"" + text + "\" is not a key colour (use auto, #rrggbb or r,g,b with each in 0-255)");
}

}  // namespace mock3d::capture
