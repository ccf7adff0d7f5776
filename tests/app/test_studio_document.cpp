// The studio's document (undo and redo as snapshots, save and save-as, the autosave) and its
// file watcher (app/studio). No window: the document and the watcher are driven directly.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "mock3d/core/error.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"
#include "studio/document.h"
#include "studio/watch.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

namespace fs = std::filesystem;
using studio::Document;
using studio::FileWatcher;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// <dir>/proj/scene.json with images in proj/maps, one folder up (shared/) and at an absolute
// path; the image files exist (any bytes: only their names matter here). Returns the scene's path.
std::string write_project(const std::string& dir) {
  fs::create_directories(dir + "/proj/maps");
  fs::create_directories(dir + "/shared");
  for (const char* f :
       {"/proj/maps/ball_shape.png", "/proj/maps/ball_dark.png", "/shared/paper.png", "/shared/env.png"})
    write_text_file(dir + f, "not really a png");
  const std::string env = fs::absolute(dir + "/shared/env.png").lexically_normal().string();
  write_text_file(dir + "/proj/scene.json", R"({"format": "mock3d-scene/1", "background": "../shared/paper.png",
    "environment": ")" + env + R"(", "light": {"position": [0.2, 0.8, 0.6]},
    "layers": [{"shape": "maps/ball_shape.png", "dark": "maps/ball_dark.png", "light": "#ffd9a0"}]})");
  return dir + "/proj/scene.json";
}

Scene moved_light(Scene s, double x) {
  s.lights[0].position.x = x;
  return s;
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec);
}

TEST(Document, EditUndoRedoNameTheirSteps) {
  const std::string path = write_project(test::temp_dir());
  Document doc(path);
  const std::string original = scene_to_json(doc.scene());
  EXPECT_EQ(doc.path(), path);
  EXPECT_FALSE(doc.dirty());
  EXPECT_FALSE(doc.can_undo());
  EXPECT_EQ(doc.undo(), "");

  doc.edit(moved_light(doc.scene(), 0.1), "move light 0");
  const std::string moved = scene_to_json(doc.scene());
  Scene s = doc.scene();
  s.layers[0].alpha = 0.5;
  doc.edit(s, "layer 0 alpha");
  EXPECT_TRUE(doc.dirty());
  EXPECT_DOUBLE_EQ(doc.scene().layers[0].alpha, 0.5);

  EXPECT_EQ(doc.undo(), "layer 0 alpha");
  EXPECT_EQ(scene_to_json(doc.scene()), moved);
  EXPECT_TRUE(doc.can_redo());
  EXPECT_EQ(doc.redo(), "layer 0 alpha");
  EXPECT_DOUBLE_EQ(doc.scene().layers[0].alpha, 0.5);
  EXPECT_EQ(doc.redo(), "");
  EXPECT_EQ(doc.undo(), "layer 0 alpha");
  EXPECT_EQ(doc.undo(), "move light 0");
  EXPECT_EQ(scene_to_json(doc.scene()), original);
  EXPECT_FALSE(doc.can_undo());
  EXPECT_FALSE(doc.dirty()) << "back to the file's scene";

  EXPECT_EQ(doc.redo(), "move light 0");
  ASSERT_TRUE(doc.can_redo());
  doc.edit(moved_light(doc.scene(), 0.7), "move light 0");
  EXPECT_FALSE(doc.can_redo()) << "a new edit clears the redo stack";

  // An edit that changes nothing a file holds is no step; an invalid scene is refused, unrecorded.
  doc.edit(doc.scene(), "nothing");
  EXPECT_EQ(doc.undo(), "move light 0");
  Scene bad = doc.scene();
  bad.layers[0].alpha = 2.0;
  EXPECT_THROW(doc.edit(bad, "bad alpha"), Error);
  EXPECT_EQ(scene_to_json(doc.scene()), moved);
  EXPECT_EQ(doc.undo(), "move light 0");
  doc.discard_autosave();
}

