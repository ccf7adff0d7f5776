#pragma once
// The studio's document (docs/studio.md): the scene being edited, its file, undo and redo, and
// the autosave that survives a crash. Plain data and files, no window: the studio's panels edit
// a Document; tests drive it directly.
#include <optional>
#include <string>
#include <vector>

#include "mock3d/core/scene.h"

namespace mock3d::studio {

class Document {
 public:
  /// An empty document (no file yet): one default light, no layers.
  Document();
  /// Opens a scene file (load_scene's errors propagate).
  explicit Document(const std::string& scene_path);

  const Scene& scene() const { return scene_; }
  const std::string& path() const { return path_; }  ///< "" until saved
  bool dirty() const { return dirty_; }

  /// Records an edit: `after` becomes the scene; the scene before goes on the undo stack (the
  /// redo stack is cleared); `what` names it for the status line ("move light 0"). A run of
  /// edits with the same `merge_key` (a drag's every step, a slider held) makes one undo step
  /// until end_merge() is called. Writes the autosave.
  void edit(const Scene& after, const std::string& what, const std::string& merge_key = "");
  void end_merge();
  bool can_undo() const;
  std::size_t undo_depth() const { return undo_.size(); }  ///< undo steps recorded
  bool can_redo() const;
  /// Steps back / forward; returns what was undone / redone ("" when nothing). Writes the autosave.
  std::string undo();
  std::string redo();

  /// Saves to `path` (or the current path when empty) with the CLI's scene writer (save_scene),
  /// atomically; the document is then clean and its autosave removed. Relative image paths are
  /// rewritten so they still name the same files from the new folder.
  void save(const std::string& path = "");

  /// The autosave beside the file: "<dir>/.<name>.autosave" (for an unsaved document,
  /// "<cwd>/.untitled.mock3d-scene.autosave"). Written on every edit, undo and redo (scene JSON,
  /// atomically), removed on save and on a clean close.
  std::string autosave_path() const;
  /// An autosave left by a session that did not end cleanly, for a document opened from
  /// `scene_path`, when it holds a scene other than the file's; nullopt otherwise.
  static std::optional<std::string> pending_autosave(const std::string& scene_path);
  /// Takes the autosave's scene as an edit (undoable, dirty), removing nothing.
  void recover(const std::string& autosave);
  /// Removes the autosave (a clean close, or the user declined the recovery).
  void discard_autosave();

 private:
  void write_autosave() const;
  Scene scene_;
  std::string path_;
  bool dirty_ = false;
  std::vector<std::pair<std::string, std::string>> undo_, redo_;  ///< (scene JSON, what)
  std::string merge_key_;
};

}  // namespace mock3d::studio
