// The `mock3d` program through its command line: help everywhere, a scene written by hand as a
// user would from docs/scene-format.md renders, and bad input fails with status != 0 and one
// line on stderr naming the cause, never destroying an existing output file.
#include <OpenImageIO/imageio.h>
#include <tuple>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "mock3d/core/image_io.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/examples.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace mock3d {
namespace {

using test::run_cli;

std::string quote(const std::string& s) {
  return "'" + s + "'";
}

// Expects a failed run whose stderr is exactly one "mock3d: error: ..." line containing `parts`.
void expect_one_line_failure(const test::CommandResult& r, std::initializer_list<std::string> parts) {
  EXPECT_NE(r.status, 0);
  EXPECT_EQ(r.err.rfind("mock3d: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
  for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << "\"" << p << "\" missing in: " << r.err;
}

std::vector<std::uint8_t> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A 64 x 64 sphere (radius 0.35 of the image, centred) as ball.png, and the scene a user would
// write by hand: a point light to the upper left, constant dark and light colours, a grey
// background. `misspell` renames "shape" to "shpe".
constexpr float kDark[3] = {0.1f, 0.1f, 0.3f}, kLight[3] = {1.0f, 0.8f, 0.5f}, kBackground = 0.5f;

std::string write_hand_scene(const std::string& dir, bool misspell = false) {
  write_image(dir + "/ball.png", data::rasterise_shape(data::sphere(0.35), 64, 64, {0.5, 0.5}, 2));
  const std::string scene = std::string(R"({
  "format": "mock3d-scene/1",
  "background": [0.5, 0.5, 0.5],
  "light": {"type": "point", "position": [0.1, 0.9, 0.5]},
  "layers": [
    {
      ")") + (misspell ? "shpe" : "shape") +
                            R"(": "ball.png",
      "dark": [0.1, 0.1, 0.3],
      "light": [1.0, 0.8, 0.5]
    }
  ]
}
)";
  write_text_file(dir + "/scene.json", scene);
  return dir + "/scene.json";
}

TEST(Cli, HelpForEveryCommandExitsZero) {
  for (const char* args : {"--help", "render --help", "demo --help", "make-examples --help"}) {
    SCOPED_TRACE(args);
    const auto r = run_cli(args);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << r.out;
  }
}

TEST(Cli, UsageErrorsAreOneLine) {
  expect_one_line_failure(run_cli(""), {"subcommand is required"});
  expect_one_line_failure(run_cli("render"), {"scene is required"});
  expect_one_line_failure(run_cli("render s.json --bogus"), {"--bogus"});
}

TEST(Cli, RendersAHandWrittenScene) {
  const std::string dir = test::temp_dir();
  const std::string scene = write_hand_scene(dir);
  const std::string out = dir + "/out.png";
  const auto r = run_cli("render " + quote(scene) + " -o " + quote(out));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(out), std::string::npos) << "the path written is printed: " << r.out;
  const Image img = read_image(out);
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 64);
  // Outside the sphere the background is unchanged (8-bit output: within one step).
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.at(2, 2, c), kBackground, 1.0 / 255) << "corner, channel " << c;
  // Inside: within the hull of dark and light, per channel (encoded space, the default), lit on
  // the side toward the light (upper left) and dark on the far side.
  for (int v = 12; v < 52; ++v)
    for (int u = 12; u < 52; ++u) {
      if (std::hypot(u + 0.5 - 32, v + 0.5 - 32) > 20) continue;
      for (int c = 0; c < 3; ++c) {
        const float lo = std::min(kDark[c], kLight[c]) - 1.0f / 255, hi = std::max(kDark[c], kLight[c]) + 1.0f / 255;
        ASSERT_GE(img.at(u, v, c), lo) << "pixel (" << u << ", " << v << ") channel " << c;
        ASSERT_LE(img.at(u, v, c), hi) << "pixel (" << u << ", " << v << ") channel " << c;
      }
    }
  EXPECT_GT(img.at(22, 22, 0), 0.8f) << "the side facing the light is near the light colour";
  EXPECT_LT(img.at(44, 44, 0), 0.3f) << "the far side is near the dark colour";
}

