// Each effect against its closed form (SPEC §3, §4; docs/scene-format.md), on shapes whose answer
// is known exactly: planes of one normal, a dome and a bowl whose normals are linear in position.
// The expected values are computed here from the documented formulas, not by the shared GLSL.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "mock3d/core/colour.h"
#include "mock3d/core/shape_map.h"
#include "mock3d/data/examples.h"
#include "mock3d/render/renderer.h"
#include "render/render_test_util.h"
#include "support/gl_fixture.h"

namespace mock3d {
namespace {

/// An n x n map of one normal (n_x, n_y), thickness 0.5, fully covered (the map stores (n + 1) / 2).
Image plane_map(int n, double nx, double ny) {
  Image m(n, n, 4, 0.0f, Encoding::Data);
  for (std::size_t p = 0; p < m.pixel_count(); ++p) {
    m.pixels[p * 4 + 0] = float(0.5 * (nx + 1.0));
    m.pixels[p * 4 + 1] = float(0.5 * (ny + 1.0));
    m.pixels[p * 4 + 2] = 0.5f;
    m.pixels[p * 4 + 3] = 1.0f;
  }
  return m;
}

Light directional(glm::dvec3 d) {
  Light l;
  l.type = LightType::Directional;
  l.direction = glm::normalize(d);
  return l;
}

Image render_view(const Scene& s, const SceneAssets& a, render::View view) {
  render::Renderer r(test::gl_context());
  r.set_scene(s, a);
  return r.render({0, 0, std::nullopt, view});
}

// The thin film: from a plane of normal n the light ray crosses the film of thickness tf along n
// over a length tf / (n.l), so c_S = clamp(tf / L_own) = n.l.
TEST(ClosedForm, TheFilmTermIsNDotLOnTiltedPlanes) {
  for (const auto& [nx, ny] : {std::pair{0.3, 0.2}, std::pair{-0.5, 0.1}, std::pair{0.0, 0.6}}) {
    const Light l = directional({-0.4, 0.5, 0.6});
    Scene s = test::one_layer_scene(l);
    s.layers[0].shadow.enabled = true;
    s.layers[0].shadow.film = 0.01;
    s.layers[0].shadow.step = 1.0 / 512;
    const Image cs = render_view(s, test::assets_for(s, plane_map(64, nx, ny)), render::View::Shadow);
    const glm::dvec3 n(nx, ny, std::sqrt(1.0 - nx * nx - ny * ny));
    const double expected = std::max(0.0, glm::dot(n, l.direction));
    double worst = 0.0;
    for (int v = 16; v < 48; ++v)
      for (int u = 16; u < 48; ++u) worst = std::max(worst, std::abs(double(cs.at(u, v, 0)) - expected));
    std::printf("film on the plane (%.1f, %.1f): c_S vs n.l = %.4f, worst %.2e\n", nx, ny, expected, worst);
    EXPECT_LT(worst, 1e-4);  // measured 5e-6 to 1.1e-5
  }
}

// The normal-based kernel (uniform weights) on a dome whose normals are n_xy = (p - c) / R:
// n_xy(p + o) - n_xy(p) = o delta / R wherever the window stays inside, so
// A = (delta / R) * mean |o| over the (2M + 1)^2 - 1 offsets (in samples) — the same at every
// such pixel; a bowl (n_xy = -(p - c) / R) gives -A.
TEST(ClosedForm, AmbientOcclusionOfADomeAndABowl) {
  const int n = 128, M = 3;
  const double R = 0.45, spacing = 1.0 / 128;
  double mean_len = 0.0;
  for (int j = -M; j <= M; ++j)
    for (int i = -M; i <= M; ++i)
      if (i || j) mean_len += std::sqrt(double(i * i + j * j));
  mean_len /= (2 * M + 1) * (2 * M + 1) - 1;
  const double expected = spacing / R * mean_len;
  for (const double sign : {1.0, -1.0}) {
    Image m(n, n, 4, 0.0f, Encoding::Data);
    for (int v = 0; v < n; ++v)
      for (int u = 0; u < n; ++u) {
        const double x = (u + 0.5) / n - 0.5, y = 0.5 - (v + 0.5) / n;
        m.at(u, v, 0) = float(0.5 * (sign * x / R + 1.0));
        m.at(u, v, 1) = float(0.5 * (sign * y / R + 1.0));
        m.at(u, v, 2) = 0.5f;
        m.at(u, v, 3) = std::hypot(x, y) < 0.42 ? 1.0f : 0.0f;
      }
    Scene s = test::one_layer_scene(directional({0, 0, 1}));
    s.layers[0].ao.enabled = true;
    s.layers[0].ao.radius = M;
    s.layers[0].ao.spacing = spacing;
    const Image a = render_view(s, test::assets_for(s, m), render::View::AmbientOcclusion);
    double worst = 0.0;
    for (int v = 0; v < n; ++v)
      for (int u = 0; u < n; ++u) {
        const double x = (u + 0.5) / n - 0.5, y = 0.5 - (v + 0.5) / n;
        if (std::hypot(x, y) > 0.3) continue;
        worst = std::max(worst, std::abs(double(a.at(u, v, 0)) - sign * expected));
      }
    std::printf("%s: A = %+.5f expected, worst error %.2e\n", sign > 0 ? "dome" : "bowl", sign * expected, worst);
    EXPECT_LT(worst, 1e-4);
  }
}

// Combining on a plane with c_D = n.l, A = 0 (c_A = 0.5 in the mean forms) and no shadow (c_S = 1):
// the weighted mean and the weighted geometric mean of the three.
TEST(ClosedForm, TheMeanAndGeometricCombineModes) {
  const Light l = directional({-0.3, 0.2, 0.7});
  const double nx = 0.2, ny = -0.1;
  const glm::dvec3 n(nx, ny, std::sqrt(1 - nx * nx - ny * ny));
  const double cd = glm::dot(n, l.direction), ca = 0.5, cs = 1.0, w[3] = {2.0, 1.0, 0.5};
  for (const Combine mode : {Combine::Mean, Combine::Geometric}) {
    Scene s = test::one_layer_scene(l);
    Layer& L = s.layers[0];
    L.ao.enabled = true;
    L.shadow.enabled = true;
    L.shadow.film = 0.0;
    L.combine.mode = mode;
    L.combine.weight_diffuse = w[0], L.combine.weight_ao = w[1], L.combine.weight_shadow = w[2];
    const Image c = render_view(s, test::assets_for(s, plane_map(48, nx, ny)), render::View::Shading);
    const double sw = w[0] + w[1] + w[2];
    const double expected = mode == Combine::Mean
                                ? (w[0] * cd + w[1] * ca + w[2] * cs) / sw
                                : std::exp((w[0] * std::log(cd) + w[1] * std::log(ca) + w[2] * std::log(cs)) / sw);
    std::printf("%s: c = %.5f, expected %.5f\n", mode == Combine::Mean ? "mean" : "geometric", double(c.at(24, 24, 0)), expected);
    EXPECT_NEAR(c.at(24, 24, 0), expected, 2e-5);
  }
}

/// The documented piecewise-linear curve through `pts`, constant beyond its ends.
double curve(const std::vector<std::array<double, 2>>& pts, double t) {
  if (t <= pts.front()[0]) return pts.front()[1];
  for (std::size_t i = 1; i < pts.size(); ++i)
    if (t <= pts[i][0]) return pts[i - 1][1] + (pts[i][1] - pts[i - 1][1]) * (t - pts[i - 1][0]) / (pts[i][0] - pts[i - 1][0]);
  return pts.back()[1];
}

// Fresnel (eq. 6.7): clear glass over a blue background mirroring a red environment shows
// f EI + (1 - f) BI, f = ((1 - a)/2) f(t_F, -1) + ((1 + a)/2) f(t_F, +1), t_F = min(1, s |n_xy|),
// a = log2(eta): the red channel is f.
TEST(ClosedForm, FresnelFollowsItsCurvesAndTheirBlend) {
  for (const double tilt : {0.2, 0.5, 0.58, 0.9}) {
    Scene s = test::one_layer_scene(directional({0, 0, 1}));
    s.environment = {"", {1, 0, 0, 1}};
    s.background = {"", {0, 0, 1, 1}};
    Layer& L = s.layers[0];
    L.controls.images = {ColourSource{"", {0, 0, 0, 0}}, ColourSource{"", {0, 0, 0, 0}}};
    L.reflection.enabled = true;
    L.refraction.enabled = true;
    L.refraction.ior = 1.5;
    const double a = std::log2(1.5), tf = std::min(1.0, L.fresnel.sensitivity * tilt);
    const double f = 0.5 * (1 - a) * curve(L.fresnel.minus, tf) + 0.5 * (1 + a) * curve(L.fresnel.plus, tf);
    const Image out = render_view(s, test::assets_for(s, plane_map(32, tilt, 0.0)), render::View::Composite);
    // The composite is written sRGB-encoded: the red environment and blue background mix in the
    // encoded numbers (blend "encoded"), so the red channel is f itself.
    std::printf("fresnel at |n_xy| = %.2f: red %.4f, f %.4f\n", tilt, double(out.at(16, 16, 0)), f);
    EXPECT_NEAR(double(out.at(16, 16, 0)), f, 2e-3);
    EXPECT_NEAR(double(out.at(16, 16, 2)), 1.0 - f, 2e-3);
  }
}

/// An n x n ramp whose red is x at each texel centre (sRGB-encoded numbers, mixed as they are).
Image red_ramp(int n) {
  Image ramp(n, n, 4, 1.0f, Encoding::SRGB);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) ramp.at(u, v, 0) = float((u + 0.5) / n), ramp.at(u, v, 1) = ramp.at(u, v, 2) = 0.0f;
  return ramp;
}

/// The red a lookup at x of red_ramp(n) reads: x inside the image; left of it the edge texel's
/// centre (clamp), the point folded back (mirror) or wrapped to the right (repeat).
double wrapped_ramp(double x, Wrap wrap, int n) {
  if (x >= 0) return x;
  return wrap == Wrap::Clamp ? 0.5 / n : wrap == Wrap::Mirror ? -x : x + 1.0;
}

// The environment lookup leaves the image on the left (p - k n_xy with n_x > 0 near the image's
// left edge): clamp holds the edge texel, mirror folds back, repeat wraps to the right. The
// environment is a ramp whose red is x (mixed as encoded numbers, the default), so the red seen
// is the looked-up x in each mode; inside the image every mode reads the same.
TEST(ClosedForm, EachWrapModeOfTheEnvironment) {
  const int n = 64;
  const Image ramp = red_ramp(n);
  const double nx = 0.4, k = 0.25;
  for (const Wrap wrap : {Wrap::Clamp, Wrap::Mirror, Wrap::Repeat}) {
    Scene s = test::one_layer_scene(directional({0, 0, 1}));
    Layer& L = s.layers[0];
    L.controls.images = {ColourSource{"", {0, 0, 0, 0}}, ColourSource{"", {0, 0, 0, 0}}};
    L.reflection.enabled = true;
    L.reflection.offset = k;
    L.reflection.light_follow = 0.0;
    L.reflection.wrap = wrap;
    L.fresnel.constant = 1.0;
    SceneAssets a = test::assets_for(s, plane_map(n, nx, 0.0));
    a.environment = ramp;
    const Image out = render_view(s, a, render::View::Composite);
    for (const int u : {2, 20}) {  // looked up at x - k n_x = -0.061 (outside) and 0.220 (inside)
      const double q = (u + 0.5) / n - k * nx;
      const double expected = wrapped_ramp(q, wrap, n);
      const double got = double(out.at(u, n / 2, 0));
      std::printf("wrap %d: lookup x %+.4f -> red %.4f, expected %.4f\n", int(wrap), q, got, expected);
      EXPECT_NEAR(got, expected, 0.6 / n) << "wrap " << int(wrap) << " at x " << q;
    }
  }
}

// The same for refraction: clear glass (Fresnel 0) of ior 2 (a = 1) and depth 0.5 over a ramp
// background looks up p - a t n_xy with t = 0.5 T = 0.25 (T = 0.5): the same shift of 0.1 as the
// mirror above, through refraction's own wrap.
TEST(ClosedForm, EachWrapModeOfWhatIsBehind) {
  const int n = 64;
  const Image ramp = red_ramp(n);
  for (const Wrap wrap : {Wrap::Clamp, Wrap::Mirror, Wrap::Repeat}) {
    Scene s = test::one_layer_scene(directional({0, 0, 1}));
    Layer& L = s.layers[0];
    L.controls.images = {ColourSource{"", {0, 0, 0, 0}}, ColourSource{"", {0, 0, 0, 0}}};
    L.refraction.enabled = true;
    L.refraction.ior = 2.0;
    L.refraction.depth = 0.5;
    L.refraction.wrap = wrap;
    L.fresnel.constant = 0.0;
    SceneAssets a = test::assets_for(s, plane_map(n, 0.4, 0.0));
    a.background = ramp;
    const Image out = render_view(s, a, render::View::Composite);
    for (const int u : {2, 20}) {
      const double q = (u + 0.5) / n - 1.0 * 0.25 * 0.4;
      const double expected = wrapped_ramp(q, wrap, n);
      const double got = double(out.at(u, n / 2, 0));
      std::printf("refraction wrap %d: lookup x %+.4f -> red %.4f, expected %.4f\n", int(wrap), q, got, expected);
      EXPECT_NEAR(got, expected, 0.6 / n) << "wrap " << int(wrap) << " at x " << q;
    }
  }
}

// Gloss: roughness g reads mip level g log2(size) of the environment: 0 the texel itself, 1 the
// coarsest level, the mean of a checkerboard (0.5); between, the level whose texels first span
// several squares.
TEST(ClosedForm, GlossReadsTheMipLevelOfItsRoughness) {
  const int n = 64;
  Image checker(n, n, 4, 1.0f, Encoding::Data);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const float c = ((u / 8 + v / 8) % 2) ? 1.0f : 0.0f;
      checker.at(u, v, 0) = checker.at(u, v, 1) = checker.at(u, v, 2) = c;
    }
  for (const double gloss : {0.0, 0.5, 4.0 / 6.0, 1.0}) {
    Scene s = test::one_layer_scene(directional({0, 0, 1}));
    s.blend = BlendSpace::Linear;
    Layer& L = s.layers[0];
    L.controls.images = {ColourSource{"", {0, 0, 0, 0}}, ColourSource{"", {0, 0, 0, 0}}};
    L.reflection.enabled = true;
    L.reflection.offset = 0.0;
    L.reflection.light_follow = 0.0;
    L.reflection.gloss = gloss;
    L.fresnel.constant = 1.0;
    SceneAssets a = test::assets_for(s, plane_map(n, 0.0, 0.0));
    a.environment = checker;
    const Image out = render_view(s, a, render::View::Composite);
    double lo = 1, hi = 0;
    for (int v = 4; v < n - 4; ++v)
      for (int u = 4; u < n - 4; ++u) {
        const double x = srgb_to_linear(out.at(u, v, 0));
        lo = std::min(lo, x), hi = std::max(hi, x);
      }
    std::printf("gloss %.2f: red from %.4f to %.4f\n", gloss, lo, hi);
    // The level read is gloss x log2(64) = 6 gloss: at level 3 (gloss 0.5) a texel is one 8 x 8
    // square and the checker keeps its contrast; from level 4 (gloss 2/3) a texel spans four
    // squares and it is their mean.
    if (gloss <= 0.5) {
      EXPECT_LT(lo, gloss == 0.0 ? 0.01 : 0.2);
      EXPECT_GT(hi, gloss == 0.0 ? 0.99 : 0.8);
    } else {
      EXPECT_NEAR(lo, 0.5, 0.01);
      EXPECT_NEAR(hi, 0.5, 0.01);
    }
  }
}

