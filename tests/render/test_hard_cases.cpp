// Hard cases that must stay numerically stable (SPEC §12), through every pass at once: AO,
// shadows (with displacement), reflection, refraction, Fresnel. Each gets a finite, bounded result:
// shading parameters in [0, 1], colours in [0, 1], nothing NaN.
#include <cmath>
#include <functional>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "mock3d/core/shape_map.h"
#include "mock3d/data/examples.h"
#include "mock3d/render/reference.h"
#include "mock3d/render/renderer.h"
#include "render/render_test_util.h"
#include "support/gl_fixture.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

Scene everything(const Light& light) {
  Scene s = test::one_layer_scene(light);
  Layer& l = s.layers[0];
  l.ao.enabled = true;
  l.ao.radius = 2;
  l.shadow.enabled = true;
  l.shadow.step = 1.0 / 64;
  l.reflection.enabled = true;
  l.reflection.gloss = 0.5;
  l.refraction.enabled = true;
  l.refraction.translucency = 1.0;
  l.alpha = 0.5;
  return s;
}

// Renders composite, shading and shadow views with each shadow method and checks every sample is
// finite and in [0, 1].
void expect_bounded(const Scene& in, const SceneAssets& assets, const std::string& what) {
  render::Renderer r(test::gl_context());
  for (ShadowMethod m : {ShadowMethod::Lines, ShadowMethod::Rays}) {
    Scene scene = in;
    for (Layer& l : scene.layers) l.shadow.method = m;
    r.set_scene(scene, assets);
    const char* method = m == ShadowMethod::Lines ? "lines" : "rays";
    for (render::View v : {render::View::Composite, render::View::Shading, render::View::Shadow}) {
      const Image img = r.render({0, 0, std::nullopt, v});
      for (std::size_t i = 0; i < img.pixels.size(); ++i) {
        const float x = img.pixels[i];
        ASSERT_TRUE(std::isfinite(x) && x >= -1e-6f && x <= 1.0f + 1e-6f)
            << what << " (" << method << "): view " << int(v) << " sample " << i << " (pixel "
            << i / std::size_t(img.channels) % std::size_t(img.width) << ", "
            << i / std::size_t(img.channels) / std::size_t(img.width) << ") = " << x;
      }
    }
  }
}

Image filled(int w, int h, float r, float g, float b, float a) {
  Image img(w, h, 4);
  for (std::size_t p = 0; p < img.pixel_count(); ++p) {
    img.pixels[p * 4] = r;
    img.pixels[p * 4 + 1] = g;
    img.pixels[p * 4 + 2] = b;
    img.pixels[p * 4 + 3] = a;
  }
  return img;
}

Light point(double x, double y, double z) {
  Light l;
  l.position = {x, y, z};
  return l;
}

TEST(HardCases, PaintedVectorsLongerThanOneWithQualityOne) {
  const Scene s = everything(point(0.2, 0.8, 0.5));  // quality 1 is the default
  expect_bounded(s, test::assets_for(s, filled(24, 24, 1.0f, 1.0f, 0.5f, 1.0f)), "n0 = n1 = 1");
  expect_bounded(s, test::assets_for(s, filled(24, 24, 0.0f, 1.0f, 0.5f, 1.0f)), "n0 = -1, n1 = 1");
}

TEST(HardCases, AllZeroAndAllFlatMapsAndZeroAndFullThickness) {
  const Scene s = everything(point(0.2, 0.8, 0.5));
  expect_bounded(s, test::assets_for(s, filled(16, 16, 0, 0, 0, 1)), "all-zero map with alpha");
  expect_bounded(s, test::assets_for(s, filled(16, 16, 0.5f, 0.5f, 1.0f, 1)), "flat, full thickness");
  expect_bounded(s, test::assets_for(s, filled(16, 16, 0.5f, 0.5f, 0.0f, 1)), "flat, zero thickness");
}