TEST(Cli, MisspelledKeyFailsNamingIt) {
  const std::string dir = test::temp_dir();
  const std::string scene = write_hand_scene(dir, true);
  const auto r = run_cli("render " + quote(scene) + " -o " + quote(dir + "/out.png"));
  expect_one_line_failure(r, {scene, "layers[0].shpe", "unknown key", "did you mean \"shape\""});
  EXPECT_FALSE(fs::exists(dir + "/out.png"));
}

TEST(Cli, MissingSceneFails) {
  const std::string dir = test::temp_dir();
  const auto r = run_cli("render " + quote(dir + "/none.json") + " -o " + quote(dir + "/out.png"));
  expect_one_line_failure(r, {dir + "/none.json", "no such file"});
}

TEST(Cli, BadSizeFails) {
  const std::string dir = test::temp_dir();
  const std::string scene = write_hand_scene(dir);
  for (const char* size : {"12x", "0x64", "20000x20"}) {
    SCOPED_TRACE(size);
    const auto r = run_cli("render " + quote(scene) + " -o " + quote(dir + "/out.png") + " --size " + size);
    expect_one_line_failure(r, {"--size"});
  }
  EXPECT_FALSE(fs::exists(dir + "/out.png"));
}

TEST(Cli, BadLightFails) {
  const std::string dir = test::temp_dir();
  const std::string scene = write_hand_scene(dir);
  for (const char* light : {"1,2,3,4", "a,b,c"}) {
    SCOPED_TRACE(light);
    const auto r = run_cli("render " + quote(scene) + " -o " + quote(dir + "/out.png") + " --light " + quote(light));
    expect_one_line_failure(r, {"--light"});
  }
  const auto r = run_cli("render " + quote(scene) + " -o " + quote(dir + "/out.png") + " --light-dir 0,0,0");
  expect_one_line_failure(r, {"--light-dir", "zero"});
  // Numbers on the command line are checked as a scene file's are: finite, within +-1e6.
  for (const auto& [option, value, why] : {std::tuple{"--light", "nan,0,1", "\"nan\" is not a finite number"},
                                           std::tuple{"--light", "0.2,inf,1", "\"inf\" is not a finite number"},
                                           std::tuple{"--light", "1e9,0,1", "out of range"},
                                           std::tuple{"--light-dir", "0,-nan,1", "not a finite number"}}) {
    SCOPED_TRACE(value);
    const auto bad = run_cli("render " + quote(scene) + " -o " + quote(dir + "/out.png") + " " + option + " " + quote(value));
    expect_one_line_failure(bad, {option, why});
  }
  EXPECT_FALSE(fs::exists(dir + "/out.png"));
}

// --restrict-paths: a scene from elsewhere may name only images inside its own folder. A path
// through "..", an absolute path and a link that leads out are refused, naming the key and where
// the path leads, before any image is read; a scene whose images are all inside renders.
TEST(Cli, RestrictPathsKeepsASceneInsideItsFolder) {
  const std::string root = test::temp_dir(), dir = root + "/job";
  fs::create_directories(dir);
  const std::string scene = write_hand_scene(dir);
  write_image(root + "/outside.png", data::rasterise_shape(data::sphere(0.35), 64, 64, {0.5, 0.5}, 2));
  fs::create_symlink(root + "/outside.png", dir + "/link.png");
  const auto ok = run_cli("render " + quote(scene) + " -o " + quote(root + "/ok.png") + " --restrict-paths");
  EXPECT_EQ(ok.status, 0) << ok.err;
  const std::string text = read_text_file(scene);
  for (const std::string& path : {std::string("../outside.png"), root + "/outside.png", std::string("link.png")}) {
    SCOPED_TRACE(path);
    std::string bad = text;
    bad.replace(bad.find("\"ball.png\""), 10, "\"" + path + "\"");
    write_text_file(dir + "/bad.json", bad);
    // Without the flag the scene renders (the image exists); with it, it is refused.
    EXPECT_EQ(run_cli("render " + quote(dir + "/bad.json") + " -o " + quote(root + "/free.png")).status, 0);
    const auto r = run_cli("render " + quote(dir + "/bad.json") + " -o " + quote(root + "/bad.png") + " --restrict-paths");
    expect_one_line_failure(r, {"layers[0].shape", "outside the scene's folder", "--restrict-paths"});
    EXPECT_FALSE(fs::exists(root + "/bad.png"));
  }
}