// Blending: black and white control images at c = 0.5 (a plane with n.l = 0.5) give the encoded
// number 0.5 with blend "encoded" (as paint programs mix) and linear 0.5 — encoded 0.7354 — with
// blend "linear".
TEST(ClosedForm, LinearBlendingMixesLight) {
  for (const BlendSpace blend : {BlendSpace::Encoded, BlendSpace::Linear}) {
    // n.l = 0.5: the light at 60 degrees from a plane facing the viewer.
    Scene s = test::one_layer_scene(directional({std::sqrt(0.75), 0.0, 0.5}));
    s.blend = blend;
    const Image out = render_view(s, test::assets_for(s, plane_map(16, 0.0, 0.0)), render::View::Composite);
    const double expected = blend == BlendSpace::Encoded ? 0.5 : double(linear_to_srgb(0.5f));
    std::printf("blend %s: %.4f, expected %.4f\n", blend == BlendSpace::Encoded ? "encoded" : "linear", double(out.at(8, 8, 0)), expected);
    EXPECT_NEAR(double(out.at(8, 8, 0)), expected, 1e-3);
  }
}

/// A flat layer of full thickness whose displacement map is `disp`, shadowed from the left at
/// elevation e with heights from the displacement alone (s1 = 0.5, no film).
Scene displaced_scene(DisplacementMode mode, double elevation_deg, double quantum) {
  const double e = elevation_deg * M_PI / 180.0;
  Scene s = test::one_layer_scene(directional({-std::cos(e), 0.0, std::sin(e)}));
  Layer& L = s.layers[0];
  L.displacement = "(memory)";
  L.displacement_mode = mode;
  L.shadow.enabled = true;
  L.shadow.normal_scale = 0.0;
  L.shadow.displacement_scale = 0.5;
  L.shadow.thickness_scale = 1.0;
  L.shadow.film = 0.0;
  L.shadow.gain = 10.0;
  L.shadow.quantum = quantum;
  L.shadow.step = 1.0 / 1024;
  return s;
}

