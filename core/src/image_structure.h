#pragma once
// The structure of an image file checked before OpenImageIO opens it (image_io.cpp). Debian 12's
// OpenImageIO 2.4 and the libraries under it trust the sizes a file declares: a 365-byte PNG
// whose tEXt chunk claims 512 MiB is allocated and filled, an EXR whose data window is 2^31 rows
// allocates its offset table, and a PSD layer record that lacks a colour channel crashes the PSD
// reader (docs/reliability.md). So, by the file's signature (not its name, which OpenImageIO
// falls back from):
//   PNG  every chunk's length fits in the file; IHDR comes first and holds 13 bytes;
//   EXR  every header attribute fits, and one of a fixed-size type (v2f, box2i, ...) declares that
//        size (OpenEXR reads the type's size whatever is declared, and then loses its place); a
//        channel list, preview or string vector (which OpenEXR reads by their own structure) fills
//        its declared size exactly, with valid channels; the
//        data window is within the limits and no taller than the file's offset table could
//        describe (32 lines per chunk, 8 bytes an offset);
//   PSD  every section, resource, layer record, channel and the merged image data fit in their
//        enclosing section; the canvas and every layer's rectangle are within the limits; each
//        layer has its colour mode's channels once each, nothing else but alpha and masks; the
//        compression is one Photoshop defines, and raw or RLE data is as long as it must be.
// Other formats pass unchecked (their libraries, libtiff and libjpeg-turbo, bound their own reads).
// A refusal is a mock3d::Error naming the file, the part and the sizes.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "mock3d/core/image_io.h"

namespace mock3d::detail {

/// The bytes of a file, read at offsets: a file on disk or bytes in memory.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual std::uint64_t size() const = 0;
  /// Reads n bytes at `offset` into `out`; false when they are not all there.
  virtual bool read(std::uint64_t offset, void* out, std::size_t n) const = 0;
};

class MemorySource final : public ByteSource {
 public:
  MemorySource(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint64_t size() const override { return size_; }
  bool read(std::uint64_t offset, void* out, std::size_t n) const override;

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

class FileSource final : public ByteSource {
 public:
  explicit FileSource(const std::string& path);  ///< Error if it cannot be opened
  ~FileSource() override;
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;
  std::uint64_t size() const override { return size_; }
  bool read(std::uint64_t offset, void* out, std::size_t n) const override;

 private:
  std::FILE* file_ = nullptr;
  std::uint64_t size_ = 0;
};

/// The OpenImageIO format the file's first bytes say ("png", "openexr", "tiff", "jpeg", "psd"),
/// or "" for none of those. image_io.cpp opens such a file with that format's reader alone: left
/// to itself OpenImageIO tries every reader it has on a file its first choice refuses (LibRaw's
/// among them, which allocates and clears megabytes for each try).
std::string signature_format(const ByteSource& src);

/// Checks `src` (named `name` in errors) as described above, under `limits`.
void check_image_structure(const ByteSource& src, const std::string& name, const ImageLimits& limits);

}  // namespace mock3d::detail