// A light animation (docs/light-paths.md): numbered frames, each written whole and the same bit
// for bit when rendered again; --no-clobber skips frames that exist; a frame that fails is named
// and the others still render (status 1); bad inputs are refused before the first frame (status
// 2, one line, nothing written).
TEST(Cli, LightPathsRenderNumberedFrames) {
  const std::string dir = test::temp_dir();
  const std::string scene = write_hand_scene(dir);
  write_text_file(dir + "/orbit.json", R"({"format": "mock3d-light-path/1", "keys": [
    {"frame": 1, "light": {"type": "point", "position": [0.1, 0.9, 0.5]}},
    {"frame": 9, "light": {"type": "point", "position": [0.9, 0.9, 0.5]}}]})");
  fs::create_directories(dir + "/frames");
  const std::string render = "render " + quote(scene) + " --light-path " + quote(dir + "/orbit.json") + " -o " +
                             quote(dir + "/frames/shot_####.png");
  const auto r = run_cli(render + " -f 1-9x4");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "") << "no progress line when stderr is not a terminal";
  EXPECT_EQ(r.out, dir + "/frames/shot_0001.png\n" + dir + "/frames/shot_0005.png\n" + dir + "/frames/shot_0009.png\n");
  // The light moves from the left to the right: the left of the ball is lighter in frame 1.
  const Image f1 = read_image(dir + "/frames/shot_0001.png"), f9 = read_image(dir + "/frames/shot_0009.png");
  EXPECT_GT(f1.at(20, 32, 0), f9.at(20, 32, 0) + 0.1f);
  EXPECT_GT(f9.at(44, 32, 0), f1.at(44, 32, 0) + 0.1f);
  // Rendered again: the same bytes.
  const std::string first = read_text_file(dir + "/frames/shot_0005.png");
  ASSERT_EQ(run_cli(render + " -f 5").status, 0);
  EXPECT_EQ(read_text_file(dir + "/frames/shot_0005.png"), first);
  // --no-clobber: frame 5 exists and is kept (made recognisable), frame 3 is new.
  write_text_file(dir + "/frames/shot_0005.png", "kept");
  const auto nc = run_cli(render + " -f 3,5 --no-clobber");
  ASSERT_EQ(nc.status, 0) << nc.err;
  EXPECT_EQ(read_text_file(dir + "/frames/shot_0005.png"), "kept");
  EXPECT_TRUE(fs::exists(dir + "/frames/shot_0003.png"));
  // A frame that cannot be written (a folder has its name) fails alone.
  fs::create_directories(dir + "/frames/shot_0007.png");
  const auto partial = run_cli(render + " -f 6-8");
  EXPECT_EQ(partial.status, 1) << partial.err;
  EXPECT_NE(partial.err.find("frame 7"), std::string::npos) << partial.err;
  EXPECT_TRUE(fs::exists(dir + "/frames/shot_0006.png"));
  EXPECT_TRUE(fs::exists(dir + "/frames/shot_0008.png"));
  // Refused before the first frame.
  write_text_file(dir + "/mixed.json", R"({"format": "mock3d-light-path/1", "keys": [
    {"frame": 1, "light": {"type": "point", "position": [0.1, 0.9, 0.5]}},
    {"frame": 2, "light": {"type": "directional", "direction": [0, 0, 1]}}]})");
  for (const auto& [args, why] :
       {std::pair{"render " + quote(scene) + " --light-path " + quote(dir + "/mixed.json") + " -o " + quote(dir + "/frames/x_##.png"),
                  std::string("a light keeps its type")},
        std::pair{render + " -f 3-1", std::string("-f")},
        std::pair{"render " + quote(scene) + " --light-path " + quote(dir + "/orbit.json") + " -o " + quote(dir + "/frames/x.png"),
                  std::string("no '#'")},
        std::pair{render + " --light 0.5,0.5,0.5", std::string("--light-path")},
        std::pair{"render " + quote(scene) + " -o " + quote(dir + "/y.png") + " -f 1-3", std::string("needs --light-path")}}) {
    SCOPED_TRACE(args);
    const auto bad = run_cli(args);
    EXPECT_EQ(bad.status, 2) << bad.err;
    EXPECT_NE(bad.err.find(why), std::string::npos) << bad.err;
    EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/frames/shot_0002.png"));
  EXPECT_FALSE(fs::exists(dir + "/frames/x_01.png"));
  EXPECT_FALSE(fs::exists(dir + "/y.png"));
}

