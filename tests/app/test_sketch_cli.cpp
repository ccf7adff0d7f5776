// `mock3d sketch` through its command line (docs/sketch-format.md): the bundled sketches and the
// documented complete example sketch and render to what they show; SVG drawings and raster line
// drawings become the same shapes; every bad sketch fails with status 2 and one line naming the
// file and the key, writing nothing; the documented hard cases give the documented results.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <glm/vec2.hpp>

#include "mock3d/core/image_io.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/sketches.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace mock3d {
namespace {

using test::run_cli;

constexpr double kPi = 3.14159265358979323846;

void expect_one_line_failure(const test::CommandResult& r, std::initializer_list<std::string> parts) {
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("mock3d: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
  for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << "\"" << p << "\" missing in: " << r.err;
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

Image read_data(const std::string& path) {
  ReadOptions ro;
  ro.role = ImageRole::Data;
  return read_image(path, ro);
}

std::string sketch_json(const std::string& size, const std::string& curves) {
  return "{\"format\": \"mock3d-sketch/1\", \"size\": " + size + ", \"curves\": [" + curves + "]}";
}

// Decoded normal (scene space) of an encoded shape map at (u, v).
glm::dvec2 normal_at(const Image& shape, int u, int v) {
  return {2.0 * double(shape.at(u, v, 0)) - 1.0, 2.0 * double(shape.at(u, v, 1)) - 1.0};
}

TEST(SketchCli, HelpNamesTheCommandAndItsOptions) {
  const auto r = run_cli("sketch --help");
  EXPECT_EQ(r.status, 0);
  for (const char* flag : {"Usage: ", "mock3d sketch", "-o", "--render", "--scene", "--save-sketch", "--tolerance",
                           "--ink-threshold", "--stats"})
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
}

// The four bundled sketches sketch and render; each shows what it is for.
TEST(SketchCli, BundledSketchesSketchAndRender) {
  const std::string dir = test::temp_dir();
  const std::vector<std::string> files = data::write_sketch_examples(dir);
  ASSERT_EQ(files.size(), 4u);
  for (const std::string& f : files) {
    const fs::path p(f);
    const std::string stem = (p.parent_path() / p.stem()).string();
    const auto r = run_cli("sketch '" + f + "' -o '" + stem + ".png' --render '" + stem + "-lit.png'");
    ASSERT_EQ(r.status, 0) << f << ": " << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    const Image shape = read_data(stem + ".png"), lit = read_image(stem + "-lit.png");
    ASSERT_EQ(shape.width, 512);
    ASSERT_EQ(shape.channels, 4);
    // The render differs from the background where the shape is, and is not flat there.
    double lo = 1, hi = 0;
    for (int v = 0; v < 512; v += 4)
      for (int u = 0; u < 512; u += 4)
        if (shape.at(u, v, 3) > 0.99f) {
          lo = std::min(lo, double(lit.at(u, v, 1)));
          hi = std::max(hi, double(lit.at(u, v, 1)));
        }
    EXPECT_GT(hi - lo, 0.3) << f << ": the lit shape has a range of tones";
  }
  const std::string d = dir;
  {  // Leaf: the midrib is a valley (normals on either side lean toward it); the outline faces out.
    const Image s = read_data(d + "/sketch_leaf/leaf.png");
    EXPECT_GT(normal_at(s, 246, 250).x - normal_at(s, 266, 250).x, 0.1);
    EXPECT_GT(normal_at(s, 120, 268).x, -1.0);
    EXPECT_LT(normal_at(s, 120, 268).x, -0.6) << "the left edge faces left";
    EXPECT_EQ(s.at(5, 5, 3), 0.0f) << "outside the leaf";
  }
  {  // Bottle: the label stands out (displacement step), is opaque and matte; the glass is clear and glossy.
    const Image z = read_data(d + "/sketch_bottle/bottle-displacement.png");
    const Image c = read_image(d + "/sketch_bottle/bottle-colour.png");
    const Image g = read_data(d + "/sketch_bottle/bottle-gloss.png");
    EXPECT_NEAR(2.0 * double(z.at(256, 320) - z.at(256, 200)), 0.25, 0.01);
    EXPECT_GT(c.at(256, 280, 3), 0.99f);
    EXPECT_LT(c.at(256, 200, 3), 0.5f);
    EXPECT_NEAR(g.at(256, 320), 0.7f, 0.01f);
    EXPECT_NEAR(g.at(256, 200), 0.05f, 0.01f);
    const std::string scene = read_text_file(d + "/sketch_bottle/bottle-scene.json");
    for (const char* key : {"\"refraction\"", "\"reflection\"", "bottle-gloss.png", "bottle-dark.png", "background.png"})
      EXPECT_NE(scene.find(key), std::string::npos) << key;
  }
  {  // Head: the ear is in front of the head and above it; its left edge faces left.
    const Image s = read_data(d + "/sketch_head/head.png");
    const Image z = read_data(d + "/sketch_head/head-displacement.png");
    EXPECT_LT(normal_at(s, 86, 260).x, -0.6) << "the ear's outer edge";
    EXPECT_GT(normal_at(s, 140, 260).x, 0.3) << "the ear's inner edge, in front of the head's left side";
    EXPECT_NEAR(2.0 * double(z.at(120, 260) - z.at(200, 260)), 0.2, 0.01) << "the ear's lift";
  }
  {  // Pillow: the four tufts meet at the button; opposite quadrants mirror each other.
    const Image s = read_data(d + "/sketch_pillow/pillow.png");
    const glm::dvec2 a = normal_at(s, 180, 180), b = normal_at(s, 331, 331);
    EXPECT_NEAR(a.x, -b.x, 0.08);
    EXPECT_NEAR(a.y, -b.y, 0.08);
  }
}

TEST(SketchCli, TheDocumentedCompleteExampleSketches) {
  const std::string doc = read_text_file(std::string(MOCK3D_SOURCE_DIR) + "/docs/sketch-format.md");
  const auto marker = doc.find("<!-- complete-example -->");
  ASSERT_NE(marker, std::string::npos);
  const auto begin = doc.find("```json\n", marker) + 8, end = doc.find("```", begin);
  const std::string dir = test::temp_dir();
  std::string json = doc.substr(begin, end - begin);
  write_text_file(dir + "/complete.json", json);
  write_image(dir + "/paper.png", Image(8, 8, 4, 0.9f, Encoding::SRGB));
  const auto r = run_cli("sketch '" + dir + "/complete.json' -o '" + dir + "/c.png' --render '" + dir + "/c-lit.png'");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"c.png", "c-displacement.png", "c-colour.png", "c-dark.png", "c-gloss.png", "c-scene.json", "c-lit.png"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
}

// Every sketch the documentation shows (README.md, docs/sketch-format.md) sketches as written.
TEST(SketchCli, EverySketchInTheDocsSketches) {
  const std::string dir = test::temp_dir();
  write_image(dir + "/paper.png", Image(8, 8, 4, 0.9f, Encoding::SRGB));
  int found = 0;
  for (const char* doc : {"/README.md", "/docs/sketch-format.md"}) {
    const std::string text = read_text_file(std::string(MOCK3D_SOURCE_DIR) + doc);
    for (std::size_t at = text.find("```json\n"); at != std::string::npos; at = text.find("```json\n", at + 1)) {
      const std::size_t begin = at + 8, end = text.find("```", begin);
      const std::string json = text.substr(begin, end - begin);
      if (json.find("mock3d-sketch/1") == std::string::npos) continue;
      const std::string file = dir + "/doc" + std::to_string(found++) + ".json";
      write_text_file(file, json);
      const auto r = run_cli("sketch '" + file + "' -o '" + dir + "/doc" + std::to_string(found) + ".png'");
      EXPECT_EQ(r.status, 0) << doc << " block at " << at << ": " << r.err;
    }
  }
  EXPECT_GE(found, 3);
}

// An SVG drawn as a user would: a circle (a silhouette by the default rule), a crease in a layer
// named "Creases", a displacement curve with data attributes, under a group transform.
TEST(SketchCli, SvgDrawingsSketchLikeTheirSketchFile) {
  const std::string dir = test::temp_dir();
  write_text_file(dir + "/d.svg", R"svg(<?xml version="1.0"?>
<svg xmlns="http://www.w3.org/2000/svg" xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"
     width="100mm" height="100mm" viewBox="0 0 256 256">
  <g inkscape:label="Shapes" transform="translate(28 28)">
    <circle cx="100" cy="100" r="90" fill="#c0a080"/>
  </g>
  <g inkscape:label="Creases">
    <path d="M 128 60 L 128 200" fill="none" stroke="black" data-mock3d-kind="ridge" data-mock3d-angle="40"/>
  </g>
  <path d="M 0 240 L 256 240" data-mock3d-type="diffusion" data-mock3d-target="displacement"
        data-mock3d-left="0.5" data-mock3d-right="0" fill="none" stroke="red"/>
</svg>
)svg");
  const auto r = run_cli("sketch '" + dir + "/d.svg' -o '" + dir + "/d.png' --save-sketch '" + dir + "/d.json'");
  ASSERT_EQ(r.status, 0) << r.err;
  const Image s = read_data(dir + "/d.png");
  ASSERT_EQ(s.width, 256);
  // The circle, moved by the group's translate: centred at (128, 128), radius 90.
  double area = 0;
  for (int v = 0; v < 256; ++v)
    for (int u = 0; u < 256; ++u) area += double(s.at(u, v, 3));
  EXPECT_NEAR(area, kPi * 90 * 90, 0.01 * 2 * kPi * 90 + 1);
  EXPECT_GT(normal_at(s, 128 + 70, 150).x, 0.7);
  // The ridge: walking down the screen its left side is image-right, leaning right.
  EXPECT_GT(normal_at(s, 135, 128).x - normal_at(s, 120, 128).x, 0.5);
  EXPECT_TRUE(fs::exists(dir + "/d-displacement.png"));
  // The converted sketch sketches to the same map.
  const auto r2 = run_cli("sketch '" + dir + "/d.json' -o '" + dir + "/d2.png'");
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_LE(test::max_abs_diff(s, read_data(dir + "/d2.png")), 2.0 / 65535);
}

// A raster line drawing: an ink ring on paper becomes a disc at the middle of the ink.
TEST(SketchCli, RasterLineDrawingsBecomeSilhouettes) {
  const std::string dir = test::temp_dir();
  const int n = 256;
  Image ink(n, n, 3, 1.0f, Encoding::SRGB);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      double cover = 0;
      for (int k = 0; k < 16; ++k) {
        const double x = u + (k % 4 + 0.5) / 4 - 128, y = v + (k / 4 + 0.5) / 4 - 128;
        cover += std::fabs(std::hypot(x, y) - 90) < 2.0 ? 1.0 / 16 : 0.0;
      }
      for (int c = 0; c < 3; ++c) ink.at(u, v, c) = float(1.0 - 0.9 * cover);
    }
  write_image(dir + "/ring.png", ink);
  const auto r = run_cli("sketch '" + dir + "/ring.png' -o '" + dir + "/ring-shape.png'");
  ASSERT_EQ(r.status, 0) << r.err;
  const Image s = read_data(dir + "/ring-shape.png");
  double area = 0;
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) area += double(s.at(u, v, 3));
  EXPECT_NEAR(std::sqrt(area / kPi), 90.0, 0.5) << "the outline lies at the middle of the ink";
  EXPECT_GT(normal_at(s, 128, 128 - 80).y, 0.7) << "the top faces up";
  // No ink at all is an error that says what to try.
  write_image(dir + "/blank.png", Image(32, 32, 3, 1.0f, Encoding::SRGB));
  const auto bad = run_cli("sketch '" + dir + "/blank.png' -o '" + dir + "/blank-shape.png'");
  expect_one_line_failure(bad, {"blank.png", "no ink"});
}

struct BadSketch {
  const char* what;
  std::string json;
  std::vector<std::string> parts;
};

TEST(SketchCli, BadSketchesFailWithOneLineAndWriteNothing) {
  const std::string circle = R"({"type": "silhouette", "path": "M 60 32 A 28 28 0 0 0 4 32 A 28 28 0 0 0 60 32 Z"})";
  const std::vector<BadSketch> cases = {
      {"unparseable path", sketch_json("[64, 64]", R"({"type": "crease", "path": "M 10 10 L 20 x"})"), {"curves[0].path", "character"}},
      {"non-finite path", sketch_json("[64, 64]", R"({"type": "crease", "path": "M 10 10 L 1e999 5"})"), {"curves[0].path"}},
      {"unknown command", sketch_json("[64, 64]", R"({"type": "crease", "path": "M 10 10 K 20 20"})"), {"curves[0].path", "K"}},
      {"no M", sketch_json("[64, 64]", R"({"type": "crease", "path": "L 10 10 20 20"})"), {"curves[0].path"}},
      {"empty curve list", sketch_json("[64, 64]", ""), {"curves", "empty"}},
      {"canvas too large", sketch_json("[20000, 100]", circle), {"size", "16384"}},
      {"canvas too many pixels", sketch_json("[16000, 16000]", circle), {"size", "pixels"}},
      {"zero-length path", sketch_json("[64, 64]", circle + R"(, {"type": "crease", "path": "M 10 10 L 10 10"})"),
       {"curves[1].path", "zero length"}},
      {"misspelt key", sketch_json("[64, 64]", R"({"type": "silhouette", "rim_tilte": 10, "path": "M 1 1 L 9 1 L 5 9 Z"})"),
       {"curves[0].rim_tilte", "did you mean \"rim_tilt\""}},
      {"key of another type", sketch_json("[64, 64]", R"({"type": "silhouette", "target": "colour", "path": "M 1 1 L 9 1 L 5 9 Z"})"),
       {"curves[0].target", "diffusion"}},
      {"value out of range", sketch_json("[64, 64]", R"({"type": "diffusion", "target": "displacement", "value": 3, "path": "M 1 1 L 9 9"})"),
       {"curves[0].value", "[-1, 1]"}},
      {"normal too long", sketch_json("[64, 64]", R"({"type": "diffusion", "target": "normal", "value": [0.9, 0.9], "path": "M 1 1 L 9 9"})"),
       {"curves[0].value", "n0^2 + n1^2"}},
      {"bad colour", sketch_json("[64, 64]", R"({"type": "diffusion", "target": "colour", "value": "#12345", "path": "M 1 1 L 9 9"})"),
       {"curves[0].value", "#12345"}},
      {"no target", sketch_json("[64, 64]", R"({"type": "diffusion", "value": 0.5, "path": "M 1 1 L 9 9"})"), {"curves[0].target"}},
      {"unknown silhouette", sketch_json("[64, 64]", circle + R"(, {"type": "crease", "silhouette": "hed", "path": "M 10 10 L 20 20"})"),
       {"curves[1].silhouette", "hed"}},
      {"bad scene key", "{\"format\": \"mock3d-sketch/1\", \"size\": [64, 64], \"layer\": {\"shadw\": {}}, \"curves\": [" + circle + "]}",
       {"shadw", "did you mean \"shadow\""}},
      {"not a sketch", R"({"format": "mock3d-scene/1", "layers": []})", {"format", "mock3d render"}},
      {"not JSON", "{\"format\": ", {"not valid JSON"}},
  };
  for (const BadSketch& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string dir = test::temp_dir() + "/" + std::to_string(&c - &cases[0]);
    fs::create_directories(dir);
    write_text_file(dir + "/s.json", c.json);
    const auto r = run_cli("sketch '" + dir + "/s.json' -o '" + dir + "/out.png' --render '" + dir + "/lit.png'");
    std::vector<std::string> parts = c.parts;
    parts.push_back(dir + "/s.json");
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err.rfind("mock3d: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
    for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << "\"" << p << "\" missing in: " << r.err;
    EXPECT_EQ(files_in(dir), std::vector<std::string>{"s.json"}) << "nothing written";
  }
  // Bad numbers on the command line, and a missing output folder, before any work.
  const std::string dir = test::temp_dir();
  write_text_file(dir + "/ok.json", sketch_json("[64, 64]", circle));
  expect_one_line_failure(run_cli("sketch '" + dir + "/ok.json' -o '" + dir + "/o.png' --tolerance 2"), {"--tolerance"});
  expect_one_line_failure(run_cli("sketch '" + dir + "/ok.json' -o '" + dir + "/o.png' --ink-threshold 0"), {"--ink-threshold"});
  expect_one_line_failure(run_cli("sketch '" + dir + "/ok.json' -o '" + dir + "/o.jpg'"), {"o.jpg", "16-bit"});
  expect_one_line_failure(run_cli("sketch '" + dir + "/ok.json' -o '" + dir + "/no/such/o.png'"), {"does not exist"});
  expect_one_line_failure(run_cli("sketch '" + dir + "/missing.json' -o '" + dir + "/o.png'"), {"missing.json", "no such file"});
  EXPECT_FALSE(fs::exists(dir + "/o.png"));
}

TEST(SketchCli, AFailedRunLeavesExistingOutputsAsTheyWere) {
  const std::string dir = test::temp_dir();
  write_text_file(dir + "/out.png", "an artist's file");
  write_text_file(dir + "/out-scene.json", "another");
  write_text_file(dir + "/s.json", sketch_json("[64, 64]", R"({"type": "crease", "path": "M 10 10 Q 20 x"})"));
  const auto r = run_cli("sketch '" + dir + "/s.json' -o '" + dir + "/out.png'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(read_text_file(dir + "/out.png"), "an artist's file");
  EXPECT_EQ(read_text_file(dir + "/out-scene.json"), "another");
  EXPECT_EQ(files_in(dir), (std::vector<std::string>{"out-scene.json", "out.png", "s.json"}));
}

// The documented results of the hard cases (docs/sketch-format.md, "Results to expect").
TEST(SketchCli, HardCasesGiveTheDocumentedResults) {
  const std::string dir = test::temp_dir();
  auto sketch = [&](const std::string& name, const std::string& json) {
    write_text_file(dir + "/" + name + ".json", json);
    const auto r = run_cli("sketch '" + dir + "/" + name + ".json' -o '" + dir + "/" + name + ".png'");
    EXPECT_EQ(r.status, 0) << name << ": " << r.err;
    return read_data(dir + "/" + name + ".png");
  };
  // An open silhouette is closed by a straight line back to its start: the same as closed.
  const Image open = sketch("open", sketch_json("[96, 96]", R"({"type": "silhouette", "path": "M 20 20 L 80 24 L 60 80"})"));
  const Image closed = sketch("closed", sketch_json("[96, 96]", R"({"type": "silhouette", "path": "M 20 20 L 80 24 L 60 80 Z"})"));
  EXPECT_EQ(test::max_abs_diff(open, closed), 0.0);
  // A figure eight fills both loops (nonzero rule); where the outline crosses itself each loop's
  // normals still point out of it.
  const Image eight = sketch("eight", sketch_json("[128, 64]", R"({"type": "silhouette", "path": "M 10 10 L 118 54 L 118 10 L 10 54 Z"})"));
  EXPECT_GT(eight.at(20, 32, 3), 0.99f);
  EXPECT_GT(eight.at(108, 32, 3), 0.99f);
  EXPECT_EQ(eight.at(64, 8, 3), 0.0f);
  EXPECT_LT(normal_at(eight, 12, 32).x, -0.5) << "the left loop's left edge faces left";
  EXPECT_GT(normal_at(eight, 116, 32).x, 0.5);
  // A circle partly off the canvas is clipped: its visible part covers what the disc covers there,
  // and the normals follow the circle's (the canvas edge is free).
  const Image clipped = sketch("clipped", sketch_json("[64, 64]", R"({"type": "silhouette", "path": "M 84 32 A 40 40 0 0 0 4 32 A 40 40 0 0 0 84 32 Z"})"));
  double area = 0;
  for (int v = 0; v < 64; ++v)
    for (int u = 0; u < 64; ++u) area += double(clipped.at(u, v, 3));
  // The disc of radius 40 about (44, 32) within [0, 64]^2, by fine sampling.
  double expect = 0;
  for (int j = 0; j < 640; ++j)
    for (int i = 0; i < 640; ++i) expect += std::hypot((i + 0.5) / 10 - 44, (j + 0.5) / 10 - 32) < 40 ? 0.01 : 0.0;
  EXPECT_NEAR(area, expect, 3.0);
  EXPECT_LT(normal_at(clipped, 6, 32).x, -0.8) << "the visible rim faces left";
  // A curve entirely off the canvas changes nothing.
  const Image off = sketch("off", sketch_json("[96, 96]", R"({"type": "silhouette", "path": "M 20 20 L 80 24 L 60 80 Z"},
      {"type": "diffusion", "target": "displacement", "value": 1, "path": "M 200 200 L 300 300"})"));
  EXPECT_EQ(test::max_abs_diff(off, closed), 0.0);
}

}  // namespace
}  // namespace mock3d
