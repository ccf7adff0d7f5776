// The renderer runs only what a scene calls for, and caches what does not depend on the light
// (SPEC §5). The plan is asserted, and the per-pass counters prove what actually ran.
#include <cmath>

#include <gtest/gtest.h>

#include "mock3d/core/error.h"
#include "mock3d/data/examples.h"
#include "mock3d/render/plan.h"
#include "mock3d/render/renderer.h"
#include "render/render_test_util.h"
#include "support/gl_fixture.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

struct Fixture {
  Scene scene;
  SceneAssets assets;
};

Fixture make(bool ao, bool shadow, bool reflect, bool refract, double alpha = 1.0) {
  Light l;
  Fixture f{test::one_layer_scene(l), {}};
  Layer& layer = f.scene.layers[0];
  layer.ao.enabled = ao;
  layer.shadow.enabled = shadow;
  layer.shadow.step = 1.0 / 32;
  layer.reflection.enabled = reflect;
  layer.refraction.enabled = refract;
  layer.alpha = alpha;
  f.assets = test::assets_for(f.scene, data::rasterise_shape(data::sphere(0.35), 32, 32, {0.5, 0.5}, 1));
  return f;
}

TEST(Plan, DiffuseOnlySceneHasNoAoShadowOrEnvironmentPass) {
  const Fixture f = make(false, false, false, false);
  const render::Plan p = render::plan_render(f.scene, f.assets);
  EXPECT_TRUE(p.has("decode", 0));
  EXPECT_TRUE(p.has("shade", 0));
  EXPECT_TRUE(p.has("composite", 0));
  EXPECT_FALSE(p.has("ambient_occlusion"));
  EXPECT_FALSE(p.has("shadow"));
  EXPECT_FALSE(p.has("environment_mips"));
  EXPECT_FALSE(p.has("behind_mips"));
  EXPECT_FALSE(p.environment_mips);

  render::Renderer r(test::gl_context());
  r.set_scene(f.scene, f.assets);
  r.render();
  EXPECT_EQ(r.stats().runs("ambient_occlusion"), 0);
  EXPECT_EQ(r.stats().runs("shadow"), 0);
  EXPECT_EQ(r.stats().runs("decode"), 1);
}

TEST(Plan, OpaqueLayerSkipsEnvironmentAndBackgroundLookups) {
  Fixture f = make(false, false, true, true, 1.0);  // constant, opaque control images, alpha_G = 1
  render::Plan p = render::plan_render(f.scene, f.assets);
  bool said = false;
  for (const auto& s : p.skipped) said = said || s.find("alpha_C = 1 everywhere") != std::string::npos;
  EXPECT_TRUE(said);
  f.scene.layers[0].alpha = 0.5;
  p = render::plan_render(f.scene, f.assets);
  for (const auto& s : p.skipped) EXPECT_EQ(s.find("alpha_C = 1 everywhere"), std::string::npos) << s;
}

TEST(Plan, GlossAndTranslucencyAloneBuildMipChains) {
  Fixture f = make(false, false, true, true, 0.5);
  EXPECT_FALSE(render::plan_render(f.scene, f.assets).environment_mips);
  f.scene.layers[0].reflection.gloss = 0.3;
  EXPECT_TRUE(render::plan_render(f.scene, f.assets).environment_mips);
  EXPECT_FALSE(render::plan_render(f.scene, f.assets).behind_mips);
  f.scene.layers[0].refraction.translucency = 1.0;
  EXPECT_TRUE(render::plan_render(f.scene, f.assets).behind_mips);
}

TEST(Cache, MovingTheLightReRunsNoAoAndNoDecode) {
  const Fixture f = make(true, true, false, false);
  render::Renderer r(test::gl_context());
  r.set_scene(f.scene, f.assets);
  r.render();
  EXPECT_EQ(r.stats().runs("ambient_occlusion"), 1);
  EXPECT_EQ(r.stats().runs("shadow"), 1);
  Light moved;
  moved.position = {0.1, 0.2, 0.5};
  r.render({0, 0, std::vector<Light>{moved}, render::View::Composite});
  EXPECT_EQ(r.stats().runs("decode"), 0);
  EXPECT_EQ(r.stats().reused("decode"), 1);
  EXPECT_EQ(r.stats().runs("ambient_occlusion"), 0);
  EXPECT_EQ(r.stats().reused("ambient_occlusion"), 1);
  EXPECT_EQ(r.stats().runs("shadow"), 1);  // the light-dependent work does re-run
  EXPECT_EQ(r.stats().runs("shade"), 1);
  EXPECT_EQ(r.stats().total_runs.at("ambient_occlusion"), 1);
}

