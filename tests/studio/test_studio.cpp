// The studio's window under Xvfb, driven with real X input (xdotool) and read back (xwd): each test
// starts `mock3d studio --trace` on a scene of its own and checks what the window shows against
// `mock3d render` of the same scene, and what it writes against the files (docs/studio.md).
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "mock3d/core/image_io.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"
#include "support/test_support.h"
#include "x_harness.h"

namespace fs = std::filesystem;

namespace mock3d::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------------------------------------
// A small full-stack scene: a 256 x 256 sphere with diffuse, ambient occlusion and shadows over
// a painted background, written by this test (not by the code under test).

constexpr int kSize = 256;

/// An encoded shape map of a sphere of radius r (pixels) centred in the image: (R, G) = (n + 1)/2,
/// B = thickness, A = coverage (1 inside, 0 outside).
Image sphere_map(int size, double r) {
  Image img(size, size, 4, 0.0f, Encoding::Data);
  const double c = 0.5 * size;
  for (int v = 0; v < size; ++v)
    for (int u = 0; u < size; ++u) {
      const double x = (u + 0.5 - c) / r, y = -(v + 0.5 - c) / r;  // y up
      const double q = x * x + y * y;
      if (q >= 1.0) continue;
      const double z = std::sqrt(1.0 - q);
      img.at(u, v, 0) = float(0.5 * (x + 1.0));
      img.at(u, v, 1) = float(0.5 * (y + 1.0));
      img.at(u, v, 2) = float(z);
      img.at(u, v, 3) = 1.0f;
    }
  return img;
}

/// A background with structure (so a wrong offset or a stale image shows): stripes and a ramp.
Image background(int size, float tint) {
  Image img(size, size, 3, 0.0f, Encoding::SRGB);
  for (int v = 0; v < size; ++v)
    for (int u = 0; u < size; ++u) {
      const bool stripe = ((u / 16) + (v / 16)) % 2 == 0;
      img.at(u, v, 0) = stripe ? 0.85f : 0.70f;
      img.at(u, v, 1) = (stripe ? 0.80f : 0.62f) * tint;
      img.at(u, v, 2) = float(0.5 + 0.4 * v / size);
    }
  return img;
}

/// Writes the scene into `dir`; returns the scene file. `extra_layer_keys` go into the layer.
std::string write_scene(const std::string& dir, const std::string& extra_layer_keys = "",
                        const std::string& light = R"({"type": "point", "position": [0.3, 0.75, 0.6]})") {
  fs::create_directories(dir);
  WriteOptions w;
  w.format = SampleFormat::U16;
  write_image(dir + "/shape.png", sphere_map(kSize, 80.0), w);
  write_image(dir + "/background.png", background(kSize, 1.0f));
  const std::string json = R"({
  "format": "mock3d-scene/1",
  "background": "background.png",
  "light": )" + light + R"(,
  "layers": [{
    "name": "sphere",
    "shape": "shape.png",
    "dark": [0.10, 0.08, 0.20, 1.0],
    "light": [0.98, 0.80, 0.55, 1.0],
    "ambient_occlusion": {"radius": 4, "spacing": 0.008, "gain": 2.0},
    "shadow": {"step": 0.004, "thickness_scale": 0.5, "film": 0.004, "gain": 30.0})" +
                           extra_layer_keys + R"(
  }]
})";
  // Through the scene writer, so that a save of the unchanged scene writes the same bytes.
  write_text_file(dir + "/hand.json", json);
  const std::string path = dir + "/scene.json";
  save_scene(load_scene(dir + "/hand.json"), path);
  return path;
}

// ---------------------------------------------------------------------------------------------
// The studio as a child process and its trace.

struct Layout {
  int x = 0, y = 0, w = 0, h = 0;
  double zoom = 0;
};
struct LightLine {
  int index = -1;
  std::string type;
  double v[3] = {0, 0, 0};
  int hx = 0, hy = 0;
};

std::optional<Layout> parse_layout(const std::string& line) {
  Layout l;
  if (std::sscanf(line.c_str(), "layout image %d %d %d %d zoom %lf", &l.x, &l.y, &l.w, &l.h, &l.zoom) != 5) return std::nullopt;
  return l;
}

std::optional<std::pair<std::string, Layout>> parse_item(const std::string& line) {
  char name[128] = {};
  Layout l;
  if (std::sscanf(line.c_str(), "item %127s %d %d %d %d", name, &l.x, &l.y, &l.w, &l.h) != 5) return std::nullopt;
  return std::make_pair(std::string(name), l);
}

