// The GPU (llvmpipe) against the CPU reference, pass by pass, on small scenes with every effect.
// Both run the same shared GLSL; they differ by float against double and by the order of
// operations (for the `lines` shadow method also a parallel prefix sum against a sequential one,
// and a march that skips blocks against one that visits every sample), so per-pass tolerances are
// small but not zero:
//   decode, AO: at most kMax (float rounding of a few hundred operations);
//   shadow c_S and the composite: mean kMean, and 99% of pixels within kP99 — a march of hundreds
//     of float steps can flip one sample's inside/outside decision where the ray grazes the
//     surface, so a few pixels may differ more (the values measured are beside the constants).
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "mock3d/data/examples.h"
#include "mock3d/render/reference.h"
#include "mock3d/render/renderer.h"
#include "render/render_test_util.h"
#include "support/gl_fixture.h"
#include "support/test_support.h"

namespace mock3d {
namespace {


Scene full_scene(const Light& light) {
  Scene s = test::one_layer_scene(light);
  Layer& l = s.layers[0];
  l.ao.enabled = true;
  l.ao.radius = 3;
  l.ao.spacing = 1.0 / 40;
  l.shadow.enabled = true;
  l.shadow.step = 1.0 / 64;
  l.shadow.thickness_scale = 0.3;
  l.reflection.enabled = true;
  l.refraction.enabled = true;
  l.alpha = 0.6;  // let the optics show
  return s;
}

class GpuVsReference : public ::testing::TestWithParam<int> {};

// Measured on llvmpipe: c_S and the composite mean 2e-8 to 6e-8, p99 4e-7 to 8e-7; decode and AO
// at most 2.1e-7. The bounds are some 25 to 50 times that, so that a bug of 3e-4 in 1% of the
// pixels fails.
constexpr double kMean = 3e-6, kP99 = 4e-5, kMax = 5e-6;

// Parameter: light (0 point, 1 directional) + 2 x shadow method (0 lines, 1 rays, 2 lines with
// their grid's steps 1-4 as device passes where this machine would run them on the CPU, or the
// other way round: both ways are checked on every machine).
TEST_P(GpuVsReference, EveryPassAgrees) {
  const bool software = test::gl_context().is_software();
  const char* other = software ? "device" : "cpu";
  test::ScopedEnv stages("MOCK3D_SHADOW_LINES", GetParam() / 2 == 2 ? other : nullptr);
  Light light;
  if (GetParam() % 2 == 0) {
    light.position = {0.15, 0.85, 0.4};
  } else {
    light.type = LightType::Directional;
    light.direction = {-0.6, 0.3, 0.5};
  }
  Scene scene = full_scene(light);
  scene.layers[0].shadow.method = GetParam() / 2 == 1 ? ShadowMethod::Rays : ShadowMethod::Lines;
  const Image shape = data::rasterise_shape(data::torus(0.28, 0.14), 64, 64, {0.5, 0.5}, 2);
  SceneAssets assets = test::assets_for(scene, shape);
  assets.background = data::background_image(64, 64);
  assets.environment = data::environment_image(64, 64);
  render::Renderer r(test::gl_context());
  r.set_scene(scene, assets);
  std::vector<render::ReferencePasses> ref;
  const Image cpu = render::reference_render(scene, assets, {}, &ref, 2);
  ASSERT_EQ(ref.size(), 1u);

  std::string where;
  const Image n = r.render({0, 0, std::nullopt, render::View::Normal});
  const double dn = test::max_abs_diff(n, ref[0].normal, &where);
  EXPECT_LT(dn, kMax) << "decode: " << where;
  const Image ao = r.render({0, 0, std::nullopt, render::View::AmbientOcclusion});
  const double da = test::max_abs_diff(ao, ref[0].ao, &where);
  EXPECT_LT(da, kMax) << "ambient occlusion: " << where;
  std::printf("decode: max %.2e; ambient occlusion: max %.2e\n", dn, da);
  const Image cs = r.render({0, 0, std::nullopt, render::View::Shadow});
  const Image sh = r.render({0, 0, std::nullopt, render::View::Shading});
  const Image gpu = r.render();
  const double cs_mean = test::mean_abs_diff(cs, ref[0].shadow), cs_p99 = test::percentile_abs_diff(cs, ref[0].shadow, 0.99);
  // The shading parameters over the whole output (0 off the layer in both).
  const double sh_mean = test::mean_abs_diff(sh, ref[0].shade), sh_p99 = test::percentile_abs_diff(sh, ref[0].shade, 0.99);
  std::printf("shading: mean %.2e, p99 %.2e\n", sh_mean, sh_p99);
  EXPECT_LT(sh_mean, kMean) << "shading";
  EXPECT_LT(sh_p99, kP99) << "shading";
  const double c_mean = test::mean_abs_diff(gpu, cpu), c_p99 = test::percentile_abs_diff(gpu, cpu, 0.99);
  std::printf("shadow: mean %.2e, p99 %.2e; composite: mean %.2e, p99 %.2e\n", cs_mean, cs_p99, c_mean, c_p99);
  EXPECT_LT(cs_mean, kMean) << "shadow";
  EXPECT_LT(cs_p99, kP99) << "shadow";
  EXPECT_LT(c_mean, kMean) << "composite";
  EXPECT_LT(c_p99, kP99) << "composite";
}

INSTANTIATE_TEST_SUITE_P(LightsAndMethods, GpuVsReference, ::testing::Values(0, 1, 2, 3, 4, 5));

// Several lights share the renderer's line-grid targets: a later light with a larger grid must
// not lose an earlier light's result (c_S of every light against the reference). A lost result
// would fall back to per-pixel rays, ~5e-4 away on average; the same computation is ~1e-7 away.
// Channel k of `img` as a one-channel image (light k's c_S of a shadow view).
Image channel(const Image& img, int k) {
  Image c(img.width, img.height, 1);
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) c.at(u, v) = img.at(u, v, k);
  return c;
}

TEST(GpuVsReference, LinesWithLightsOfDifferentGridSizes) {
  for (const char* stages : {"device", "cpu"}) {
  SCOPED_TRACE(std::string("grid steps 1-4: ") + stages);
  test::ScopedEnv env("MOCK3D_SHADOW_LINES", stages);
  Light small;  // directional: about as many texels as the box
  small.type = LightType::Directional;
  small.direction = {-0.6, 0.3, 0.5};
  Light large;  // a point light inside the box: a fan all round, a wider grid
  large.position = {0.2, 0.8, 0.4};
  Light far = large;  // outside: a partial fan
  far.position = {1.4, -0.3, 0.6};
  Scene scene = full_scene(small);
  scene.lights = {far, large, small};  // growing grids: each later light needs larger targets
  const Image shape = data::rasterise_shape(data::torus(0.28, 0.14), 64, 64, {0.5, 0.5}, 2);
  SceneAssets assets = test::assets_for(scene, shape);
  render::Renderer r(test::gl_context());
  r.set_scene(scene, assets);
  std::vector<render::ReferencePasses> ref;
  // At 256^2 the grids (about 300, 500 and 800 lines) outgrow the targets' 256-texel rounding.
  render::reference_render(scene, assets, {256, 256, std::nullopt, render::View::Composite}, &ref, 2);
  const Image cs = r.render({256, 256, std::nullopt, render::View::Shadow});
  for (int k = 0; k < 3; ++k) {
    const Image a = channel(cs, k), b = channel(ref[0].shadow, k);
    EXPECT_LT(test::mean_abs_diff(a, b), 1e-4) << "light " << k;
    EXPECT_LT(test::percentile_abs_diff(a, b, 0.99), 5e-3) << "light " << k;
  }
  }
}

// A light without a grid (a directional light straight above: every pixel takes the closed
// form on the device) beside one with a grid, in either order: each channel of c_S is its own
// light's, and the detail light 0's, wherever the grid's light runs (the CPU path uploads its
// channels, the device's exact pass then writes the other's).
TEST(GpuVsReference, ALightWithoutAGridBesideOneWithAGrid) {
  Light up;
  up.type = LightType::Directional;
  up.direction = {0, 0, 1};
  Light point;
  point.position = {0.2, 0.8, 0.4};
  const Image shape = data::rasterise_shape(data::torus(0.28, 0.14), 48, 48, {0.5, 0.5}, 2);
  for (const char* stages : {"device", "cpu"})
    for (bool up_first : {true, false}) {
      SCOPED_TRACE(std::string("lines on the ") + stages + (up_first ? ", the light above first" : ", the light above second"));
      test::ScopedEnv env("MOCK3D_SHADOW_LINES", stages);
      Scene scene = full_scene(point);
      scene.lights = up_first ? std::vector<Light>{up, point} : std::vector<Light>{point, up};
      const SceneAssets assets = test::assets_for(scene, shape);
      render::Renderer r(test::gl_context());
      r.set_scene(scene, assets);
      std::vector<render::ReferencePasses> ref;
      render::reference_render(scene, assets, {}, &ref, 2);
      const Image cs = r.render({0, 0, std::nullopt, render::View::Shadow});
      for (int k = 0; k < 2; ++k) {
        const Image a = channel(cs, k), b = channel(ref[0].shadow, k);
        EXPECT_LT(test::mean_abs_diff(a, b), 1e-5) << "light " << k;
        EXPECT_LT(test::percentile_abs_diff(a, b, 0.99), 1e-4) << "light " << k;
      }
      // The light above: inside the torus c_S is the film's closed form tf / L_own with
      // L_own = tf / max(n_z, n2_min) and no cast shadow, max(n_z, n2_min) (HardCases too).
      const int k_up = up_first ? 0 : 1;
      const ShapeMap& m = assets.layers[0].shape;
      int inside = 0;
      for (int v = 0; v < m.height; ++v)
        for (int u = 0; u < m.width; ++u) {
          if (m.coverage.at(u, v) < 1.0f) continue;  // the silhouette's partial pixels filter
          const double nz = std::max(double(m.normal.at(u, v, 2)), scene.layers[0].shape_options.n2_min);
          ASSERT_NEAR(cs.at(u, v, k_up), nz, 1e-4) << "pixel " << u << ", " << v;
          ++inside;
        }
      EXPECT_GT(inside, 500);
    }
}

}  // namespace
}  // namespace mock3d