// A render larger than any machine's memory is refused from an estimate, before a context or an
// image: 256 layers with shadows at 16384^2 would need terabytes. The message names the size that
// would fit; nothing is written.
TEST(Cli, ARenderTooLargeForTheMachineIsRefusedWithASizeThatFits) {
  const std::string dir = test::temp_dir();
  write_hand_scene(dir);
  std::string layers;
  for (int i = 0; i < 256; ++i)
    layers += std::string(i ? ", " : "") + R"({"shape": "ball.png", "shadow": {}, "ambient_occlusion": {}})";
  write_text_file(dir + "/huge.json", R"({"format": "mock3d-scene/1", "layers": [)" + layers + "]}");
  const auto r = run_cli("render " + quote(dir + "/huge.json") + " -o " + quote(dir + "/huge.png") + " --size 16384x16384");
  expect_one_line_failure(r, {"--size: 16384x16384 needs about", "GB of memory", "would fit"});
  EXPECT_FALSE(fs::exists(dir + "/huge.png"));
}

// The progress line of long jobs: one line on stderr, updated in place and cleared at the end,
// only when stderr is a terminal (here a pseudo-terminal made by script(1)); none with --quiet,
// none in a pipe or a log, and never before a refusal.
TEST(Cli, ProgressShowsOnATerminalOnlyAndNeverBeforeARefusal) {
  if (std::system("command -v script > /dev/null 2>&1") != 0) GTEST_SKIP() << "script(1) is not installed";
  const std::string dir = test::temp_dir();
  const std::string scene = write_hand_scene(dir);
  auto on_terminal = [&](const std::string& args) {  // what the terminal shows (stdout and stderr), and the status
    const std::string cmd = std::string(MOCK3D_CLI) + " " + args;
    const auto r = test::run_shell("script -qec " + quote(cmd) + " /dev/null");
    return r;
  };
  const auto shown = on_terminal("render " + quote(scene) + " -o " + quote(dir + "/a.png"));
  EXPECT_EQ(shown.status, 0) << shown.out;
  EXPECT_NE(shown.out.find("\r\033[Krender: "), std::string::npos) << shown.out;
  EXPECT_NE(shown.out.find("\r\033[K" + dir + "/a.png"), std::string::npos) << "cleared before the result: " << shown.out;
  const auto quiet = on_terminal("render " + quote(scene) + " -o " + quote(dir + "/b.png") + " --quiet");
  EXPECT_EQ(quiet.out.find("render: "), std::string::npos) << quiet.out;
  const auto piped = run_cli("render " + quote(scene) + " -o " + quote(dir + "/c.png"));
  EXPECT_EQ(piped.err, "") << "nothing on stderr when it is not a terminal";
  write_text_file(dir + "/bad.json", R"({"format": "mock3d-scene/1", "layers": [{"shpe": "ball.png"}]})");
  const auto refused = on_terminal("render " + quote(dir + "/bad.json") + " -o " + quote(dir + "/d.png"));
  EXPECT_EQ(refused.out.rfind("mock3d: error: ", 0), 0u) << "the refusal comes first and alone: " << refused.out;
}

TEST(Cli, LightOptionMovesTheHighlight) {
  const std::string dir = test::temp_dir();
  const std::string scene = write_hand_scene(dir);
  const auto r = run_cli("render " + quote(scene) + " -o " + quote(dir + "/right.png") + " --light 0.9,0.5,0.5");
  ASSERT_EQ(r.status, 0) << r.err;
  const Image img = read_image(dir + "/right.png");
  EXPECT_GT(img.at(50, 32, 0), img.at(14, 32, 0)) << "lit from the right, the right side is brighter";
}

TEST(Cli, OutputIntoAMissingFolderFails) {
  const std::string dir = test::temp_dir();
  const std::string scene = write_hand_scene(dir);
  const auto r = run_cli("render " + quote(scene) + " -o " + quote(dir + "/no/such/out.png"));
  expect_one_line_failure(r, {dir + "/no/such/out.png", "does not exist"});
}