// The `lines` shadows' shell along the light lines depends on where the lines run (a point
// light's foot, a directional light's azimuth), not on how high the light is: a light that only
// rises reuses it, and renders what a fresh renderer renders, bit for bit. Moving the foot builds
// it again; a second light keeps its own. The same whether the grid's steps run on the device or
// on the CPU.
TEST(Cache, RaisingALightReusesItsLineShellAndMatchesAFreshRender) {
  Fixture f = make(false, true, false, false);
  f.scene.layers[0].shadow.step = 1.0 / 64;
  Light point;
  point.position = {0.2, 0.7, 0.4};
  Light sun;
  sun.type = LightType::Directional;
  sun.direction = {-0.6, 0.3, 0.5};
  for (const char* stages : {"device", "cpu"})  // the grid's steps 1-4 as device passes, and on the CPU
  for (const Light& first : {point, sun}) {
    SCOPED_TRACE(std::string(first.type == LightType::Point ? "point light" : "directional light") + ", steps 1-4: " + stages);
    test::ScopedEnv env("MOCK3D_SHADOW_LINES", stages);
    render::Renderer r(test::gl_context());
    r.set_scene(f.scene, f.assets);
    r.render({0, 0, std::vector<Light>{first}, render::View::Shadow});
    EXPECT_EQ(r.stats().line_shells_built, 1);
    EXPECT_EQ(r.stats().line_shells_reused, 0);

    Light raised = first;
    if (first.type == LightType::Point) raised.position.z = 0.9;
    else raised.direction = {-0.6, 0.3, 1.5};  // same azimuth, higher
    const Image cached = r.render({0, 0, std::vector<Light>{raised}, render::View::Shadow});
    EXPECT_EQ(r.stats().runs("shadow"), 1);
    EXPECT_EQ(r.stats().line_shells_built, 0);
    EXPECT_EQ(r.stats().line_shells_reused, 1);
    render::Renderer fresh(test::gl_context());
    fresh.set_scene(f.scene, f.assets);
    const Image expected = fresh.render({0, 0, std::vector<Light>{raised}, render::View::Shadow});
    ASSERT_EQ(cached.pixels.size(), expected.pixels.size());
    for (std::size_t p = 0; p < expected.pixels.size(); ++p) ASSERT_EQ(cached.pixels[p], expected.pixels[p]) << "value " << p;

    Light moved = raised;  // a new foot or azimuth: new lines
    if (first.type == LightType::Point) moved.position.x = 0.6;
    else moved.direction = {0.6, 0.3, 1.5};
    r.render({0, 0, std::vector<Light>{moved, raised}, render::View::Shadow});
    EXPECT_EQ(r.stats().line_shells_built, 2);  // light 1 had none yet
    Light moved_up = moved;
    if (first.type == LightType::Point) moved_up.position.z = 0.3;
    else moved_up.direction = {0.6, 0.3, 0.9};
    Light raised_across = raised;  // light 1's foot or azimuth moves
    if (first.type == LightType::Point) raised_across.position.y = 0.2;
    else raised_across.direction = {-0.6, -0.3, 1.5};
    r.render({0, 0, std::vector<Light>{moved_up, raised_across}, render::View::Shadow});
    EXPECT_EQ(r.stats().line_shells_reused, 1);  // light 0 only rose
    EXPECT_EQ(r.stats().line_shells_built, 1);   // light 1 moved across
  }
}

