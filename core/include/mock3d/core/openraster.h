#pragma once
// OpenRaster (.ora, what Krita, GIMP and MyPaint save): a zip whose first member "mimetype" holds
// "image/openraster" stored, a "stack.xml" describing the layers, each a PNG member placed at an
// offset on the canvas, and "mergedimage.png" / "Thumbnails/thumbnail.png" (docs/layered-files.md).
//
// OraReader refuses (mock3d::Error naming the file and the member or the XML element) what does
// not follow that: a mimetype that is missing, not first, compressed or not "image/openraster";
// a stack.xml that is not well-formed XML or lacks <image w h><stack>; a canvas over the image
// limits; a layer whose src is not a PNG member of the archive; a number attribute that is not one.
// Nothing is inflated before its declared size is checked (zip_archive.h).
#include <cstdint>
#include <string>
#include <vector>

#include "mock3d/core/image.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/zip_archive.h"

namespace mock3d {

inline constexpr const char* kOraMimetype = "image/openraster";
/// The member export-ora stores the whole scene file in.
inline constexpr const char* kOraSceneMember = "mock3d/scene.json";
/// The most layers read from one layered file.
inline constexpr int kMaxFileLayers = 1024;

struct OraLayer {
  std::string name;   ///< the layer's name attribute ("" when it has none)
  std::string group;  ///< the names of the stacks (groups) it sits in, outermost first, joined by "."
  std::string src;    ///< its PNG member
  int x = 0, y = 0;   ///< offset of its top-left pixel on the canvas (y down)
  bool visible = true;
  double opacity = 1.0;
};

struct OraDocument {
  int width = 0, height = 0;
  std::vector<OraLayer> layers;  ///< bottom first (stack.xml lists the top first)
};

class OraReader {
 public:
  explicit OraReader(const std::string& path, const ImageLimits& limits = {});
  /// An archive held in memory; `name` names it in errors.
  OraReader(std::vector<std::uint8_t> bytes, const std::string& name, const ImageLimits& limits = {});

  const OraDocument& document() const { return document_; }
  bool has_member(const std::string& name) const { return zip_.find(name) >= 0; }
  /// A member's bytes (at most `max_bytes`).
  std::vector<std::uint8_t> member(const std::string& name, std::uint64_t max_bytes);
  /// A PNG member decoded as stored (ImageRole::Data, no colour conversion) under the limits;
  /// `bits` receives its bits per sample.
  Image image(const std::string& member_name, int* bits = nullptr);
  const std::string& path() const { return zip_.name(); }

 private:
  void parse();
  ZipReader zip_;
  ImageLimits limits_;
  OraDocument document_;
};

struct OraLayerOut {
  std::string name;
  std::vector<std::uint8_t> png;  ///< the layer's PNG file
  int x = 0, y = 0;
  bool visible = true;
};

struct OraOut {
  int width = 0, height = 0;
  std::vector<OraLayerOut> layers;          ///< top first, as stack.xml lists them
  std::vector<std::uint8_t> merged_png;     ///< mergedimage.png (the canvas size)
  std::vector<std::uint8_t> thumbnail_png;  ///< Thumbnails/thumbnail.png (at most 256 per side)
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> extra;  ///< further members (kOraSceneMember)
};

/// The member name a layer's PNG is stored under ("data/<name>.png", the name made safe and unique).
std::vector<std::string> ora_member_names(const std::vector<OraLayerOut>& layers);

/// Writes `ora` to `path` (a temporary file of the zip library, renamed when complete). Layers are
/// stored under ora_member_names(ora.layers).
void write_openraster(const std::string& path, const OraOut& ora);

/// The stack.xml text for `ora` (its layers under `members`).
std::string ora_stack_xml(const OraOut& ora, const std::vector<std::string>& members);

}  // namespace mock3d