TEST(Document, ARunOfEditsWithOneMergeKeyIsOneStep) {
  const std::string path = write_project(test::temp_dir());
  Document doc(path);
  const std::string original = scene_to_json(doc.scene());
  for (int i = 1; i <= 10; ++i) doc.edit(moved_light(doc.scene(), 0.05 * i), "move light 0", "drag light 0");
  const std::string dragged = scene_to_json(doc.scene());
  EXPECT_EQ(doc.undo(), "move light 0");
  EXPECT_EQ(scene_to_json(doc.scene()), original);
  EXPECT_FALSE(doc.can_undo());
  EXPECT_EQ(doc.redo(), "move light 0");
  EXPECT_EQ(scene_to_json(doc.scene()), dragged);

  // end_merge() splits two drags with the same key; so does an edit under another key.
  Document two(path);
  for (int i = 1; i <= 3; ++i) two.edit(moved_light(two.scene(), 0.1 * i), "move light 0", "drag light 0");
  const std::string first_drag = scene_to_json(two.scene());
  two.end_merge();
  for (int i = 4; i <= 6; ++i) two.edit(moved_light(two.scene(), 0.1 * i), "move light 0", "drag light 0");
  Scene s = two.scene();
  s.layers[0].alpha = 0.25;
  two.edit(s, "layer 0 alpha", "slider alpha");
  two.edit(moved_light(two.scene(), 0.9), "move light 0", "drag light 0");
  EXPECT_EQ(two.undo(), "move light 0");
  EXPECT_EQ(two.undo(), "layer 0 alpha");
  EXPECT_EQ(two.undo(), "move light 0");
  EXPECT_EQ(scene_to_json(two.scene()), first_drag);
  EXPECT_EQ(two.undo(), "move light 0");
  EXPECT_EQ(scene_to_json(two.scene()), original);
  EXPECT_FALSE(two.can_undo());
  two.discard_autosave();
}

TEST(Document, UndoThenSaveWritesTheSameBytes) {
  const std::string path = write_project(test::temp_dir());
  Document doc(path);
  Scene s = doc.scene();
  s.lights[0].position = {0.1 + 0.2, 1.0 / 3.0, 2e-7};  // doubles with no short decimal form
  s.layers[0].remap.center = std::nextafter(0.1, 1.0);
  doc.edit(s, "odd numbers");
  doc.save();
  EXPECT_FALSE(doc.dirty());
  EXPECT_FALSE(fs::exists(doc.autosave_path())) << "saving removes the autosave";
  const std::string before = read_text_file(path);

  doc.edit(moved_light(doc.scene(), 0.9), "move light 0");
  s = doc.scene();
  s.layers[0].shape_options.quality = 0.7;
  doc.edit(s, "quality");
  doc.undo();
  doc.undo();
  EXPECT_FALSE(doc.dirty());
  doc.save();
  EXPECT_EQ(read_text_file(path), before);
  EXPECT_EQ(load_scene(path).lights[0].position.x, 0.1 + 0.2);
}