// On a light move a one-layer scene's background, and the mips translucency blurs it through,
// are still in the target the composite read them from: neither is drawn again, and the picture
// is a fresh renderer's, bit for bit. set_parameters draws it again. With a second layer, whose
// composite writes into that target, it is drawn at every render.
TEST(Cache, ALightMoveKeepsTheBackgroundAndItsMipsAndMatchesAFreshRender) {
  Fixture f = make(false, true, false, true, 0.5);
  f.scene.layers[0].refraction.translucency = 1.0;
  Image bg(32, 32, 4, 1.0f, Encoding::SRGB);  // a checker with ramps: a stale or unblurred background shows
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      bg.at(x, y, 0) = float(x) / 31.0f;
      bg.at(x, y, 1) = float(y) / 31.0f;
      bg.at(x, y, 2) = float((x / 4 + y / 4) % 2);
    }
  f.assets.background = bg;
  Light moved;
  moved.position = {0.1, 0.2, 0.5};
  auto fresh_render = [&](const Fixture& x) {
    render::Renderer fresh(test::gl_context());
    fresh.set_scene(x.scene, x.assets);
    return fresh.render({0, 0, std::vector<Light>{moved}, render::View::Composite});
  };
  auto expect_same = [](const Image& a, const Image& b) {
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    for (std::size_t i = 0; i < b.pixels.size(); ++i) ASSERT_EQ(a.pixels[i], b.pixels[i]) << "value " << i;
  };
  {
    render::Renderer r(test::gl_context());
    r.set_scene(f.scene, f.assets);
    r.render();
    EXPECT_EQ(r.stats().runs("background"), 1);
    EXPECT_EQ(r.stats().runs("behind_mips"), 1);
    const Image kept = r.render({0, 0, std::vector<Light>{moved}, render::View::Composite});
    EXPECT_EQ(r.stats().runs("background"), 0);
    EXPECT_EQ(r.stats().reused("background"), 1);
    EXPECT_EQ(r.stats().runs("behind_mips"), 0);
    EXPECT_EQ(r.stats().reused("behind_mips"), 1);
    EXPECT_EQ(r.stats().runs("shadow"), 1);
    expect_same(kept, fresh_render(f));
    r.set_parameters(f.scene);
    expect_same(r.render({0, 0, std::vector<Light>{moved}, render::View::Composite}), fresh_render(f));
    EXPECT_EQ(r.stats().runs("background"), 1);
    EXPECT_EQ(r.stats().runs("behind_mips"), 1);
  }
  Fixture two = f;
  two.scene.layers.push_back(f.scene.layers[0]);
  two.assets.layers.push_back(f.assets.layers[0]);
  render::Renderer r(test::gl_context());
  r.set_scene(two.scene, two.assets);
  r.render();
  const Image again = r.render({0, 0, std::vector<Light>{moved}, render::View::Composite});
  EXPECT_EQ(r.stats().runs("background"), 1);
  EXPECT_EQ(r.stats().runs("behind_mips"), 2);
  expect_same(again, fresh_render(two));
}

// set_scene keeps the old scene's textures for the next: a scene of the same size allocates
// nothing, and what it renders is what a fresh renderer renders (no old contents leak through).
TEST(Cache, ASceneOfTheSameSizeReusesTheLastScenesTextures) {
  const Fixture a = make(true, true, true, true, 0.7);
  Fixture b = make(true, true, true, true, 0.7);
  b.assets = test::assets_for(b.scene, data::rasterise_shape(data::torus(0.25, 0.1), 32, 32, {0.5, 0.5}, 1));
  b.scene.layers[0].alpha = 0.6;
  render::Renderer r(test::gl_context());
  r.set_scene(a.scene, a.assets);
  r.render();
  EXPECT_GT(r.stats().textures_created, 0);
  r.set_scene(b.scene, b.assets);
  const Image reused = r.render();
  EXPECT_EQ(r.stats().textures_created, 0);
  EXPECT_GT(r.stats().textures_reused, 5);

  render::Renderer fresh(test::gl_context());
  fresh.set_scene(b.scene, b.assets);
  const Image expected = fresh.render();
  ASSERT_EQ(reused.pixels.size(), expected.pixels.size());
  for (std::size_t i = 0; i < expected.pixels.size(); ++i) ASSERT_EQ(reused.pixels[i], expected.pixels[i]) << "value " << i;

  r.render({48, 48, std::nullopt, render::View::Composite});  // a new size needs new targets
  EXPECT_GT(r.stats().textures_created, 0);
}

TEST(Cache, ACompositingParameterReRunsOnlyCompositing) {
  Fixture f = make(true, true, true, true, 0.5);
  render::Renderer r(test::gl_context());
  r.set_scene(f.scene, f.assets);
  const Image before = r.render();
  f.scene.layers[0].fresnel.constant = 1.0;  // a perfect mirror now
  f.scene.layers[0].alpha = 0.2;
  r.set_parameters(f.scene);
  const Image after = r.render();
  EXPECT_EQ(r.stats().runs("shadow"), 0);
  EXPECT_EQ(r.stats().runs("shade"), 0);
  EXPECT_EQ(r.stats().runs("ambient_occlusion"), 0);
  EXPECT_EQ(r.stats().runs("composite"), 1);
  EXPECT_GT(std::fabs(double(after.at(16, 16, 0)) - double(before.at(16, 16, 0))) +
                std::fabs(double(after.at(16, 16, 2)) - double(before.at(16, 16, 2))),
            1e-3);  // and the picture did change
  // A shadow parameter re-runs the march but not the AO.
  f.scene.layers[0].shadow.gain = 5.0;
  r.set_parameters(f.scene);
  r.render();
  EXPECT_EQ(r.stats().runs("shadow"), 1);
  EXPECT_EQ(r.stats().runs("ambient_occlusion"), 0);
}

