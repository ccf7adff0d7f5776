// Compositing and remap properties of the GPU renderer (SPEC §2).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "mock3d/core/glsl_math.h"
#include "mock3d/data/examples.h"
#include "mock3d/render/renderer.h"
#include "render/render_test_util.h"
#include "support/gl_fixture.h"

namespace mock3d {
namespace {

Image random_colour_image(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(0.0f, 1.0f);
  Image img(w, h, 4, 1.0f, Encoding::SRGB);
  for (std::size_t p = 0; p < img.pixel_count(); ++p)
    for (int c = 0; c < 3; ++c) img.pixels[p * 4 + std::size_t(c)] = d(rng);
  return img;
}

// Output stays inside the convex hull of the control images, checked per pixel and channel in
// the encoded (sRGB) space, the default blend space: for 2 axes x 3 images (9 controls, a
// quadratic tensor-product Bezier) under two lights.
TEST(Composite, StaysInsideTheConvexHullOfTheControlImages) {
  const int w = 64, h = 48;
  const Image shape = data::rasterise_shape(data::sphere(0.3), w, h, {0.5, 0.375}, 2);
  Light a, b;
  a.position = {0.1, 0.7, 0.5};
  b.type = LightType::Directional;
  b.direction = {0.7, -0.2, 0.6};
  Scene scene = test::one_layer_scene(a);
  scene.lights = {a, b};
  scene.layers[0].controls.axes = 2;
  scene.layers[0].controls.images.assign(9, ColourSource{});
  SceneAssets assets = test::assets_for(scene, shape);
  for (int i = 0; i < 9; ++i) assets.layers[0].controls[std::size_t(i)] = random_colour_image(w, h, 100u + unsigned(i));
  render::Renderer r(test::gl_context());
  r.set_scene(scene, assets);
  const Image out = r.render();
  const Image c = r.render({0, 0, std::nullopt, render::View::Shading});
  const ShapeMap& s = assets.layers[0].shape;
  int inside = 0;
  double max_c1 = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (s.coverage.at(u, v) < 1.0f) continue;  // fully covered pixels only (no background mix)
      ++inside;
      max_c1 = std::max(max_c1, double(c.at(u, v, 1)));
      for (int ch = 0; ch < 3; ++ch) {
        float lo = 1, hi = 0;
        for (const Image& ctl : assets.layers[0].controls) {
          lo = std::min(lo, ctl.at(u, v, ch));
          hi = std::max(hi, ctl.at(u, v, ch));
        }
        ASSERT_GE(out.at(u, v, ch), lo - 1e-5f) << "pixel (" << u << ", " << v << ") channel " << ch;
        ASSERT_LE(out.at(u, v, ch), hi + 1e-5f) << "pixel (" << u << ", " << v << ") channel " << ch;
      }
    }
  EXPECT_GT(inside, 500);
  EXPECT_GT(max_c1, 0.5);  // the second axis really is driven by the second light
}

// The end images are reproduced exactly where c = 0 and c = 1 (Bezier end-point interpolation).
TEST(Composite, ReproducesDarkAtZeroAndLightAtOne) {
  const int w = 32, h = 32;
  const Image shape = data::rasterise_shape(data::sphere(0.45), w, h, {0.5, 0.5}, 1);
  Light l;
  l.type = LightType::Directional;
  l.direction = {1, 0, 0};  // from the right: the left half has c = 0, the far right approaches 1
  Scene scene = test::one_layer_scene(l);
  scene.layers[0].remap.width = 0.0;  // a hard step: every pixel is exactly 0 or 1
  SceneAssets assets = test::assets_for(scene, shape);
  assets.layers[0].controls[0] = random_colour_image(w, h, 1);
  assets.layers[0].controls[1] = random_colour_image(w, h, 2);
  render::Renderer r(test::gl_context());
  r.set_scene(scene, assets);
  const Image out = r.render();
  const Image c = r.render({0, 0, std::nullopt, render::View::Shading});
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (assets.layers[0].shape.coverage.at(u, v) < 1.0f) continue;
      const float cv = c.at(u, v, 0);
      ASSERT_TRUE(cv == 0.0f || cv == 1.0f) << "pixel (" << u << ", " << v << ") c = " << cv;
      const Image& expect = assets.layers[0].controls[cv == 0.0f ? 0 : 1];
      for (int ch = 0; ch < 3; ++ch) ASSERT_NEAR(out.at(u, v, ch), expect.at(u, v, ch), 1e-5) << u << "," << v;
    }
}

