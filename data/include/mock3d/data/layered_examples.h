#pragma once
// The layered example files: a still life painted as an artist's layers, saved as OpenRaster the
// way Krita saves it (each layer cropped to what it covers, at its offset; one scene layer as a
// group) and as a layered 8-bit Photoshop document, both without any mock3d file inside, for
// `mock3d import-ora` and `import-psd` (docs/layered-files.md).
#include <array>
#include <string>
#include <utility>
#include <vector>

namespace mock3d::data {

struct LayeredExample {
  std::string ora, psd;  ///< the files written
  int width = 0, height = 0;
  /// Where each layer lies on the canvas (x, y, width, height), by its name in the files.
  std::vector<std::pair<std::string, std::array<int, 4>>> rects;
};

/// Writes dir/layered/still_life.ora and still_life.psd (folders created).
LayeredExample write_layered_examples(const std::string& dir);

}  // namespace mock3d::data
