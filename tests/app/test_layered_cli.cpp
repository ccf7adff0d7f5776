// `mock3d import-ora | export-ora | import-psd` (docs/layered-files.md), end to end through the CLI.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "mock3d/core/image_io.h"
#include "mock3d/core/openraster.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"
#include "mock3d/core/zip_archive.h"
#include "mock3d/data/examples.h"
#include "mock3d/data/layered_examples.h"
#include "mock3d/data/psd_file.h"
#include "support/test_support.h"
#include "support/zip_bytes.h"

namespace fs = std::filesystem;

namespace mock3d {
namespace {

using test::run_cli;

std::string q(const std::string& s) { return "'" + s + "'"; }

void expect_refusal(const test::CommandResult& r, const std::string& part) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.rfind("mock3d: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << "\"" << part << "\" missing in: " << r.err;
}

Image render_of(const std::string& scene, const std::string& out) {
  const auto r = run_cli("render " + q(scene) + " -o " + q(out) + " --quiet");
  EXPECT_EQ(r.status, 0) << r.err;
  return read_image(out, {ImageRole::Data, {}});
}

// A scene whose maps are not 8-bit PNGs: a float EXR shape map, a 16-bit displacement, a JPEG
// dark image, so that export converts them (to 16-bit PNG layers) rather than copying.
std::string write_deep_scene(const std::string& dir) {
  const Image ball = data::rasterise_shape(data::sphere(0.3), 96, 80, {0.45, 0.42}, 2);
  write_image(dir + "/ball.exr", ball, {SampleFormat::Float});
  Image disp(96, 80, 1, 0.0f, Encoding::Data);
  for (int v = 0; v < 80; ++v)
    for (int u = 0; u < 96; ++u) disp.at(u, v) = float(u) / 95.0f * 0.6f + 0.2f;
  write_image(dir + "/disp.tif", disp, {SampleFormat::U16});
  const float a[3] = {0.2f, 0.1f, 0.3f}, b[3] = {0.4f, 0.2f, 0.5f};
  write_image(dir + "/dark.jpg", data::painted_image(96, 80, a, b, 5u));
  write_text_file(dir + "/scene.json", R"({
  "format": "mock3d-scene/1",
  "background": [0.6, 0.6, 0.55],
  "light": {"type": "point", "position": [0.2, 0.8, 0.7]},
  "layers": [{"name": "ball", "shape": "ball.exr", "displacement": "disp.tif", "dark": "dark.jpg", "light": [1, 0.9, 0.7],
              "ambient_occlusion": {"enabled": true}, "shadow": {"enabled": true, "displacement_scale": 0.3}}]
})");
  return dir + "/scene.json";
}

TEST(LayeredCli, ExportImportRenderReproducesTheRender) {
  const std::string dir = test::temp_dir();
  data::write_examples(dir + "/ex");
  fs::create_directories(dir + "/deep");
  for (const std::string& scene : {dir + "/ex/demo/scene.json", dir + "/ex/table_top/scene.json", write_deep_scene(dir + "/deep")}) {
    SCOPED_TRACE(scene);
    const std::string name = fs::path(scene).parent_path().filename().string();
    const std::string ora = dir + "/" + name + ".ora";
    const auto e = run_cli("export-ora " + q(scene) + " " + q(ora));
    ASSERT_EQ(e.status, 0) << e.err;
    EXPECT_EQ(e.out, ora + "\n");
    const auto i = run_cli("import-ora " + q(ora) + " -o " + q(dir + "/back/" + name + "/scene.json"));
    ASSERT_EQ(i.status, 0) << i.err;
    EXPECT_EQ(i.err, "");
    const Image original = render_of(scene, dir + "/" + name + "-a.png");
    const Image again = render_of(dir + "/back/" + name + "/scene.json", dir + "/" + name + "-b.png");
    std::string where;
    EXPECT_LE(test::max_abs_diff(original, again, &where), 1.5 / 255.0) << where;

    // What an artist opens: mimetype first and stored, every image a named layer, the render as
    // the merged image, a thumbnail of at most 256 pixels a side, the scene inside.
    ZipReader zip(ora);
    EXPECT_EQ(zip.members().front().name, "mimetype");
    EXPECT_TRUE(zip.members().front().stored);
    OraReader doc(ora);
    EXPECT_EQ(doc.document().width, original.width);
    EXPECT_EQ(doc.document().height, original.height);
    const Image merged = doc.image("mergedimage.png");
    EXPECT_LE(test::max_abs_diff(merged, original), 0.5 / 255.0 + 1e-6);
    const Image thumb = doc.image("Thumbnails/thumbnail.png");
    EXPECT_LE(std::max(thumb.width, thumb.height), 256);
    EXPECT_TRUE(doc.has_member(kOraSceneMember));
    const Scene s = load_scene(scene);
    std::vector<std::string> names;
    for (const OraLayer& l : doc.document().layers) names.push_back(l.name);
    const std::string first = s.layers[0].name.empty() ? "layer0" : s.layers[0].name;
    EXPECT_NE(std::find(names.begin(), names.end(), first + ".shape"), names.end());
  }
  // The deep scene's EXR shape map became a 16-bit layer, not an 8-bit one.
  OraReader deep(dir + "/deep.ora");
  int bits = 0;
  for (const OraLayer& l : deep.document().layers)
    if (l.name == "ball.shape") deep.image(l.src, &bits);
  EXPECT_EQ(bits, 16);
}

// What Krita does to an exported file when the artist saves it: every layer cropped to what it
// covers (alpha > 0) at its offset, members renamed data/layerN.png, and mock3d/scene.json gone.
std::string resave_like_krita(const std::string& ora_path, const std::string& out) {
  OraReader in(ora_path);
  std::vector<test::RawMember> members{{"mimetype", test::bytes_of(kOraMimetype)}};
  std::string xml = "<?xml version='1.0' encoding='UTF-8'?>\n<image w=\"" + std::to_string(in.document().width) + "\" h=\"" +
                    std::to_string(in.document().height) + "\" version=\"0.0.5\"><stack>\n";
  std::vector<test::RawMember> pngs;
  const auto& layers = in.document().layers;
  for (std::size_t k = layers.size(); k-- > 0;) {  // top first
    int bits = 8;
    const Image img = in.image(layers[k].src, &bits);
    int x0 = 0, y0 = 0, x1 = img.width - 1, y1 = img.height - 1;
    if (img.channels == 4) {
      x0 = img.width, y0 = img.height, x1 = -1, y1 = -1;
      for (int v = 0; v < img.height; ++v)
        for (int u = 0; u < img.width; ++u)
          if (img.at(u, v, 3) > 0.0f) x0 = std::min(x0, u), y0 = std::min(y0, v), x1 = std::max(x1, u), y1 = std::max(y1, v);
    }
    Image crop(x1 - x0 + 1, y1 - y0 + 1, img.channels, 0.0f, Encoding::Data);
    for (int v = 0; v < crop.height; ++v)
      for (int u = 0; u < crop.width; ++u)
        for (int c = 0; c < img.channels; ++c) crop.at(u, v, c) = img.at(x0 + u, y0 + v, c);
    const std::string src = "data/layer" + std::to_string(k) + ".png";
    xml += "<layer name=\"" + layers[k].name + "\" src=\"" + src + "\" x=\"" + std::to_string(x0) + "\" y=\"" + std::to_string(y0) +
           "\" visibility=\"visible\" selected=\"false\"/>\n";
    pngs.push_back({src, encode_png(crop, bits), true});
  }
  xml += "</stack></image>\n";
  members.push_back({"stack.xml", test::bytes_of(xml), true});
  for (auto& p : pngs) members.push_back(p);
  members.push_back({"mergedimage.png", in.member("mergedimage.png", 0), true});
  test::write_bytes(out, test::make_zip(members));
  return out;
}

TEST(LayeredCli, PaintedInKritaAndImportedWithTheSettingsItRendersAsBefore) {
  const std::string dir = test::temp_dir();
  data::write_examples(dir + "/ex");
  for (const std::string& name : {std::string("demo"), std::string("two_layers")}) {
    SCOPED_TRACE(name);
    const std::string scene = dir + "/ex/" + name + "/scene.json";
    ASSERT_EQ(run_cli("export-ora " + q(scene) + " " + q(dir + "/" + name + ".ora")).status, 0);
    const std::string krita = resave_like_krita(dir + "/" + name + ".ora", dir + "/" + name + "-krita.ora");
    const std::string back = dir + "/back-" + name + "/scene.json";
    const auto r = run_cli("import-ora " + q(krita) + " --settings " + q(scene) + " -o " + q(back));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.err, "");
    std::string where;
    EXPECT_LE(test::max_abs_diff(render_of(scene, dir + "/" + name + "-a.png"), render_of(back, dir + "/" + name + "-b.png"), &where),
              1.5 / 255.0)
        << where;
    // Without the settings the same layers give a scene of defaults, which renders otherwise.
    ASSERT_EQ(run_cli("import-ora " + q(krita) + " -o " + q(dir + "/plain-" + name + "/scene.json")).status, 0);
    EXPECT_GT(test::max_abs_diff(render_of(scene, dir + "/" + name + "-a.png"),
                                 render_of(dir + "/plain-" + name + "/scene.json", dir + "/" + name + "-c.png")),
              0.1);
  }
}