std::optional<LightLine> parse_light(const std::string& line) {
  LightLine l;
  char type[32] = {};
  if (std::sscanf(line.c_str(), "light %d %31s %lf %lf %lf handle %d %d", &l.index, type, &l.v[0], &l.v[1], &l.v[2], &l.hx, &l.hy) != 7)
    return std::nullopt;
  l.type = type;
  return l;
}

class Studio {
 public:
  explicit Studio(const std::vector<std::string>& args) : child_(argv(args)) {}

  static std::vector<std::string> argv(const std::vector<std::string>& args) {
    std::vector<std::string> a{MOCK3D_CLI, "studio", "--trace"};
    a.insert(a.end(), args.begin(), args.end());
    return a;
  }

  /// Waits for "ready"; records the layout and lights printed on the way.
  void wait_ready() {
    const auto r = wait_for("ready", 60s);
    ASSERT_TRUE(r) << "the studio did not get ready; stderr: " << child_.stderr_text();
    window_ = find_window(child_.pid(), 10s);
    ASSERT_NE(window_, 0ul) << "no window";
  }

  /// The next line starting with `prefix` (lines on the way update layout and lights).
  std::optional<std::string> wait_for(const std::string& prefix, std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - Clock::now());
      auto line = child_.read_line(std::max(left, 1ms));
      if (!line) {
        if (!child_.running()) return std::nullopt;
        continue;
      }
      if (auto l = parse_layout(*line)) layout_ = *l;
      if (auto i = parse_item(*line)) items_[i->first] = i->second;
      if (auto l = parse_light(*line)) {
        if (lights_.size() <= std::size_t(l->index)) lights_.resize(std::size_t(l->index) + 1);
        lights_[std::size_t(l->index)] = *l;
      }
      if (line->rfind(prefix, 0) == 0) return line;
    }
    return std::nullopt;
  }

  /// The last lines the studio printed (for failure messages).
  std::string tail() const {
    std::string t;
    const auto& l = child_.lines();
    for (std::size_t i = l.size() > 12 ? l.size() - 12 : 0; i < l.size(); ++i) t += "\n  " + l[i];
    return t;
  }

  /// The viewport's image region of the window now (RGB).
  Image viewport() {
    const Image win = capture_window(window_);
    Image out(layout_.w, layout_.h, 3, 0.0f, Encoding::SRGB);
    for (int v = 0; v < layout_.h; ++v)
      for (int u = 0; u < layout_.w; ++u)
        for (int c = 0; c < 3; ++c) out.at(u, v, c) = win.at(layout_.x + u, layout_.y + v, c);
    return out;
  }

  /// Hides the light handles (H) and waits until a frame without them is on screen.
  void hide_handles() {
    key(window_, "h");
    ASSERT_TRUE(wait_for("handles off", 10s));
    std::this_thread::sleep_for(400ms);
  }

  /// Clicks the middle of a panel widget the trace named ("item NAME X Y W H").
  void click(const std::string& item) {
    auto it = items_.find(item);
    ASSERT_NE(it, items_.end()) << "no item " << item << " in the trace" << tail();
    const Layout& r = it->second;
    mouse_move(window_, r.x + r.w / 2, r.y + r.h / 2);
    std::this_thread::sleep_for(100ms);
    mouse_down();
    std::this_thread::sleep_for(60ms);
    mouse_up();
  }

  Child child_;
  unsigned long window_ = 0;
  Layout layout_;
  std::map<std::string, Layout> items_;
  std::vector<LightLine> lights_;
};

/// The RGB of a render (drops alpha; the test scene is opaque).
Image rgb(const Image& img) {
  Image out(img.width, img.height, 3, 0.0f, Encoding::SRGB);
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u)
      for (int c = 0; c < 3; ++c) out.at(u, v, c) = img.at(u, v, c);
  return out;
}

/// Quantised to 8 bits as the window shows it.
Image quantised(Image img) {
  for (float& x : img.pixels) x = std::round(std::clamp(x, 0.0f, 1.0f) * 255.0f) / 255.0f;
  return img;
}

Image render_cli(const std::string& scene, const std::string& out, const std::string& extra = "") {
  const CommandResult r = run_cli("render '" + scene + "' -o '" + out + "' " + extra);
  EXPECT_EQ(r.status, 0) << r.err;
  return quantised(rgb(read_image(out)));
}