TEST(HardCases, PlainNormalMapWithN2Zero) {
  Scene s = everything(point(0.2, 0.8, 0.5));
  s.layers[0].shape_options.blue = BlueChannel::NormalZ;
  expect_bounded(s, test::assets_for(s, filled(16, 16, 1.0f, 0.5f, 0.0f, 1)), "n = (1, 0, 0), n2 = 0");
}

TEST(HardCases, LightAboveOnBelowAndAtInfinity) {
  const Image shape = data::rasterise_shape(data::sphere(0.4), 32, 32, {0.5, 0.5}, 1);
  const double centre = (16 + 0.5) / 32, row = (32 - (16 + 0.5)) / 32;  // exactly above pixel (16, 16)
  for (const Light& l : {point(centre, row, 0.5), point(0.3, 0.6, 0.0), point(0.3, 0.6, -0.4)}) {
    const Scene s = everything(l);
    expect_bounded(s, test::assets_for(s, shape), "point light z = " + std::to_string(l.position.z));
  }
  Light up;
  up.type = LightType::Directional;
  up.direction = {0, 0, 1};  // straight above every pixel: the closed form, no march direction
  Light grazing = up;
  grazing.direction = {1, 0, 0};  // on the plane, at infinity
  for (const Light& l : {up, grazing}) {
    const Scene s = everything(l);
    expect_bounded(s, test::assets_for(s, shape), "directional");
  }
  // Straight above: c_S equals the closed form n_z (the film along the normal, tf / L_own).
  Scene s = everything(up);
  s.layers[0].ao.enabled = false;
  render::Renderer r(test::gl_context());
  const SceneAssets a = test::assets_for(s, shape);
  r.set_scene(s, a);
  const Image cs = r.render({0, 0, std::nullopt, render::View::Shadow});
  EXPECT_NEAR(cs.at(16, 16, 0), a.layers[0].shape.normal.at(16, 16, 2), 1e-4);
}

TEST(HardCases, FilmZeroStepZeroAndNoQuantum) {
  Scene s = everything(point(0.2, 0.8, 0.5));
  s.layers[0].shadow.film = 0.0;
  s.layers[0].remap.width = 0.0;
  s.layers[0].shadow.quantum = 0.0;
  const Image shape = data::rasterise_shape(data::torus(0.3, 0.15), 32, 32, {0.5, 0.5}, 1);
  expect_bounded(s, test::assets_for(s, shape), "tf = 0, delta_c = 0, delta_z = 0");
}

TEST(HardCases, MarchOfThousandsOfSteps) {
  Light l;
  l.type = LightType::Directional;
  l.direction = {1, 0.2, 0.05};  // grazing: the march runs to the image edge
  Scene s = everything(l);
  s.layers[0].shadow.step = 1.0 / 16384;  // 1/256 of a pixel at 64^2: up to ~16000 steps
  s.layers[0].shadow.max_steps = 20000;
  s.layers[0].reflection.enabled = s.layers[0].refraction.enabled = s.layers[0].ao.enabled = false;
  const Image shape = data::rasterise_shape(data::sphere(0.45), 16, 16, {0.5, 0.5}, 1);
  expect_bounded(s, test::assets_for(s, shape), "thousands of steps");
  // On its light-line grid the lines method marches thousands of steps too (above, the grid would
  // need more samples than a texture holds and the pass marches per-pixel rays instead): at 128^2
  // with a step of 1/4096 a grazing line crosses ~3500 samples. It gives the rays' answer, the same
  // march resampled onto the lines (test_reference.cpp: LinesVsRays).
  s.layers[0].shadow.step = 1.0 / 4096;
  s.layers[0].shadow.max_steps = 8000;
  s.layers[0].shadow.method = ShadowMethod::Lines;
  const SceneAssets a = test::assets_for(s, data::rasterise_shape(data::sphere(0.45), 128, 128, {0.5, 0.5}, 1));
  render::Renderer r(test::gl_context());
  r.set_scene(s, a);
  const Image lines = r.render({0, 0, std::nullopt, render::View::Shadow});
  EXPECT_GE(r.stats().line_shells_built, 1) << "the grid was built";
  s.layers[0].shadow.method = ShadowMethod::Rays;
  r.set_scene(s, a);
  const Image rays = r.render({0, 0, std::nullopt, render::View::Shadow});
  const double mean = test::mean_abs_diff(lines, rays);
  std::printf("thousands of steps: mean |lines - rays| %.2e\n", mean);
  EXPECT_LT(mean, 0.004);  // LinesVsRays's bound
}

