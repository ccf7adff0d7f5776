#pragma once
// The bundled capture examples (docs/capture.md): synthetic photos of a torus, under a red and a
// green light with a calibration sphere, and under four white lights with four spheres.
// `mock3d make-examples DIR` writes them and captures each into its shape map and scene.
#include <string>
#include <vector>

namespace mock3d::data {

struct CaptureExample {
  std::string folder;               ///< dir/capture_red_green, dir/capture_lights
  std::vector<std::string> photos;  ///< the photos, in light order
  std::vector<std::string> spheres; ///< the sphere photos, one per photo (red/green: one)
  std::vector<std::string> dirs;    ///< lights: the true light directions, "x,y,z"
};

/// Writes both examples' photos under `dir` (folders created) and says what they are.
std::vector<CaptureExample> write_capture_examples(const std::string& dir);

}  // namespace mock3d::data