TEST(LayeredCli, AKritaFileImportsByItsLayerNames) {
  const std::string dir = test::temp_dir();
  const data::LayeredExample e = data::write_layered_examples(dir);
  for (const std::string& file : {e.ora, e.psd}) {
    SCOPED_TRACE(file);
    const std::string cmd = file == e.ora ? "import-ora " : "import-psd ";
    const std::string out = dir + "/" + fs::path(file).extension().string().substr(1) + "/deeper/scene.json";
    const auto r = run_cli(cmd + q(file) + " -o " + q(out));
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, out + "\n");
    EXPECT_EQ(r.err, "mock3d: warning: " + file + ": 1 layer(s) match no name of the convention and were left out: \"sketch\"\n");
    const Scene s = load_scene(out);
    ASSERT_EQ(s.layers.size(), 2u);
    EXPECT_EQ(s.layers[0].name, "bottle");  // lower in the stack: behind
    EXPECT_EQ(s.layers[1].name, "apple");
    EXPECT_EQ(s.background.path, "background.png");
    // The apple's shape map is the canvas with the painted layer at its offset: the rasterised
    // sphere again, bit for bit at 8 bits, and outside where the cropped layer did not reach.
    const Image truth = data::rasterise_shape(data::sphere(0.14), e.width, e.height, {0.34, 0.3}, 2);
    const Image got = read_image(fs::path(out).parent_path().string() + "/" + s.layers[1].shape, {ImageRole::Data, {}});
    ASSERT_EQ(got.width, e.width);
    ASSERT_EQ(got.height, e.height);
    double worst = 0.0;
    for (int v = 0; v < e.height; ++v)
      for (int u = 0; u < e.width; ++u) {
        worst = std::max(worst, double(std::fabs(got.at(u, v, 3) - truth.at(u, v, 3))));
        if (truth.at(u, v, 3) > 0.0f)
          for (int c = 0; c < 3; ++c) worst = std::max(worst, double(std::fabs(got.at(u, v, c) - truth.at(u, v, c))));
      }
    EXPECT_LE(worst, 0.5 / 255.0 + 1e-6);
    // And the render shows the apple: red where the sphere is, the background far from it.
    const Image img = render_of(out, dir + "/" + cmd.substr(7, 3) + ".png");
    const int cu = int(0.34 * 320), cv = int(256 - 0.3 * 320);
    EXPECT_GT(img.at(cu, cv, 0), img.at(cu, cv, 1) + 0.2f);
    const Image bg = data::background_image(e.width, e.height);
    EXPECT_NEAR(img.at(5, 5, 1), bg.at(5, 5, 1), 1.0 / 255.0);
  }
}

