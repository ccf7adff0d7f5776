// The X harness's own tests: Child against /bin/sh, the XWD reader against hand-made files, and
// xdotool/xwd against studio_x_probe (x_probe.cpp), a GLFW window with a known pattern.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "mock3d/core/error.h"
#include "x_harness.h"
#include "xwd.h"

namespace mock3d::test {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

// --- Child -----------------------------------------------------------------------------------------

TEST(XHarnessChild, WaitForFindsPrefixAndTimesOut) {
  Child child({"sh", "-c", "echo one; echo skip me; sleep 0.3; echo two words; exec sleep 30"});
  auto t0 = Clock::now();
  EXPECT_FALSE(child.wait_for("two", 60ms));  // "two" comes only after 300 ms
  EXPECT_GE(elapsed_ms(t0), 55.0);
  EXPECT_LT(elapsed_ms(t0), 250.0);
  const auto two = child.wait_for("two", 5000ms);
  ASSERT_TRUE(two);
  EXPECT_EQ(*two, "two words");
  EXPECT_EQ(child.lines(), (std::vector<std::string>{"one", "skip me", "two words"}));
  t0 = Clock::now();
  EXPECT_FALSE(child.wait_for("three", 100ms));
  EXPECT_GE(elapsed_ms(t0), 95.0);
  EXPECT_TRUE(child.running());
}

TEST(XHarnessChild, ReadLineGivesUnterminatedLastLineThenNothingAtEof) {
  Child child({"sh", "-c", "echo first; printf last; exit 3"});
  EXPECT_EQ(child.read_line(5000ms).value_or("<none>"), "first");
  EXPECT_EQ(child.read_line(5000ms).value_or("<none>"), "last");
  const auto t0 = Clock::now();
  EXPECT_FALSE(child.read_line(5000ms));  // EOF answers at once, not after the timeout
  EXPECT_LT(elapsed_ms(t0), 1000.0);
  EXPECT_EQ(child.wait(5000ms), 3);
  EXPECT_FALSE(child.running());
  EXPECT_EQ(child.wait(0ms), 3);  // the status is kept
}

TEST(XHarnessChild, WaitTimesOutWhileRunningAndReportsTheSignal) {
  Child child({"sleep", "30"});
  auto t0 = Clock::now();
  EXPECT_EQ(child.wait(80ms), -1);
  EXPECT_GE(elapsed_ms(t0), 75.0);
  EXPECT_TRUE(child.running());
  child.kill();
  t0 = Clock::now();
  EXPECT_EQ(child.wait(5000ms), 128 + SIGKILL);
  EXPECT_LT(elapsed_ms(t0), 1000.0);
  EXPECT_FALSE(child.running());

  Child terminated({"sleep", "30"});
  terminated.kill(SIGTERM);
  EXPECT_EQ(terminated.wait(5000ms), 128 + SIGTERM);
}

TEST(XHarnessChild, CapturesStderrApartFromStdout) {
  Child child({"sh", "-c", "echo to-err >&2; echo to-out; echo more-err >&2"});
  EXPECT_EQ(child.read_line(5000ms).value_or("<none>"), "to-out");
  EXPECT_EQ(child.wait(5000ms), 0);
  EXPECT_EQ(child.stderr_text(), "to-err\nmore-err\n");
  EXPECT_EQ(child.lines(), std::vector<std::string>{"to-out"});
}

TEST(XHarnessChild, LargeStderrDoesNotBlockTheChild) {
  // 1 MB on stderr overflows a pipe many times: the child finishes only if stderr is drained.
  Child child({"sh", "-c", "head -c 1000000 /dev/zero | tr '\\0' x >&2; echo done"});
  EXPECT_TRUE(child.wait_for("done", 10000ms));
  EXPECT_EQ(child.wait(5000ms), 0);
  EXPECT_EQ(child.stderr_text().size(), 1000000u);
}

TEST(XHarnessChild, ExtraEnvironmentAddsAndReplaces) {
  Child child({"sh", "-c", "echo \"$MOCK3D_X_ONE|$HOME\""}, {"MOCK3D_X_ONE=hello world", "HOME=/nowhere"});
  EXPECT_EQ(child.read_line(5000ms).value_or("<none>"), "hello world|/nowhere");
}

TEST(XHarnessChild, MissingProgramThrows) {
  EXPECT_THROW(Child({"mock3d-no-such-program-anywhere"}), Error);
  EXPECT_THROW(Child(std::vector<std::string>{}), Error);
}

TEST(XHarnessChild, DestructorKillsAndReaps) {
  int pid = -1;
  {
    Child child({"sleep", "30"});
    pid = child.pid();
    ASSERT_GT(pid, 0);
    EXPECT_EQ(::kill(pid, 0), 0);
  }
  EXPECT_EQ(::kill(pid, 0), -1);  // gone and reaped (a zombie would still accept signal 0)
}

// --- XWD reader ------------------------------------------------------------------------------------

struct XwdLayout {
  std::uint32_t bits_per_pixel = 32, byte_order = 0, visual_class = 4, pad_bytes = 0;
  std::uint32_t red_mask = 0xff0000, green_mask = 0x00ff00, blue_mask = 0x0000ff;
  std::vector<std::array<std::uint32_t, 4>> colors;  // pixel, r16, g16, b16
  std::string name = "probe";
};

void put_be32(std::string& s, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) s.push_back(char((v >> shift) & 0xff));
}

