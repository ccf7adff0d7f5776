// Zip containers, OpenRaster documents and the layer naming convention (docs/layered-files.md),
// against archives built byte by byte (tests/support/zip_bytes.h).
#include <gtest/gtest.h>

#include <filesystem>

#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/layered_import.h"
#include "mock3d/core/openraster.h"
#include "mock3d/core/zip_archive.h"
#include "support/test_support.h"
#include "support/zip_bytes.h"

namespace mock3d {
namespace {

using test::bytes_of;
using test::make_zip;
using test::RawMember;

// The Error message of `f`, "" when it succeeds.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

ZipReader reader_of(const std::vector<RawMember>& members, const ZipLimits& limits = {}) {
  return ZipReader(make_zip(members), "t.zip", limits);
}

TEST(Zip, ReadsStoredAndDeflatedMembersInDirectoryOrder) {
  std::vector<std::uint8_t> big(100000);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = std::uint8_t((i * 7) % 13);
  ZipReader z = reader_of({{"mimetype", bytes_of("image/openraster")}, {"data/a.bin", big, true}});
  ASSERT_EQ(z.members().size(), 2u);
  EXPECT_EQ(z.members()[0].name, "mimetype");
  EXPECT_TRUE(z.members()[0].stored);
  EXPECT_FALSE(z.members()[1].stored);
  EXPECT_LT(z.members()[1].compressed_size, 2000u);
  EXPECT_EQ(z.read("data/a.bin"), big);
  EXPECT_EQ(z.read("mimetype"), bytes_of("image/openraster"));
}

TEST(Zip, RefusesMemberPathsThatLeaveTheFolder) {
  for (const char* bad : {"../evil.png", "data/../../evil.png", "/etc/passwd", "C:evil.png", "c:/evil.png",
                          "data\\evil.png", "a\nb", ".."}) {
    const std::string e = error_of([&] { reader_of({{"ok.txt", bytes_of("x")}, {bad, bytes_of("x")}}); });
    EXPECT_NE(e.find("refused"), std::string::npos) << bad << ": " << e;
    EXPECT_EQ(e.rfind("t.zip: ", 0), 0u) << e;
  }
  for (const char* good : {"data/a.png", "a..b.png", "x/./y.png", "mock3d/scene.json"}) EXPECT_TRUE(is_safe_member_name(good)) << good;
}

TEST(Zip, RefusesADeclaredSizeOverTheLimitBeforeInflating) {
  ZipLimits limits;
  limits.max_member_bytes = 1000;
  ZipReader z = reader_of({{"a.bin", std::vector<std::uint8_t>(5000, 1), true}}, limits);
  const std::string e = error_of([&] { z.read("a.bin"); });
  EXPECT_NE(e.find("declares 5000 bytes inflated, over the limit of 1000; refused before inflating"), std::string::npos) << e;
}

TEST(Zip, RefusesAMemberThatInflatesPastItsDeclaredSize) {
  // A deflate bomb that lies: 4 MB of zeros declared as 100 bytes. Only 101 bytes are ever allocated.
  RawMember bomb{"bomb.bin", std::vector<std::uint8_t>(4u << 20, 0), true, 100u};
  ZipReader z = reader_of({bomb});
  const double before = test::peak_rss_mib();
  const std::string e = error_of([&] { z.read("bomb.bin"); });
  EXPECT_EQ(e, "t.zip: \"bomb.bin\": inflates to more than its declared 100 bytes; refused");
  EXPECT_LT(test::peak_rss_mib() - before, 3.0);
}

TEST(Zip, RefusesAMemberThatFailsItsChecksum) {
  ZipReader z = reader_of({{"x.bin", std::vector<std::uint8_t>(50, 3), false, 20u}});  // 20 of 50 bytes: another CRC
  EXPECT_EQ(error_of([&] { z.read("x.bin"); }), "t.zip: \"x.bin\": corrupt member (CRC error)");
}

TEST(Zip, RefusesTooManyMembersAndWhatIsNoZip) {
  ZipLimits limits;
  limits.max_members = 3;
  std::vector<RawMember> four;
  for (int i = 0; i < 4; ++i) four.push_back({"m" + std::to_string(i), bytes_of("x")});
  EXPECT_NE(error_of([&] { reader_of(four, limits); }).find("4 members, more than the 3 read"), std::string::npos);
  EXPECT_NE(error_of([&] { ZipReader(bytes_of("this is not a zip archive at all"), "t.zip"); }).find("t.zip: not a readable zip archive"),
            std::string::npos);
  EXPECT_NE(error_of([&] { reader_of({{"a", bytes_of("1")}, {"a", bytes_of("2")}}); }).find("t.zip: not a readable zip archive"),
            std::string::npos);
  EXPECT_EQ(error_of([] { ZipReader("/no/such/file.ora"); }), "/no/such/file.ora: no such file");
}

TEST(Zip, WriterKeepsTheOrderAndStoresWhatItIsAskedTo) {
  const std::string path = test::temp_dir() + "/w.zip";
  ZipWriter w;
  w.add("mimetype", bytes_of("image/openraster"), false);
  w.add("b/second.txt", std::vector<std::uint8_t>(3000, 'x'), true);
  w.add("a/third.txt", bytes_of("three"), false);
  w.write(path);
  ZipReader z(path);
  ASSERT_EQ(z.members().size(), 3u);
  EXPECT_EQ(z.members()[0].name, "mimetype");
  EXPECT_TRUE(z.members()[0].stored);
  EXPECT_EQ(z.members()[1].name, "b/second.txt");
  EXPECT_FALSE(z.members()[1].stored);
  EXPECT_EQ(z.members()[2].name, "a/third.txt");
  EXPECT_EQ(z.read("a/third.txt"), bytes_of("three"));
  // The first member's data starts at byte 30 + 8 of the file: OpenRaster's fixed-offset magic.
  const std::vector<std::uint8_t> raw = [&] {
    std::ifstream in(path, std::ios::binary);
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), {});
  }();
  EXPECT_EQ(std::string(raw.begin() + 38, raw.begin() + 54), "image/openraster");
}