TEST(HardCases, SlopeBoundAndLargeCurlAndDisplacementStepsEverywhere) {
  Scene s = everything(point(0.1, 0.9, 0.3));
  s.layers[0].shape_options.n2_min = 0.001;  // slopes up to ~1000
  Image rim = filled(32, 32, 1.0f, 0.5f, 0.5f, 1.0f);  // every pixel at the slope bound
  expect_bounded(s, test::assets_for(s, rim), "slope bound");
  // A vortex: curl G large everywhere.
  Image vortex(32, 32, 4);
  for (int v = 0; v < 32; ++v)
    for (int u = 0; u < 32; ++u) {
      const double x = (u - 15.5) / 16, y = (15.5 - v) / 16;
      vortex.at(u, v, 0) = float(0.5 * (-y + 1));
      vortex.at(u, v, 1) = float(0.5 * (x + 1));
      vortex.at(u, v, 2) = 0.5f;
      vortex.at(u, v, 3) = 1.0f;
    }
  expect_bounded(s, test::assets_for(s, vortex), "vortex");
  // Displacement steps at every pixel (a checkerboard), relative and absolute.
  Image checker(32, 32, 1);
  for (int v = 0; v < 32; ++v)
    for (int u = 0; u < 32; ++u) checker.at(u, v) = float((u + v) % 2);
  for (DisplacementMode m : {DisplacementMode::Relative, DisplacementMode::Absolute}) {
    Scene d = s;
    d.layers[0].displacement_mode = m;
    d.layers[0].shadow.quantum = 0.5;
    SceneAssets a = test::assets_for(d, vortex);
    attach_displacement(a.layers[0].shape, checker, m);
    expect_bounded(d, a, "checkerboard displacement");
  }
}

TEST(HardCases, NaNAndInfPixelsAreOutsideTheShape) {
  Image shape = data::rasterise_shape(data::sphere(0.4), 16, 16, {0.5, 0.5}, 1);
  shape.at(8, 8, 0) = std::nanf("");
  shape.at(9, 8, 2) = INFINITY;
  const Scene s = everything(point(0.2, 0.8, 0.5));
  SceneAssets a = test::assets_for(s, shape);
  EXPECT_EQ(a.layers[0].shape.nonfinite_pixels, 2u);
  // As load_scene_assets does: the non-finite pixels become outside-D in the uploaded copy.
  for (int u : {8, 9})
    for (int c = 0; c < 4; ++c) a.layers[0].shape_encoded.at(u, 8, c) = c < 2 ? 0.5f : 0.0f;
  expect_bounded(s, a, "NaN/Inf pixels");
}

TEST(HardCases, OneByOneOneByNAndNonSquare) {
  const Scene s = everything(point(0.2, 0.8, 0.5));
  expect_bounded(s, test::assets_for(s, filled(1, 1, 0.7f, 0.4f, 0.5f, 1)), "1x1");
  expect_bounded(s, test::assets_for(s, filled(1, 37, 0.7f, 0.4f, 0.5f, 1)), "1x37");
  expect_bounded(s, test::assets_for(s, filled(53, 1, 0.7f, 0.4f, 0.5f, 1)), "53x1");
  expect_bounded(s, test::assets_for(s, data::rasterise_shape(data::torus(0.2, 0.1), 48, 20, {0.5, 0.2}, 1)), "48x20");
}