/// An XWD file of `width` x `height` whose pixel (u, v) has the raw value `pixel(u, v)`.
std::string make_xwd(const XwdLayout& layout, std::uint32_t width, std::uint32_t height,
                     const std::function<std::uint32_t(std::uint32_t, std::uint32_t)>& pixel) {
  const std::uint32_t pixel_bytes = layout.bits_per_pixel / 8;
  const std::uint32_t bytes_per_line = width * pixel_bytes + layout.pad_bytes;
  const std::uint32_t header_size = 100 + std::uint32_t(layout.name.size()) + 1;
  std::string s;
  const std::uint32_t fields[25] = {header_size,
                                    7,
                                    2,
                                    layout.bits_per_pixel == 32 ? 24 : layout.bits_per_pixel,
                                    width,
                                    height,
                                    0,
                                    layout.byte_order,
                                    32,
                                    layout.byte_order,
                                    32,
                                    layout.bits_per_pixel,
                                    bytes_per_line,
                                    layout.visual_class,
                                    layout.red_mask,
                                    layout.green_mask,
                                    layout.blue_mask,
                                    8,
                                    std::uint32_t(layout.colors.size()),
                                    std::uint32_t(layout.colors.size()),
                                    width,
                                    height,
                                    0,
                                    0,
                                    0};
  for (std::uint32_t f : fields) put_be32(s, f);
  s += layout.name;
  s.push_back('\0');
  for (const auto& c : layout.colors) {
    put_be32(s, c[0]);
    for (int k = 1; k <= 3; ++k) {
      s.push_back(char(c[std::size_t(k)] >> 8));
      s.push_back(char(c[std::size_t(k)] & 0xff));
    }
    s.push_back(7);  // flags: DoRed | DoGreen | DoBlue
    s.push_back(0);
  }
  for (std::uint32_t v = 0; v < height; ++v) {
    for (std::uint32_t u = 0; u < width; ++u) {
      const std::uint32_t p = pixel(u, v);
      for (std::uint32_t b = 0; b < pixel_bytes; ++b) {
        const std::uint32_t shift = layout.byte_order == 0 ? 8 * b : 8 * (pixel_bytes - 1 - b);
        s.push_back(char((p >> shift) & 0xff));
      }
    }
    s.append(layout.pad_bytes, '\x5a');
  }
  return s;
}

/// A pixel value (0xRRGGBB) for (u, v) that differs in every channel across the image.
std::uint32_t test_rgb(std::uint32_t u, std::uint32_t v) {
  return ((u * 40 + 3) & 0xff) << 16 | ((v * 70 + 5) & 0xff) << 8 | ((u * 13 + v * 29) & 0xff);
}