Image solid_flat_map(int n) {
  Image m = plane_map(n, 0.0, 0.0);
  for (std::size_t p = 0; p < m.pixel_count(); ++p) m.pixels[p * 4 + 2] = 1.0f;  // full thickness
  return m;
}

// A relative displacement is a sum of jumps, each rounded to the quantum: q(x) = dz floor(x/dz + 1/2).
// One step of Delta Z = 0.8 at u = 32 under a light from the left: the own height right of it
// stands s1 q(0.8) = 0.5 (0.8, 0.75, 1.0) above the height left of it for dz = (0, 0.25, 0.5)
// (heights are integrated from where the light line enters the domain behind the pixel, here the
// right edge: the right part is at 0, the left part below it).
TEST(ClosedForm, RelativeDisplacementJumpsAreRoundedToTheQuantum) {
  const int n = 64;
  Image disp(n, n, 1, 0.25f, Encoding::Data);  // Z = -0.5
  for (int v = 0; v < n; ++v)
    for (int u = n / 2; u < n; ++u) disp.at(u, v) = 0.65f;  // Z = 0.3: a jump of 0.8
  for (const auto& [dz, q] : {std::pair{0.0, 0.8}, std::pair{0.25, 0.75}, std::pair{0.5, 1.0}}) {
    const Scene s = displaced_scene(DisplacementMode::Relative, 45.0, dz);
    SceneAssets a = test::assets_for(s, solid_flat_map(n));
    attach_displacement(a.layers[0].shape, disp, DisplacementMode::Relative);
    const Image h = render_view(s, a, render::View::Height);
    const double left = double(h.at(16, 32, 0)), right = double(h.at(48, 32, 0));
    std::printf("quantum %.2f: height left %.4f, right %.4f: the step %.4f, expected %.4f\n", dz, left, right, right - left, 0.5 * q);
    EXPECT_NEAR(right - left, 0.5 * q, 1e-5);
    EXPECT_NEAR(double(h.at(8, 32, 0)), left, 1e-6) << "flat on each side";
    EXPECT_NEAR(double(h.at(56, 32, 0)), right, 1e-6);
  }
}

