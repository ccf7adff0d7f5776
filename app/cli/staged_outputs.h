#pragma once
// The outputs of one command run, written all or nothing (core/output_set.h), and a render of a
// scene whose maps are among them before they are renamed into place.
#include <map>
#include <string>
#include <vector>

#include "mock3d/core/image.h"
#include "mock3d/core/output_set.h"
#include "mock3d/core/scene.h"

namespace mock3d::app {

/// Refuses, before any work, a folder a command is to create or fill that cannot be: a regular
/// file in its place or in its path. Error "<dir>: <that file> is a file, not a folder".
void check_folder_target(const std::string& dir);

class StagedOutputs {
 public:
  /// The temporary path to write `target` to now.
  std::string stage(const std::string& target);
  /// A 16-bit (float for .exr) data map, staged.
  void data_map(const std::string& target, const Image& image);
  /// Renders `scene` (whose maps may be staged files of this run) and stages the image at `target`.
  void render(const Scene& scene, const std::string& target);
  /// Renames everything into place; returns the targets.
  std::vector<std::string> commit();

 private:
  OutputSet files_;
  std::map<std::string, std::string> staged_;  ///< absolute target -> temporary
};

}  // namespace mock3d::app
