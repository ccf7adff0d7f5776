#pragma once
// Zero-copy Eigen views of one channel of a mock3d::Image: a height x width matrix, row 0 on top,
// entry (v, u) is pixel (u, v). Header-only.
#include <Eigen/Core>

#include "mock3d/core/image.h"

namespace mock3d {

/// Channel c of `image` as an Eigen matrix view (inner stride = channels). No copy.
inline Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0,
                  Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>
channel_view(Image& image, int c) {
  return {image.pixels.data() + c, image.height, image.width,
          Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>(image.width * image.channels, image.channels)};
}
inline Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0,
                  Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>
channel_view(const Image& image, int c) {
  return {image.pixels.data() + c, image.height, image.width,
          Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>(image.width * image.channels, image.channels)};
}

}  // namespace mock3d