// A pass turned off with set_parameters leaves its last targets behind: its view is then what a
// fresh renderer gives (not computed), not the last result. And set_parameters refuses what the
// uploads were prepared with (the blend space the images are premultiplied in; the map's blue
// channel and displacement mode), naming set_scene, so that the studio sets the scene again.
TEST(Cache, AViewOfAPassTurnedOffIsNotItsLastResultAndUploadSettingsNeedSetScene) {
  Fixture f = make(true, true, false, false);
  render::Renderer r(test::gl_context());
  r.set_scene(f.scene, f.assets);
  r.render({0, 0, std::nullopt, render::View::Shadow});
  r.render({0, 0, std::nullopt, render::View::AmbientOcclusion});
  f.scene.layers[0].shadow.enabled = false;
  f.scene.layers[0].ao.enabled = false;
  r.set_parameters(f.scene);
  for (const render::View v : {render::View::Shadow, render::View::Height, render::View::AmbientOcclusion}) {
    try {
      r.render({0, 0, std::nullopt, v});
      ADD_FAILURE() << "view " << int(v) << " of a pass turned off";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("is not computed"), std::string::npos) << e.what();
    }
  }
  Scene linear = f.scene;
  linear.blend = BlendSpace::Linear;
  Scene blue = f.scene;
  blue.layers[0].shape_options.blue = f.scene.layers[0].shape_options.blue == BlueChannel::Thickness ? BlueChannel::NormalZ : BlueChannel::Thickness;
  for (const Scene* x : {&linear, &blue}) {
    try {
      r.set_parameters(*x);
      ADD_FAILURE() << "set_parameters took a change of the uploads' settings";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("call set_scene"), std::string::npos) << e.what();
    }
  }
  // In depth order, a card whose shadows were turned off shows c_S 1 where it is in front, as a
  // fresh renderer does.
  Fixture c = make(false, true, false, false);
  Layer card = c.scene.layers[0];
  Billboard b;
  b.centre = {0.5, 0.5, 0.5};
  b.size = {0.5, 0.5};
  b.centre_given = b.size_given = true;
  card.billboard = b;
  c.scene.layers.push_back(card);
  c.assets.layers.push_back(c.assets.layers[0]);
  render::Renderer kept(test::gl_context());
  kept.set_scene(c.scene, c.assets);
  kept.render({0, 0, std::nullopt, render::View::Shadow});
  c.scene.layers[1].shadow.enabled = false;
  kept.set_parameters(c.scene);
  render::Renderer fresh(test::gl_context());
  fresh.set_scene(c.scene, c.assets);
  EXPECT_EQ(test::max_abs_diff(kept.render({0, 0, std::nullopt, render::View::Shadow}),
                               fresh.render({0, 0, std::nullopt, render::View::Shadow})),
            0.0);
}

// An opaque layer skips its optics; lowering its alpha with set_parameters brings them back.
TEST(Cache, LoweringAlphaOfAnOpaqueLayerTurnsItsOpticsOn) {
  Fixture f = make(false, false, true, false, 1.0);
  f.scene.layers[0].fresnel.constant = 1.0;  // a mirror: the environment shows where alpha_C < 1
  f.assets.environment = constant_image({1.0, 0.0, 0.0, 1.0});
  render::Renderer r(test::gl_context());
  r.set_scene(f.scene, f.assets);
  const Image opaque = r.render();
  f.scene.layers[0].alpha = 0.0;
  r.set_parameters(f.scene);
  const Image mirror = r.render();
  bool said = false;
  for (const auto& s : r.plan().skipped) said = said || s.find("alpha_C = 1 everywhere") != std::string::npos;
  EXPECT_FALSE(said);
  EXPECT_NEAR(mirror.at(16, 16, 0), 1.0f, 1e-4);  // the red environment, reflected
  EXPECT_NEAR(mirror.at(16, 16, 1), 0.0f, 1e-4);
  EXPECT_GT(std::fabs(double(opaque.at(16, 16, 1)) - double(mirror.at(16, 16, 1))), 0.1);
}

TEST(Plan, OneLayerSceneHasNoInterLayerWork) {
  const Fixture f = make(true, true, true, true, 0.5);
  const render::Plan p = render::plan_render(f.scene, f.assets);
  for (const auto& pass : p.passes) EXPECT_TRUE(pass.layer == -1 || pass.layer == 0) << pass.name;
  int composites = 0;
  for (const auto& pass : p.passes) composites += pass.name == "composite";
  EXPECT_EQ(composites, 1);
}

}  // namespace
}  // namespace mock3d