// An existing output survives every failure, and no temporary file is left beside it.
TEST(Cli, ExistingOutputSurvivesAFailedRender) {
  const std::string dir = test::temp_dir();
  const std::string good = write_hand_scene(dir);
  fs::create_directories(dir + "/out");
  const std::string out = dir + "/out/render.png";
  ASSERT_EQ(run_cli("render " + quote(good) + " -o " + quote(out) + " --size 32x32").status, 0);
  const auto before = bytes_of(out);
  const auto files = files_in(dir + "/out");

  const std::string bad = dir + "/bad.json";
  write_text_file(bad, R"({"format": "mock3d-scene/1", "layers": [{"shape": "ball.png", "alpah": 1}]})");
  expect_one_line_failure(run_cli("render " + quote(bad) + " -o " + quote(out)), {"alpah"});
  write_text_file(dir + "/missing_image.json", R"({"format": "mock3d-scene/1", "layers": [{"shape": "gone.png"}]})");
  expect_one_line_failure(run_cli("render " + quote(dir + "/missing_image.json") + " -o " + quote(out)), {"gone.png"});
  EXPECT_EQ(bytes_of(out), before) << "the existing output changed";
  EXPECT_EQ(files_in(dir + "/out"), files) << "a temporary file was left behind";

  // A failure at the very end, in the write itself: an extension no writer knows.
  const std::string odd = dir + "/out/render.nosuchformat";
  fs::copy_file(out, odd);
  expect_one_line_failure(run_cli("render " + quote(good) + " -o " + quote(odd)), {odd, "cannot write this format"});
  EXPECT_EQ(bytes_of(odd), before);
  EXPECT_EQ(files_in(dir + "/out").size(), files.size() + 1);
}

// What would stop a command at its end is found at its start: an output that is a folder or of a
// format nothing writes is refused before the scene is even read (a scene with an error names
// the output, not the scene), `demo` writes no example before its -o is known to be writable,
// and a frame number beyond 9999999 is refused; diagnose finds its output folder impossible
// before integrating. A text file over 64 MiB is refused before it is read. A failed rename says why (it said "Success"). Non-finite numbers are refused by name.
TEST(Cli, WhatWouldStopACommandAtItsEndIsFoundAtItsStart) {
  const std::string dir = test::temp_dir();
  const std::string good = write_hand_scene(dir);
  const std::string bad = dir + "/bad.json";
  write_text_file(bad, R"({"format": "mock3d-scene/1", "layers": [{"shape": "ball.png", "alpah": 1}]})");
  fs::create_directories(dir + "/folder.png/inside");
  expect_one_line_failure(run_cli("render " + quote(bad) + " -o " + quote(dir + "/folder.png")), {"folder.png", "is a folder"});
  expect_one_line_failure(run_cli("render " + quote(bad) + " -o " + quote(dir + "/out.nosuchformat")),
                          {"out.nosuchformat", "cannot write this format"});
  expect_one_line_failure(run_cli("demo --data " + quote(dir + "/examples") + " -o " + quote(dir + "/nodir/demo.png")), {"nodir"});
  EXPECT_FALSE(fs::exists(dir + "/examples")) << "demo wrote its examples before finding -o unwritable";
  write_text_file(dir + "/orbit.json", R"({"format": "mock3d-light-path/1", "keys": [
    {"frame": 1, "light": {"type": "point", "position": [0.1, 0.9, 0.5]}}]})");
  const std::string frames = "render " + quote(good) + " --light-path " + quote(dir + "/orbit.json") + " -o ";
  expect_one_line_failure(run_cli(frames + quote(dir + "/shot_#.png") + " -f 123456789"), {"-f", "123456789"});
  expect_one_line_failure(run_cli(frames + quote(dir + "/shot_#.nosuchformat")), {"shot_#.nosuchformat", "cannot write this format"});
  // A sparse file of 100 MiB: refused by its size, not read.
  {
    std::ofstream(dir + "/huge.json") << "{";
  }
  fs::resize_file(dir + "/huge.json", std::uintmax_t(100) << 20);
  expect_one_line_failure(run_cli("render " + quote(dir + "/huge.json") + " -o " + quote(dir + "/r.png")), {"huge.json", "at most 64 MiB"});
  // A rename onto a folder that is not empty: the reason, not "Success".
  const auto r = run_cli("make-mesh sphere -o " + quote(dir + "/folder.png"));
  expect_one_line_failure(r, {"folder.png"});
  EXPECT_EQ(r.err.find("Success"), std::string::npos) << r.err;
  // diagnose's output folder, made at its end, under a regular file.
  std::ofstream(dir + "/afile") << "mine";
  expect_one_line_failure(run_cli("diagnose " + quote(dir + "/ball.png") + " -o " + quote(dir + "/afile/sub")), {"afile", "is a file"});
  const auto made = run_cli("make-examples " + quote(dir + "/afile/examples"));
  expect_one_line_failure(made, {"afile", "is a file"});
  EXPECT_EQ(made.status, 2) << "an error of the input, not an internal one";
  ASSERT_EQ(run_cli("make-mesh sphere -o " + quote(dir + "/ball.obj")).status, 0);
  expect_one_line_failure(run_cli("bake " + quote(dir + "/ball.obj") + " -o " + quote(dir + "/baked.png") + " --size 32 --rotate x:inf"),
                          {"--rotate", "inf"});
  EXPECT_FALSE(fs::exists(dir + "/baked.png"));
}

