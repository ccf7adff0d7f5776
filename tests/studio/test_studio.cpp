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
std::string write_scene(const std::string& dir, const std::string& extra_layer_keys = "") {
  fs::create_directories(dir);
  WriteOptions w;
  w.format = SampleFormat::U16;
  write_image(dir + "/shape.png", sphere_map(kSize, 80.0), w);
  write_image(dir + "/background.png", background(kSize, 1.0f));
  const std::string json = R"({
  "format": "mock3d-scene/1",
  "background": "background.png",
  "light": {"type": "point", "position": [0.3, 0.75, 0.6]},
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

  Child child_;
  unsigned long window_ = 0;
  Layout layout_;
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

}  // namespace
}  // namespace mock3d::test
