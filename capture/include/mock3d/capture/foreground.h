#pragma once
// Separating the object from the background of a capture photo (docs/capture.md).
#include <array>
#include <string>

#include "mock3d/core/image.h"

namespace mock3d::capture {

struct KeyOptions {
  bool auto_key = true;                    ///< take the key colour from the image border
  std::array<double, 3> key{1.0, 1.0, 0.0};  ///< the key colour, sRGB-encoded in [0, 1], when not auto
  /// A pixel is background when every channel lies within this of the key (encoded, 8 of 255 by
  /// default): an RGB box, not a hue or chroma key, which would delete an object that is itself
  /// a darker yellow under red and green lights.
  double tolerance = 8.0 / 255.0;
  bool grabcut = false;                    ///< refine the keyed mask with OpenCV's GrabCut
};

struct Foreground {
  Image mask;                       ///< 1 channel, 1 on the object, 0 on the background
  std::array<double, 3> key{};      ///< the key colour used (encoded)
  int specks_removed = 0;           ///< small islands of either kind cleaned up
};

/// The object's mask: keyed, then cleaned (islands of object smaller than 0.05 % of the image,
/// or 16 pixels, removed, and holes of background inside the object that small filled) without
/// eroding the silhouette. `source` names the photo in errors: no object left (the key covers
/// everything: "check --key / --key-tolerance"), or nothing keyed (the border is not the key colour).
Foreground find_foreground(const Image& photo, const KeyOptions& options, const std::string& source);

/// The key colour from the image border: the per-channel median of the pixels of the outermost
/// 2-pixel frame (encoded).
std::array<double, 3> border_key(const Image& photo);

/// "auto", "#rrggbb" or "r,g,b" (0-255) into options; an Error naming `where` otherwise.
void parse_key(const std::string& text, KeyOptions& options, const std::string& where = "--key");

}  // namespace mock3d::capture