// MOCK3D_SHADOW_LINES names where the `lines` shadows' grid steps run; a value it does not know
// is refused in one line naming it, and the existing output is kept.
TEST(Cli, AnUnknownShadowLinesPlacementIsRefused) {
  const std::string dir = test::temp_dir();
  write_image(dir + "/ball.png", data::rasterise_shape(data::sphere(0.35), 64, 64, {0.5, 0.5}, 2));
  write_text_file(dir + "/scene.json", R"({"format": "mock3d-scene/1", "light": {"type": "point", "position": [0.1, 0.9, 0.5]},
    "layers": [{"shape": "ball.png", "shadow": {"thickness_scale": 0.3}}]})");
  const std::string out = dir + "/out.png";
  for (const char* placement : {"device", "cpu"})
    ASSERT_EQ(test::run_shell(std::string("MOCK3D_SHADOW_LINES=") + placement + " '" + MOCK3D_CLI + "' render '" + dir +
                              "/scene.json' -o '" + out + "'").status, 0) << placement;
  const auto before = bytes_of(out);
  const auto r = test::run_shell("MOCK3D_SHADOW_LINES=gpu '" + std::string(MOCK3D_CLI) + "' render '" + dir + "/scene.json' -o '" + out + "'");
  expect_one_line_failure(r, {"MOCK3D_SHADOW_LINES", "\"gpu\" is not one of device, cpu"});
  EXPECT_EQ(bytes_of(out), before);
}

// MOCK3D_HUGE_PAGES=0 leaves the heap as it is: the same picture, byte for byte; a value other
// than 0 or 1 is refused in one line naming it, and the existing output is kept.
TEST(Cli, HugePagesChangeNoPictureAndAnUnknownSettingIsRefused) {
  const std::string dir = test::temp_dir();
  write_image(dir + "/ball.png", data::rasterise_shape(data::sphere(0.35), 64, 64, {0.5, 0.5}, 2));
  write_text_file(dir + "/scene.json", R"({"format": "mock3d-scene/1", "light": {"type": "point", "position": [0.1, 0.9, 0.5]},
    "layers": [{"shape": "ball.png", "shadow": {"thickness_scale": 0.3}, "ambient_occlusion": {}}]})");
  const std::string scene = " '" + std::string(MOCK3D_CLI) + "' render '" + dir + "/scene.json' -o '";
  ASSERT_EQ(test::run_shell("MOCK3D_HUGE_PAGES=1" + scene + dir + "/on.png'").status, 0);
  ASSERT_EQ(test::run_shell("MOCK3D_HUGE_PAGES=0" + scene + dir + "/off.png'").status, 0);
  EXPECT_EQ(bytes_of(dir + "/on.png"), bytes_of(dir + "/off.png"));
  const auto before = bytes_of(dir + "/on.png");
  expect_one_line_failure(test::run_shell("MOCK3D_HUGE_PAGES=yes" + scene + dir + "/on.png'"),
                          {"MOCK3D_HUGE_PAGES", "\"yes\" is not 0 or 1"});
  EXPECT_EQ(bytes_of(dir + "/on.png"), before);
}