// A layer without thickness or film has an empty shell: c_S is 1 without a march, but the height
// view still shows its own heights, the integral of its slopes toward the light, which do not
// depend on the shell (the same as a shell 1e-9 thick; a dome's rise near its lit side).
TEST(ClosedForm, AnEmptyShellsHeightsAreStillTheIntegralOfItsSlopes) {
  const Scene base = test::one_layer_scene(directional({-0.8, 0.2, 0.5}));
  const SceneAssets a = test::assets_for(base, data::rasterise_shape(data::sphere(0.4), 64, 64, {0.5, 0.5}, 1));
  auto heights = [&](double thickness) {
    Scene s = base;
    s.layers[0].shadow.enabled = true;
    s.layers[0].shadow.film = 0.0;
    s.layers[0].shadow.thickness_scale = thickness;
    s.layers[0].shadow.step = 1.0 / 128;
    return std::pair{render_view(s, a, render::View::Height), render_view(s, a, render::View::Shadow)};
  };
  const auto [empty, empty_cs] = heights(0.0);
  const auto [thin, thin_cs] = heights(1e-9);
  double worst = 0, highest = 0, darkest = 1;
  for (int v = 0; v < 64; ++v)
    for (int u = 0; u < 64; ++u) {
      worst = std::max(worst, std::abs(double(empty.at(u, v, 0)) - double(thin.at(u, v, 0))));
      highest = std::max(highest, double(empty.at(u, v, 0)));
      darkest = std::min(darkest, double(empty_cs.at(u, v, 0)));
    }
  std::printf("empty shell: highest own height %.4f, largest difference from a shell 1e-9 thick %.2e\n", highest, worst);
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(highest, 0.1) << "the dome rises toward the light";
  EXPECT_EQ(darkest, 1.0) << "nothing in an empty shell shadows";
}