std::string light_arg(const double v[3]) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", v[0], v[1], v[2]);
  return buf;
}

#define REQUIRE_DISPLAY()                                                     \
  if (!have_display()) GTEST_SKIP() << "no X display (the suite runs these under xvfb-run)"

// ---------------------------------------------------------------------------------------------

TEST(Studio, WithoutDisplayPrintsOneLineAndExits2) {
  Child c({"env", "-u", "DISPLAY", "-u", "WAYLAND_DISPLAY", MOCK3D_CLI, "studio"});
  const int status = c.wait(30s);
  EXPECT_EQ(status, 2);
  const std::string err = c.stderr_text();
  EXPECT_EQ(err.rfind("mock3d: error: studio: no display", 0), 0u) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "exactly one line: " << err;
  EXPECT_TRUE(c.lines().empty() && !c.read_line(100ms)) << "nothing on stdout";
}

TEST(Studio, BadOptionsAreRefused) {
  const CommandResult small = run_cli("studio --size 600x400");
  EXPECT_EQ(small.status, 2);
  EXPECT_NE(small.err.find("--size"), std::string::npos) << small.err;
  const CommandResult frames = run_cli("studio --frames 3");
  EXPECT_EQ(frames.status, 2);
  EXPECT_NE(frames.err.find("--frames"), std::string::npos) << frames.err;
  const CommandResult shot = run_cli("studio --screenshot /no/such/folder/x.png");
  EXPECT_EQ(shot.status, 2);
  EXPECT_NE(shot.err.find("--screenshot"), std::string::npos) << shot.err;
  const CommandResult preview = run_cli("studio --preview 40");
  EXPECT_EQ(preview.status, 2);
  EXPECT_NE(preview.err.find("--preview"), std::string::npos) << preview.err;
  const CommandResult inspect = run_cli("studio --inspect shininess");
  EXPECT_EQ(inspect.status, 2);
  EXPECT_NE(inspect.err.find("--inspect"), std::string::npos) << inspect.err;
  EXPECT_NE(inspect.err.find("c_D"), std::string::npos) << "it lists the views: " << inspect.err;
}

TEST(Studio, DraggingTheLightMatchesRenderLight) {
  REQUIRE_DISPLAY();
  const std::string dir = temp_dir();
  const std::string scene = write_scene(dir);
  Studio s({scene});
  s.wait_ready();
  ASSERT_EQ(s.layout_.zoom, 1.0) << "the 256 x 256 scene fits the default window at 100 %";
  ASSERT_EQ(s.layout_.w, kSize);
  ASSERT_EQ(s.lights_.size(), 1u);
  const LightLine before = s.lights_[0];
  ASSERT_EQ(before.type, "point");
  // The handle sits where the light is: x = 0.3, y = 0.75 of a 256-pixel square.
  EXPECT_NEAR(before.hx, s.layout_.x + 0.3 * kSize, 1.0);
  EXPECT_NEAR(before.hy, s.layout_.y + 0.25 * kSize, 1.0);

  const Image start = render_cli(scene, dir + "/start.png");
  // Drag the handle to the lower right of the sphere, in real mouse steps.
  const int tx = s.layout_.x + 190, ty = s.layout_.y + 170;
  drag(s.window_, before.hx, before.hy, tx, ty, 10, 40);
  ASSERT_TRUE(s.wait_for("render full", 30s)) << "no full render after the release" << s.tail();
  // The light is at the centre of the pixel the drag ended on, at its old height.
  const double S = kSize;
  const double expect[3] = {(tx + 0.5 - s.layout_.x) / S, (S - (ty + 0.5 - s.layout_.y)) / S, before.v[2]};
  const LightLine after = s.lights_[0];
  EXPECT_NEAR(after.v[0], expect[0], 1e-9);
  EXPECT_NEAR(after.v[1], expect[1], 1e-9);
  EXPECT_NEAR(after.v[2], expect[2], 1e-12);

  s.hide_handles();
  const Image shown = s.viewport();
  const Image ref = render_cli(scene, dir + "/ref.png", "--light " + light_arg(expect));
  std::string where;
  EXPECT_LE(max_abs_diff(shown, ref, &where), 2.0 / 255 + 1e-6) << "at " << where;
  // And the light did move: the picture is not the one before the drag.
  EXPECT_GT(max_abs_diff(shown, start), 0.2);
  EXPECT_GT(mean_abs_diff(shown, start), 0.01);
}