namespace mock3d {
namespace {

// The `lines` method against the exact per-pixel rays, both on the CPU in double: they differ by
// the resampling onto light lines, so pixels agree closely but not exactly (tolerances below).
class LinesVsRays : public ::testing::TestWithParam<int> {};

TEST_P(LinesVsRays, ShadowsAgree) {
  Light light;
  if (GetParam() == 0) {
    light.position = {0.15, 0.85, 0.4};  // the foot inside the domain's box: a whole-circle fan
  } else if (GetParam() == 1) {
    light.position = {-0.4, 1.3, 0.5};   // outside it: a partial fan
  } else {
    light.type = LightType::Directional;
    light.direction = {-0.6, 0.3, 0.5};
  }
  Scene scene = full_scene(light);
  scene.layers[0].shadow.step = 1.0 / 128;
  const Image shape = data::rasterise_shape(data::torus(0.28, 0.14), 128, 128, {0.5, 0.5}, 2);
  SceneAssets assets = test::assets_for(scene, shape);
  assets.background = data::background_image(128, 128);
  assets.environment = data::environment_image(128, 128);
  std::vector<render::ReferencePasses> lines, rays;
  render::reference_render(scene, assets, {}, &lines, 2);
  scene.layers[0].shadow.method = ShadowMethod::Rays;
  render::reference_render(scene, assets, {}, &rays, 2);
  const double mean = test::mean_abs_diff(lines[0].shadow, rays[0].shadow);
  const double p99 = test::percentile_abs_diff(lines[0].shadow, rays[0].shadow, 0.99);
  // Measured: mean 9e-4 / 5e-4 / 3e-5, p99 0.019 / 0.011 / 0 (point in the box, point outside,
  // directional); the margins allow for other CPUs' rounding.
  EXPECT_LT(mean, 0.004) << "mean |lines - rays|";
  EXPECT_LT(p99, 0.05) << "p99 |lines - rays|";
  // Where the grid's samples disagree the pixel marches exactly: the two must not differ far.
  EXPECT_LT(test::percentile_abs_diff(lines[0].shadow, rays[0].shadow, 0.999), 0.15);
}

INSTANTIATE_TEST_SUITE_P(Lights, LinesVsRays, ::testing::Values(0, 1, 2));

}  // namespace
}  // namespace mock3d