TEST(Document, SaveAsIntoAnotherFolderKeepsImagesResolvable) {
  const std::string dir = test::temp_dir();
  const std::string path = write_project(dir);
  Document doc(path);
  const Scene original = doc.scene();
  doc.edit(moved_light(doc.scene(), 0.3), "move light 0");

  fs::create_directories(dir + "/out/deep");
  const std::string copy = dir + "/out/deep/copy.json";
  doc.save(copy);
  EXPECT_EQ(doc.path(), copy);
  EXPECT_FALSE(doc.dirty());

  const Scene saved = load_scene(copy);
  EXPECT_EQ(saved.layers[0].shape, "../../proj/maps/ball_shape.png");
  EXPECT_TRUE(same_file(saved.resolve(saved.layers[0].shape), original.resolve(original.layers[0].shape)));
  EXPECT_TRUE(same_file(saved.resolve(saved.layers[0].controls.images[0].path),
                        original.resolve(original.layers[0].controls.images[0].path)));
  EXPECT_TRUE(same_file(saved.resolve(saved.background.path), dir + "/shared/paper.png"));
  EXPECT_EQ(saved.environment.path, original.environment.path) << "absolute paths are kept";
  EXPECT_FALSE(saved.layers[0].controls.images[1].is_image());
  EXPECT_TRUE(same_file(doc.scene().resolve(doc.scene().layers[0].shape), dir + "/proj/maps/ball_shape.png"));

  // The undo stack moved with the document: the scene before the edit still names the files.
  EXPECT_EQ(doc.undo(), "move light 0");
  EXPECT_TRUE(same_file(doc.scene().resolve(doc.scene().layers[0].shape), dir + "/proj/maps/ball_shape.png"));
  EXPECT_TRUE(same_file(doc.scene().resolve(doc.scene().background.path), dir + "/shared/paper.png"));
  doc.save();
  EXPECT_TRUE(same_file(load_scene(copy).resolve(load_scene(copy).layers[0].shape), dir + "/proj/maps/ball_shape.png"));

  // The original file is untouched; saving under another name in the same folder keeps paths.
  EXPECT_EQ(load_scene(path).layers[0].shape, "maps/ball_shape.png");
  Document same(path);
  same.save(dir + "/proj/renamed.json");
  EXPECT_EQ(load_scene(dir + "/proj/renamed.json").layers[0].shape, "maps/ball_shape.png");
}

TEST(Document, UntitledAndLayerlessDocuments) {
  Document doc;
  EXPECT_EQ(doc.path(), "");
  EXPECT_EQ(doc.scene().lights.size(), 1u);
  EXPECT_TRUE(doc.scene().layers.empty());
  EXPECT_FALSE(doc.dirty());
  EXPECT_EQ(doc.autosave_path(), (fs::current_path() / ".untitled.mock3d-scene.autosave").string());
  EXPECT_THROW(doc.save(), Error) << "no file yet";

  // Deleting the last layer is an edit like any other; saving it is refused (no file could load).
  const std::string path = write_project(test::temp_dir());
  Document d(path);
  Scene s = d.scene();
  s.layers.clear();
  d.edit(s, "delete layer 0");
  EXPECT_TRUE(d.scene().layers.empty());
  EXPECT_THROW(d.save(), Error);
  EXPECT_EQ(d.undo(), "delete layer 0");
  EXPECT_EQ(d.scene().layers.size(), 1u);
  EXPECT_EQ(d.redo(), "delete layer 0");
  EXPECT_TRUE(d.scene().layers.empty());
  d.discard_autosave();
}

TEST(Document, AutosaveIsWrittenOnEditAndRemovedOnSave) {
  const std::string dir = test::temp_dir();
  const std::string path = write_project(dir);
  Document doc(path);
  EXPECT_EQ(doc.autosave_path(), dir + "/proj/.scene.json.autosave");
  EXPECT_FALSE(fs::exists(doc.autosave_path()));
  doc.edit(moved_light(doc.scene(), 0.4), "move light 0");
  ASSERT_TRUE(fs::exists(doc.autosave_path()));

  const auto env = nlohmann::json::parse(read_text_file(doc.autosave_path()));
  const std::string base = env.at("base_dir").get<std::string>();
  EXPECT_TRUE(fs::path(base).is_absolute());
  EXPECT_TRUE(same_file(base, dir + "/proj"));
  const Scene autosaved = parse_scene(env.at("scene").dump(), "autosave", base);
  EXPECT_EQ(scene_to_json(autosaved), scene_to_json(doc.scene()));
  EXPECT_TRUE(same_file(autosaved.resolve(autosaved.layers[0].shape), dir + "/proj/maps/ball_shape.png"));

  doc.undo();
  EXPECT_EQ(scene_to_json(
                parse_scene(nlohmann::json::parse(read_text_file(doc.autosave_path())).at("scene").dump(), "a", base)),
            scene_to_json(load_scene(path)))
      << "undo rewrites the autosave";
  doc.redo();
  doc.save();
  EXPECT_FALSE(fs::exists(doc.autosave_path()));
}