TEST(Studio, EditThenUndoSavesTheSameBytesAndSaveRendersTheSame) {
  REQUIRE_DISPLAY();
  const std::string dir = temp_dir();
  const std::string scene = write_scene(dir);
  const std::string original = read_text_file(scene);
  Studio s({scene});
  s.wait_ready();
  const LightLine before = s.lights_[0];
  drag(s.window_, before.hx, before.hy, s.layout_.x + 60, s.layout_.y + 200, 8, 40);
  ASSERT_TRUE(s.wait_for("render full", 30s)) << s.tail();
  key(s.window_, "ctrl+s");
  ASSERT_TRUE(s.wait_for("saved " + scene, 10s)) << s.tail();
  const std::string edited = read_text_file(scene);
  EXPECT_NE(edited, original);
  // The CLI renders the saved scene as the window shows it.
  s.hide_handles();
  const Image shown = s.viewport();
  std::string where;
  EXPECT_LE(max_abs_diff(shown, render_cli(scene, dir + "/saved.png"), &where), 2.0 / 255 + 1e-6) << "at " << where;
  // Undo, save: the file is byte for byte the one before the edit.
  key(s.window_, "ctrl+z");
  ASSERT_TRUE(s.wait_for("undo move light 0", 10s)) << s.tail();
  key(s.window_, "ctrl+s");
  ASSERT_TRUE(s.wait_for("saved " + scene, 10s)) << s.tail();
  EXPECT_EQ(read_text_file(scene), original);
  // Redo brings the edit back.
  key(s.window_, "ctrl+shift+z");
  ASSERT_TRUE(s.wait_for("redo move light 0", 10s)) << s.tail();
  key(s.window_, "ctrl+s");
  ASSERT_TRUE(s.wait_for("saved " + scene, 10s)) << s.tail();
  EXPECT_EQ(read_text_file(scene), edited);
}

TEST(Studio, AnImageChangedOnDiskShowsWithinASecond) {
  REQUIRE_DISPLAY();
  const std::string dir = temp_dir();
  const std::string scene = write_scene(dir);
  Studio s({scene});
  s.wait_ready();
  s.hide_handles();
  const Image before = s.viewport();
  // A paint program saves the background again, greener.
  const auto t0 = Clock::now();
  write_image(dir + "/background.png", background(kSize, 1.25f));
  ASSERT_TRUE(s.wait_for("reloaded", 5s)) << "no reload" << s.tail();
  ASSERT_TRUE(s.wait_for("render full", 5s)) << s.tail();
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  EXPECT_LT(ms, 1000.0) << "reloaded and rendered after " << ms << " ms";
  std::this_thread::sleep_for(300ms);
  const Image after = s.viewport();
  EXPECT_GT(max_abs_diff(before, after), 0.05) << "the viewport did not change";
  EXPECT_LE(max_abs_diff(after, render_cli(scene, dir + "/new.png")), 2.0 / 255 + 1e-6);

  // A half-written file: the last good image stays, the status line says why, the studio runs on.
  {
    std::ofstream f(dir + "/background.png", std::ios::binary | std::ios::trunc);
    f << "\x89PNG\r\n\x1a\n truncated";
  }
  const auto err = s.wait_for("error ", 5s);
  ASSERT_TRUE(err) << "no error shown";
  EXPECT_NE(err->find("background.png"), std::string::npos) << *err;
  EXPECT_NE(err->find("showing the last good image"), std::string::npos) << *err;
  std::this_thread::sleep_for(400ms);
  EXPECT_TRUE(s.child_.running());
  EXPECT_LE(max_abs_diff(s.viewport(), after), 1e-6) << "the last good image is kept";
}

