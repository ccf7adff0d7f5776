#pragma once
// Image files through OpenImageIO: 8/16-bit PNG, JPEG, TIFF, EXR, PSD (merged image), and what
// else OpenImageIO reads.
//
//  - Sizes are checked against ImageLimits from the header *before* any pixel is allocated
//    (OpenImageIO 2.4 enforces no limit for PNG: a 65535x65535 header would allocate ~17 GB).
//  - Integer files are normalised to [0, 1]; float files (EXR, float TIFF) are read as stored.
//  - ImageRole::Colour images come back Encoding::SRGB (or Linear for float files and files that
//    say so); ImageRole::Data images come back Encoding::Data, never colour-managed.
//  - Alpha is straight (unassociated) in memory, as PNG and PSD store it. Colour read from a file
//    that stores premultiplied colour (OpenEXR, TIFF with associated alpha) is divided by alpha;
//    colour written to OpenEXR is multiplied by it (PNG and TIFF are written straight). Data maps
//    are read and written exactly as stored.
//  - Writes go to a temporary file beside the target and are renamed over it only when complete,
//    so a failed write never destroys an existing file.
// Every failure is a mock3d::Error naming the file.
#include <cstdint>
#include <string>

#include "mock3d/core/image.h"

namespace mock3d {

struct ImageLimits {
  int max_side = 32768;                       ///< longest allowed width or height
  std::uint64_t max_pixels = 1ull << 27;      ///< 134M pixels (e.g. 16384 x 8192)
  int max_channels = 16;
};

enum class ImageRole { Colour, Data };

struct ImageHeader {
  int width = 0, height = 0, channels = 0;
  std::string format;     ///< OpenImageIO format name ("png", "openexr", ...)
  int bits = 0;           ///< bits per sample as stored
  bool is_float = false;
  bool has_alpha = false;
  std::string colour_space;  ///< oiio:ColorSpace as read, may be empty
};

/// Reads the header only (no pixels). Throws Error if the file is missing or unreadable.
ImageHeader probe_image(const std::string& path);

struct ReadOptions {
  ImageRole role = ImageRole::Colour;
  ImageLimits limits;
};

/// Reads the whole image (first subimage; for PSD the merged composite).
Image read_image(const std::string& path, const ReadOptions& options = {});

enum class SampleFormat { Auto, U8, U16, Half, Float };

struct WriteOptions {
  /// Auto: U8 for colour in PNG/JPEG/TIFF, U16 for data in PNG/TIFF, Half in EXR.
  SampleFormat format = SampleFormat::Auto;
};

/// Writes `image` (its encoding decides the colour metadata) via a temporary file + rename.
/// Samples are clamped to [0, 1] for integer formats; non-finite samples are written as 0.
void write_image(const std::string& path, const Image& image, const WriteOptions& options = {});

}  // namespace mock3d
