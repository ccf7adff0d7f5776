#include "studio/watch.h"

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace fs = std::filesystem;

// Conventions: a file's state is (modification time in ns since the file clock's epoch, size in
// bytes); a missing file, or anything that is not a regular file, is size -1 (its mtime then -1
// too, whatever the clock's epoch, so two missing states compare equal). A change is reported
// once the file has been seen in one state for `settle`, timed from the first poll that saw that
// state. A file that disappears is not reported (there is nothing to reload); its reappearance
// is.

namespace mock3d::studio {
namespace {

struct FileState {
  long long mtime_ns = -1, size = -1;
};

FileState state_of(const std::string& path) {
  std::error_code ec;
  const auto time = fs::last_write_time(path, ec);
  if (ec) return {};
  const auto size = fs::file_size(path, ec);  // fails for folders and other non-files
  if (ec) return {};
  return {std::chrono::duration_cast<std::chrono::nanoseconds>(time.time_since_epoch()).count(),
          static_cast<long long>(size)};
}

}  // namespace

FileWatcher::FileWatcher(std::chrono::milliseconds settle) : settle_(settle) {}

void FileWatcher::watch(const std::vector<std::string>& paths) {
  // Files watched before keep their state (a pending change is not lost, nothing is re-reported);
  // new ones start from their state now.
  std::vector<Entry> next;
  next.reserve(paths.size());
  const auto now = std::chrono::steady_clock::now();
  for (const std::string& path : paths) {
    auto named = [&path](const Entry& e) { return e.path == path; };
    if (std::any_of(next.begin(), next.end(), named)) continue;
    const auto old = std::find_if(entries_.begin(), entries_.end(), named);
    if (old != entries_.end()) {
      next.push_back(std::move(*old));
      continue;
    }
    Entry e;
    e.path = path;
    const FileState s = state_of(path);
    e.mtime_ns = e.seen_mtime = s.mtime_ns;
    e.size = e.seen_size = s.size;
    e.seen_at = now;
    next.push_back(std::move(e));
  }
  entries_ = std::move(next);
}

std::vector<std::string> FileWatcher::poll() {
  std::vector<std::string> changed;
  const auto now = std::chrono::steady_clock::now();
  for (Entry& e : entries_) {
    const FileState s = state_of(e.path);
    if (s.mtime_ns != e.seen_mtime || s.size != e.seen_size) {
      e.seen_mtime = s.mtime_ns;
      e.seen_size = s.size;
      e.seen_at = now;
      e.pending = true;
    }
    if (!e.pending || now - e.seen_at < settle_) continue;
    e.pending = false;
    if (e.seen_mtime == e.mtime_ns && e.seen_size == e.size) continue;  // back as it was reported
    e.mtime_ns = e.seen_mtime;
    e.size = e.seen_size;
    if (e.size >= 0) changed.push_back(e.path);
  }
  return changed;
}

}  // namespace mock3d::studio