// --- OpenRaster ---

std::vector<std::uint8_t> png_of(int w, int h, float value) {
  return encode_png(Image(w, h, 4, value, Encoding::Data), 8);
}

std::vector<RawMember> ora_members(const std::string& stack_xml) {
  return {{"mimetype", bytes_of(kOraMimetype)},
          {"stack.xml", bytes_of(stack_xml), true},
          {"data/a.png", png_of(4, 3, 0.5f)},
          {"data/b.png", png_of(8, 6, 1.0f)}};
}

OraReader ora_of(const std::vector<RawMember>& members) { return OraReader(make_zip(members), "w.ora"); }

TEST(OpenRaster, ReadsTheStackBottomFirstWithGroupsAndOffsets) {
  const std::string xml = R"(<?xml version="1.0"?>
<image w="8" h="6" version="0.0.5"><stack>
  <stack name="apple" isolation="isolate">
    <layer name="light" src="data/a.png" x="3" y="-1" visibility="hidden" opacity="0.5"/>
    <text>ignored</text>
  </stack>
  <layer name="background" src="data/b.png"/>
</stack></image>)";
  OraReader ora = ora_of(ora_members(xml));
  const OraDocument& d = ora.document();
  EXPECT_EQ(d.width, 8);
  EXPECT_EQ(d.height, 6);
  ASSERT_EQ(d.layers.size(), 2u);
  EXPECT_EQ(d.layers[0].name, "background");
  EXPECT_EQ(d.layers[0].group, "");
  EXPECT_EQ(d.layers[1].name, "light");
  EXPECT_EQ(d.layers[1].group, "apple");
  EXPECT_EQ(d.layers[1].x, 3);
  EXPECT_EQ(d.layers[1].y, -1);
  EXPECT_FALSE(d.layers[1].visible);
  EXPECT_DOUBLE_EQ(d.layers[1].opacity, 0.5);
  int bits = 0;
  const Image a = ora.image("data/a.png", &bits);
  EXPECT_EQ(bits, 8);
  EXPECT_EQ(a.width, 4);
  EXPECT_NEAR(a.at(1, 1, 0), 128.0 / 255.0, 1e-6);
}