TEST(LayeredCli, DeepPhotoshopDocumentsGiveTheirMergedImageOnly) {
  const std::string dir = test::temp_dir();
  const int w = 12, h = 10;
  data::PsdLayer shape{"ball.shape", 2, 2, 6, 5, std::vector<float>(6 * 5 * 4, 0.5f)};
  std::vector<float> merged(std::size_t(w * h * 4), 0.0f);
  for (std::size_t p = 0; p < merged.size(); p += 4) merged[p] = 0.8f, merged[p + 1] = 0.4f, merged[p + 2] = 0.2f, merged[p + 3] = 1.0f;
  for (int depth : {8, 16, 32}) {
    SCOPED_TRACE(depth);
    const std::string psd = dir + "/doc" + std::to_string(depth) + ".psd";
    data::write_psd(psd, w, h, {shape}, merged, depth);
    // As an image (a background, say) every depth reads as its merged picture.
    const Image m = read_image(psd, {ImageRole::Data, {}});
    EXPECT_EQ(m.width, w);
    EXPECT_NEAR(m.at(3, 4, 0), 0.8, 1.0 / 255.0);
    EXPECT_NEAR(m.at(3, 4, 1), 0.4, 1.0 / 255.0);
    const std::string out = dir + "/out" + std::to_string(depth) + "/scene.json";
    const auto r = run_cli("import-psd " + q(psd) + " -o " + q(out));
    if (depth == 8) {
      EXPECT_EQ(r.status, 0) << r.err;
      continue;
    }
    expect_refusal(r, psd + ": " + std::to_string(depth) + "-bit document: OpenImageIO gives its merged image only, no layers");
    EXPECT_FALSE(fs::exists(dir + "/out" + std::to_string(depth)));  // nothing written, not even the folder
  }
}