TEST(Studio, AfterSigkillTheAutosaveIsOfferedAndNothingIsLost) {
  REQUIRE_DISPLAY();
  const std::string dir = temp_dir();
  const std::string scene = write_scene(dir);
  const std::string original = read_text_file(scene);
  LightLine dragged;
  {
    Studio s({scene});
    s.wait_ready();
    const LightLine before = s.lights_[0];
    drag(s.window_, before.hx, before.hy, s.layout_.x + 200, s.layout_.y + 60, 8, 40);
    ASSERT_TRUE(s.wait_for("render full", 30s)) << s.tail();
    dragged = s.lights_[0];
    s.child_.kill(SIGKILL);
    EXPECT_EQ(s.child_.wait(10s), 128 + SIGKILL);
  }
  EXPECT_EQ(read_text_file(scene), original) << "the scene file is untouched until a save";
  Studio s({scene});
  const auto offer = s.wait_for("recovery-offer", 60s);
  ASSERT_TRUE(offer) << "no recovery offered";
  s.wait_ready();
  key(s.window_, "Return");
  ASSERT_TRUE(s.wait_for("recovered", 10s)) << s.tail();
  ASSERT_TRUE(s.wait_for("render full", 30s)) << s.tail();
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(s.lights_[0].v[k], dragged.v[k]) << "component " << k;
  key(s.window_, "ctrl+s");
  ASSERT_TRUE(s.wait_for("saved", 10s)) << s.tail();
  const Scene saved = load_scene(scene);
  EXPECT_DOUBLE_EQ(saved.lights[0].position.x, dragged.v[0]);
  EXPECT_DOUBLE_EQ(saved.lights[0].position.y, dragged.v[1]);
  EXPECT_FALSE(fs::exists(dir + "/.scene.json.autosave")) << "a save removes the autosave";
}

TEST(Studio, ABadSceneShowsItsErrorAndKeepsRunning) {
  REQUIRE_DISPLAY();
  const std::string dir = temp_dir();
  write_scene(dir);
  const std::string bad = dir + "/bad.json";
  write_text_file(bad, R"({"format": "mock3d-scene/1", "layers": [{"shape": "shape.png", "remap": {"width": -1}}]})");
  Studio s({bad});
  const auto err = s.wait_for("error ", 30s);
  ASSERT_TRUE(err);
  // The line the CLI prints for the same file.
  const CommandResult cli = run_cli("render '" + bad + "' -o '" + dir + "/x.png'");
  ASSERT_EQ(cli.status, 2);
  EXPECT_EQ("mock3d: error: " + err->substr(6) + "\n", cli.err);
  s.wait_ready();
  std::this_thread::sleep_for(500ms);
  EXPECT_TRUE(s.child_.running());
  EXPECT_EQ(s.child_.stderr_text(), "");
  // It still works: the good scene opens with Ctrl+O and its path typed into the dialog.
  key(s.window_, "ctrl+o");
  ASSERT_TRUE(s.wait_for("dialog Open", 10s)) << s.tail();
  std::this_thread::sleep_for(200ms);
  type_text(s.window_, dir + "/scene.json");
  key(s.window_, "Return");
  ASSERT_TRUE(s.wait_for("status opened " + dir + "/scene.json", 10s)) << s.tail();
}

TEST(Studio, QuittingWithUnsavedChangesAsksFirst) {
  REQUIRE_DISPLAY();
  const std::string dir = temp_dir();
  const std::string scene = write_scene(dir);
  Studio s({scene});
  s.wait_ready();
  const LightLine before = s.lights_[0];
  drag(s.window_, before.hx, before.hy, s.layout_.x + 100, s.layout_.y + 100, 6, 40);
  ASSERT_TRUE(s.wait_for("render full", 30s)) << s.tail();
  key(s.window_, "ctrl+q");
  ASSERT_TRUE(s.wait_for("confirm-quit", 10s)) << s.tail();
  std::this_thread::sleep_for(500ms);
  EXPECT_TRUE(s.child_.running()) << "it asked instead of quitting";
  key(s.window_, "Escape");  // cancel
  std::this_thread::sleep_for(300ms);
  EXPECT_TRUE(s.child_.running());
}

TEST(Studio, ScreenshotWritesTheWholeWindowAndExits) {
  REQUIRE_DISPLAY();
  const std::string dir = temp_dir();
  const std::string scene = write_scene(dir);
  const std::string shot = dir + "/shot.png";
  Child c(Studio::argv({scene, "--size", "1024x700", "--screenshot", shot, "--frames", "3"}));
  std::optional<Layout> layout;
  for (auto line = c.read_line(60s); line; line = c.read_line(60s))
    if (auto l = parse_layout(*line)) layout = l;
  EXPECT_EQ(c.wait(30s), 0) << c.stderr_text();
  ASSERT_TRUE(layout);
  const Image img = read_image(shot);
  EXPECT_EQ(img.width, 1024);
  EXPECT_EQ(img.height, 700);
  // The viewport in it is the render (away from the light's handle, at the top left).
  const Image ref = render_cli(scene, dir + "/ref.png");
  double worst = 0;
  for (int v = kSize / 2; v < kSize; ++v)
    for (int u = 0; u < kSize; ++u)
      for (int k = 0; k < 3; ++k)
        worst = std::max(worst, double(std::fabs(img.at(layout->x + u, layout->y + v, k) - ref.at(u, v, k))));
  EXPECT_LE(worst, 2.0 / 255 + 1e-6);
  // And the panels are there: the left panel is not the viewport's colour.
  EXPECT_GT(std::fabs(img.at(20, 300, 0) - img.at(layout->x - 5, 300, 0)) + std::fabs(img.at(20, 60, 1) - img.at(layout->x - 5, 60, 1)),
            0.0);
}

