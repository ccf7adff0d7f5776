#pragma once
// Image files through OpenImageIO: 8/16-bit PNG, JPEG, TIFF, EXR, PSD (merged image), and what
// else OpenImageIO reads.
//
//  - Sizes are checked against ImageLimits from the header *before* any pixel is allocated
//    (OpenImageIO 2.4 enforces no limit for PNG: a 65535x65535 header would allocate ~17 GB), and
//    PNG, EXR and PSD files have their declared structure checked before OpenImageIO opens them
//    (core/src/image_structure.h: what fuzzing found Debian's libraries trust).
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
#include <vector>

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

/// Reads an image held in memory (a member of a layered file): `name` names it in errors and its
/// extension picks the reader; the same limits and roles as read_image. `header`, when given,
/// receives the header as stored (its bits per sample). Formats whose OpenImageIO reader cannot
/// read from memory (PSD in OpenImageIO 2.4) are refused.
Image read_image_memory(const std::vector<std::uint8_t>& bytes, const std::string& name, const ReadOptions& options = {},
                        ImageHeader* header = nullptr);

/// One layer of a layered image file: its name, its offset on the canvas (pixels, y down) and its
/// pixels as stored.
struct ImageLayer {
  std::string name;
  int x = 0, y = 0;
  int bits = 8;  ///< bits per sample as stored
  Image image;
};

/// The layers of a layered file that OpenImageIO gives as subimages after the merged image (PSD,
/// bottom layer first), each under `options`' limits; none when the file holds the merged image
/// only (as OpenImageIO 2.4 gives 16- and 32-bit PSDs). `canvas`, when given, receives the merged
/// image's header (the canvas size).
std::vector<ImageLayer> read_image_layers(const std::string& path, const ReadOptions& options = {},
                                          ImageHeader* canvas = nullptr);

enum class SampleFormat { Auto, U8, U16, Half, Float };

struct WriteOptions {
  /// Auto: U8 for colour in PNG/JPEG/TIFF, U16 for data in PNG/TIFF, Half in EXR.
  SampleFormat format = SampleFormat::Auto;
};

/// Writes `image` (its encoding decides the colour metadata) via a temporary file + rename.
/// Samples are clamped to [0, 1] for integer formats; non-finite samples are written as 0.
void write_image(const std::string& path, const Image& image, const WriteOptions& options = {});

/// What write_image would refuse about `path` before it writes anything, checked up front so that
/// a long job fails before its work: a missing folder, a folder where the file would go, a format
/// the image library cannot write (by the extension). Error "<path>: ..." otherwise.
void check_image_target(const std::string& path);

/// The bytes of a PNG file of `image` with 8 or 16 bits per sample, samples clamped to [0, 1] and
/// the colour metadata as write_image writes it.
std::vector<std::uint8_t> encode_png(const Image& image, int bits);

}  // namespace mock3d
