#pragma once
// The XWD reader behind capture_window() (x_harness.h), on its own so that its tests can feed it
// hand-made files in every pixel layout, not only the one the local X server happens to use.
#include <string>

#include "mock3d/core/image.h"

namespace mock3d::test {

/// Decodes an XWD (version 7, ZPixmap) file held in `bytes` into an RGB image (3 channels, sRGB,
/// values k/255 for 8-bit components, row 0 on top). TrueColor/DirectColor pixels of 8 to 32 bits
/// are split with the header's masks and byte order; other visuals are looked up in the file's
/// colormap. Throws mock3d::Error naming `where` when the file is malformed or truncated.
Image decode_xwd(const std::string& bytes, const std::string& where = "xwd");

}  // namespace mock3d::test