// The documented values of the lights at the limits (docs/rendering.md, "Shadows"), on a sphere of
// radius 0.4 whose exact normal is known at every pixel, with the film on (c_S = n.l where nothing
// occludes, the cosine of the light in the film) and both shadow methods:
// - a point light exactly above a pixel: the closed form c_S = n_z there;
// - a directional light on the plane from the right, (1, 0, 0): the half facing it keeps
//   c_S = n_x (its heights fall toward the light, nothing occludes) to within 0.05 (measured
//   0.047, at the steep rim); the half facing away is not black but at most 0.15 (measured 0.13
//   lines, 0.05 rays): the two-sided shell lets the light through where the body is thin;
// - a light below the plane, (0.3, 0, -0.5): where n.l <= 0, c_S is at most 0.15 for the same
//   reason (measured 0.144).
TEST(HardCases, LightsAtTheLimitsGiveTheirDocumentedValues) {
  const int n = 64;
  const Image shape = data::rasterise_shape(data::sphere(0.4), n, n, {0.5, 0.5}, 1);
  auto normal_at = [&](int u, int v) {
    const double x = ((u + 0.5) / n - 0.5) / 0.4, y = (0.5 - (v + 0.5) / n) / 0.4;
    return glm::dvec3(x, y, std::sqrt(std::max(0.0, 1.0 - x * x - y * y)));
  };
  auto inside = [&](int u, int v) { return std::hypot((u + 0.5) / n - 0.5, (v + 0.5) / n - 0.5) < 0.37; };
  for (const ShadowMethod method : {ShadowMethod::Lines, ShadowMethod::Rays}) {
    const char* m = method == ShadowMethod::Lines ? "lines" : "rays";
    auto shadow_of = [&](const Light& l) {
      Scene sc = test::one_layer_scene(l);
      sc.layers[0].shadow.enabled = true;
      sc.layers[0].shadow.method = method;
      sc.layers[0].shadow.step = 1.0 / 256;
      render::Renderer r(test::gl_context());
      r.set_scene(sc, test::assets_for(sc, shape));
      return r.render({0, 0, std::nullopt, render::View::Shadow});
    };
    // Exactly above pixel (20, 24).
    const Image above = shadow_of(point((20 + 0.5) / n, (n - 24 - 0.5) / n, 0.8));
    EXPECT_NEAR(double(above.at(20, 24, 0)), normal_at(20, 24).z, 2e-3) << m;
    Light side;
    side.type = LightType::Directional;
    side.direction = {1, 0, 0};
    const Image on_plane = shadow_of(side);
    double worst_lit = 0.0, worst_dark = 0.0;
    for (int v = 0; v < n; ++v)
      for (int u = 0; u < n; ++u) {
        if (!inside(u, v)) continue;
        const double nx = normal_at(u, v).x, cs = double(on_plane.at(u, v, 0));
        if (nx > 0.05) worst_lit = std::max(worst_lit, std::abs(cs - nx));
        if (nx < -0.05) worst_dark = std::max(worst_dark, cs);
      }
    std::printf("%s: light on the plane: facing it |c_S - n_x| <= %.2e, facing away c_S <= %.2e\n", m, worst_lit, worst_dark);
    EXPECT_LT(worst_lit, 0.05) << m;
    EXPECT_LT(worst_dark, 0.15) << m;
    Light below = side;
    below.direction = {0.3, 0.0, -0.5};
    const Image under = shadow_of(below);
    const glm::dvec3 lb = glm::normalize(below.direction);
    double worst_under = 0.0;
    for (int v = 0; v < n; ++v)
      for (int u = 0; u < n; ++u)
        if (inside(u, v) && glm::dot(normal_at(u, v), lb) <= 0.0) worst_under = std::max(worst_under, double(under.at(u, v, 0)));
    std::printf("%s: light below the plane: c_S <= %.2e where n.l <= 0\n", m, worst_under);
    EXPECT_LT(worst_under, 0.15) << m;
  }
}