TEST(Studio, DraggingADirectionalLightMatchesRenderLightDir) {
  REQUIRE_DISPLAY();
  const std::string dir = temp_dir();
  const std::string scene = write_scene(dir, "", R"({"type": "directional", "direction": [-0.5, 0.5, 0.70710678118654757]})");
  Studio s({scene});
  s.wait_ready();
  ASSERT_EQ(s.layout_.zoom, 1.0);
  ASSERT_EQ(s.lights_.size(), 1u);
  ASSERT_EQ(s.lights_[0].type, "directional");
  // docs/studio.md: the handle lies on a disc about the image centre of radius R = 0.45 of the
  // shorter side; its offset from the centre is (d_x, -d_y) R for the unit direction d.
  const double R = 0.45 * kSize, cx = s.layout_.x + 0.5 * kSize, cy = s.layout_.y + 0.5 * kSize;
  EXPECT_NEAR(s.lights_[0].hx + 0.5, cx - 0.5 * R, 1.0);
  EXPECT_NEAR(s.lights_[0].hy + 0.5, cy - 0.5 * R, 1.0);
  // Drag it to the lower right of the disc: the light comes from there, lower in the sky.
  const int tx = int(cx + 0.55 * R), ty = int(cy + 0.35 * R);
  drag(s.window_, s.lights_[0].hx, s.lights_[0].hy, tx, ty, 10, 40);
  ASSERT_TRUE(s.wait_for("render full", 30s)) << s.tail();
  const double ox = (tx + 0.5 - cx) / R, oy = -(ty + 0.5 - cy) / R;
  const double expect[3] = {ox, oy, std::sqrt(1.0 - ox * ox - oy * oy)};
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.lights_[0].v[k], expect[k], 1e-6) << "component " << k;
  s.hide_handles();
  std::string where;
  EXPECT_LE(max_abs_diff(s.viewport(), render_cli(scene, dir + "/ref.png", "--light-dir " + light_arg(s.lights_[0].v)), &where),
            2.0 / 255 + 1e-6)
      << "at " << where;
}

TEST(Studio, TheWheelOverAPointLightRaisesIt) {
  REQUIRE_DISPLAY();
  const std::string dir = temp_dir();
  const std::string scene = write_scene(dir);
  Studio s({scene});
  s.wait_ready();
  const LightLine before = s.lights_[0];
  scroll(s.window_, before.hx, before.hy, 3);
  // Each notch raises it by 0.05 scene units (docs/studio.md).
  const auto end = Clock::now() + 15s;
  while (Clock::now() < end && std::fabs(s.lights_[0].v[2] - (before.v[2] + 0.15)) > 1e-9) s.wait_for("light 0", 1s);
  EXPECT_NEAR(s.lights_[0].v[2], before.v[2] + 0.15, 1e-9) << s.tail();
  EXPECT_EQ(s.lights_[0].v[0], before.v[0]);
  EXPECT_EQ(s.lights_[0].v[1], before.v[1]);
  std::this_thread::sleep_for(500ms);
  s.hide_handles();
  std::string where;
  EXPECT_LE(max_abs_diff(s.viewport(), render_cli(scene, dir + "/ref.png", "--light " + light_arg(s.lights_[0].v)), &where),
            2.0 / 255 + 1e-6)
      << "at " << where;
}

