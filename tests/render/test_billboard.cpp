// Billboard scenes (SPEC §2, docs/scene-format.md "billboard"): the format and its refusals, and a
// card's maps laid over its projected rectangle with its normals turned into scene space,
// against closed forms; the GPU against the reference on a tilted card with every effect.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include <glm/geometric.hpp>

#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/examples.h"
#include "mock3d/render/reference.h"
#include "mock3d/render/renderer.h"
#include "render/render_test_util.h"
#include "support/gl_fixture.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

std::string scene_with_card(const std::string& card) {
  return R"({"format": "mock3d-scene/1", "size": [128, 128], "layers": [{"shape": "s.png", "billboard": )" + card + "}]}";
}

Scene parse(const std::string& text) { return parse_scene(text, "scene.json", "."); }

/// The error a scene's text gets (empty when it parses and its cards fit a 128 x 128 output).
std::string refusal(const std::string& text) {
  try {
    check_billboards(parse(text), 128, 128);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(BillboardFormat, ReadsNormalisesAndWritesBack) {
  const Scene s = parse(scene_with_card(R"({"centre": [0.5, 0.4, 0.6], "size": [0.5, 0.25], "normal": [0, 3, 4]})"));
  ASSERT_TRUE(s.layers[0].billboard);
  const Billboard& b = *s.layers[0].billboard;
  EXPECT_EQ(b.centre, glm::dvec3(0.5, 0.4, 0.6));
  EXPECT_EQ(b.size, glm::dvec2(0.5, 0.25));
  EXPECT_NEAR(b.normal.y, 0.6, 1e-15);
  EXPECT_NEAR(b.normal.z, 0.8, 1e-15);
  EXPECT_TRUE(s.has_billboards());
  // d = z - (n_x (x - x_c) + n_y (y - y_c)) / n_z: 0.1 above the centre is 0.6 - 0.6 * 0.1 / 0.8 deep.
  EXPECT_NEAR(b.depth_at(0.5, 0.5), 0.6 - 0.075, 1e-15);
  const Scene back = parse(scene_to_json(s));
  ASSERT_TRUE(back.layers[0].billboard);
  EXPECT_EQ(back.layers[0].billboard->centre, b.centre);
  EXPECT_EQ(back.layers[0].billboard->size, b.size);
  EXPECT_NEAR(back.layers[0].billboard->normal.y, 0.6, 1e-15);
  // A scene without cards writes none and has none.
  const Scene plain = parse(R"({"format": "mock3d-scene/1", "layers": [{"shape": "s.png"}]})");
  EXPECT_FALSE(plain.has_billboards());
  EXPECT_EQ(scene_to_json(plain).find("billboard"), std::string::npos);
}

TEST(BillboardFormat, DefaultsAreTheWholeImageAtMidDepth) {
  const Scene s = parse(scene_with_card("{}"));
  const Billboard b = s.layers[0].billboard->resolved(1.0, 0.5);  // a 2:1 image
  EXPECT_EQ(b.centre, glm::dvec3(0.5, 0.25, 0.5));
  EXPECT_EQ(b.size, glm::dvec2(1.0, 0.5));
  EXPECT_EQ(b.normal, glm::dvec3(0, 0, 1));
  EXPECT_EQ(refusal(scene_with_card("{}")), "");
}

TEST(BillboardFormat, EdgeOnCardsAreRefused) {
  try {
    parse(scene_with_card(R"({"normal": [1, 0, 0.04]})"));
    FAIL() << "an edge-on card was accepted";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("layers[0].billboard.normal"), std::string::npos) << m;
    EXPECT_NE(m.find("edge-on"), std::string::npos) << m;
  }
  EXPECT_THROW(parse(scene_with_card(R"({"normal": [0, 0, -1]})")), Error);  // from behind
  EXPECT_THROW(parse(scene_with_card(R"({"normal": [0, 0, 0]})")), Error);
  // n_z = 0.05 exactly after normalising is the limit, and allowed.
  EXPECT_NO_THROW(parse(scene_with_card(R"({"normal": [0.99874921777190895, 0, 0.05], "size": [0.01, 0.01]})")));
}

TEST(BillboardFormat, OpticsIterationsOutsideOneToEightAreRefused) {
  for (const char* bad : {"0", "9", "2.5"}) {
    try {
      parse(std::string(R"({"format": "mock3d-scene/1", "optics_iterations": )") + bad + R"(, "layers": [{"shape": "s.png"}]})");
      ADD_FAILURE() << bad << " was accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("optics_iterations"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(parse(R"({"format": "mock3d-scene/1", "optics_iterations": 4, "layers": [{"shape": "s.png"}]})").optics_iterations, 4);
}

TEST(BillboardFormat, CornersOutsideTheImageOrTheCubeAreRefusedByName) {
  // The top right corner at x = 0.8 + 0.25 = 1.05.
  const std::string right = refusal(scene_with_card(R"({"centre": [0.8, 0.5, 0.5], "size": [0.5, 0.5]})"));
  EXPECT_NE(right.find("layers[0].billboard"), std::string::npos) << right;
  EXPECT_NE(right.find("bottom right corner"), std::string::npos) << right;
  EXPECT_NE(right.find("leaves the image"), std::string::npos) << right;
  // Tilted back to the right: the right edge goes behind the cube (d = 0.2 - 0.25 * 1 / 1 < 0).
  const std::string deep = refusal(scene_with_card(R"({"centre": [0.5, 0.5, 0.2], "size": [0.5, 0.5], "normal": [1, 0, 1]})"));
  EXPECT_NE(deep.find("right corner"), std::string::npos) << deep;
  EXPECT_NE(deep.find("unit cube"), std::string::npos) << deep;
  // The same card nearer the viewer fits.
  EXPECT_EQ(refusal(scene_with_card(R"({"centre": [0.5, 0.5, 0.5], "size": [0.5, 0.5], "normal": [1, 0, 1]})")), "");
}

TEST(BillboardFormat, TheCliRefusesABadCardInOneLineAndWritesNothing) {
  const std::string dir = test::temp_dir();
  write_image(dir + "/s.png", Image(16, 16, 4, 1.0f));
  write_text_file(dir + "/scene.json", scene_with_card(R"({"centre": [0.1, 0.5, 0.5], "size": [0.5, 0.5]})"));
  const test::CommandResult r = test::run_cli("render '" + dir + "/scene.json' -o '" + dir + "/out.png'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("mock3d: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("left corner"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::ifstream(dir + "/out.png").good());
}

/// A flat card's map: normal (0, 0, 1) everywhere, thickness 0.5, opaque.
Image flat_map(int n) {
  Image m(n, n, 4, 0.0f, Encoding::Data);
  for (std::size_t p = 0; p < m.pixel_count(); ++p) {
    m.pixels[p * 4 + 0] = m.pixels[p * 4 + 1] = 0.5f;
    m.pixels[p * 4 + 2] = 0.5f;
    m.pixels[p * 4 + 3] = 1.0f;
  }
  return m;
}

TEST(BillboardRender, ACardCoversItsRectangleWithTheCardsNormal) {
  Light l;
  l.type = LightType::Directional;
  l.direction = {-0.3, 0.4, 0.8};
  Scene s = test::one_layer_scene(l);
  Billboard b;
  b.centre = {0.5, 0.5, 0.5};
  b.size = {0.5, 0.25};
  b.normal = glm::normalize(glm::dvec3(0.3, -0.2, 1.0));
  b.centre_given = b.size_given = true;
  s.layers[0].billboard = b;
  SceneAssets a = test::assets_for(s, flat_map(32));
  a.width = a.height = 128;  // the output; the card's map is 32 x 32
  render::Renderer r(test::gl_context());
  r.set_scene(s, a);
  const Image cov = r.render({0, 0, std::nullopt, render::View::Coverage});
  const Image nrm = r.render({0, 0, std::nullopt, render::View::Normal});
  const Image sh = r.render({0, 0, std::nullopt, render::View::Shading});
  // The rectangle: x in [0.25, 0.75] -> pixels [32, 96); y in [0.375, 0.625] -> rows [48, 80).
  const double cD = std::clamp(glm::dot(b.normal, glm::normalize(l.direction)), 0.0, 1.0);
  int inside = 0;
  for (int v = 0; v < 128; ++v)
    for (int u = 0; u < 128; ++u) {
      const bool in = u >= 32 && u < 96 && v >= 48 && v < 80;
      ASSERT_EQ(cov.at(u, v, 0), in ? 1.0f : 0.0f) << u << ", " << v;
      if (!in) continue;
      ++inside;
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(nrm.at(u, v, k), b.normal[k], 2e-6) << u << ", " << v << " component " << k;
      ASSERT_NEAR(sh.at(u, v, 0), cD, 2e-6) << "c_D = N . l at " << u << ", " << v;
    }
  EXPECT_EQ(inside, 64 * 32);
}

TEST(BillboardRender, AFlatTiltedCardCastsNoShadowOnItself) {
  for (const ShadowMethod method : {ShadowMethod::Lines, ShadowMethod::Rays}) {
    Light l;
    l.position = {0.1, 0.9, 0.35};  // low on the left: a tilted plane's own heights would shadow it
    Scene s = test::one_layer_scene(l);
    s.layers[0].shadow.enabled = true;
    s.layers[0].shadow.method = method;
    s.layers[0].shadow.film = 0.0;
    Billboard b;
    b.centre = {0.5, 0.5, 0.5};
    b.size = {0.6, 0.6};
    b.normal = glm::normalize(glm::dvec3(0.6, -0.3, 1.0));
    b.centre_given = b.size_given = true;
    s.layers[0].billboard = b;
    SceneAssets a = test::assets_for(s, flat_map(32));
    a.width = a.height = 96;
    render::Renderer r(test::gl_context());
    r.set_scene(s, a);
    const Image cs = r.render({0, 0, std::nullopt, render::View::Shadow});
    float lowest = 1.0f;
    for (int v = 0; v < 96; ++v)
      for (int u = 0; u < 96; ++u) lowest = std::min(lowest, cs.at(u, v, 0));
    EXPECT_EQ(lowest, 1.0f) << (method == ShadowMethod::Lines ? "lines" : "rays");
  }
}

/// Two opaque flat cards of one colour each, crossing along x = 0.5: the first nearer on the
/// left (its depth falls to the right), the second nearer on the right.
Scene crossing_cards(bool swap) {
  Light l;
  Scene s = test::one_layer_scene(l);
  s.background = {"", {0.0, 0.0, 1.0, 1.0}};
  Layer a = s.layers[0], b = s.layers[0];
  a.controls.images = {ColourSource{"", {1, 0, 0, 1}}, ColourSource{"", {1, 0, 0, 1}}};
  b.controls.images = {ColourSource{"", {0, 1, 0, 1}}, ColourSource{"", {0, 1, 0, 1}}};
  Billboard ca, cb;
  ca.centre = cb.centre = {0.5, 0.5, 0.5};
  ca.size = cb.size = {0.6, 0.4};
  ca.centre_given = cb.centre_given = ca.size_given = cb.size_given = true;
  ca.normal = glm::normalize(glm::dvec3(0.5, 0, 1));   // d = 0.5 - 0.5 (x - 0.5): nearer on the left
  cb.normal = glm::normalize(glm::dvec3(-0.5, 0, 1));  // nearer on the right
  a.billboard = ca;
  b.billboard = cb;
  s.layers = swap ? std::vector<Layer>{b, a} : std::vector<Layer>{a, b};
  return s;
}

SceneAssets crossing_assets(const Scene& s, int size = 100) {
  SceneAssets a;
  for (std::size_t i = 0; i < s.layers.size(); ++i) {
    Scene one = s;
    one.layers = {s.layers[i]};
    SceneAssets x = test::assets_for(one, flat_map(16));
    a.layers.push_back(x.layers[0]);
    a.background = x.background;
    a.environment = x.environment;
  }
  a.width = a.height = size;
  return a;
}

TEST(BillboardRender, CrossingCardsShowTheNearerOneAtEachPixel) {
  for (bool swap : {false, true}) {
    const Scene s = crossing_cards(swap);
    render::Renderer r(test::gl_context());
    r.set_scene(s, crossing_assets(s));
    EXPECT_TRUE(r.plan().depth_order);
    EXPECT_TRUE(r.plan().has("depth_order"));
    const Image out = r.render();
    // The cards cover x in [0.2, 0.8] (pixels 20..79), y in [0.3, 0.7] (rows 30..69).
    for (int v = 0; v < 100; ++v)
      for (int u = 0; u < 100; ++u) {
        const bool on = u >= 20 && u < 80 && v >= 30 && v < 70;
        const double x = (u + 0.5) / 100;
        const char* want = !on ? "blue" : x < 0.5 ? "red" : "green";
        const double R = out.at(u, v, 0), G = out.at(u, v, 1), B = out.at(u, v, 2);
        const char* got = R > 0.99 && G < 0.01 && B < 0.01 ? "red" : G > 0.99 && R < 0.01 && B < 0.01 ? "green"
                          : B > 0.99 && R < 0.01 && G < 0.01 ? "blue" : "mixed";
        ASSERT_STREQ(got, want) << "pixel " << u << ", " << v << (swap ? " (layers swapped)" : "");
      }
  }
}

// The depth order is light-independent: a light move reuses it; a card brought forward (its
// rectangle, and so its decode, unchanged) gets a new one. Each layer is composited only at the ranks it takes: the crossing cards each take
// ranks 0 and 1 (4 composites), and once one is in front everywhere, 1 and 0 alone (2).
TEST(BillboardRender, TheDepthOrderIsKeptForLightMovesAndRedoneWhenACardMoves) {
  Scene s = crossing_cards(false);
  const SceneAssets assets = crossing_assets(s);
  render::Renderer r(test::gl_context());
  r.set_scene(s, assets);
  const Image first = r.render();
  EXPECT_EQ(r.stats().runs("depth_order"), 1);
  EXPECT_EQ(r.stats().runs("composite"), 4);
  std::vector<Light> moved = s.lights;
  moved[0].position.x += 0.2;
  r.render({0, 0, moved});
  EXPECT_EQ(r.stats().runs("depth_order"), 0);
  EXPECT_EQ(r.stats().reused("depth_order"), 1);
  // The red card (layer 0) brought forward to depth 0.82 at its centre, its tilt kept (so its
  // decode is kept too): 0.82 - 0.5 (x - 0.5) >= 0.67 > 0.5 + 0.5 (x - 0.5), in front of the
  // green one everywhere.
  s.layers[0].billboard->centre.z = 0.82;
  r.set_parameters(s);
  const Image front = r.render();
  EXPECT_EQ(r.stats().runs("decode"), 0);
  EXPECT_EQ(r.stats().runs("depth_order"), 1);
  EXPECT_EQ(r.stats().runs("composite"), 2);
  for (int u : {25, 40, 60, 75}) {
    EXPECT_GT(front.at(u, 50, 0), 0.99f) << u;
    EXPECT_LT(front.at(u, 50, 1), 0.01f) << u;
  }
  EXPECT_GT(first.at(75, 50, 1), 0.99f);  // green was in front there before
  render::Renderer fresh(test::gl_context());
  fresh.set_scene(s, assets);
  std::string where;
  EXPECT_EQ(test::max_abs_diff(front, fresh.render(), &where), 0.0) << "the moved card against a new renderer's, at " << where;
}

TEST(BillboardRender, ViewsShowTheFrontMostLayerAtEachPixel) {
  const Scene s = crossing_cards(false);
  render::Renderer r(test::gl_context());
  r.set_scene(s, crossing_assets(s));
  const Image n = r.render({0, 0, std::nullopt, render::View::Normal});
  const Image cov = r.render({0, 0, std::nullopt, render::View::Coverage});
  const glm::dvec3 na = s.layers[0].billboard->normal, nb = s.layers[1].billboard->normal;
  for (int u : {25, 40, 60, 75}) {
    const glm::dvec3 want = (u + 0.5) / 100 < 0.5 ? na : nb;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(n.at(u, 50, k), want[k], 2e-6) << "pixel " << u << " component " << k;
    EXPECT_EQ(cov.at(u, 50, 0), 1.0f);
  }
  EXPECT_EQ(cov.at(5, 50, 0), 0.0f);  // no layer: data 0 (and c_S would be 1)
  EXPECT_EQ(n.at(5, 50, 0), 0.0f);
}

TEST(BillboardRender, OnlyScenesWithCardsPlanADepthOrder) {
  Scene s = crossing_cards(false);
  for (Layer& l : s.layers) l.billboard.reset();
  render::Renderer r(test::gl_context());
  r.set_scene(s, crossing_assets(s));
  EXPECT_FALSE(r.plan().depth_order);
  EXPECT_FALSE(r.plan().has("depth_order"));
  // Without cards the later layer is on top everywhere: green over the whole image.
  const Image out = r.render();
  EXPECT_GT(out.at(20, 50, 1), 0.99f);
  EXPECT_LT(out.at(20, 50, 0), 0.01f);
}

// The scene of the two tests below: a backdrop receiving shadows and a 0.2 x 0.2 card at depth
// 0.7 whose shell is 0.05 deep (T = 0.5), under a directional light toward (0.5, 0, 1).
Scene card_over_backdrop() {
  Light l;
  l.type = LightType::Directional;
  l.direction = {0.5, 0.0, 1.0};
  Scene s = test::one_layer_scene(l);
  Layer backdrop = s.layers[0], card = s.layers[0];
  backdrop.shadow.enabled = true;
  backdrop.shadow.film = 0.0;
  backdrop.shadow.gain = 30.0;
  backdrop.shadow.step = 1.0 / 512;
  backdrop.shadow.max_steps = 2048;
  card.shadow.thickness_scale = 0.1;  // T = 0.5: a shell 0.05 deep
  Billboard b;
  b.centre = {0.4, 0.5, 0.7};
  b.size = {0.2, 0.2};
  b.centre_given = b.size_given = true;
  card.billboard = b;
  s.layers = {backdrop, card};
  return s;
}

// A small card in front of a backdrop, a directional light toward (0.5, 0, 1): the card's shell
// (depths 0.65 to 0.7) seen from the backdrop's plane z = 0 along the light lies over
// x + 0.5 z in [0.3, 0.5], y in [0.4, 0.6]: its shadow on the backdrop covers x in
// [0.3 - 0.35, 0.5 - 0.325] and y in [0.4, 0.6], and where every depth of the shell is crossed
// the ray's length inside is 0.05 |d| / d_z.
TEST(BillboardRender, ACardCastsItsShellsShadowOntoTheBackdrop) {
  const Scene s = card_over_backdrop();
  const Light l = s.lights[0];
  SceneAssets a = crossing_assets(s);
  render::Renderer r(test::gl_context());
  r.set_scene(s, a);
  EXPECT_TRUE(r.plan().has("cast_shadow", 0));
  EXPECT_FALSE(r.plan().has("cast_shadow", 1)) << "the card has no shadow block: it receives none";
  const Image cs = r.render({0, 0, std::nullopt, render::View::Shadow});
  const double len = 0.05 * std::sqrt(1.25), expect = 1.0 / (1.0 + 30.0 * len);
  int inter = 0, uni = 0;
  for (int v = 0; v < 100; ++v)
    for (int u = 0; u < 100; ++u) {
      const double x = (u + 0.5) / 100, y = 1.0 - (v + 0.5) / 100;
      const bool on_card = x > 0.3 && x < 0.5 && y > 0.4 && y < 0.6;
      if (on_card) continue;  // the front-most layer there is the card
      const bool truth = x >= -0.05 && x <= 0.175 && y >= 0.4 && y <= 0.6;
      const bool shadowed = cs.at(u, v, 0) < 0.99f;
      inter += truth && shadowed;
      uni += truth || shadowed;
      const bool full = x > -0.025 + 0.01 && x < 0.15 - 0.01 && y > 0.41 && y < 0.59;
      if (full) {
        EXPECT_NEAR(cs.at(u, v, 0), expect, 0.05) << "pixel " << u << ", " << v;
      }
    }
  ASSERT_GT(uni, 0);
  EXPECT_GE(double(inter) / uni, 0.9) << inter << " of " << uni;
  std::printf("cast shadow IoU %.3f (%d of %d), c_S %.4f where the whole shell is crossed (closed form %.4f)\n", double(inter) / uni, inter, uni,
              double(cs.at(8, 50, 0)), expect);
  // A light move re-runs the casting; the geometry stays cached.
  r.render({0, 0, std::vector<Light>{l}, render::View::Composite});
  Light l2 = l;
  l2.direction = {0.3, 0.0, 1.0};
  r.render({0, 0, std::vector<Light>{l2}, render::View::Composite});
  EXPECT_EQ(r.stats().runs("cast_shadow"), 1);
  EXPECT_EQ(r.stats().runs("decode"), 0);
}

// A thin upright card standing on a tilted floor card, a directional light from the left at
// elevation e above the floor: the floor's shadowed pixels against the card's outline projected
// along the light onto the floor plane (computed here: each floor point's ray toward the light
// meets the card's plane inside its rectangle).
struct FloorShadow {
  double iou = 0, length = 0;  ///< IoU with the projection; the shadow's extent in x (scene units)
};

FloorShadow floor_shadow(const Light& light) {
  Scene s = test::one_layer_scene(light);
  Layer floor = s.layers[0], card = s.layers[0];
  floor.shadow.enabled = true;
  floor.shadow.film = 0.0;
  floor.shadow.gain = 30.0;
  floor.shadow.step = 1.0 / 512;
  floor.shadow.max_steps = 2048;
  card.shadow.thickness_scale = 0.02;  // T = 0.5: a shell 0.01 deep
  Billboard f, c;
  f.centre = {0.5, 0.3, 0.5};
  f.size = {1.0, 0.6};
  f.normal = glm::normalize(glm::dvec3(0.0, 1.5, 1.0));  // d = 0.5 - 1.5 (y - 0.3): the floor recedes upward
  c.centre = {0.45, 0.425, 0.5};                          // its foot on the floor at y = 0.3, depth 0.5
  c.size = {0.1, 0.25};
  f.centre_given = f.size_given = c.centre_given = c.size_given = true;
  floor.billboard = f;
  card.billboard = c;
  s.layers = {floor, card};
  constexpr int N = 200;
  const SceneAssets a = crossing_assets(s, N);
  render::Renderer r(test::gl_context());
  r.set_scene(s, a);
  const Image cs = r.render({0, 0, std::nullopt, render::View::Shadow});
  FloorShadow out;
  int inter = 0, uni = 0;
  double x_min = 1e9, x_max = -1e9;
  const glm::dvec3 l = light.type == LightType::Directional ? glm::normalize(light.direction) : glm::dvec3(0);
  for (int v = 0; v < N; ++v)
    for (int u = 0; u < N; ++u) {
      const double x = (u + 0.5) / N, y = 1.0 - (v + 0.5) / N;
      if (y > 0.6) continue;                                       // above the floor card
      if (x > 0.4 && x < 0.5 && y > 0.3 && y < 0.55) continue;     // the card is in front there
      const glm::dvec3 X(x, y, f.depth_at(x, y));
      const glm::dvec3 d = light.type == LightType::Directional ? l : glm::normalize(light.position - X);
      bool truth = false;  // the ray crosses the card's shell, depths 0.49 to 0.5, inside its rectangle
      for (int k = 0; k <= 8 && d.z > 1e-9 && !truth; ++k) {
        const double t = (c.centre.z - 0.01 * k / 8 - X.z) / d.z;
        const glm::dvec3 H = X + t * d;
        const bool before_light = light.type == LightType::Directional || t < glm::length(light.position - X);
        truth = t > 0 && before_light && H.x > 0.4 && H.x < 0.5 && H.y > 0.3 && H.y < 0.55;
      }
      const bool shadowed = cs.at(u, v, 0) < 0.99f;
      inter += truth && shadowed;
      uni += truth || shadowed;
      if (shadowed) x_min = std::min(x_min, x), x_max = std::max(x_max, x);
    }
  out.iou = uni > 0 ? double(inter) / uni : 0.0;
  out.length = x_max - x_min;
  return out;
}

// The receiver's pixels that march are those whose rays can reach the occluder's box: with a
// card off the middle and lights off its axes, the shadow on the backdrop is still where the rays
// from the backdrop toward the light cross the card's shell (rectangle x [0.30, 0.50], y [0.60,
// 0.80], depths [0.65, 0.70]), for a directional light and for a point light above.
TEST(BillboardRender, AnOffCentreCardsShadowLiesWhereTheRaysCrossItsShell) {
  Light sun;
  sun.type = LightType::Directional;
  sun.direction = {0.5, -0.3, 1.0};
  Light lamp;
  lamp.position = {0.7, 0.3, 1.6};
  for (const Light& l : {sun, lamp}) {
    SCOPED_TRACE(l.type == LightType::Point ? "point light" : "directional light");
    Scene s = card_over_backdrop();
    s.lights = {l};
    s.layers[1].billboard->centre = {0.4, 0.7, 0.7};
    render::Renderer r(test::gl_context());
    r.set_scene(s, crossing_assets(s));
    const Image cs = r.render({0, 0, std::nullopt, render::View::Shadow});
    int inter = 0, uni = 0;
    for (int v = 0; v < 100; ++v)
      for (int u = 0; u < 100; ++u) {
        const glm::dvec3 X((u + 0.5) / 100, 1.0 - (v + 0.5) / 100, 0.0);
        if (X.x > 0.3 && X.x < 0.5 && X.y > 0.6 && X.y < 0.8) continue;  // the card is in front there
        const glm::dvec3 d = l.type == LightType::Point ? l.position - X : l.direction;  // X + t d, t >= 0
        double t0 = 0.65 / d.z, t1 = 0.70 / d.z;  // the shell's depths
        for (int a = 0; a < 2; ++a) {
          const double lo = a == 0 ? 0.3 : 0.6, hi = a == 0 ? 0.5 : 0.8;
          const double ta = (lo - X[a]) / d[a], tb = (hi - X[a]) / d[a];
          t0 = std::max(t0, std::min(ta, tb)), t1 = std::min(t1, std::max(ta, tb));
        }
        const bool truth = t0 < t1;
        const bool shadowed = cs.at(u, v, 0) < 0.99f;
        inter += truth && shadowed;
        uni += truth || shadowed;
      }
    ASSERT_GT(uni, 100);
    EXPECT_GE(double(inter) / uni, 0.9) << inter << " of " << uni;
  }
}

// The march through an occluder's shell covers the depths its shell can reach, its absolute
// displacement included: the card above (front 0.7, back 0.65), placed at depth 0.5 and raised
// by an absolute displacement s1 (Z + 1) = 0.2, casts the same shadow onto the backdrop.
TEST(BillboardRender, ACardRaisedByAnAbsoluteDisplacementCastsAsOnePlacedAtItsHeight) {
  const Scene s = card_over_backdrop();
  auto shadow_view = [](const Scene& x, const SceneAssets& a) {
    render::Renderer r(test::gl_context());
    r.set_scene(x, a);
    return r.render({0, 0, std::nullopt, render::View::Shadow});
  };
  const Image placed = shadow_view(s, crossing_assets(s));
  Scene raised = s;
  raised.layers[1].billboard->centre.z = 0.5;
  raised.layers[1].displacement = "(generated)";
  raised.layers[1].displacement_mode = DisplacementMode::Absolute;
  raised.layers[1].shadow.displacement_scale = 0.1;
  SceneAssets a = crossing_assets(raised);
  attach_displacement(a.layers[1].shape, Image(16, 16, 1, 1.0f, Encoding::Data), DisplacementMode::Absolute);  // Z = 1
  const Image got = shadow_view(raised, a);
  ASSERT_EQ(got.pixels.size(), placed.pixels.size());
  int shadowed = 0;
  for (std::size_t p = 0; p < placed.pixel_count(); ++p) {
    shadowed += placed.pixels[p * 4] < 0.5f;
    ASSERT_NEAR(got.pixels[p * 4], placed.pixels[p * 4], 1e-5) << "pixel " << p;
  }
  EXPECT_GT(shadowed, 300);  // the shadow (about 22 x 20 pixels) is there to compare
}

TEST(BillboardRender, AnUprightCardsShadowOnATiltedFloorIsItsOutlineProjectedAlongTheLight) {
  const glm::dvec3 along(-1, 0, 0), up = glm::normalize(glm::dvec3(0.0, 1.5, 1.0));  // the floor's in-plane x and its normal
  double last = 1e9;
  for (double e_deg : {30.0, 45.0, 60.0}) {
    const double e = e_deg * 3.14159265358979323846 / 180;
    Light l;
    l.type = LightType::Directional;
    l.direction = std::cos(e) * along + std::sin(e) * up;  // from the left, e above the floor
    const FloorShadow fs = floor_shadow(l);
    std::printf("elevation %2.0f deg: IoU %.3f, shadow length %.3f\n", e_deg, fs.iou, fs.length);
    EXPECT_GE(fs.iou, 0.9) << "elevation " << e_deg;
    EXPECT_LT(fs.length, last) << "the shadow shortens as the light rises (" << e_deg << " deg)";
    last = fs.length;
  }
}

TEST(BillboardRender, APointLightsShadowGrowsAsTheLightComesCloser) {
  double last = 0;
  for (double dist : {1.6, 1.0, 0.7}) {
    Light l;
    const glm::dvec3 foot(0.45, 0.3, 0.5), dir = glm::normalize(glm::dvec3(-1.0, 0.9, 0.6));
    l.position = foot + dist * dir;
    const FloorShadow fs = floor_shadow(l);
    std::printf("point light %.1f from the foot: IoU %.3f, shadow length %.3f\n", dist, fs.iou, fs.length);
    EXPECT_GE(fs.iou, 0.9) << "distance " << dist;
    EXPECT_GT(fs.length, last) << "the shadow grows as the light comes closer (" << dist << ")";
    last = fs.length;
  }
}

/// A clear card (controls of alpha 0) at `depth` with a constant tilt n_x = 0.4 and thickness
/// 0.5, 0.5 wide about the centre of a 100 x 100 output.
struct ClearCard {
  Scene scene;
  SceneAssets assets;
};

ClearCard clear_tilted_card(double depth) {
  Light l;
  ClearCard c;
  c.scene = test::one_layer_scene(l);
  Layer& L = c.scene.layers[0];
  L.controls.images = {ColourSource{"", {0, 0, 0, 0}}, ColourSource{"", {0, 0, 0, 0}}};
  Billboard b;
  b.centre = {0.5, 0.5, depth};
  b.size = {0.5, 0.5};
  b.centre_given = b.size_given = true;
  L.billboard = b;
  Image map = flat_map(16);
  for (std::size_t p = 0; p < map.pixel_count(); ++p) map.pixels[p * 4] = 0.7f;  // n_x = 0.4
  c.assets = test::assets_for(c.scene, map);
  c.assets.width = c.assets.height = 100;
  return c;
}

/// A 100 x 100 image whose red is the scene's x at each pixel centre.
Image red_ramp() {
  Image img(100, 100, 4, 1.0f, Encoding::SRGB);
  for (int v = 0; v < 100; ++v)
    for (int u = 0; u < 100; ++u) {
      img.at(u, v, 0) = float((u + 0.5) / 100);
      img.at(u, v, 1) = img.at(u, v, 2) = 0.0f;
    }
  return img;
}

/// How far left of the pixel the card at the output's centre shows the ramp.
double shift_at_centre(const ClearCard& c) {
  render::Renderer r(test::gl_context());
  r.set_scene(c.scene, c.assets);
  const Image out = r.render();
  return (50 + 0.5) / 100 - double(out.at(50, 50, 0));
}

// As a mirror (Fresnel 1) in front of an environment that is the ramp: it shows the environment
// at p - k (1 - d) n_xy, so the ramp is shifted by 0.3 (1 - d) 0.4 — half as much at depth 0.6
// as at 0.2.
double mirror_shift(double depth) {
  ClearCard c = clear_tilted_card(depth);
  Layer& L = c.scene.layers[0];
  L.reflection.enabled = true;
  L.reflection.offset = 0.3;
  L.reflection.light_follow = 0.0;
  L.reflection.gloss = 0.0;
  L.reflection.wrap = Wrap::Clamp;
  L.fresnel.constant = 1.0;
  c.assets.environment = red_ramp();
  return shift_at_centre(c);
}

// As clear glass (Fresnel 0, ior 2: a = 1) over a background that is the ramp: it shows the
// background at p - a d t n_xy, t = depth T = 0.5: shifted by d 0.5 0.4.
double glass_shift(double depth) {
  ClearCard c = clear_tilted_card(depth);
  Layer& L = c.scene.layers[0];
  L.refraction.enabled = true;
  L.refraction.ior = 2.0;
  L.refraction.depth = 1.0;
  L.refraction.wrap = Wrap::Clamp;
  L.fresnel.constant = 0.0;
  c.assets.background = red_ramp();
  return shift_at_centre(c);
}

TEST(BillboardOptics, AGlassCardsRefractionScalesWithItsDepth) {
  const double back = glass_shift(0.2), front = glass_shift(0.6);
  std::printf("refraction shift at depth 0.2: %.4f, at 0.6: %.4f\n", back, front);
  EXPECT_NEAR(back, 0.2 * 0.5 * 0.4, 0.005);
  EXPECT_NEAR(front, 0.6 * 0.5 * 0.4, 0.005);
}

// A mirror floor card (clear, Fresnel 1, no offset) under an upright red card, a blue
// environment: from the second iteration the floor shows the card where the view ray reflected
// about the floor's normal meets it — below its foot, flipped (a point farther below the foot sees
// a point higher up the card) — and the environment elsewhere. Computed here: the ray
// r = v - 2 (v . n) n from the floor point meets the card's plane z = 0.5 inside its rectangle.
TEST(BillboardOptics, AMirrorFloorShowsTheCardBelowItsFootFlipped) {
  Light l;
  l.type = LightType::Directional;
  l.direction = {0, 0, 1};
  Scene s = test::one_layer_scene(l);
  s.background = {"", {0.5, 0.5, 0.5, 1.0}};
  s.environment = {"", {0.0, 0.0, 1.0, 1.0}};
  Layer floor = s.layers[0], card = s.layers[0];
  floor.controls.images = {ColourSource{"", {0, 0, 0, 0}}, ColourSource{"", {0, 0, 0, 0}}};
  floor.reflection.enabled = true;
  floor.reflection.offset = 0.0;
  floor.reflection.light_follow = 0.0;
  floor.fresnel.constant = 1.0;
  card.controls.images = {ColourSource{"", {1, 0, 0, 1}}, ColourSource{"", {1, 0, 0, 1}}};
  Billboard f, c;
  f.centre = {0.5, 0.3, 0.5};
  f.size = {1.0, 0.6};
  f.normal = glm::normalize(glm::dvec3(0.0, 1.5, 1.0));
  c.centre = {0.45, 0.425, 0.5};
  c.size = {0.1, 0.25};
  f.centre_given = f.size_given = c.centre_given = c.size_given = true;
  floor.billboard = f;
  card.billboard = c;
  s.layers = {floor, card};
  constexpr int N = 200;
  const SceneAssets a = crossing_assets(s, N);
  render::Renderer r(test::gl_context());
  r.set_scene(s, a);
  EXPECT_EQ(r.plan().optics_iterations, 2);
  const Image out = r.render();
  const glm::dvec3 n = f.normal, rd = glm::dvec3(0, 0, -1) + 2.0 * n.z * n;  // v - 2 (v . n) n
  int inter = 0, uni = 0, red_rows_low = N, red_rows_high = 0;
  for (int v = 0; v < N; ++v)
    for (int u = 0; u < N; ++u) {
      const double x = (u + 0.5) / N, y = 1.0 - (v + 0.5) / N;
      if (y > 0.6 || (x > 0.4 && x < 0.5 && y > 0.3 && y < 0.55)) continue;  // off the floor, or the card itself
      const glm::dvec3 X(x, y, f.depth_at(x, y));
      bool truth = false;
      for (int k = 0; k <= 6 && !truth; ++k) {  // the card's front and the 0.03 behind it the mirror counts
        const double t = (c.centre.z - 0.03 * k / 6 - X.z) / rd.z;
        const glm::dvec3 H = X + t * rd;
        truth = t > 0 && H.x > 0.4 && H.x < 0.5 && H.y > 0.3 && H.y < 0.55;
      }
      const bool red = out.at(u, v, 0) > 0.5f && out.at(u, v, 2) < 0.5f;
      inter += truth && red;
      uni += truth || red;
      if (red) red_rows_low = std::min(red_rows_low, v), red_rows_high = std::max(red_rows_high, v);
    }
  std::printf("mirror floor: IoU %.3f (%d of %d), reflection rows %d to %d\n", uni ? double(inter) / uni : 0.0, inter, uni,
              red_rows_low, red_rows_high);
  ASSERT_GT(uni, 50);
  EXPECT_GE(double(inter) / uni, 0.85);
  EXPECT_GT(red_rows_low, int((1.0 - 0.3) * N) - 2) << "the reflection lies below the card's foot";
  // With one iteration the mirror shows the environment only.
  s.optics_iterations = 1;
  r.set_scene(s, a);
  const Image once = r.render();
  int red_once = 0;
  for (int v = 0; v < N; ++v)
    for (int u = 0; u < N; ++u) red_once += once.at(u, v, 0) > 0.5f && once.at(u, v, 2) < 0.5f && !(u >= 80 && u < 100 && v >= 90 && v < 140);
  EXPECT_EQ(red_once, 0);
}

// A layer without `billboard` in a scene with cards is a full-image card at depth 0 (a
// backdrop): a reflective one reflects the cards as that card does. A mirror backdrop tilted
// toward the top (n = (0, 0.3, 0.954)) under a red card at depth 0.5: from the second iteration
// its reflected rays, r = v - 2 (v . n) n, meet the card's plane above where they start, and it
// shows red there, exactly as the same backdrop written as a card; with one iteration it shows
// the environment only (blue).
TEST(BillboardOptics, AReflectiveBackdropReflectsTheCardsAsAFullImageCardDoes) {
  Light l;
  l.type = LightType::Directional;
  l.direction = {0, 0, 1};
  Scene s = test::one_layer_scene(l);
  s.background = {"", {0.5, 0.5, 0.5, 1.0}};
  s.environment = {"", {0.0, 0.0, 1.0, 1.0}};
  Layer back = s.layers[0], card = s.layers[0];
  back.controls.images = {ColourSource{"", {0.25, 0.25, 0.25, 0.5}}, ColourSource{"", {0.25, 0.25, 0.25, 0.5}}};
  back.reflection.enabled = true;
  back.reflection.offset = 0.0;
  back.reflection.light_follow = 0.0;
  back.fresnel.constant = 1.0;
  card.controls.images = {ColourSource{"", {1, 0, 0, 1}}, ColourSource{"", {1, 0, 0, 1}}};
  Billboard c;
  c.centre = {0.5, 0.8, 0.5};
  c.size = {0.3, 0.2};
  c.centre_given = c.size_given = true;
  card.billboard = c;
  s.layers = {back, card};
  Scene as_card = s;
  Billboard full;
  full.centre = {0.5, 0.5, 0.0};
  full.size = {1.0, 1.0};
  full.centre_given = full.size_given = true;
  as_card.layers[0].billboard = full;
  SceneAssets a = crossing_assets(s, 128);
  Image tilted = flat_map(16);
  const double ny = 0.3;
  for (std::size_t p = 0; p < tilted.pixel_count(); ++p) {
    tilted.pixels[p * 4 + 1] = float(0.5 * (ny + 1.0));
    tilted.pixels[p * 4 + 2] = 1.0f;
  }
  a.layers[0].shape_encoded = tilted;
  a.layers[0].shape = decode_shape_map(tilted, s.layers[0].shape_options);
  render::Renderer r(test::gl_context()), rc(test::gl_context());
  r.set_scene(s, a);
  rc.set_scene(as_card, a);
  EXPECT_EQ(r.plan().optics_iterations, 2);
  EXPECT_EQ(rc.plan().optics_iterations, 2);
  const Image got = r.render(), want = rc.render();
  EXPECT_LT(test::max_abs_diff(got, want), 1e-6);
  int red = 0;  // the backdrop's pixels that show the card (the card itself is at rows 13 to 38)
  for (int v = 40; v < 128; ++v)
    for (int u = 0; u < 128; ++u) red += got.at(u, v, 0) > 0.3f && got.at(u, v, 2) < 0.3f;
  EXPECT_GT(red, 200) << "the backdrop reflects the card";
  s.optics_iterations = 1;
  r.set_scene(s, a);
  const Image once = r.render();
  int red_once = 0;
  for (int v = 40; v < 128; ++v)
    for (int u = 0; u < 128; ++u) red_once += once.at(u, v, 0) > 0.3f && once.at(u, v, 2) < 0.3f;
  EXPECT_EQ(red_once, 0) << "one iteration reflects the environment only";
}

TEST(BillboardOptics, TheMirrorFloorsReflectionIsUpsideDown) {
  // The upright card as two: red below (y 0.3 to 0.425), green above (0.425 to 0.55). Just below
  // the foot the mirror shows red, farther below green: the reflection is flipped.
  Light l;
  l.type = LightType::Directional;
  l.direction = {0, 0, 1};
  Scene s = test::one_layer_scene(l);
  s.background = {"", {0.5, 0.5, 0.5, 1.0}};
  s.environment = {"", {0.0, 0.0, 1.0, 1.0}};
  Layer floor = s.layers[0], low = s.layers[0], high = s.layers[0];
  floor.controls.images = {ColourSource{"", {0, 0, 0, 0}}, ColourSource{"", {0, 0, 0, 0}}};
  floor.reflection.enabled = true;
  floor.reflection.offset = 0.0;
  floor.reflection.light_follow = 0.0;
  floor.fresnel.constant = 1.0;
  low.controls.images = {ColourSource{"", {1, 0, 0, 1}}, ColourSource{"", {1, 0, 0, 1}}};
  high.controls.images = {ColourSource{"", {0, 1, 0, 1}}, ColourSource{"", {0, 1, 0, 1}}};
  Billboard f, a, b;
  f.centre = {0.5, 0.3, 0.5};
  f.size = {1.0, 0.6};
  f.normal = glm::normalize(glm::dvec3(0.0, 1.5, 1.0));
  a.centre = {0.45, 0.3625, 0.5};
  a.size = {0.1, 0.125};
  b.centre = {0.45, 0.4875, 0.5};
  b.size = {0.1, 0.125};
  f.centre_given = f.size_given = a.centre_given = a.size_given = b.centre_given = b.size_given = true;
  floor.billboard = f;
  low.billboard = a;
  high.billboard = b;
  s.layers = {floor, low, high};
  constexpr int N = 200;
  render::Renderer r(test::gl_context());
  r.set_scene(s, crossing_assets(s, N));
  const Image out = r.render();
  // Down the column at x = 0.45 below the foot (row 140): red first, then green.
  int first_red = -1, first_green = -1;
  for (int v = 141; v < 180; ++v) {
    const bool red = out.at(90, v, 0) > 0.5f && out.at(90, v, 1) < 0.5f, green = out.at(90, v, 1) > 0.5f && out.at(90, v, 0) < 0.5f;
    if (red && first_red < 0) first_red = v;
    if (green && first_green < 0) first_green = v;
  }
  std::printf("mirror column: red from row %d, green from row %d\n", first_red, first_green);
  ASSERT_GE(first_red, 0);
  ASSERT_GE(first_green, 0);
  EXPECT_LT(first_red, first_green) << "the card's foot is reflected nearest to it";
}

TEST(BillboardOptics, AMirrorCardsReflectionOffsetShrinksWithOneMinusItsDepth) {
  const double near_back = mirror_shift(0.2), nearer = mirror_shift(0.6);
  std::printf("reflection shift at depth 0.2: %.4f, at 0.6: %.4f\n", near_back, nearer);
  EXPECT_NEAR(near_back, 0.3 * 0.8 * 0.4, 0.005);
  EXPECT_NEAR(nearer, 0.3 * 0.4 * 0.4, 0.005);
  EXPECT_NEAR(near_back / nearer, 0.8 / 0.4, 0.1);
}

// SPEC §3's label patterns with p the receiving pixel's layer, C the layer checked and S the layer
// front-most at the march's sample. Every layer keeps its own geometry here, so each pattern has
// the answer of the true shapes: these scenes pin it.
struct Patterns {
  Scene scene;
  SceneAssets assets;
};

/// A backdrop receiving shadows, plus flat cards (centre, size, shell depth) of one colour each.
Patterns pattern_scene(const Light& light, const std::vector<std::array<double, 6>>& cards) {
  Patterns p;
  p.scene = test::one_layer_scene(light);
  Layer backdrop = p.scene.layers[0];
  backdrop.shadow.enabled = true;
  backdrop.shadow.film = 0.0;
  backdrop.shadow.gain = 30.0;
  backdrop.shadow.step = 1.0 / 512;
  backdrop.shadow.max_steps = 2048;
  std::vector<Layer> layers = {backdrop};
  for (const auto& c : cards) {
    Layer l = p.scene.layers[0];
    l.shadow.thickness_scale = 2.0 * c[5];  // T = 0.5
    Billboard b;
    b.centre = {c[0], c[1], c[2]};
    b.size = {c[3], c[4]};
    b.centre_given = b.size_given = true;
    l.billboard = b;
    layers.push_back(l);
  }
  p.scene.layers = layers;
  p.assets.width = p.assets.height = 100;
  for (const Layer& l : layers) {
    Scene one = p.scene;
    one.layers = {l};
    const SceneAssets x = test::assets_for(one, flat_map(16));
    p.assets.layers.push_back(x.layers[0]);
    p.assets.background = x.background;
    p.assets.environment = x.environment;
  }
  return p;
}

Image shadow_view(const Patterns& p) {
  render::Renderer r(test::gl_context());
  r.set_scene(p.scene, p.assets);
  return r.render({0, 0, std::nullopt, render::View::Shadow});
}

TEST(BillboardPatterns, AnOccluderHiddenBehindAThirdLayerStillCasts) {
  // p = backdrop, C = a card at depth 0.5, S = a thin card at depth 0.95 in front of C where the
  // backdrop's rays cross C (all three labels different): C's shadow on the backdrop is the same
  // with S as without it, where S itself does not cover the backdrop's pixel.
  Light l;
  l.type = LightType::Directional;
  l.direction = {0.6, 0.0, 1.0};
  // Along the light x = x0 + 0.6 z: the backdrop's rays cross C's shell (z 0.45 to 0.5) over C's
  // rectangle x in [0.45, 0.65] for x0 in [0.15, 0.38], where S covers them in the image; they
  // meet S's own shell (z 0.94 to 0.95) only for x0 below 0.086. So from x0 = 0.1 to the cards
  // S changes nothing that is true, though it hides C at every sample.
  const std::array<double, 6> C = {0.55, 0.5, 0.5, 0.2, 0.2, 0.05}, S = {0.55, 0.5, 0.95, 0.2, 0.2, 0.01};
  const Image without = shadow_view(pattern_scene(l, {C})), with = shadow_view(pattern_scene(l, {C, S}));
  int shadowed = 0;
  for (int v = 40; v < 60; ++v)
    for (int u = 10; u < 40; ++u) {  // left of both cards: the backdrop is front-most
      shadowed += without.at(u, v, 0) < 0.9f;
      EXPECT_EQ(with.at(u, v, 0), without.at(u, v, 0)) << u << ", " << v;
    }
  EXPECT_GT(shadowed, 100) << "C casts a shadow there";
}

TEST(BillboardPatterns, ALayerBehindTheReceiverCastsNothingOntoIt) {
  // p = S: the receiving card is front-most along its rays toward a light in front; C lies
  // behind it: nothing is cast (the seed: hold the height, add nothing).
  Light l;
  l.type = LightType::Directional;
  l.direction = {0.3, 0.2, 1.0};
  Patterns p = pattern_scene(l, {{0.5, 0.5, 0.3, 0.5, 0.5, 0.2}, {0.5, 0.5, 0.7, 0.4, 0.4, 0.05}});
  // Make the front card the receiver too.
  p.scene.layers[2].shadow.enabled = true;
  p.scene.layers[2].shadow.film = 0.0;
  p.scene.layers[2].shadow.gain = 30.0;
  const Image cs = shadow_view(p);
  for (int v = 31; v < 69; ++v)
    for (int u = 31; u < 69; ++u) EXPECT_EQ(cs.at(u, v, 0), 1.0f) << "the front card at " << u << ", " << v;
}

TEST(BillboardPatterns, ACardInFrontOfAnotherShadowsIt) {
  // C = S != p: the receiving card behind, the occluder in front and front-most at the samples.
  Light l;
  l.type = LightType::Directional;
  l.direction = {-0.5, 0.0, 1.0};
  Patterns p = pattern_scene(l, {{0.5, 0.5, 0.3, 0.6, 0.6, 0.02}, {0.45, 0.5, 0.6, 0.1, 0.3, 0.05}});
  p.scene.layers[1].shadow = p.scene.layers[0].shadow;  // the back card receives
  const Image cs = shadow_view(p);
  // The occluder's shell (0.55 to 0.6 deep) seen from the back card's plane (0.3) along the
  // light, x - 0.5 (z - 0.3) in [0.4, 0.5]: its shadow lies at x in [0.525, 0.65], y in [0.35, 0.65].
  int in = 0, out = 0;
  for (int v = 38; v < 62; ++v) {
    for (int u = 54; u < 63; ++u) in += cs.at(u, v, 0) < 0.9f;
    for (int u = 22; u < 38; ++u) out += cs.at(u, v, 0) < 0.99f;
  }
  EXPECT_GT(in, 24 * 9 * 9 / 10) << "shadowed where the occluder's shell projects";
  EXPECT_EQ(out, 0) << "lit elsewhere on the card";
}

/// Finite and in [0, 1] (in [-1, 1] with `signed_values`: normals).
bool finite_and_bounded(const Image& im, bool signed_values = false) {
  const float lo = signed_values ? -1.0f - 1e-6f : -1e-6f;
  for (float x : im.pixels)
    if (!std::isfinite(x) || x < lo || x > 1.0f + 1e-6f) return false;
  return true;
}

TEST(BillboardHardCases, ACardAtTheEdgeOnLimitRendersFiniteWithEveryEffect) {
  Light l;
  l.position = {0.2, 0.8, 0.7};
  Scene s = test::one_layer_scene(l);
  Layer& L = s.layers[0];
  L.ao.enabled = L.shadow.enabled = L.reflection.enabled = L.refraction.enabled = true;
  L.alpha = 0.6;
  Billboard b;
  b.centre = {0.5, 0.5, 0.5};
  b.size = {0.02, 0.5};  // narrow: at n_z = 0.05 its depth changes by 20 per unit of x
  b.normal = {std::sqrt(1.0 - 0.05 * 0.05), 0.0, 0.05};
  b.centre_given = b.size_given = true;
  L.billboard = b;
  Scene two = s;
  two.layers.insert(two.layers.begin(), test::one_layer_scene(l).layers[0]);  // and a backdrop behind it
  two.layers[0].shadow.enabled = true;
  for (const Scene& sc : {s, two}) {
    check_billboards(sc, 100, 100);
    SceneAssets a;
    for (const Layer& layer : sc.layers) {
      Scene one = sc;
      one.layers = {layer};
      const SceneAssets x = test::assets_for(one, data::rasterise_shape(data::sphere(0.45), 32, 32, {0.5, 0.5}, 1));
      a.layers.push_back(x.layers[0]);
      a.background = x.background;
      a.environment = x.environment;
    }
    a.width = a.height = 100;
    render::Renderer r(test::gl_context());
    r.set_scene(sc, a);
    for (const render::View v : {render::View::Composite, render::View::Shadow, render::View::Normal, render::View::Shading})
      EXPECT_TRUE(finite_and_bounded(r.render({0, 0, std::nullopt, v}), v == render::View::Normal))
          << sc.layers.size() << " layers, view " << int(v);
  }
}

TEST(BillboardHardCases, CoplanarCardsGoByTheFileOrder) {
  Scene s = crossing_cards(false);
  for (Layer& l : s.layers) l.billboard->normal = {0, 0, 1};  // one plane, depth 0.5
  render::Renderer r(test::gl_context());
  r.set_scene(s, crossing_assets(s));
  const Image out = r.render();
  for (int u : {25, 50, 75}) {  // the later (green) card in front everywhere they overlap
    EXPECT_GT(out.at(u, 50, 1), 0.99f) << u;
    EXPECT_LT(out.at(u, 50, 0), 0.01f) << u;
  }
}

TEST(BillboardHardCases, ALightBetweenTwoCardsLetsNeitherShadowTheOther) {
  // A point light at depth 0.5 between a card at 0.2 and one at 0.8 that overlap in the image:
  // every ray toward it ends at the light before it reaches the other card.
  Light l;
  l.position = {0.5, 0.5, 0.5};
  Patterns p = pattern_scene(l, {{0.5, 0.5, 0.2, 0.5, 0.5, 0.05}, {0.5, 0.5, 0.8, 0.3, 0.3, 0.05}});
  for (std::size_t i = 1; i < 3; ++i) p.scene.layers[i].shadow = p.scene.layers[0].shadow;
  const Image cs = shadow_view(p);
  for (int v = 26; v < 74; ++v)
    for (int u = 26; u < 74; ++u) ASSERT_EQ(cs.at(u, v, 0), 1.0f) << u << ", " << v;
  // Behind both, the backdrop is shadowed by the back card, which is between it and the light:
  // from (0.155, 0.845, 0) the ray crosses the back card's shell over (0.28, 0.72).
  EXPECT_LT(cs.at(15, 15, 0), 0.99f);
}

TEST(BillboardHardCases, AnEmptyShellShadowsNothingAsTheFullMarchAgrees) {
  // No thickness and no film: the renderer skips the march (c_S is 1 by the inside test); the
  // reference marches every step of a bumpy sphere under a low light and finds the same.
  Light l;
  l.position = {0.05, 0.5, 0.15};
  Scene s = test::one_layer_scene(l);
  s.layers[0].shadow.enabled = true;
  s.layers[0].shadow.thickness_scale = 0.0;
  s.layers[0].shadow.film = 0.0;
  s.layers[0].shadow.method = ShadowMethod::Rays;
  const SceneAssets a = test::assets_for(s, data::rasterise_shape(data::torus(0.3, 0.15), 48, 48, {0.5, 0.5}, 1));
  render::Renderer r(test::gl_context());
  r.set_scene(s, a);
  const Image gpu = r.render({0, 0, std::nullopt, render::View::Shadow});
  std::vector<render::ReferencePasses> ref;
  render::reference_render(s, a, {}, &ref, 2);
  EXPECT_EQ(test::max_abs_diff(gpu, ref[0].shadow), 0.0);
  for (float x : ref[0].shadow.pixels) ASSERT_EQ(x, 1.0f);
}

// The bundled billboard examples render, plan what their cards need, and their shadows fall on
// the floor: beside the shape, away from the light, the floor is darker than far from it.
TEST(BillboardExamples, TheTableTopTwoShapesAndTheImpossibleRingCastOntoTheFloor) {
  const std::string dir = test::temp_dir();
  data::write_examples(dir);
  auto luminance = [](const Image& im, int u, int v) { return 0.3 * double(im.at(u, v, 0)) + 0.59 * double(im.at(u, v, 1)) + 0.11 * double(im.at(u, v, 2)); };
  struct Case {
    const char* name;
    int shadow_u, shadow_v, lit_u, lit_v;
  };
  for (const Case& c : {Case{"table_top", 400, 290, 60, 290}, Case{"two_shapes", 300, 262, 30, 262},
                        Case{"impossible_floor", 330, 205, 60, 205}}) {
    const Scene scene = load_scene(dir + "/" + c.name + "/scene.json");
    render::Renderer r(test::gl_context());
    r.set_scene(scene, load_scene_assets(scene));
    EXPECT_TRUE(r.plan().depth_order) << c.name;
    EXPECT_TRUE(r.plan().has("cast_shadow", 0)) << c.name << ": the floor receives";
    const Image out = r.render();
    const double in_shadow = luminance(out, c.shadow_u, c.shadow_v), lit = luminance(out, c.lit_u, c.lit_v);
    std::printf("%s: floor in the shadow %.3f, lit %.3f\n", c.name, in_shadow, lit);
    EXPECT_LT(in_shadow, lit - 0.1) << c.name;
  }
}

// The table-top's polished floor mirrors the blue teapot below its foot from the second optics
// iteration on (the first sees the warm environment only), and nowhere far from it.
TEST(BillboardExamples, TheTableTopsFloorMirrorsTheTeapotBelowItsFoot) {
  const std::string dir = test::temp_dir();
  data::write_examples(dir);
  Scene scene = load_scene(dir + "/table_top/scene.json");
  const SceneAssets assets = load_scene_assets(scene);
  render::Renderer r(test::gl_context());
  r.set_scene(scene, assets);
  EXPECT_EQ(r.plan().optics_iterations, 2);
  const Image twice = r.render();
  scene.optics_iterations = 1;
  r.set_scene(scene, assets);
  const Image once = r.render();
  auto bluer = [&](int u0, int u1, int v0, int v1) {  // mean rise of blue over red
    double s = 0.0;
    for (int v = v0; v < v1; ++v)
      for (int u = u0; u < u1; ++u)
        s += (double(twice.at(u, v, 2)) - double(twice.at(u, v, 0))) - (double(once.at(u, v, 2)) - double(once.at(u, v, 0)));
    return s / ((u1 - u0) * (v1 - v0));
  };
  const double below = bluer(210, 290, 310, 335), far = bluer(20, 80, 300, 360);
  std::printf("table-top reflection: blue over red rises %.4f below the teapot, %.4f far from it\n", below, far);
  EXPECT_GT(below, 0.03);
  EXPECT_LT(std::abs(far), 0.002);
}

// A card shades only the pixels its rectangle can cover and copies what is behind elsewhere
// (the test above has one inside the output): a card wholly off the output leaves the picture
// what the background alone makes.
TEST(BillboardRender, ACardOffTheOutputLeavesWhatIsBehind) {
  Light l;
  l.position = {0.2, 0.8, 0.7};
  Scene s = test::one_layer_scene(l);
  Billboard b;
  b.centre = {1.6, 0.5, 0.5};
  b.size = {0.3, 0.3};
  b.centre_given = b.size_given = true;
  s.layers[0].billboard = b;
  SceneAssets a = test::assets_for(s, data::rasterise_shape(data::sphere(0.4), 32, 32, {0.5, 0.5}, 1));
  a.width = a.height = 64;
  a.background = data::background_image(64, 64);
  render::Renderer r(test::gl_context());
  r.set_scene(s, a);
  const Image got = r.render();
  Image expected = a.background;  // premultiplied and opaque: the output is the background image
  ASSERT_EQ(got.width, 64);
  double worst = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(double(got.at(x, y, c)) - double(expected.at(x, y, c))));
  EXPECT_LT(worst, 2e-3);  // the background's own round trip through the sRGB targets
}

TEST(BillboardRender, GpuAgreesWithTheReferenceOnATiltedCardWithEveryEffect) {
  Light l;
  l.position = {0.2, 0.8, 0.7};
  Scene s = test::one_layer_scene(l);
  Layer& L = s.layers[0];
  L.ao.enabled = true;
  L.ao.radius = 3;
  L.ao.spacing = 1.0 / 40;
  L.shadow.enabled = true;
  L.shadow.step = 1.0 / 64;
  L.shadow.thickness_scale = 0.3;
  L.reflection.enabled = true;
  L.refraction.enabled = true;
  L.alpha = 0.6;
  Billboard b;
  b.centre = {0.45, 0.55, 0.5};
  b.size = {0.6, 0.5};
  b.normal = glm::normalize(glm::dvec3(-0.25, 0.15, 1.0));
  b.centre_given = b.size_given = true;
  L.billboard = b;
  const Image shape = data::rasterise_shape(data::torus(0.3, 0.15), 48, 40, {0.5, 0.5}, 2);
  SceneAssets a = test::assets_for(s, shape);
  a.width = a.height = 96;
  a.background = data::background_image(96, 96);
  a.environment = data::environment_image(96, 96);
  render::Renderer r(test::gl_context());
  r.set_scene(s, a);
  std::vector<render::ReferencePasses> ref;
  const Image cpu = render::reference_render(s, a, {}, &ref, 2);
  std::string where;
  const double dn = test::max_abs_diff(r.render({0, 0, std::nullopt, render::View::Normal}), ref[0].normal, &where);
  EXPECT_LT(dn, 3e-5) << where;  // measured 5.7e-6: the card's frame turns the normal in float
  const double da = test::max_abs_diff(r.render({0, 0, std::nullopt, render::View::AmbientOcclusion}), ref[0].ao, &where);
  EXPECT_LT(da, 3e-5) << where;  // measured 3.0e-6
  const Image cs = r.render({0, 0, std::nullopt, render::View::Shadow});
  const Image gpu = r.render();
  const double ds = test::mean_abs_diff(cs, ref[0].shadow), dc = test::mean_abs_diff(gpu, cpu);
  const double dc99 = test::percentile_abs_diff(gpu, cpu, 0.99);
  std::printf("tilted card, GPU against the reference: normal %.1e, AO %.1e (max); shadow %.1e, composite %.1e (mean), %.1e (p99)\n",
              dn, da, ds, dc, dc99);
  // The bounds of test_reference.cpp (measured there: mean ~5e-8, p99 ~8e-7).
  EXPECT_LT(ds, 3e-6);
  EXPECT_LT(dc, 3e-6);
  EXPECT_LT(dc99, 4e-5);
}

}  // namespace
}  // namespace mock3d
