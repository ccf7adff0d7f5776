#pragma once
// The bundled sketches (mock3d-sketch/1 files, docs/sketch-format.md): a leaf with a midrib
// crease and veins, a tufted pillow, a glass bottle with a raised paper label (a displacement
// step), and a character head with an ear and a nose in front of it (layering). `mock3d
// make-examples DIR` writes them and sketches each into its shape map and scene.
#include <string>
#include <vector>

namespace mock3d::data {

struct SketchExample {
  std::string name;         ///< "leaf", ...: the folder is sketch_<name>, the file <name>.json
  std::string description;  ///< one line: what it shows
  std::string json;         ///< the sketch file's text
};

/// Every bundled sketch.
const std::vector<SketchExample>& sketch_examples();

/// Writes dir/sketch_<name>/<name>.json for each (with the folder's background.png and
/// environment.png, which the bottle's scene keys name), creating folders. Returns the sketch
/// files written.
std::vector<std::string> write_sketch_examples(const std::string& dir);

}  // namespace mock3d::data