TEST(Cli, NanPixelsWarnAndRender) {
  const std::string dir = test::temp_dir();
  Image shape = data::rasterise_shape(data::sphere(0.35), 32, 32, {0.5, 0.5}, 1);
  shape.at(16, 16, 0) = std::nanf("");
  {  // through OpenImageIO directly: write_image never writes non-finite samples
    auto o = OIIO::ImageOutput::create(dir + "/nan.exr");
    ASSERT_TRUE(o);
    ASSERT_TRUE(o->open(dir + "/nan.exr", OIIO::ImageSpec(32, 32, 4, OIIO::TypeDesc::FLOAT)));
    ASSERT_TRUE(o->write_image(OIIO::TypeDesc::FLOAT, shape.pixels.data()));
    ASSERT_TRUE(o->close());
  }
  write_text_file(dir + "/scene.json", R"({"format": "mock3d-scene/1", "background": "#000000",
      "layers": [{"shape": "nan.exr", "dark": "#ffffff", "light": "#ffffff"}]})");
  const auto r = run_cli("render " + quote(dir + "/scene.json") + " -o " + quote(dir + "/out.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 pixel(s) with NaN/Inf (first at 16,16)"), std::string::npos) << r.err;
  const Image img = read_image(dir + "/out.png");
  EXPECT_EQ(img.at(16, 16, 0), 0.0f) << "the NaN pixel is outside the shape: background";
  EXPECT_EQ(img.at(15, 16, 0), 1.0f) << "its neighbour is shaded";
}

// The complete example of docs/scene-format.md, with the images it names made here.
TEST(Cli, TheDocumentedCompleteExampleRenders) {
  const std::string doc = read_text_file(std::string(MOCK3D_SOURCE_DIR) + "/docs/scene-format.md");
  const auto marker = doc.find("<!-- complete-example -->");
  ASSERT_NE(marker, std::string::npos);
  const auto start = doc.find("```json\n", marker);
  const auto end = doc.find("```", start + 8);
  ASSERT_NE(start, std::string::npos);
  const std::string json = doc.substr(start + 8, end - start - 8);

  const std::string dir = test::temp_dir();
  write_text_file(dir + "/scene.json", json);
  const float dark_a[3] = {0.1f, 0.05f, 0.15f}, dark_b[3] = {0.2f, 0.1f, 0.2f};
  const float light_a[3] = {0.9f, 0.6f, 0.4f}, light_b[3] = {1.0f, 0.8f, 0.6f};
  write_image(dir + "/ball_shape.png", data::rasterise_shape(data::sphere(0.3), 256, 192, {0.35, 0.4}));
  write_image(dir + "/ball_dark.png", data::painted_image(256, 192, dark_a, dark_b, 1));
  write_image(dir + "/ball_light.png", data::painted_image(256, 192, light_a, light_b, 2));
  write_image(dir + "/ball_height.png", Image(256, 192, 1, 0.5f));
  write_image(dir + "/ring_shape.png", data::rasterise_shape(data::torus(0.12, 0.05), 128, 96, {0.75, 0.35}));
  write_image(dir + "/paper.png", data::background_image(128, 96));
  const std::string out = dir + "/example.png";
  // At half its size (--size overrides "size"): the shadow march dominates the time.
  const auto r = run_cli("render " + quote(dir + "/scene.json") + " -o " + quote(out) + " --size 256x192");
  ASSERT_EQ(r.status, 0) << r.err;
  const Image img = read_image(out);
  ASSERT_EQ(img.width, 256);
  ASSERT_EQ(img.height, 192);
  EXPECT_GT(test::max_abs_diff(img, Image(256, 192, 4, img.at(0, 0, 0), img.encoding)), 0.3) << "a flat image";
}

}  // namespace
}  // namespace mock3d

namespace mock3d {
namespace {

// MOCK3D_REQUIRE_GPU=1 refuses a software device in one line (make bench-gpu relies on it); on a
// machine with a GPU the same render succeeds.
TEST(Cli, RequiringAGpuRefusesSoftwareRendering) {
  const std::string dir = test::temp_dir();
  const std::string scene = write_hand_scene(dir);
  const bool software = test::run_cli("render '" + scene + "' -o '" + dir + "/a.png' --stats").err.find("llvmpipe") != std::string::npos;
  const auto r = test::run_shell("MOCK3D_REQUIRE_GPU=1 '" + std::string(MOCK3D_CLI) + "' render '" + scene + "' -o '" + dir + "/b.png'");
  if (software) {
    expect_one_line_failure(r, {"MOCK3D_REQUIRE_GPU: no hardware GPU: only software rendering", "llvmpipe"});
    EXPECT_FALSE(fs::exists(dir + "/b.png"));
  } else {
    EXPECT_EQ(r.status, 0) << r.err;
  }
}

}  // namespace
}  // namespace mock3d