// Outside the domain the composite is the background, unchanged.
TEST(Composite, OutsideTheDomainTheBackgroundIsUnchanged) {
  const int w = 40, h = 30;
  const Image shape = data::rasterise_shape(data::torus(0.2, 0.08), w, h, {0.5, 0.375}, 2);
  Light l;
  Scene scene = test::one_layer_scene(l);
  SceneAssets assets = test::assets_for(scene, shape);
  assets.background = random_colour_image(w, h, 9);
  render::Renderer r(test::gl_context());
  r.set_scene(scene, assets);
  const Image out = r.render();
  int outside = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (assets.layers[0].shape.coverage.at(u, v) > 0.0f) continue;
      ++outside;
      for (int ch = 0; ch < 4; ++ch)
        ASSERT_NEAR(out.at(u, v, ch), assets.background.at(u, v, ch), 1e-6)
            << "pixel (" << u << ", " << v << ") channel " << ch << " coverage " << assets.layers[0].shape.coverage.at(u, v);
    }
  EXPECT_GT(outside, 400);
}

// The remap of SPEC §2: identity at width 1, a step at 0.5 + c0 at width 0, against the raw c_D.
TEST(Remap, IdentityAtWidthOneAndStepAtWidthZero) {
  const Image shape = data::rasterise_shape(data::sphere(0.45), 48, 48, {0.5, 0.5}, 1);
  Light l;
  l.position = {0.8, 0.9, 0.6};
  Scene scene = test::one_layer_scene(l);
  scene.layers[0].remap = {0.3, 100.0, 0};  // nearly flat: not the identity
  render::Renderer r(test::gl_context());
  r.set_scene(scene, test::assets_for(scene, shape));
  const Image flat = r.render({0, 0, std::nullopt, render::View::Shading});
  scene.layers[0].remap = {0.0, 1.0, 0};
  r.set_scene(scene, test::assets_for(scene, shape));
  const Image raw = r.render({0, 0, std::nullopt, render::View::Shading});
  const double c0 = 0.1;
  scene.layers[0].remap = {c0, 0.0, 0};
  r.set_scene(scene, test::assets_for(scene, shape));
  const Image step = r.render({0, 0, std::nullopt, render::View::Shading});
  scene.layers[0].remap = {0.0, 1.0, 4};
  r.set_scene(scene, test::assets_for(scene, shape));
  const Image bands = r.render({0, 0, std::nullopt, render::View::Shading});
  int differs = 0;
  for (std::size_t p = 0; p < raw.pixel_count(); ++p) {
    const double cd = raw.pixels[p * 4];
    const double cd_ref = glsl::remap_shading(cd, 0.0, 1.0, 0);
    ASSERT_NEAR(cd, cd_ref, 1e-7);  // identity
    ASSERT_EQ(step.pixels[p * 4], cd >= 0.5 + c0 ? 1.0f : 0.0f) << "pixel index " << p << " c_D = " << cd;
    const float q = bands.pixels[p * 4];
    ASSERT_TRUE(q == 0.0f || std::fabs(q - 1.0f / 3) < 1e-6f || std::fabs(q - 2.0f / 3) < 1e-6f || q == 1.0f) << q;
    if (std::fabs(double(flat.pixels[p * 4]) - double(raw.pixels[p * 4])) > 0.05) ++differs;
  }
  EXPECT_GT(differs, 100);
}

}  // namespace
}  // namespace mock3d
