#pragma once
// Zero-copy OpenCV views of a mock3d::Image (row 0 on top in both). Header-only; a target that
// includes this must link OpenCV itself (the core library does not expose it).
#include <opencv2/core.hpp>

#include "mock3d/core/image.h"

namespace mock3d {

/// A cv::Mat of type CV_32FC(channels) that shares `image`'s pixels (no copy). Valid while the
/// image lives and is not resized.
inline cv::Mat as_cv_mat(Image& image) {
  return cv::Mat(image.height, image.width, CV_32FC(image.channels), image.pixels.data());
}
inline const cv::Mat as_cv_mat(const Image& image) {
  return cv::Mat(image.height, image.width, CV_32FC(image.channels),
                 const_cast<float*>(image.pixels.data()));
}

}  // namespace mock3d