void expect_rgb(const Image& image, std::uint32_t width, std::uint32_t height) {
  ASSERT_EQ(image.width, int(width));
  ASSERT_EQ(image.height, int(height));
  ASSERT_EQ(image.channels, 3);
  EXPECT_EQ(image.encoding, Encoding::SRGB);
  for (std::uint32_t v = 0; v < height; ++v) {
    for (std::uint32_t u = 0; u < width; ++u) {
      const std::uint32_t rgb = test_rgb(u, v);
      for (int c = 0; c < 3; ++c) {
        const float want = float((rgb >> (16 - 8 * c)) & 0xff) / 255.0f;
        ASSERT_FLOAT_EQ(image.at(int(u), int(v), c), want) << "pixel (" << u << ", " << v << ") channel " << c;
      }
    }
  }
}

TEST(XwdReader, Reads32BitPixelsInBothByteOrders) {
  for (std::uint32_t order : {0u, 1u}) {
    XwdLayout layout;
    layout.byte_order = order;
    layout.colors = {{0, 0, 0, 0}, {1, 65535, 65535, 65535}};  // a TrueColor file still lists colours
    SCOPED_TRACE("byte order " + std::to_string(order));
    expect_rgb(decode_xwd(make_xwd(layout, 5, 3, [](auto u, auto v) { return 0xee000000u | test_rgb(u, v); })), 5, 3);
  }
}

TEST(XwdReader, Reads24BitPixelsWithRowPaddingAndOtherMasks) {
  for (std::uint32_t order : {0u, 1u}) {
    XwdLayout layout;
    layout.bits_per_pixel = 24;
    layout.byte_order = order;
    layout.pad_bytes = 3;
    layout.red_mask = 0x0000ff;  // BGR layout
    layout.blue_mask = 0xff0000;
    SCOPED_TRACE("byte order " + std::to_string(order));
    const auto bgr = [](std::uint32_t u, std::uint32_t v) {
      const std::uint32_t rgb = test_rgb(u, v);
      return (rgb & 0xff) << 16 | (rgb & 0xff00) | (rgb >> 16);
    };
    expect_rgb(decode_xwd(make_xwd(layout, 7, 4, bgr)), 7, 4);
  }
}

TEST(XwdReader, Reads16BitPixelsScaledTo8Bits) {
  XwdLayout layout;
  layout.bits_per_pixel = 16;
  layout.red_mask = 0xf800;
  layout.green_mask = 0x07e0;
  layout.blue_mask = 0x001f;
  const Image image = decode_xwd(make_xwd(layout, 2, 1, [](auto u, auto) { return u == 0 ? 0xffffu : 0x8010u; }));
  ASSERT_EQ(image.width, 2);
  EXPECT_FLOAT_EQ(image.at(0, 0, 0), 1.0f);
  EXPECT_FLOAT_EQ(image.at(0, 0, 1), 1.0f);
  EXPECT_FLOAT_EQ(image.at(0, 0, 2), 1.0f);
  EXPECT_FLOAT_EQ(image.at(1, 0, 0), 132.0f / 255.0f);  // 16/31 -> round(131.6)
  EXPECT_FLOAT_EQ(image.at(1, 0, 1), 0.0f);
  EXPECT_FLOAT_EQ(image.at(1, 0, 2), 132.0f / 255.0f);
}

TEST(XwdReader, LooksUpColormapVisuals) {
  XwdLayout layout;
  layout.bits_per_pixel = 8;
  layout.visual_class = 3;  // PseudoColor
  layout.red_mask = layout.green_mask = layout.blue_mask = 0;
  layout.colors = {{0, 0, 0, 0}, {1, 0xffff, 0x8080, 0x0000}, {2, 0x0101, 0x0202, 0xfefe}};
  const Image image = decode_xwd(make_xwd(layout, 3, 1, [](auto u, auto) { return u; }));
  EXPECT_FLOAT_EQ(image.at(1, 0, 0), 1.0f);
  EXPECT_FLOAT_EQ(image.at(1, 0, 1), 128.0f / 255.0f);
  EXPECT_FLOAT_EQ(image.at(2, 0, 0), 1.0f / 255.0f);
  EXPECT_FLOAT_EQ(image.at(2, 0, 2), 254.0f / 255.0f);
  EXPECT_THROW(decode_xwd(make_xwd(layout, 3, 1, [](auto, auto) { return 9u; })), Error);  // not in the map
}