// A solid block of height H = 0.2 and width W = 12 px on a flat ground (absolute displacement),
// lit from the left at elevation e: the ray from a ground pixel at distance d right of the block
// runs inside it from where it meets the block's right face (at height d tan e < H) until it leaves
// through the top or the far face: L = (min(d + W, H / tan e) - d) / cos e; and c_S = 1 / (1 + g L).
TEST(ClosedForm, TheShadowOfASolidBlockIsOneOverOnePlusGainTimesThePathInside) {
  const int n = 128;
  const double H = 0.2, e_deg = 35.0, e = e_deg * M_PI / 180.0, g = 10.0;
  const int u0 = 40, u1 = 52;  // the block's columns
  Image disp(n, n, 1, 0.0f, Encoding::Data);
  for (int v = 0; v < n; ++v)
    for (int u = u0; u < u1; ++u) disp.at(u, v) = float(H);  // s1 (Z + 1) = 0.5 (2 H) = H
  const Scene s = displaced_scene(DisplacementMode::Absolute, e_deg, 0.0);
  SceneAssets a = test::assets_for(s, solid_flat_map(n));
  attach_displacement(a.layers[0].shape, disp, DisplacementMode::Absolute);
  const Image h = render_view(s, a, render::View::Height), cs = render_view(s, a, render::View::Shadow);
  const double W = double(u1 - u0) / n, right = double(u1) / n;
  double worst_l = 0, worst_c = 0;
  for (const int u : {u1 + 2, u1 + 8, u1 + 16, u1 + 24, u1 + 34}) {
    const double d = (u + 0.5) / n - right;
    const double L = std::max(0.0, (std::min(d + W, H / std::tan(e)) - d) / std::cos(e));
    const double got_l = double(h.at(u, n / 2, 2)), got_c = double(cs.at(u, n / 2, 0));
    std::printf("d = %.4f: L %.4f (closed form %.4f), c_S %.4f (1 / (1 + g L) = %.4f)\n", d, got_l, L, got_c, 1 / (1 + g * got_l));
    worst_l = std::max(worst_l, std::abs(got_l - L));
    worst_c = std::max(worst_c, std::abs(got_c - 1.0 / (1.0 + g * got_l)));
  }
  EXPECT_LT(worst_l, 0.003);  // measured 0.0012: the march steps 1/1024 and meets the faces at texel edges
  EXPECT_LT(worst_c, 1e-5);
}