TEST(Document, ACrashLeavesAnAutosaveToRecover) {
  const std::string dir = test::temp_dir();
  const std::string path = write_project(dir);
  EXPECT_EQ(Document::pending_autosave(path), std::nullopt) << "no autosave";

  std::string edited;
  {
    Document session(path);  // edited, then gone without a clean close: a crash
    Scene s = session.scene();
    s.layers[0].alpha = 0.6;
    session.edit(s, "layer 0 alpha");
    session.edit(moved_light(session.scene(), 0.15), "move light 0");
    edited = scene_to_json(session.scene());
  }
  const std::string autosave = dir + "/proj/.scene.json.autosave";
  ASSERT_TRUE(fs::exists(autosave)) << "the destructor must leave the autosave";
  const auto pending = Document::pending_autosave(path);
  ASSERT_TRUE(pending.has_value());
  EXPECT_TRUE(same_file(*pending, autosave));

  Document doc(path);
  doc.recover(*pending);
  EXPECT_TRUE(doc.dirty());
  EXPECT_EQ(scene_to_json(doc.scene()), edited);
  EXPECT_EQ(doc.path(), path) << "the recovered document is the scene file's, not the autosave's";
  EXPECT_TRUE(same_file(doc.scene().base_dir, dir + "/proj"));
  EXPECT_TRUE(same_file(doc.scene().resolve(doc.scene().layers[0].shape), dir + "/proj/maps/ball_shape.png"));
  EXPECT_EQ(doc.undo(), "recover autosave");
  EXPECT_EQ(scene_to_json(doc.scene()), scene_to_json(load_scene(path)));
  EXPECT_FALSE(doc.dirty());
  // The autosave now holds the file's scene: nothing to recover.
  EXPECT_EQ(Document::pending_autosave(path), std::nullopt);
  EXPECT_TRUE(fs::exists(autosave));
  doc.discard_autosave();
  EXPECT_FALSE(fs::exists(autosave));
  EXPECT_EQ(Document::pending_autosave(path), std::nullopt);
}

TEST(Document, RecoveryAfterTheProjectMovedKeepsImagesResolvable) {
  // The autosave names its base_dir; moved with the project (the old folder gone), the
  // autosave's own folder is the base, and the recovered paths still name the moved files.
  const std::string dir = test::temp_dir();
  {
    Document session(write_project(dir + "/a"));
    session.edit(moved_light(session.scene(), 0.25), "move light 0");
  }
  fs::rename(dir + "/a", dir + "/b");
  const std::string path = dir + "/b/proj/scene.json";
  const auto pending = Document::pending_autosave(path);
  ASSERT_TRUE(pending.has_value());
  Document doc(path);
  doc.recover(*pending);
  EXPECT_DOUBLE_EQ(doc.scene().lights[0].position.x, 0.25);
  EXPECT_EQ(doc.scene().layers[0].shape, "maps/ball_shape.png");
  EXPECT_TRUE(same_file(doc.scene().resolve(doc.scene().background.path), dir + "/b/shared/paper.png"));
  doc.save();
  EXPECT_EQ(Document::pending_autosave(path), std::nullopt);
}

// Polls every 10 ms until `watcher` reports something or `limit` passes.
std::vector<std::string> poll_until_reported(FileWatcher& watcher, milliseconds limit) {
  const auto end = Clock::now() + limit;
  while (Clock::now() < end) {
    auto changed = watcher.poll();
    if (!changed.empty()) return changed;
    std::this_thread::sleep_for(milliseconds(10));
  }
  return {};
}

std::vector<std::string> poll_for(FileWatcher& watcher, milliseconds time) {
  std::vector<std::string> all;
  const auto end = Clock::now() + time;
  while (Clock::now() < end) {
    for (auto& p : watcher.poll()) all.push_back(p);
    std::this_thread::sleep_for(milliseconds(10));
  }
  return all;
}