TEST(XwdReader, RejectsMalformedFiles) {
  const XwdLayout layout;
  const std::string good = make_xwd(layout, 4, 4, test_rgb);
  EXPECT_NO_THROW(decode_xwd(good));
  EXPECT_THROW(decode_xwd(good.substr(0, 60)), Error);               // shorter than the header
  EXPECT_THROW(decode_xwd(good.substr(0, good.size() - 1)), Error);  // a byte of pixels missing
  std::string version = good;
  version[7] = 6;
  EXPECT_THROW(decode_xwd(version), Error);
  std::string format = good;
  format[11] = 1;  // XYPixmap
  EXPECT_THROW(decode_xwd(format), Error);
  try {
    decode_xwd(good.substr(0, good.size() - 1), "shot.xwd");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("shot.xwd: ", 0), 0u) << e.what();
  }
}

// --- A real window -----------------------------------------------------------------------------------

struct Point {
  int x = 0, y = 0;
};

/// The coordinates of a probe line "<word> X Y".
Point point_of(const std::string& line) {
  Point p;
  char word[32];
  EXPECT_EQ(std::sscanf(line.c_str(), "%31s %d %d", word, &p.x, &p.y), 3) << line;
  return p;
}

struct Rgb {
  int r, g, b;
};

/// How far pixel (u, v) is from `want`, in 1/255 steps (the largest channel difference).
int distance(const Image& image, int u, int v, Rgb want) {
  const int got[3] = {int(std::lround(image.at(u, v, 0) * 255.0f)), int(std::lround(image.at(u, v, 1) * 255.0f)),
                      int(std::lround(image.at(u, v, 2) * 255.0f))};
  return std::max({std::abs(got[0] - want.r), std::abs(got[1] - want.g), std::abs(got[2] - want.b)});
}

constexpr Rgb red{255, 0, 0}, blue{0, 0, 255}, grey{32, 32, 32}, green{0, 255, 0}, yellow{255, 255, 0};

class XWindow : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!have_display()) GTEST_SKIP() << "no X display (DISPLAY unset or unreachable): run under xvfb-run";
    probe_ = std::make_unique<Child>(std::vector<std::string>{MOCK3D_STUDIO_X_PROBE});
    ASSERT_TRUE(probe_->wait_for("ready", 10000ms)) << "stderr: " << probe_->stderr_text();
    window_ = find_window(probe_->pid(), 5000ms);
    ASSERT_NE(window_, 0ul) << "no window for pid " << probe_->pid();
  }

  /// The bottom strip's colour after it settles: captures until (200, 250) is `want` or 3 s pass.
  bool background_becomes(Rgb want) {
    const auto deadline = Clock::now() + 3000ms;
    do {
      if (distance(capture_window(window_), 200, 250, want) <= 2) return true;
      std::this_thread::sleep_for(20ms);
    } while (Clock::now() < deadline);
    return false;
  }

  std::unique_ptr<Child> probe_;
  unsigned long window_ = 0;
};

TEST_F(XWindow, CaptureShowsThePattern) {
  const Image image = capture_window(window_);
  ASSERT_EQ(image.width, 400);
  ASSERT_EQ(image.height, 300);
  ASSERT_EQ(image.channels, 3);
  int wrong = 0;
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const Rgb want = v >= 200 ? grey : u < 200 ? red : blue;
      if (distance(image, u, v, want) > 2 && wrong++ < 5) {
        ADD_FAILURE() << "pixel (" << u << ", " << v << ") is " << image.at(u, v, 0) * 255 << ", "
                      << image.at(u, v, 1) * 255 << ", " << image.at(u, v, 2) * 255;
      }
    }
  }
  EXPECT_EQ(wrong, 0);
}