// The back surface: "parallel" puts it s2 T below the front, "mirror" at -k front - s2 T (a
// flattened mirror of the front; scene.h). A block of height H = 0.2 with thickness s2 T = 0.05: a ray from the ground at distance
// d crosses the block's columns over horizontal distances s in [d, d + W] at heights s tan e; it is
// inside where the height lies between the back and the front, so
// L = max(0, min(d + W, H / tan e) - max(d, lo / tan e)) / cos e with lo = H - s2 T (parallel) or
// lo = -k H - s2 T < 0 (mirror: every height from the ground up). A mirrored back makes a shell
// without any thickness or film too (s2 = 0, tf = 0: lo = -k H), which casts the same.
TEST(ClosedForm, TheParallelAndTheMirroredBackSide) {
  const int n = 128;
  const double H = 0.2, e_deg = 35.0, e = e_deg * M_PI / 180.0, T = 0.25, s2 = 0.2, k = 0.1;
  const int u0 = 40, u1 = 52;
  Image disp(n, n, 1, 0.0f, Encoding::Data);
  for (int v = 0; v < n; ++v)
    for (int u = u0; u < u1; ++u) disp.at(u, v) = float(H);
  Image map = plane_map(n, 0.0, 0.0);
  for (std::size_t p = 0; p < map.pixel_count(); ++p) map.pixels[p * 4 + 2] = float(T);
  const double W = double(u1 - u0) / n, right = double(u1) / n;
  for (const auto& [back, scale] : {std::pair{BackSide::Parallel, s2}, std::pair{BackSide::Mirror, s2}, std::pair{BackSide::Mirror, 0.0}}) {
    Scene s = displaced_scene(DisplacementMode::Absolute, e_deg, 0.0);
    ASSERT_EQ(s.layers[0].shadow.film, 0.0);
    s.layers[0].shadow.thickness_scale = scale;
    s.layers[0].shadow.back = back;
    s.layers[0].shadow.back_mirror = k;
    SceneAssets a = test::assets_for(s, map);
    attach_displacement(a.layers[0].shape, disp, DisplacementMode::Absolute);
    const Image h = render_view(s, a, render::View::Height);
    const double lo = back == BackSide::Parallel ? H - s2 * T : -k * H;
    double worst = 0;
    for (const int u : {u1 + 2, u1 + 8, u1 + 16, u1 + 24}) {
      const double d = (u + 0.5) / n - right;
      const double L = std::max(0.0, std::min(d + W, H / std::tan(e)) - std::max(d, lo / std::tan(e))) / std::cos(e);
      const double got = double(h.at(u, n / 2, 2));
      std::printf("%s back, s2 %.1f, d = %.4f: L %.4f, closed form %.4f\n", back == BackSide::Parallel ? "parallel" : "mirrored", scale, d,
                  got, L);
      worst = std::max(worst, std::abs(got - L));
    }
    EXPECT_LT(worst, 0.003) << (back == BackSide::Parallel ? "parallel" : "mirrored") << " back, s2 " << scale;
  }
}