// A NaN in an absolute displacement inside the shape is a height at the back of the cube
// (decode_height: Z = -1), not "outside, fully lit": on the ground in a block's shadow, a pixel
// whose displacement is NaN stays in the shadow like its neighbours.
TEST(HardCases, NaNHeightsInAShadowStayShadowed) {
  const int n = 64;
  Image flat(n, n, 4, 0.0f, Encoding::Data);
  for (std::size_t p = 0; p < flat.pixel_count(); ++p)  // flat, full thickness: the block is solid
    flat.pixels[p * 4] = flat.pixels[p * 4 + 1] = 0.5f, flat.pixels[p * 4 + 2] = 1.0f, flat.pixels[p * 4 + 3] = 1.0f;
  Image disp(n, n, 1, 0.0f, Encoding::Data);  // the ground at Z = -1: height 0
  for (int v = 20; v < 44; ++v)
    for (int u = 16; u < 28; ++u) disp.at(u, v) = 0.3f;  // a block of height s1 (Z + 1) = 0.5 (2 0.3) = 0.3
  const int u_nan = 32, v_nan = 32;  // right of the block, in its shadow from a light on the left
  disp.at(u_nan, v_nan) = NAN;
  Light l;
  l.type = LightType::Directional;
  l.direction = {-1.0, 0.0, 1.0};  // 45 degrees from the left: the shadow reaches 0.3 (19 px) to the right
  Scene sc = test::one_layer_scene(l);
  Layer& L = sc.layers[0];
  L.displacement = "(memory)";
  L.displacement_mode = DisplacementMode::Absolute;
  L.shadow.enabled = true;
  L.shadow.normal_scale = 0.0;
  L.shadow.displacement_scale = 0.5;
  L.shadow.thickness_scale = 1.0;
  L.shadow.film = 0.0;
  L.shadow.step = 1.0 / 256;
  SceneAssets a = test::assets_for(sc, flat);
  attach_displacement(a.layers[0].shape, disp, DisplacementMode::Absolute);
  for (const ShadowMethod method : {ShadowMethod::Lines, ShadowMethod::Rays}) {
    sc.layers[0].shadow.method = method;
    render::Renderer r(test::gl_context());
    r.set_scene(sc, a);
    const Image cs = r.render({0, 0, std::nullopt, render::View::Shadow});
    std::printf("NaN height in the shadow: c_S %.4f, its neighbour %.4f\n", double(cs.at(u_nan, v_nan, 0)), double(cs.at(u_nan + 1, v_nan, 0)));
    EXPECT_LT(double(cs.at(u_nan + 1, v_nan, 0)), 0.5) << "the neighbour is in the block's shadow";
    EXPECT_LT(double(cs.at(u_nan, v_nan, 0)), 0.5) << "the NaN pixel too";
  }
}

