#pragma once
// A file dialog drawn with Dear ImGui (there is none in Dear ImGui, and none packaged for it):
// the folder's sub-folders and the files with the wanted extensions, a path field that takes a
// typed or pasted path (Enter accepts), and Up / folder navigation. Modal; one open at a time.
#include <optional>
#include <string>
#include <vector>

namespace mock3d::studio {

class FileDialog {
 public:
  enum class Mode { Open, Save };
  /// Opens the dialog (drawn from the next draw() on). `extensions` like {".json", ".png"} ({}
  /// for all files); `start` a file or folder to begin in ("" for the working folder).
  void open(const std::string& title, Mode mode, const std::vector<std::string>& extensions, const std::string& start);
  bool is_open() const { return open_; }
  /// Draws the dialog when open; returns the chosen path once (then the dialog is closed), or
  /// nullopt. `cancelled()` tells a closed dialog from one still open.
  std::optional<std::string> draw();
  bool cancelled() const { return cancelled_; }

 private:
  void list_folder();
  std::string title_;
  Mode mode_ = Mode::Open;
  std::vector<std::string> extensions_;
  std::string folder_;
  std::string name_;  ///< the path field: a file name in folder_, or any path
  struct Entry {
    std::string name;
    bool folder;
  };
  std::vector<Entry> entries_;
  std::string error_;
  bool open_ = false, opened_now_ = false, cancelled_ = false;
};

}  // namespace mock3d::studio
