// Qualitative acceptability, tested the seed's way (§3.4, SPEC §13): a shading term is acceptable
// when it is monotone in the physical quantity it stands for; measured by Kendall's tau on
// generated shapes (GPU renders on llvmpipe).
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "mock3d/data/examples.h"
#include "mock3d/render/renderer.h"
#include "render/render_test_util.h"
#include "support/gl_fixture.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

Image render_view(const Scene& scene, const SceneAssets& assets, render::View view) {
  render::Renderer r(test::gl_context());
  r.set_scene(scene, assets);
  return r.render({0, 0, std::nullopt, view});
}

// The thin-film term c_S (no cast shadows, gain 0) against n . l on a sphere.
TEST(Qualitative, FilmTermIsMonotoneInNDotL) {
  Light l;
  l.type = LightType::Directional;
  l.direction = {0.5, 0.4, 0.77};
  Scene scene = test::one_layer_scene(l);
  scene.layers[0].shadow.enabled = true;
  scene.layers[0].shadow.step = 1.0 / 128;
  scene.layers[0].shadow.gain = 0.0;
  const Image shape = data::rasterise_shape(data::sphere(0.4), 96, 96, {0.5, 0.5}, 1);
  const SceneAssets assets = test::assets_for(scene, shape);
  const Image cs = render_view(scene, assets, render::View::Shadow);
  const glm::dvec3 ld = glm::normalize(l.direction);
  std::vector<double> ndotl, film;
  const ShapeMap& s = assets.layers[0].shape;
  for (int v = 0; v < 96; ++v)
    for (int u = 0; u < 96; ++u) {
      if (s.coverage.at(u, v) < 1) continue;
      const glm::dvec3 n(s.normal.at(u, v, 0), s.normal.at(u, v, 1), s.normal.at(u, v, 2));
      const double nl = glm::dot(n, ld);
      if (nl < 0.15 || n.z < 0.2) continue;  // lit, away from the rim
      ndotl.push_back(nl);
      film.push_back(cs.at(u, v, 0));
    }
  ASSERT_GT(ndotl.size(), 2000u);
  EXPECT_GT(test::kendall_tau(ndotl, film), 0.9);
}

// c_A (the A of the AO pass) at the centre of bumps against their mean curvature: domes of
// radius r have curvature +1/r, bowls (inverted normals) -1/r.
TEST(Qualitative, AmbientOcclusionIsMonotoneInMeanCurvature) {
  std::vector<double> curvature, ao;
  for (double r : {0.12, 0.18, 0.26, 0.36, 0.5}) {
    for (int sign : {+1, -1}) {
      Image shape = data::rasterise_shape(data::sphere(r), 64, 64, {0.5, 0.5}, 1);
      for (int v = 0; v < 64; ++v)
        for (int u = 0; u < 64; ++u)
          if (sign < 0)
            for (int c = 0; c < 2; ++c) shape.at(u, v, c) = 1.0f - shape.at(u, v, c);  // a bowl
      // A full square domain, so the window never leaves it.
      for (int v = 0; v < 64; ++v)
        for (int u = 0; u < 64; ++u) {
          shape.at(u, v, 3) = 1.0f;
          shape.at(u, v, 2) = std::max(shape.at(u, v, 2), 0.1f);
        }
      Light l;
      Scene scene = test::one_layer_scene(l);
      scene.layers[0].ao.enabled = true;
      scene.layers[0].ao.radius = 3;
      scene.layers[0].ao.spacing = 0.02;
      const Image a = render_view(scene, test::assets_for(scene, shape), render::View::AmbientOcclusion);
      curvature.push_back(sign / r);
      ao.push_back(a.at(32, 32));
    }
  }
  EXPECT_GT(test::kendall_tau(curvature, ao), 0.95);
  EXPECT_GT(ao[0], 0.0);  // a dome is convex: brighter than flat
  EXPECT_LT(ao[1], 0.0);  // a bowl is concave
}