TEST(LayeredCli, RefusalsAreOneLineAndWriteNothing) {
  const std::string dir = test::temp_dir();
  using test::bytes_of;
  const auto png = encode_png(Image(4, 4, 4, 0.5f, Encoding::Data), 8);
  const std::string xml = "<image w=\"4\" h=\"4\"><stack><layer name=\"a.shape\" src=\"data/a.png\"/></stack></image>";
  auto ora = [&](const std::string& name, std::vector<test::RawMember> members) {
    test::write_bytes(dir + "/" + name, test::make_zip(members));
    return dir + "/" + name;
  };
  const std::string climbing = ora("climb.ora", {{"mimetype", bytes_of(kOraMimetype)}, {"stack.xml", bytes_of(xml)}, {"data/a.png", png},
                                                 {"../../outside.png", png}});
  expect_refusal(run_cli("import-ora " + q(climbing) + " -o " + q(dir + "/c/scene.json")),
                 "climb.ora: \"../../outside.png\": member path is absolute, climbs out with \"..\"");
  EXPECT_FALSE(fs::exists(dir + "/c"));

  const std::string bad_xml = ora("xml.ora", {{"mimetype", bytes_of(kOraMimetype)}, {"stack.xml", bytes_of("<image w=\"4\"")}, {"data/a.png", png}});
  expect_refusal(run_cli("import-ora " + q(bad_xml) + " -o " + q(dir + "/x/scene.json")), "xml.ora: stack.xml: not well-formed XML");

  // A stored scene that names a file outside the archive.
  const std::string escaping = ora("esc.ora", {{"mimetype", bytes_of(kOraMimetype)}, {"stack.xml", bytes_of(xml)}, {"data/a.png", png},
                                               {kOraSceneMember, bytes_of(R"({"format": "mock3d-scene/1", "layers": [{"shape": "/etc/passwd"}]})")}});
  expect_refusal(run_cli("import-ora " + q(escaping) + " -o " + q(dir + "/e/scene.json")),
                 "esc.ora:mock3d/scene.json: layers[0].shape: \"/etc/passwd\" is not a member of the archive");
  EXPECT_FALSE(fs::exists(dir + "/e"));
  // --by-names reads its layers instead.
  EXPECT_EQ(run_cli("import-ora " + q(escaping) + " --by-names -o " + q(dir + "/e/scene.json")).status, 0);

  const std::string twice = ora("twice.ora", {{"mimetype", bytes_of(kOraMimetype)},
                                              {"stack.xml", bytes_of("<image w=\"4\" h=\"4\"><stack><layer name=\"a.shape\" src=\"data/a.png\"/>"
                                                                     "<layer name=\"A.shape\" src=\"data/a.png\"/></stack></image>")},
                                              {"data/a.png", png}});
  expect_refusal(run_cli("import-ora " + q(twice) + " -o " + q(dir + "/t/scene.json")), "twice.ora: layer \"a.shape\": a second shape layer");

  fs::create_directories(dir + "/folder");
  expect_refusal(run_cli("import-ora " + q(twice) + " -o " + q(dir + "/folder")), "is a folder; give the scene file's path");
  expect_refusal(run_cli("import-ora " + q(dir + "/none.ora") + " -o " + q(dir + "/n/scene.json")), "none.ora: no such file");
  expect_refusal(run_cli("import-psd " + q(climbing) + " -o " + q(dir + "/p/scene.json")), "climb.ora");

  // export-ora never leaves a half-written file in place of a good one.
  write_text_file(dir + "/broken.json", R"({"format": "mock3d-scene/1", "layers": [{"shape": "missing.png"}]})");
  test::write_bytes(dir + "/keep.ora", bytes_of("the artist's file"));
  expect_refusal(run_cli("export-ora " + q(dir + "/broken.json") + " " + q(dir + "/keep.ora")), "missing.png");
  EXPECT_EQ(read_text_file(dir + "/keep.ora"), "the artist's file");
}

