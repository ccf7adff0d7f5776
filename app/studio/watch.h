#pragma once
// Watching a scene's files for changes made elsewhere (an artist saving from Krita or
// Photoshop): polled modification times and sizes, debounced, so a half-written file is not
// reloaded until it has stopped changing (docs/studio.md, "Live reload").
#include <chrono>
#include <string>
#include <vector>

namespace mock3d::studio {

class FileWatcher {
 public:
  /// `settle`: how long a changed file must stay unchanged before it is reported.
  explicit FileWatcher(std::chrono::milliseconds settle = std::chrono::milliseconds(250));
  /// Replaces the watched set (absolute or relative paths; missing files are watched for appearing).
  void watch(const std::vector<std::string>& paths);
  /// Polls (cheap: one stat per file; call every frame or every ~100 ms) and returns the files
  /// that changed and have settled since the last report.
  std::vector<std::string> poll();

 private:
  struct Entry {
    std::string path;
    long long mtime_ns = -1, size = -1;     ///< as last reported (-1: missing)
    long long seen_mtime = -1, seen_size = -1;  ///< as last seen
    std::chrono::steady_clock::time_point seen_at{};
    bool pending = false;
  };
  std::chrono::milliseconds settle_;
  std::vector<Entry> entries_;
};

}  // namespace mock3d::studio