// A block raised by an absolute displacement casts a shadow whose length follows the light's
// elevation: about height / tan(elevation).
TEST(Qualitative, CastShadowLengthFollowsLightElevation) {
  const int n = 128;
  Image shape(n, n, 4, 0.0f);
  Image disp(n, n, 1, 0.0f);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      shape.at(u, v, 0) = shape.at(u, v, 1) = 0.5f;
      shape.at(u, v, 2) = 0.5f;
      shape.at(u, v, 3) = 1.0f;
      disp.at(u, v) = (u >= 20 && u < 40 && v >= 44 && v < 84) ? 0.75f : 0.25f;  // Z = +0.5 block, -0.5 ground
    }
  std::vector<double> elevation, length;
  for (double deg : {20.0, 30.0, 40.0, 55.0, 70.0}) {
    const double e = deg * M_PI / 180;
    Light l;
    l.type = LightType::Directional;
    l.direction = {-std::cos(e), 0.0, std::sin(e)};  // from the left, so the shadow falls right
    Scene scene = test::one_layer_scene(l);
    Layer& layer = scene.layers[0];
    layer.shadow.enabled = true;
    layer.shadow.normal_scale = 0.0;          // heights from the displacement alone
    layer.shadow.displacement_scale = 0.1;    // s1: the block stands s1 (0.5 - (-0.5)) = 0.1 high
    layer.shadow.thickness_scale = 1.0;
    layer.shadow.film = 0.0;
    layer.shadow.step = 1.0 / 256;
    layer.displacement_mode = DisplacementMode::Absolute;
    SceneAssets assets = test::assets_for(scene, shape);
    attach_displacement(assets.layers[0].shape, disp, DisplacementMode::Absolute);
    const Image cs = render_view(scene, assets, render::View::Shadow);
    int shadowed = 0;
    for (int u = 40; u < n; ++u)
      if (cs.at(u, 64, 0) < 0.9f) ++shadowed;
    elevation.push_back(deg);
    length.push_back(shadowed);
    const double expected_px = 0.1 / std::tan(e) * n;
    EXPECT_NEAR(shadowed, expected_px, 0.15 * expected_px + 2) << deg << " degrees";
  }
  EXPECT_LT(test::kendall_tau(elevation, length), -0.95);  // higher light, shorter shadow
}

// Refraction: the background displacement grows with a = log2(eta).
TEST(Qualitative, RefractionDisplacementIsMonotoneInA) {
  const int n = 64;
  const Image shape = data::rasterise_shape(data::sphere(0.4), n, n, {0.5, 0.5}, 1);
  Image ramp(n, n, 4, 1.0f, Encoding::SRGB);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) ramp.at(u, v, 0) = (u + 0.5f) / n;  // red encodes x
  std::vector<double> as, shift;
  for (double eta : {1.05, 1.2, 1.4, 1.6, 1.8, 2.0}) {
    Light l;
    Scene scene = test::one_layer_scene(l);
    scene.layers[0].controls.images = {ColourSource{"", {0, 0, 0, 0}}, ColourSource{"", {0, 0, 0, 0}}};  // clear glass
    scene.layers[0].refraction.enabled = true;
    scene.layers[0].refraction.ior = eta;
    scene.layers[0].refraction.wrap = Wrap::Clamp;
    SceneAssets assets = test::assets_for(scene, shape);
    assets.background = ramp;
    const Image out = render_view(scene, assets, render::View::Composite);
    const int u = 40;  // right of the centre: n_x > 0, so the lookup moves left (p - a t n)
    as.push_back(std::log2(eta));
    shift.push_back((u + 0.5) / n - double(out.at(u, 32, 0)));
  }
  EXPECT_GT(test::kendall_tau(as, shift), 0.99);
  EXPECT_GT(shift.back(), 0.0);
}