TEST(Studio, TheDiffuseViewOfASphereIsNDotL) {
  REQUIRE_DISPLAY();
  const std::string dir = temp_dir();
  // Light straight from the front: c_D = n . (0, 0, 1) = n_z = sqrt(1 - x^2 - y^2) on the sphere.
  const std::string scene = write_scene(dir, "", R"({"type": "directional", "direction": [0, 0, 1]})");
  Studio s({scene});
  s.wait_ready();
  s.click("inspect:2");
  ASSERT_TRUE(s.wait_for("inspect c_D", 10s)) << s.tail();
  ASSERT_TRUE(s.wait_for("render full", 30s)) << s.tail();
  s.hide_handles();
  const Image shown = s.viewport();
  const double c = 0.5 * kSize, r = 80.0;
  double worst = 0;
  int n = 0;
  for (int v = 0; v < kSize; ++v)
    for (int u = 0; u < kSize; ++u) {
      const double x = (u + 0.5 - c) / r, y = (v + 0.5 - c) / r, q = x * x + y * y;
      if (q > 0.95) continue;  // the rim's last pixels are filtered with the outside
      const double expect = std::round(std::sqrt(1.0 - q) * 255.0) / 255.0;
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(double(shown.at(u, v, k)) - expect));
      ++n;
    }
  EXPECT_GT(n, 15000);
  EXPECT_LE(worst, 1.0 / 255 + 1e-6);
  // Outside the shape the view is transparent: the checkerboard, not the background.
  EXPECT_GT(std::fabs(shown.at(4, 4, 0) - shown.at(4 + 8, 4, 0)) + std::fabs(shown.at(4, 4, 0) - shown.at(4, 4 + 8, 0)), 0.02)
      << "no checkerboard outside the shape";
}

TEST(Studio, HidingTheLayerShowsTheBackground) {
  REQUIRE_DISPLAY();
  const std::string dir = temp_dir();
  const std::string scene = write_scene(dir);
  const std::string original = read_text_file(scene);
  Studio s({scene});
  s.wait_ready();
  s.click("layer-visible:0");
  ASSERT_TRUE(s.wait_for("layer 0 hidden", 10s)) << s.tail();
  ASSERT_TRUE(s.wait_for("render full", 30s)) << s.tail();
  s.hide_handles();
  std::string where;
  EXPECT_LE(max_abs_diff(s.viewport(), quantised(background(kSize, 1.0f)), &where), 0.5 / 255 + 1e-6) << "at " << where;
  // Hiding is a view of the scene, not an edit: nothing to save, and a second click shows it again.
  key(s.window_, "ctrl+s");
  std::this_thread::sleep_for(300ms);
  s.click("layer-visible:0");
  ASSERT_TRUE(s.wait_for("layer 0 shown", 10s)) << s.tail();
  ASSERT_TRUE(s.wait_for("render full", 30s)) << s.tail();
  EXPECT_EQ(read_text_file(scene), original);
  std::this_thread::sleep_for(300ms);
  EXPECT_LE(max_abs_diff(s.viewport(), render_cli(scene, dir + "/ref.png"), &where), 2.0 / 255 + 1e-6) << "at " << where;
}

TEST(Studio, ExportWritesWhatRenderWrites) {
  REQUIRE_DISPLAY();
  const std::string dir = temp_dir();
  const std::string scene = write_scene(dir);
  Studio s({scene});
  s.wait_ready();
  const LightLine before = s.lights_[0];
  drag(s.window_, before.hx, before.hy, s.layout_.x + 180, s.layout_.y + 90, 6, 40);
  ASSERT_TRUE(s.wait_for("render full", 30s)) << s.tail();
  const std::string out = dir + "/exported.png";
  key(s.window_, "ctrl+e");
  ASSERT_TRUE(s.wait_for("dialog Export render", 10s)) << s.tail();
  std::this_thread::sleep_for(200ms);
  type_text(s.window_, out);  // replaces the suggested name, which is selected
  key(s.window_, "Return");
  ASSERT_TRUE(s.wait_for("exported " + out, 30s)) << s.tail();
  // The same pixels as `mock3d render` of the edited scene (the scene file itself is unsaved).
  const Image got = read_image(out);
  const Image ref = read_image([&] {
    const std::string ref_path = dir + "/ref.png";
    EXPECT_EQ(run_cli("render '" + scene + "' -o '" + ref_path + "' --light " + light_arg(s.lights_[0].v)).status, 0);
    return ref_path;
  }());
  ASSERT_EQ(got.width, ref.width);
  ASSERT_EQ(got.channels, ref.channels);
  EXPECT_LE(max_abs_diff(got, ref), 1e-6);
  // A bad name: the error in the status line, nothing written, still running.
  key(s.window_, "ctrl+e");
  ASSERT_TRUE(s.wait_for("dialog Export render", 10s)) << s.tail();
  std::this_thread::sleep_for(200ms);
  type_text(s.window_, dir + "/exported.bmp");
  key(s.window_, "Return");
  const auto err = s.wait_for("error ", 10s);
  ASSERT_TRUE(err) << s.tail();
  EXPECT_NE(err->find("exported.bmp"), std::string::npos) << *err;
  EXPECT_FALSE(fs::exists(dir + "/exported.bmp"));
  EXPECT_TRUE(s.child_.running());
}