TEST(OpenRaster, RefusesWhatIsNotOne) {
  const std::string ok = R"(<image w="8" h="6"><stack><layer name="x" src="data/a.png"/></stack></image>)";
  auto members = [&](const std::string& xml) { return ora_members(xml); };
  struct Case {
    std::vector<RawMember> m;
    const char* expect;
  };
  std::vector<Case> cases;
  {
    auto m = members(ok);
    std::swap(m[0], m[1]);
    cases.push_back({m, "w.ora: not an OpenRaster file: its first member is not \"mimetype\""});
  }
  {
    auto m = members(ok);
    m[0].deflate = true;
    cases.push_back({m, "w.ora: mimetype: must be stored without compression"});
  }
  {
    auto m = members(ok);
    m[0].data = bytes_of("image/png");
    cases.push_back({m, "w.ora: mimetype: \"image/png\", not \"image/openraster\""});
  }
  {
    auto m = members(ok);
    m.erase(m.begin() + 1);
    cases.push_back({m, "w.ora: stack.xml: missing"});
  }
  cases.push_back({members("<image w=\"8\" h=\"6\"><stack><layer src=\"data/a.png\"></stack></image>"),
                   "w.ora: stack.xml: not well-formed XML at byte"});
  cases.push_back({members("<image h=\"6\"><stack/></image>"), "w.ora: stack.xml: <image>: needs the canvas size w and h"});
  cases.push_back({members("<image w=\"8px\" h=\"6\"><stack/></image>"), "attribute w=\"8px\" is not an integer"});
  cases.push_back({members("<image w=\"99999999\" h=\"6\"><stack/></image>"), "attribute w=\"99999999\" is outside [1, 32768]"});
  cases.push_back({members("<image w=\"8\" h=\"6\"/>"), "<image>: holds no <stack>"});
  cases.push_back({members("<image w=\"8\" h=\"6\"><stack><layer name=\"x\" src=\"data/zz.png\"/></stack></image>"),
                   "<layer name=\"x\">: src=\"data/zz.png\": no such member in the archive"});
  cases.push_back({members("<image w=\"8\" h=\"6\"><stack><layer name=\"x\" src=\"stack.xml\"/></stack></image>"),
                   "src=\"stack.xml\": layers are read as PNG members only"});
  cases.push_back({members("<image w=\"8\" h=\"6\"><stack><layer name=\"x\" src=\"data/a.png\" x=\"1e3\"/></stack></image>"),
                   "attribute x=\"1e3\" is not an integer"});
  cases.push_back({members("<image w=\"8\" h=\"6\"><stack><layer name=\"x\" src=\"data/a.png\" opacity=\"nan\"/></stack></image>"),
                   "attribute opacity=\"nan\" is not a number"});
  cases.push_back({members("<image w=\"8\" h=\"6\"><stack><layer name=\"x\" src=\"data/a.png\" visibility=\"maybe\"/></stack></image>"),
                   "visibility=\"maybe\": \"visible\" or \"hidden\""});
  {
    std::string deep = "<image w=\"8\" h=\"6\"><stack>";
    for (int i = 0; i < 70; ++i) deep += "<stack>";
    for (int i = 0; i < 70; ++i) deep += "</stack>";
    cases.push_back({members(deep + "</stack></image>"), "stacks nested deeper than 64"});
  }
  for (const Case& c : cases) {
    const std::string e = error_of([&] { ora_of(c.m); });
    EXPECT_NE(e.find(c.expect), std::string::npos) << "expected: " << c.expect << "\n     got: " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
  // A member that is no PNG at all is refused when it is read, naming the member.
  auto m = members(ok);
  m[2].data = bytes_of("not a png");
  OraReader ora = ora_of(m);
  EXPECT_NE(error_of([&] { ora.image("data/a.png"); }).find("w.ora: data/a.png"), std::string::npos);
}

TEST(OpenRaster, WritesWhatItReadsBack) {
  OraOut out;
  out.width = 8;
  out.height = 6;
  out.layers.push_back({"apple.light", png_of(8, 6, 0.25f), 0, 0, false});
  out.layers.push_back({"apple.shape", png_of(4, 3, 0.75f), 2, 1, false});
  out.layers.push_back({"apple.shape", png_of(4, 3, 0.5f), 0, 0, true});  // same name: a member of its own
  out.merged_png = png_of(8, 6, 1.0f);
  out.thumbnail_png = png_of(8, 6, 1.0f);
  out.extra.push_back({kOraSceneMember, bytes_of("{}")});
  const std::string path = test::temp_dir() + "/w.ora";
  write_openraster(path, out);
  OraReader ora(path);
  const OraDocument& d = ora.document();
  ASSERT_EQ(d.layers.size(), 3u);
  EXPECT_EQ(d.layers[2].name, "apple.light");  // bottom first: the last one written is the bottom
  EXPECT_EQ(d.layers[1].name, "apple.shape");
  EXPECT_EQ(d.layers[1].x, 2);
  EXPECT_EQ(d.layers[1].y, 1);
  EXPECT_NE(d.layers[0].src, d.layers[1].src);
  EXPECT_NEAR(ora.image(d.layers[1].src).at(0, 0, 0), 191.0 / 255.0, 1e-6);
  EXPECT_TRUE(ora.has_member("mergedimage.png"));
  EXPECT_TRUE(ora.has_member("Thumbnails/thumbnail.png"));
  EXPECT_EQ(ora.member(kOraSceneMember, 100), bytes_of("{}"));
}

// --- the naming convention ---

std::vector<SourceLayerName> names_of(std::initializer_list<std::pair<const char*, const char*>> list) {
  std::vector<SourceLayerName> out;
  for (const auto& [n, g] : list) out.push_back({n, g});
  return out;
}

TEST(LayerNames, MakeScenesBackToFrontByTheirShapeLayers) {
  const NamingPlan p = plan_by_names(
      "w.ora", names_of({{"background", ""}, {"Pear.Shape ", ""}, {"shape", "apple"}, {"apple.dark", ""}, {"pear.light", ""},
                         {"Layer 1", ""}, {"apple.displacement", ""}, {"environment", ""}, {"pear.gloss", ""}}));
  ASSERT_EQ(p.scene_layers.size(), 2u);
  EXPECT_EQ(p.scene_layers[0], "Pear");  // its shape layer is lower in the stack
  EXPECT_EQ(p.scene_layers[1], "apple");
  ASSERT_EQ(p.ignored.size(), 1u);
  EXPECT_EQ(p.ignored[0], "Layer 1");
  const Scene s = scene_from_plan(p, 64, 32);
  ASSERT_EQ(s.layers.size(), 2u);
  EXPECT_EQ(s.layers[0].shape, "Pear-shape.png");
  EXPECT_EQ(s.layers[0].controls.images[1].path, "Pear-light.png");
  EXPECT_FALSE(s.layers[0].controls.images[0].is_image());  // the default dark colour
  EXPECT_EQ(s.layers[0].reflection.gloss_image, "Pear-gloss.png");
  EXPECT_EQ(s.layers[1].shape, "apple-shape.png");
  EXPECT_EQ(s.layers[1].controls.images[0].path, "apple-dark.png");
  EXPECT_EQ(s.layers[1].displacement, "apple-displacement.png");
  EXPECT_EQ(s.background.path, "background.png");
  EXPECT_EQ(s.environment.path, "environment.png");
  ASSERT_TRUE(s.size.has_value());
  EXPECT_EQ((*s.size)[0], 64);
  EXPECT_EQ(p.roles.size(), 9u - 1u);
}

TEST(LayerNames, RefuseWhatCannotBeAScene) {
  EXPECT_EQ(error_of([] { plan_by_names("w.ora", names_of({{"apple.dark", ""}, {"pear.shape", ""}})); }),
            "w.ora: layer \"apple.dark\": no \"apple.shape\" layer to go with it (each scene layer needs one)");
  EXPECT_EQ(error_of([] { plan_by_names("w.ora", names_of({{"apple.shape", ""}, {"shape", "Apple"}})); }),
            "w.ora: layer \"Apple/shape\": a second shape layer for \"Apple\" (the first is \"apple.shape\"); rename or merge one");
  EXPECT_EQ(error_of([] { plan_by_names("w.ora", names_of({{"background", ""}, {"Background", ""}, {"a.shape", ""}})); }),
            "w.ora: layer \"Background\": a second background layer (the first is \"background\"); rename or merge one");
  EXPECT_NE(error_of([] { plan_by_names("w.psd", names_of({{"Layer 1", ""}, {"background", ""}})); })
                .find("w.psd: no layer named NAME.shape"),
            std::string::npos);
}

TEST(LayerNames, PlaceLayersOnTheCanvas) {
  Image layer(3, 2, 3, 0.0f, Encoding::Data);
  for (int v = 0; v < 2; ++v)
    for (int u = 0; u < 3; ++u) layer.at(u, v, 0) = float(1 + u + 3 * v);
  const Image c = place_on_canvas(layer, 4, -1, 6, 4);  // one row above the top, one column past the right
  ASSERT_EQ(c.channels, 4);                          // gained alpha: it leaves most of the canvas
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 6; ++u) {
      const bool in = u >= 4 && v == 0;
      EXPECT_EQ(c.at(u, v, 3), in ? 1.0f : 0.0f) << u << "," << v;
      EXPECT_EQ(c.at(u, v, 0), in ? float(1 + (u - 4) + 3 * 1) : 0.0f) << u << "," << v;
    }
  const Image full = place_on_canvas(layer, 0, 0, 3, 2);
  EXPECT_EQ(full.channels, 3);
  EXPECT_EQ(full.pixels, layer.pixels);
}

}  // namespace
}  // namespace mock3d