// The seed's property (§6.4.1): n_xy = (y, -x) about the centre with a t = 1 rotates the
// background by 45 degrees and scales it by sqrt(2). The background encodes its own scene
// position, so the composite reads back where each pixel looked.
TEST(Refraction, RotationFieldRotatesBy45DegreesAndScalesBySqrt2) {
  const int n = 64;
  Image shape(n, n, 4, 0.0f);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const double x = (u + 0.5) / n - 0.5, y = (n - (v + 0.5)) / n - 0.5;
      if (x * x + y * y > 0.3 * 0.3) continue;
      shape.at(u, v, 0) = float(0.5 * (y + 1));   // n0 = y
      shape.at(u, v, 1) = float(0.5 * (-x + 1));  // n1 = -x
      shape.at(u, v, 2) = 1.0f;                   // T = 1
      shape.at(u, v, 3) = 1.0f;
    }
  Image position(n, n, 4, 1.0f, Encoding::SRGB);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      position.at(u, v, 0) = (u + 0.5f) / n;            // scene x
      position.at(u, v, 1) = (n - (v + 0.5f)) / n;      // scene y (up)
      position.at(u, v, 2) = 0.0f;
    }
  Light l;
  Scene scene = test::one_layer_scene(l);
  scene.layers[0].controls.images = {ColourSource{"", {0, 0, 0, 0}}, ColourSource{"", {0, 0, 0, 0}}};
  scene.layers[0].refraction.enabled = true;
  scene.layers[0].refraction.ior = 2.0;  // a = 1
  scene.layers[0].refraction.depth = 1.0;
  scene.layers[0].refraction.wrap = Wrap::Clamp;
  SceneAssets assets = test::assets_for(scene, shape);
  assets.background = position;
  const Image out = render_view(scene, assets, render::View::Composite);
  int checked = 0;
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      if (shape.at(u, v, 3) == 0) continue;
      const double x = (u + 0.5) / n - 0.5, y = (n - (v + 0.5)) / n - 0.5;
      // Rotated by +45 degrees and scaled by sqrt(2): (x - y, x + y).
      const double ex = 0.5 + (x - y), ey = 0.5 + (x + y);
      if (ex < 0.02 || ex > 0.98 || ey < 0.02 || ey > 0.98) continue;  // stay off the clamped border
      ASSERT_NEAR(out.at(u, v, 0), ex, 1e-3) << "pixel (" << u << ", " << v << ")";
      ASSERT_NEAR(out.at(u, v, 1), ey, 1e-3) << "pixel (" << u << ", " << v << ")";
      ++checked;
    }
  EXPECT_GT(checked, 1000);
}

// A mirror sphere shows the environment's centre on its side facing the light, and the spot
// follows the light (SPEC §4).
TEST(Reflection, HighlightFacesTheLightAndFollowsIt) {
  const int n = 64;
  const Image shape = data::rasterise_shape(data::sphere(0.4), n, n, {0.5, 0.5}, 1);
  Image env(n, n, 4, 1.0f, Encoding::SRGB);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const double x = (u + 0.5) / n - 0.5, y = (v + 0.5) / n - 0.5;
      const float spot = float(std::exp(-(x * x + y * y) / (2 * 0.06 * 0.06)));
      for (int c = 0; c < 3; ++c) env.at(u, v, c) = spot;
    }
  auto brightest_x = [&](double light_x) {
    Light l;
    l.position = {light_x, 0.5, 0.8};
    Scene scene = test::one_layer_scene(l);
    scene.layers[0].controls.images = {ColourSource{"", {0, 0, 0, 0}}, ColourSource{"", {0, 0, 0, 0}}};
    scene.layers[0].reflection.enabled = true;
    scene.layers[0].reflection.offset = 0.5;
    scene.layers[0].reflection.light_follow = 0.15;
    scene.layers[0].fresnel.constant = 1.0;  // a perfect mirror
    SceneAssets assets = test::assets_for(scene, shape);
    assets.environment = env;
    const Image out = render_view(scene, assets, render::View::Composite);
    int best_u = -1;
    float best = -1;
    for (int u = 0; u < n; ++u)
      if (out.at(u, 32, 0) > best && assets.layers[0].shape.coverage.at(u, 32) == 1.0f) {
        best = out.at(u, 32, 0);
        best_u = u;
      }
    return (best_u + 0.5) / n;
  };
  const double right = brightest_x(0.95), left = brightest_x(0.05);
  EXPECT_GT(right, 0.5);
  EXPECT_LT(left, 0.5);
}

}  // namespace
}  // namespace mock3d