/// A sketch of one circle of radius 80 about the centre of a 256 x 256 canvas, as two arcs.
std::string write_sketch(const std::string& dir) {
  fs::create_directories(dir);
  const std::string path = dir + "/circle.json";
  write_text_file(path, R"({"format": "mock3d-sketch/1", "size": [256, 256],
  "curves": [{"type": "silhouette", "path": "M 48 128 A 80 80 0 0 1 208 128 A 80 80 0 0 1 48 128 Z"}]})");
  return path;
}

TEST(Studio, ASketchRendersAsTheSketchCommandAndItsPointsMove) {
  REQUIRE_DISPLAY();
  const std::string dir = temp_dir();
  const std::string sketch = write_sketch(dir + "/studio");
  // The CLI's answer for the same sketch, in a folder of its own.
  fs::create_directories(dir + "/cli");
  const CommandResult cli = run_cli("sketch '" + sketch + "' -o '" + dir + "/cli/circle-shape.png' --render '" + dir + "/cli/lit.png'");
  ASSERT_EQ(cli.status, 0) << cli.err;
  Studio s({sketch});
  const auto sketched = s.wait_for("sketched ", 60s);
  ASSERT_TRUE(sketched) << s.tail();
  s.wait_ready();
  ASSERT_EQ(s.layout_.w, 256);
  s.hide_handles();
  std::string where;
  const Image lit = quantised(rgb(read_image(dir + "/cli/lit.png")));
  const Image start = s.viewport();
  EXPECT_LE(max_abs_diff(start, lit, &where), 2.0 / 255 + 1e-6) << "at " << where;
  // Drag the arc's end on the right, (208, 128), 24 pixels further right: the shape re-solves
  // while it moves and grows to the right.
  key(s.window_, "h");
  ASSERT_TRUE(s.wait_for("handles on", 10s)) << s.tail();
  const int px = s.layout_.x + 207, py = s.layout_.y + 127;
  drag(s.window_, px, py, px + 24, py, 8, 50);
  ASSERT_TRUE(s.wait_for("sketch-solve", 30s)) << s.tail();
  ASSERT_TRUE(s.wait_for("render full", 30s)) << s.tail();
  s.hide_handles();
  const Image moved = s.viewport();
  // Right of the old outline, on the middle row, the shape now covers what was background.
  EXPECT_GT(max_abs_diff(moved, start), 0.1);
  double changed_right = 0, changed_left = 0;
  for (int u = 212; u < 228; ++u) changed_right += double(std::fabs(moved.at(u, 128, 1) - start.at(u, 128, 1)));
  for (int u = 28; u < 44; ++u) changed_left += double(std::fabs(moved.at(u, 128, 1) - start.at(u, 128, 1)));
  EXPECT_GT(changed_right, 0.5) << "the shape did not grow to the right";
  EXPECT_LT(changed_left, changed_right / 4);
  // Undo: the circle again, as the sketch command renders it.
  key(s.window_, "ctrl+z");
  ASSERT_TRUE(s.wait_for("undo ", 10s)) << s.tail();
  ASSERT_TRUE(s.wait_for("render full", 30s)) << s.tail();
  std::this_thread::sleep_for(400ms);
  EXPECT_LE(max_abs_diff(s.viewport(), lit, &where), 2.0 / 255 + 1e-6) << "at " << where;
  // Redo and save: the sketch file holds the moved point.
  key(s.window_, "ctrl+shift+z");
  ASSERT_TRUE(s.wait_for("redo ", 10s)) << s.tail();
  key(s.window_, "ctrl+s");
  ASSERT_TRUE(s.wait_for("saved", 10s)) << s.tail();
  const std::string saved = read_text_file(sketch);
  // The point followed the cursor to the centre of the pixel it was released on, (231, 127).
  EXPECT_NE(saved.find("A80 80 0 0 1 231.5 127.5 A80 80 0 0 1 48 128"), std::string::npos) << saved;
  // And the saved sketch renders as the window shows it.
  const CommandResult again = run_cli("sketch '" + sketch + "' -o '" + dir + "/cli/moved-shape.png' --render '" + dir + "/cli/moved.png'");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_LE(max_abs_diff(moved, quantised(rgb(read_image(dir + "/cli/moved.png"))), &where), 2.0 / 255 + 1e-6) << "at " << where;
}

}  // namespace
}  // namespace mock3d::test