TEST_F(XWindow, DragGivesPressMotionAndReleaseAtTheRightPlaces) {
  drag(window_, 50, 50, 300, 200);
  const auto press = probe_->wait_for("press", 5000ms);
  ASSERT_TRUE(press) << "stdout so far: " << ::testing::PrintToString(probe_->lines());
  const Point p0 = point_of(*press);
  EXPECT_NEAR(p0.x, 50, 1);
  EXPECT_NEAR(p0.y, 50, 1);
  std::vector<Point> motion;
  std::optional<std::string> line;
  while ((line = probe_->read_line(5000ms)) && line->rfind("release", 0) != 0) {
    if (line->rfind("motion", 0) == 0) motion.push_back(point_of(*line));
  }
  ASSERT_TRUE(line) << "no release line";
  const Point p1 = point_of(*line);
  EXPECT_NEAR(p1.x, 300, 1);
  EXPECT_NEAR(p1.y, 200, 1);
  ASSERT_GE(motion.size(), 6u);  // 12 steps
  EXPECT_NEAR(motion.back().x, 300, 1);
  EXPECT_NEAR(motion.back().y, 200, 1);
  for (std::size_t i = 0; i < motion.size(); ++i) {
    // On the segment: y - 50 = (x - 50) * 150 / 250, moving right.
    EXPECT_NEAR(motion[i].y - 50, (motion[i].x - 50) * 0.6, 1.5) << "motion " << i;
    if (i > 0) {
      EXPECT_GT(motion[i].x, motion[i - 1].x) << "motion " << i;
    }
  }
}

TEST_F(XWindow, PressAndKeyChangeTheBackground) {
  mouse_move(window_, 120, 80);
  mouse_down();
  mouse_up();
  const auto press = probe_->wait_for("press", 5000ms);
  ASSERT_TRUE(press);
  EXPECT_NEAR(point_of(*press).x, 120, 1);
  EXPECT_NEAR(point_of(*press).y, 80, 1);
  EXPECT_TRUE(probe_->wait_for("release", 5000ms));
  EXPECT_TRUE(background_becomes(green));

  key(window_, "a");
  EXPECT_TRUE(probe_->wait_for("key a", 5000ms)) << ::testing::PrintToString(probe_->lines());
  EXPECT_TRUE(background_becomes(yellow));
  key(window_, "Return");
  EXPECT_TRUE(probe_->wait_for("key 257", 5000ms));  // GLFW_KEY_ENTER has no printable name
}

TEST_F(XWindow, TypeTextAndScroll) {
  type_text(window_, "Hi!");
  for (const char* want : {"char H", "char i", "char !"}) {
    EXPECT_TRUE(probe_->wait_for(want, 5000ms)) << want << " missing: " << ::testing::PrintToString(probe_->lines());
  }
  scroll(window_, 100, 100, 2);
  EXPECT_TRUE(probe_->wait_for("scroll 0 1", 5000ms));
  EXPECT_TRUE(probe_->wait_for("scroll 0 1", 5000ms));
  scroll(window_, 100, 100, -1);
  EXPECT_TRUE(probe_->wait_for("scroll 0 -1", 5000ms));
}

TEST_F(XWindow, ClosingTheProbeEndsIt) {
  probe_->kill(SIGTERM);
  EXPECT_EQ(probe_->wait(5000ms), 128 + SIGTERM);
  EXPECT_THROW(capture_window(window_), Error);  // the window is gone with its process
}

TEST(XHarnessDisplay, FindWindowGivesZeroForAProcessWithoutWindows) {
  if (!have_display()) GTEST_SKIP() << "no X display: run under xvfb-run";
  Child child({"sleep", "30"});
  const auto t0 = Clock::now();
  EXPECT_EQ(find_window(child.pid(), 150ms), 0ul);
  EXPECT_GE(elapsed_ms(t0), 145.0);
  EXPECT_THROW(capture_window(0x7ffffffful), Error);
}

}  // namespace
}  // namespace mock3d::test
