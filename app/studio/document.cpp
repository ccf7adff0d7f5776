#include "studio/document.h"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <system_error>
#include <utility>

#include "mock3d/core/error.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"

namespace fs = std::filesystem;
using nlohmann::json;

// Conventions of this file:
// - A snapshot (undo_, redo_) is scene_to_json's text re-dumped without indentation: the same
//   values (nlohmann writes every double in its shortest round-trip form), about half the bytes.
//   Every snapshot's relative paths are relative to the document's current base_dir; save-as
//   into another folder rewrites the stacks with the scene.
// - The document's scene is always a round trip through that text (edit() stores what
//   parse_scene reads back), so undo, redo and save see exactly the scene the panels see, and a
//   scene parse_scene would refuse never becomes current.
// - The autosave is an envelope {"format": "mock3d-autosave/1", "source", "base_dir", "scene"}:
//   "scene" is the scene's JSON, "base_dir" the absolute folder its relative paths resolve
//   against (the scene file's folder, or the working folder of an untitled document).
// - pending_autosave() returns the autosave's path; recover() takes that path.
// - A failure to write the autosave is thrown (an Error naming it) after the edit, undo or redo
//   has been recorded: the document stays consistent, the status line can say why.

namespace mock3d::studio {
namespace {

constexpr const char* kAutosaveFormat = "mock3d-autosave/1";

// A folder as Scene::base_dir holds it ("" is the working folder), absolute and normal, without
// a trailing separator.
fs::path absolute_dir(const std::string& dir) {
  fs::path p = (dir.empty() ? fs::current_path() : fs::absolute(dir)).lexically_normal();
  if (!p.has_filename() && p != p.root_path()) p = p.parent_path();
  return p;
}

// The same folder with symbolic links resolved (as far as it exists), so that ".." steps in a
// relative path computed from it climb the folders the file system climbs.
fs::path physical_dir(const std::string& dir) {
  const fs::path p = absolute_dir(dir);
  std::error_code ec;
  fs::path c = fs::weakly_canonical(p, ec);
  return ec ? p : c;
}

// The folder load_scene() resolves a scene file's relative paths against.
std::string folder_of(const std::string& scene_path) {
  const std::string dir = fs::path(scene_path).parent_path().string();
  return dir.empty() ? "." : dir;
}

std::string autosave_for(const std::string& scene_path) {
  if (scene_path.empty()) return (fs::current_path() / ".untitled.mock3d-scene.autosave").string();
  const fs::path p(scene_path);
  return (p.parent_path() / ("." + p.filename().string() + ".autosave")).string();
}

// Rewrites `scene`'s relative image paths, written against folder `from`, to name the same files
// from folder `to` (both as Scene::base_dir holds them). Absolute paths and constants are kept.
// The folders are compared and related physically; the path below `from` is kept as written (a
// link it names stays a link).
void rewrite_paths(Scene& scene, const std::string& from, const std::string& to) {
  const fs::path src = physical_dir(from), dst = physical_dir(to);
  if (src == dst) return;
  auto rewrite = [&](std::string& path) {
    if (path.empty() || fs::path(path).is_absolute()) return;
    const fs::path target = (src / path).lexically_normal();
    const fs::path rel = target.lexically_relative(dst);
    path = rel.empty() ? target.generic_string() : rel.generic_string();
  };
  rewrite(scene.background.path);
  rewrite(scene.environment.path);
  for (Layer& layer : scene.layers) {
    rewrite(layer.shape);
    rewrite(layer.displacement);
    for (ColourSource& image : layer.controls.images) rewrite(image.path);
    rewrite(layer.reflection.gloss_image);
  }
}

std::string compact(const std::string& scene_json) {
  return json::parse(scene_json).dump();
}

// parse_scene, but a scene without layers is allowed: a file needs one, a document being edited
// may have none (the last layer deleted, an untitled document).
Scene parse_document_scene(const std::string& text, const std::string& source, const std::string& base_dir) {
  try {
    return parse_scene(text, source, base_dir);
  } catch (const Error&) {
    json j = json::parse(text, nullptr, false);
    if (!j.is_object() || !j.contains("layers") || j["layers"] != json::array()) throw;
    j["layers"] = json::array({json{{"shape", "-"}}});
    Scene s = parse_scene(j.dump(), source, base_dir);
    s.layers.clear();
    return s;
  }
}

// An autosave's scene; its base_dir is the envelope's (or the autosave's own folder when that
// folder no longer exists: the project was moved along with its autosave).
Scene read_autosave(const std::string& file) {
  const std::string text = read_text_file(file);
  const json env = json::parse(text, nullptr, false);
  const auto format = env.is_object() ? env.find("format") : env.end();
  if (format == env.end() || *format != kAutosaveFormat)
    fail(file, std::string("not a mock3d autosave (expected \"format\": \"") + kAutosaveFormat + "\")");
  const auto base = env.find("base_dir");
  const auto scene = env.find("scene");
  if (base == env.end() || !base->is_string()) fail(file, "base_dir: missing or not a string");
  if (scene == env.end() || !scene->is_object()) fail(file, "scene: missing or not an object");
  std::string base_dir = base->get<std::string>();
  std::error_code ec;
  if (!fs::is_directory(base_dir, ec)) base_dir = absolute_dir(folder_of(file)).string();
  return parse_document_scene(scene->dump(), file, base_dir);
}

}  // namespace

Document::Document() = default;

Document::Document(const std::string& scene_path) : scene_(load_scene(scene_path)), path_(scene_path) {}

void Document::edit(const Scene& after, const std::string& what, const std::string& merge_key) {
  const std::string text = scene_to_json(after);
  const std::string current = scene_to_json(scene_);
  if (text == current) return;  // nothing a file would hold changed: no undo step
  Scene next = parse_document_scene(text, scene_.source_path, scene_.base_dir);  // refuses bad values
  next.source_path = scene_.source_path;
  if (!merge_key.empty() && merge_key == merge_key_ && !undo_.empty()) {
    undo_.back().second = what;  // the run keeps its first "before"
  } else {
    undo_.emplace_back(compact(current), what);
  }
  redo_.clear();
  scene_ = std::move(next);
  merge_key_ = merge_key;
  dirty_ = true;
  write_autosave();
}

void Document::end_merge() {
  merge_key_.clear();
}

bool Document::can_undo() const {
  return !undo_.empty();
}

bool Document::can_redo() const {
  return !redo_.empty();
}

namespace {

// Moves the top of `from` onto `to`, making its scene current; returns its "what". `dirty` is
// set by comparing with the file's scene (read again), so an undo back to the saved state leaves
// the document clean; an edit always makes it dirty.
std::string step(std::vector<std::pair<std::string, std::string>>& from,
                 std::vector<std::pair<std::string, std::string>>& to, Scene& scene, const std::string& path,
                 bool& dirty) {
  if (from.empty()) return "";
  Scene restored = parse_document_scene(from.back().first, scene.source_path, scene.base_dir);
  restored.source_path = scene.source_path;
  std::string what = std::move(from.back().second);
  from.pop_back();
  to.emplace_back(compact(scene_to_json(scene)), what);
  scene = std::move(restored);
  dirty = true;
  if (!path.empty()) {
    try {
      dirty = scene_to_json(load_scene(path)) != scene_to_json(scene);
    } catch (const Error&) {
      // the file is gone or unreadable: unsaved
    }
  }
  return what;
}

}  // namespace

std::string Document::undo() {
  merge_key_.clear();
  std::string what = step(undo_, redo_, scene_, path_, dirty_);
  if (!what.empty()) write_autosave();
  return what;
}

std::string Document::redo() {
  merge_key_.clear();
  std::string what = step(redo_, undo_, scene_, path_, dirty_);
  if (!what.empty()) write_autosave();
  return what;
}

void Document::save(const std::string& path) {
  const std::string target = path.empty() ? path_ : path;
  if (target.empty()) fail("untitled", "the document has no file yet; save it under a name");
  if (scene_.layers.empty())
    fail(target, "layers: the scene has no layers, and a scene file needs one; add a layer before saving");
  const std::string base = folder_of(target);
  const bool moving = physical_dir(scene_.base_dir) != physical_dir(base);

  // Everything is prepared first and committed only once the file is written.
  Scene out = scene_;
  std::vector<std::pair<std::string, std::string>> undo, redo;
  if (moving) {
    rewrite_paths(out, scene_.base_dir, base);
    auto move_stack = [&](const std::vector<std::pair<std::string, std::string>>& stack, auto& moved) {
      for (const auto& [text, what] : stack) {
        Scene s = parse_document_scene(text, scene_.source_path, scene_.base_dir);
        rewrite_paths(s, scene_.base_dir, base);
        moved.emplace_back(compact(scene_to_json(s)), what);
      }
    };
    move_stack(undo_, undo);
    move_stack(redo_, redo);
  }
  out.source_path = target;
  out.base_dir = base;
  save_scene(out, target);

  const std::string old_autosave = autosave_path();
  scene_ = std::move(out);
  path_ = target;
  if (moving) {
    undo_ = std::move(undo);
    redo_ = std::move(redo);
  }
  dirty_ = false;
  merge_key_.clear();
  // The file holds the work now: a leftover autosave is only a nuisance, so failures are ignored.
  std::error_code ec;
  fs::remove(old_autosave, ec);
  fs::remove(autosave_path(), ec);
}

std::string Document::autosave_path() const {
  return autosave_for(path_);
}

std::optional<std::string> Document::pending_autosave(const std::string& scene_path) {
  const std::string file = autosave_for(scene_path);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  Scene saved;
  try {
    saved = read_autosave(file);
  } catch (const Error&) {
    return std::nullopt;  // unreadable: there is nothing to recover
  }
  try {
    const Scene on_disk = load_scene(scene_path);
    rewrite_paths(saved, saved.base_dir, on_disk.base_dir);
    if (scene_to_json(saved) == scene_to_json(on_disk)) return std::nullopt;
  } catch (const Error&) {
    // the scene file is gone or broken: the autosave is all there is
  }
  return file;
}

void Document::recover(const std::string& autosave) {
  // The recovered scene belongs to this document's file: its relative paths are rewritten from
  // the folder they were written against to the document's base_dir (the same folder unless
  // the project moved), and it is saved to path(), never to the autosave.
  Scene saved = read_autosave(autosave);
  rewrite_paths(saved, saved.base_dir, scene_.base_dir);
  saved.base_dir = scene_.base_dir;
  end_merge();
  edit(saved, "recover autosave");
}

void Document::discard_autosave() {
  const std::string file = autosave_path();
  std::error_code ec;
  fs::remove(file, ec);
  if (ec) fail(file, "cannot remove the autosave: " + ec.message());
}

void Document::write_autosave() const {
  json env;
  env["format"] = kAutosaveFormat;
  env["source"] = path_.empty() ? std::string() : fs::absolute(path_).lexically_normal().string();
  env["base_dir"] = absolute_dir(scene_.base_dir).string();
  env["scene"] = json::parse(scene_to_json(scene_));
  write_text_file(autosave_path(), env.dump(2) + "\n");
}

}  // namespace mock3d::studio