// A map shown far larger than its texels (16 x 16 on a 256 x 256 output): the decode's bilinear
// coverage reaches half a map texel, 8 output pixels, past the map's domain, and those pixels
// shadow and are shadowed like the rest of it. The march stops at the domain's box only because
// nothing inside can lie beyond it, so a stray texel in a far corner, which only widens that box,
// must change nothing near the plate (a band 8 pixels wide along its silhouettes was lit).
TEST(HardCases, AMapShownLargerThanItsTexelsShadowsUpToItsDecodedSilhouette) {
  Light sun;
  sun.type = LightType::Directional;
  sun.direction = {1.0, 0.0, 0.3};
  auto plate = [](bool stray) {
    Image m(16, 16, 3, 0.0f, Encoding::Data);
    for (int v = 0; v < 16; ++v)
      for (int u = 0; u < 16; ++u) {
        m.at(u, v, 0) = m.at(u, v, 1) = 0.5f;
        m.at(u, v, 2) = (u >= 4 && u < 12 && v >= 4 && v < 12) ? 1.0f : (stray && u == 0 && v == 15 ? 0.02f : 0.0f);
      }
    return m;
  };
  for (ShadowMethod method : {ShadowMethod::Lines, ShadowMethod::Rays}) {
    SCOPED_TRACE(method == ShadowMethod::Lines ? "lines" : "rays");
    Scene s = test::one_layer_scene(sun);
    Layer& l = s.layers[0];
    l.shape_options.blue = BlueChannel::Thickness;
    l.shadow.enabled = true;
    l.shadow.method = method;
    l.shadow.thickness_scale = 0.1;
    l.shadow.film = 0.004;
    l.shadow.gain = 40;
    auto shadow_of = [&](bool stray) {
      render::Renderer r(test::gl_context());
      r.set_scene(s, test::assets_for(s, plate(stray)));
      return r.render({256, 256, std::nullopt, render::View::Shadow});
    };
    const Image alone = shadow_of(false), widened = shadow_of(true);
    double worst = 0;
    int shadowed = 0;
    for (int v = 40; v < 210; ++v)
      for (int u = 40; u < 210; ++u) {
        worst = std::max(worst, std::abs(double(alone.at(u, v, 0)) - double(widened.at(u, v, 0))));
        shadowed += alone.at(u, v, 0) < 0.5f;
      }
    EXPECT_LT(worst, 1e-6);
    EXPECT_GT(shadowed, 10000) << "the plate (128 x 128 pixels) shadows itself";
    EXPECT_LT(alone.at(60, 128, 0), 0.5f) << "the band along the left silhouette, inside the decoded coverage, is in the shell";
  }
}

// Where a ray leaves the domain's box from inside the shell, its last step is the step out of the
// domain, as at any silhouette: part of it (the margin interpolated to -1 outside) is inside. A
// disc with a deep shell (s2 = 2, film 0.1) lit from below the horizon, marched in steps of 2.6
// pixels: rays run inside the shell to the rim and step past the box's 1-pixel margin. A stray
// texel in a far corner, which only widens the box, must change nothing on the disc.
TEST(HardCases, ARayLeavingTheDomainsBoxInsideTheShellCountsItsLastStep) {
  Light low;
  low.type = LightType::Directional;
  low.direction = {1.0, 0.0, -2.0};
  auto disc = [](bool stray) {
    Image m(128, 128, 4, 0.0f, Encoding::Data);
    for (int v = 0; v < 128; ++v)
      for (int u = 0; u < 128; ++u) {
        const double dx = (u + 0.5 - 64) / 40, dy = (v + 0.5 - 64) / 40;
        const bool in = dx * dx + dy * dy < 1;
        m.at(u, v, 0) = m.at(u, v, 1) = 0.5f;
        m.at(u, v, 2) = in ? 1.0f : 0.0f;
        m.at(u, v, 3) = in || (stray && u == 126 && v == 2) ? 1.0f : 0.0f;
      }
    return m;
  };
  for (ShadowMethod method : {ShadowMethod::Lines, ShadowMethod::Rays}) {
    SCOPED_TRACE(method == ShadowMethod::Lines ? "lines" : "rays");
    Scene s = test::one_layer_scene(low);
    Layer& l = s.layers[0];
    l.shadow.enabled = true;
    l.shadow.method = method;
    l.shadow.step = 0.02;
    l.shadow.thickness_scale = 2.0;
    l.shadow.film = 0.1;
    l.shadow.gain = 40;
    auto shadow_of = [&](bool stray) {
      render::Renderer r(test::gl_context());
      r.set_scene(s, test::assets_for(s, disc(stray)));
      return r.render({0, 0, std::nullopt, render::View::Shadow});
    };
    const Image alone = shadow_of(false), widened = shadow_of(true);
    double worst = 0;
    for (int v = 0; v < 128; ++v)
      for (int u = 0; u < 128; ++u)
        if ((u + 0.5 - 64) * (u + 0.5 - 64) + (v + 0.5 - 64) * (v + 0.5 - 64) < 39.5 * 39.5)
          worst = std::max(worst, std::abs(double(alone.at(u, v, 0)) - double(widened.at(u, v, 0))));
    EXPECT_LT(worst, 1e-5);
  }
}

}  // namespace
}  // namespace mock3d