constexpr milliseconds kSettle{100};

TEST(FileWatcher, ARewrittenFileIsReportedOnceAfterSettling) {
  const std::string dir = test::temp_dir();
  const std::string a = dir + "/a.png", b = dir + "/b.png";
  write_text_file(a, "first");
  write_text_file(b, "other");
  FileWatcher watcher(kSettle);
  watcher.watch({a, b});
  EXPECT_TRUE(watcher.poll().empty());

  const auto written = Clock::now();
  write_text_file(a, "second version");
  EXPECT_TRUE(watcher.poll().empty()) << "not before it settled";
  const auto changed = poll_until_reported(watcher, milliseconds(1000));
  const auto reported = Clock::now();
  EXPECT_EQ(changed, std::vector<std::string>{a});
  EXPECT_GE(reported - written, kSettle);
  EXPECT_TRUE(poll_for(watcher, milliseconds(150)).empty()) << "reported once";
}

TEST(FileWatcher, AFileBeingWrittenIsReportedOnlyOnceItStops) {
  const std::string dir = test::temp_dir();
  const std::string a = dir + "/painting.png";
  write_text_file(a, "0");
  FileWatcher watcher(kSettle);
  watcher.watch({a});

  // Rewritten every 50 ms for 400 ms, polled every 10 ms in between. A poll only runs while the
  // last write is under 50 ms old, so a stalled test thread cannot look like a settled file.
  std::string content = "0";
  auto last_write = Clock::now();
  const auto end = last_write + milliseconds(400);
  std::vector<std::string> early;
  while (Clock::now() < end) {
    if (Clock::now() - last_write >= milliseconds(50)) {
      content += "x";  // another size too, whatever the file system's time resolution
      write_text_file(a, content);
      last_write = Clock::now();
    }
    for (auto& p : watcher.poll()) early.push_back(p);
    std::this_thread::sleep_for(milliseconds(10));
  }
  EXPECT_TRUE(early.empty()) << "reported while still being written";
  const auto changed = poll_until_reported(watcher, milliseconds(1000));
  EXPECT_EQ(changed, std::vector<std::string>{a});
  EXPECT_GE(Clock::now() - last_write, kSettle);
  EXPECT_TRUE(watcher.poll().empty());
}

TEST(FileWatcher, AMissingFileThatAppearsIsReported) {
  const std::string dir = test::temp_dir();
  const std::string a = dir + "/later.png";
  FileWatcher watcher(kSettle);
  watcher.watch({a});
  EXPECT_TRUE(poll_for(watcher, milliseconds(30)).empty());
  write_text_file(a, "here now");
  EXPECT_EQ(poll_until_reported(watcher, milliseconds(1000)), std::vector<std::string>{a});
  // Gone again: not reported (nothing to reload); back again: reported.
  fs::remove(a);
  EXPECT_TRUE(poll_for(watcher, kSettle + milliseconds(50)).empty());
  write_text_file(a, "back");
  EXPECT_EQ(poll_until_reported(watcher, milliseconds(1000)), std::vector<std::string>{a});
}

TEST(FileWatcher, UnchangedFilesAreNotReported) {
  const std::string dir = test::temp_dir();
  const std::string a = dir + "/a.png", b = dir + "/b.png";
  write_text_file(a, "a");
  write_text_file(b, "b");
  FileWatcher watcher(kSettle);
  watcher.watch({a, b, dir + "/never.png"});
  EXPECT_TRUE(poll_for(watcher, milliseconds(250)).empty());
  // Re-watching keeps what was seen: a pending change survives, nothing is re-reported.
  write_text_file(a, "changed");
  EXPECT_TRUE(watcher.poll().empty());
  watcher.watch({b, a});
  EXPECT_EQ(poll_until_reported(watcher, milliseconds(1000)), std::vector<std::string>{a});
  EXPECT_TRUE(poll_for(watcher, milliseconds(120)).empty());
}

}  // namespace
}  // namespace mock3d