// The thickness lift (shadow.thickness_lift s3): a painted map of flat normals and no
// displacement, its thickness T = 0.8 on a block of columns and 0.1 around it. With s3 = s2 the
// heights are s3 T and the back s3 T - s2 T = 0: a solid block of height 0.2 on a slab of 0.025.
// The ray from the slab at distance d rises from 0.025 and is inside the block while below 0.2:
// L = (min(d + W, (0.2 - 0.025) / tan e) - d) / cos e. Without the lift the same map casts nothing.
TEST(ClosedForm, TheThicknessLiftStandsABodyOnAFlatBack) {
  const int n = 128;
  const double e_deg = 35.0, e = e_deg * M_PI / 180.0, s3 = 0.25, Hb = s3 * 0.8, Hg = s3 * 0.1;
  const int u0 = 40, u1 = 52;
  Image map = plane_map(n, 0.0, 0.0);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) map.at(u, v, 2) = (u >= u0 && u < u1) ? 0.8f : 0.1f;
  const double W = double(u1 - u0) / n, right = double(u1) / n;
  for (const double lift : {0.0, s3}) {
    Scene s = test::one_layer_scene(directional({-std::cos(e), 0.0, std::sin(e)}));
    Layer& L = s.layers[0];
    L.shadow.enabled = true;
    L.shadow.film = 0.0;
    L.shadow.thickness_scale = s3;
    L.shadow.thickness_lift = lift;
    L.shadow.step = 1.0 / 1024;
    const Image h = render_view(s, test::assets_for(s, map), render::View::Height);
    double worst = 0;
    for (const int u : {u1 + 2, u1 + 8, u1 + 16, u1 + 24}) {
      const double d = (u + 0.5) / n - right;
      const double expected = lift == 0.0 ? 0.0 : std::max(0.0, (std::min(d + W, (Hb - Hg) / std::tan(e)) - d) / std::cos(e));
      const double got = double(h.at(u, n / 2, 2));
      std::printf("lift %.2f, d = %.4f: L %.4f, closed form %.4f (own height %.4f)\n", lift, d, got, expected, double(h.at(u, n / 2, 0)));
      worst = std::max(worst, std::abs(got - expected));
    }
    EXPECT_LT(worst, 0.003) << "lift " << lift;
  }
}

}  // namespace
}  // namespace mock3d