TEST(LayeredCli, WhatAPaintProgramLeavesUnderZeroAlphaDoesNotShow) {
  // Outside D only alpha counts: a card's map is sampled with filtering (here minified onto a
  // smaller rectangle, with mips), and the colour under zero alpha — kept, erased to black or
  // random, as paint programs leave it — must not bleed into the silhouette.
  const std::string dir = test::temp_dir();
  const Image clean = data::rasterise_shape(data::sphere(0.4), 150, 150, {0.5, 0.5}, 2);
  Image junk = clean;
  unsigned seed = 7u;
  for (std::size_t p = 0; p < junk.pixel_count(); ++p)
    if (junk.pixels[p * 4 + 3] == 0.0f)
      for (int c = 0; c < 3; ++c) junk.pixels[p * 4 + std::size_t(c)] = float((seed = seed * 1103515245u + 12345u) >> 16 & 0xff) / 255.0f;
  write_image(dir + "/clean.png", clean);
  write_image(dir + "/junk.png", junk);
  for (const char* name : {"clean", "junk"})
    write_text_file(dir + "/" + name + ".json", std::string(R"({"format": "mock3d-scene/1", "size": [128, 128],
      "light": {"type": "point", "position": [0.2, 0.8, 0.8]},
      "layers": [{"shape": ")") + name + R"(.png", "billboard": {"centre": [0.45, 0.5, 0.5], "size": [0.37, 0.37]},
                  "ambient_occlusion": {"enabled": true}, "shadow": {"enabled": true}}]})");
  std::string where;
  EXPECT_EQ(test::max_abs_diff(render_of(dir + "/clean.json", dir + "/clean-out.png"), render_of(dir + "/junk.json", dir + "/junk-out.png"), &where),
            0.0)
      << where;
}

TEST(LayeredCli, HelpNamesTheConvention) {
  for (const char* cmd : {"import-ora --help", "import-psd --help", "export-ora --help"}) {
    const auto r = run_cli(cmd);
    EXPECT_EQ(r.status, 0) << cmd;
    EXPECT_NE(r.out.find("docs/layered-files.md"), std::string::npos) << cmd;
  }
}

}  // namespace
}  // namespace mock3d
