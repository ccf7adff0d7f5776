// Synthetic capture photos (data/photos.h) against truths computed here, independently of the
// implementation: the analytic sphere's normals and area, the shading formula through the sRGB
// or gamma response, cast shadows where geometry puts them (and nowhere on a convex shape),
// the key colour behind the subject and seeded, bit-exact noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "mock3d/core/colour.h"
#include "mock3d/core/error.h"
#include "mock3d/data/photos.h"

namespace mock3d {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kN = 256;  // subjects are kN x kN, centred: the centre is at pixel coordinates (128, 128)

/// Pixel (u, v) centre in the subject's centred frame, in pixels, y up.
glm::dvec3 centre_offset(int u, int v) {
  return {u + 0.5 - 0.5 * kN, 0.5 * kN - v - 0.5, 0};
}

/// A light `elevation` degrees above the image plane, from azimuth (ax, ay).
data::PhotoLight light_at(double elevation, double ax, double ay, std::array<double, 3> colour) {
  const double e = elevation * kPi / 180;
  return {{std::cos(e) * ax, std::cos(e) * ay, std::sin(e)}, colour};
}

/// A shot with no noise and no inter-reflection: every pixel is the formula.
data::Shot exact_shot(std::vector<data::PhotoLight> lights) {
  data::Shot shot;
  shot.lights = std::move(lights);
  shot.camera.noise = 0;
  shot.interreflection = 0;
  return shot;
}

/// albedo 1 * (ambient + sum colour * max(0, n . l)) for the true normal n, per channel.
std::array<double, 3> formula(const glm::dvec3& n, const data::Shot& shot) {
  std::array<double, 3> e{shot.ambient, shot.ambient, shot.ambient};
  for (const data::PhotoLight& l : shot.lights) {
    const double c = std::max(0.0, glm::dot(n, glm::normalize(l.direction)));
    for (std::size_t k = 0; k < 3; ++k) e[k] += l.colour[k] * c;
  }
  return e;
}

/// The analytic sphere normal at the centre of pixel (u, v) (radius in pixels).
glm::dvec3 sphere_normal(int u, int v, double radius_px) {
  const glm::dvec3 p = centre_offset(u, v) / radius_px;
  return {p.x, p.y, std::sqrt(std::max(0.0, 1 - p.x * p.x - p.y * p.y))};
}

bool same_pixel(const Image& a, const Image& b, int u, int v) {
  return a.at(u, v, 0) == b.at(u, v, 0) && a.at(u, v, 1) == b.at(u, v, 1) && a.at(u, v, 2) == b.at(u, v, 2);
}

TEST(PhotoSubjects, MasksHaveTheTrueAreaAndNormalsAreUnitWhereverTheyCount) {
  const double radius = 0.4 * kN, ring = 0.28 * kN, tube = 0.13 * kN;
  const data::PhotoSubject sphere = data::sphere_subject(kN);
  const data::PhotoSubject torus = data::torus_subject(kN);
  const struct {
    const data::PhotoSubject* s;
    double area;
    const char* name;
  } cases[] = {{&sphere, kPi * radius * radius, "sphere"}, {&torus, 4 * kPi * ring * tube, "torus"}};
  for (const auto& c : cases) {
    ASSERT_EQ(c.s->width, kN);
    ASSERT_EQ(c.s->height, kN);
    double area = 0;
    for (int v = 0; v < kN; ++v)
      for (int u = 0; u < kN; ++u) {
        const float m = c.s->mask.at(u, v);
        area += double(m);
        const glm::dvec3 n(c.s->normal.at(u, v, 0), c.s->normal.at(u, v, 1), c.s->normal.at(u, v, 2));
        ASSERT_NEAR(glm::length(n), 1.0, 1e-5) << c.name << " at " << u << "," << v;
        if (m == 0) {
          ASSERT_EQ(n.z, 1.0) << c.name << ": (0, 0, 1) outside, at " << u << "," << v;
          ASSERT_EQ(c.s->height_map.at(u, v), 0.0f) << c.name << ": height 0 outside, at " << u << "," << v;
        }
      }
    EXPECT_NEAR(area / c.area, 1.0, 0.002) << c.name << ": mask area " << area << " px, pi R^2 is " << c.area;
  }
  // The sphere's height is the true one: sqrt(R^2 - rho^2) at the centre, in scene units.
  EXPECT_NEAR(sphere.height_map.at(kN / 2, kN / 2), std::sqrt(0.16 - 2 * std::pow(0.5 / kN, 2)), 1e-6);
  // subject_from_maps normalises, clamps the coverage and leaves non-finite pixels off.
  Image normal(2, 1, 3, 0.0f), height(2, 1, 1, 0.25f), coverage(2, 1, 1, 2.0f);
  normal.at(0, 0, 2) = 2.0f;
  normal.at(1, 0, 0) = NAN;
  const data::PhotoSubject maps = data::subject_from_maps(normal, height, coverage);
  EXPECT_EQ(maps.mask.at(0, 0), 1.0f);
  EXPECT_EQ(maps.normal.at(0, 0, 2), 1.0f);
  EXPECT_EQ(maps.height_map.at(0, 0), 0.25f);
  EXPECT_EQ(maps.mask.at(1, 0), 0.0f);
  EXPECT_THROW(data::subject_from_maps(normal, Image(3, 1, 1), coverage), Error);
}

TEST(PhotoShading, ShadowFreeSpherePixelsAreTheFormulaThroughTheResponse) {
  const double radius_px = 0.4 * kN;
  const data::PhotoSubject sphere = data::sphere_subject(kN);
  // sRGB, 8 bits, a red and a white light: within half a level of the encoded formula.
  data::Shot shot = exact_shot({light_at(45, 1, 0, {0.5, 0, 0}), light_at(60, -0.6, 0.8, {0.3, 0.3, 0.3})});
  const Image srgb = data::photograph(sphere, shot);
  EXPECT_EQ(srgb.encoding, Encoding::SRGB);
  ASSERT_EQ(srgb.channels, 3);
  // Gamma 2.2, float, with exposure and white balance: the same formula, scaled, to 1e-5.
  data::Shot gamma = shot;
  gamma.camera.gamma = 2.2;
  gamma.camera.bits = 0;
  gamma.camera.exposure = 1.5;
  gamma.camera.white_balance = {1.0, 0.8, 1.2};
  const Image gam = data::photograph(sphere, gamma);
  int checked = 0;
  for (int v = 0; v < kN; ++v)
    for (int u = 0; u < kN; ++u) {
      if (glm::length(centre_offset(u, v)) > radius_px - 1.5) continue;  // away from the rim
      const std::array<double, 3> e = formula(sphere_normal(u, v, radius_px), shot);
      for (int c = 0; c < 3; ++c) {
        const float expected = linear_to_srgb(float(std::min(e[std::size_t(c)], 1.0)));
        ASSERT_NEAR(srgb.at(u, v, c), expected, 0.5 / 255 + 2e-4) << "sRGB pixel " << u << "," << v << " channel " << c;
        const double scaled = std::min(1.0, e[std::size_t(c)] * 1.5 * gamma.camera.white_balance[std::size_t(c)]);
        ASSERT_NEAR(gam.at(u, v, c), std::pow(scaled, 1 / 2.2), 2e-4)
            << "gamma pixel " << u << "," << v << " channel " << c;
      }
      ++checked;
    }
  EXPECT_GT(checked, 30000);
  // 8 bits: every sample is k / 255.
  for (float x : srgb.pixels) ASSERT_EQ(std::round(x * 255.0f) / 255.0f, x);
}

TEST(PhotoShading, SetUpsPointTheirLightsAndReachAboutPointEightFive) {
  const data::Shot rg = data::red_green_shot(30);
  ASSERT_EQ(rg.lights.size(), 2u);
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  EXPECT_NEAR(glm::length(rg.lights[0].direction - glm::dvec3(c, 0, s)), 0, 1e-12) << "red from the right";
  EXPECT_NEAR(glm::length(rg.lights[1].direction - glm::dvec3(0, c, s)), 0, 1e-12) << "green from the top";
  EXPECT_EQ(rg.lights[0].colour[1], 0.0);
  EXPECT_EQ(rg.lights[1].colour[0], 0.0);
  EXPECT_NEAR(rg.ambient + rg.lights[0].colour[0], 0.85, 1e-9);
  const std::vector<data::Shot> four = data::four_light_shots(45);
  ASSERT_EQ(four.size(), 4u);
  const double axes[4][2] = {{-1, 0}, {1, 0}, {0, 1}, {0, -1}};  // left, right, top, bottom
  for (std::size_t i = 0; i < 4; ++i) {
    const glm::dvec3 d = four[i].lights.at(0).direction;
    EXPECT_NEAR(d.x, axes[i][0] * std::sqrt(0.5), 1e-12) << "shot " << i;
    EXPECT_NEAR(d.y, axes[i][1] * std::sqrt(0.5), 1e-12) << "shot " << i;
    EXPECT_NEAR(four[i].ambient + four[i].lights[0].colour[1], 0.85, 1e-9);
  }
  // The brightest red on the sphere under the default red/green shot: about 0.85, not clipped.
  const data::PhotoSubject sphere = data::sphere_subject(128);
  const Image photo = data::photograph(sphere, data::red_green_shot(45));
  float brightest = 0;
  for (std::size_t p = 0; p < photo.pixel_count(); ++p)
    if (sphere.mask.pixels[p] == 1) brightest = std::max(brightest, srgb_to_linear(photo.pixels[p * 3]));
  EXPECT_NEAR(brightest, 0.85, 0.03);
  EXPECT_THROW(data::red_green_shot(0), Error);
  data::Shot bad = rg;
  bad.camera.bits = 40;
  EXPECT_THROW(data::photograph(data::sphere_subject(8), bad), Error);
}

/// The true height of a torus lying in the image plane (centred frame, scene units).
double torus_height(double x, double y, double ring, double tube) {
  const double d = std::hypot(x, y) - ring;
  return std::sqrt(std::max(0.0, tube * tube - d * d));
}

/// The ray's clearance over the exact torus: min over the march of (ray height - true height),
/// in pixels, from the centre of pixel (u, v) toward the light, in quarter-pixel steps.
double torus_clearance_px(int u, int v, const glm::dvec3& l, double ring, double tube) {
  const glm::dvec3 p0 = centre_offset(u, v) / double(kN);  // scene units, centred
  const double horizontal = std::hypot(l.x, l.y), step = 0.25 / kN;
  const double h0 = torus_height(p0.x, p0.y, ring, tube);
  double clearance = 1e9;
  for (double t = 0.5 / kN; t < 1.5; t += step) {
    const double x = p0.x + t * l.x / horizontal, y = p0.y + t * l.y / horizontal, z = h0 + t * l.z / horizontal;
    if (std::fabs(x) > 0.5 || std::fabs(y) > 0.5 || z > tube) break;
    clearance = std::min(clearance, (z - torus_height(x, y, ring, tube)) * kN);
  }
  return clearance;
}

struct ShadowCount {
  int shadowed = 0, far_inner = 0;  // pixels in cast shadow; of them, on the inner side of the far (left) half
  int wrong = 0;                    // disagreements with the exact geometry (outside its ambiguous band)
};

/// Photographs the torus under one light, with and without cast shadows (float camera, so that
/// any blocked light shows), and holds each lit pixel against the exact geometry: blocked by
/// more than 2 px -> in shadow (the ambient only); clear to within 0.25 px -> lit as without shadows.
ShadowCount torus_shadows(double ring, double tube, const data::PhotoLight& light) {
  const data::PhotoSubject torus = data::torus_subject(kN, ring, tube);
  data::Shot shot = exact_shot({light});
  shot.camera.bits = 0;
  const Image shadowed = data::photograph(torus, shot);
  shot.cast_shadows = false;
  const Image unshadowed = data::photograph(torus, shot);
  const glm::dvec3 l = glm::normalize(light.direction);
  ShadowCount out;
  for (int v = 0; v < kN; ++v)
    for (int u = 0; u < kN; ++u) {
      if (torus.mask.at(u, v) < 1) continue;
      const glm::dvec3 n(torus.normal.at(u, v, 0), torus.normal.at(u, v, 1), torus.normal.at(u, v, 2));
      // Without cast shadows, the formula everywhere.
      EXPECT_NEAR(unshadowed.at(u, v, 0), linear_to_srgb(float(formula(n, shot)[0])), 2e-4) << u << "," << v;
      if (glm::dot(n, l) <= 0) continue;
      const bool in_shadow = !same_pixel(shadowed, unshadowed, u, v);
      if (in_shadow) {
        ++out.shadowed;
        const glm::dvec3 p = centre_offset(u, v);
        out.far_inner += p.x < 0 && glm::length(p) < ring * kN;
        EXPECT_NEAR(shadowed.at(u, v, 0), linear_to_srgb(float(shot.ambient)), 2e-4)
            << "ambient only, " << u << "," << v;
      }
      const double c = torus_clearance_px(u, v, l, ring, tube);
      if ((c < -2 && !in_shadow) || (c > -0.25 && in_shadow)) {
        ++out.wrong;
        if (out.wrong <= 5)
          ADD_FAILURE() << "pixel " << u << "," << v << ": clearance " << c << " px, shadowed " << in_shadow;
      }
    }
  return out;
}

TEST(PhotoShading, InterReflectionOnlyAddsAndMostWhereTheSurfaceFacesAway) {
  const data::PhotoSubject torus = data::torus_subject(128);
  data::Shot shot = exact_shot({light_at(45, 1, 0, {0.8, 0.8, 0.8})});
  shot.camera.gamma = 1;  // linear, float: the radiance itself
  shot.camera.bits = 0;
  const Image direct = data::photograph(torus, shot);
  shot.interreflection = 0.2;
  const Image bounced = data::photograph(torus, shot);
  const float brightest = *std::max_element(direct.pixels.begin(), direct.pixels.end());
  int raised = 0, steep = 0;
  for (int v = 0; v < 128; ++v)
    for (int u = 0; u < 128; ++u) {
      if (torus.mask.at(u, v) < 1) continue;
      const double away = 1 - double(torus.normal.at(u, v, 2)), gain = double(bounced.at(u, v, 0) - direct.at(u, v, 0));
      // Received: 0.2 * (1 - n_z) * a mean of the light leaving the neighbourhood, at most the brightest.
      ASSERT_GE(gain, -1e-6) << u << "," << v;
      ASSERT_LE(gain, 0.2 * away * double(brightest) + 1e-5) << u << "," << v;
      steep += away > 0.5;
      raised += away > 0.5 && gain > 1e-3;
    }
  EXPECT_GT(steep, 100);
  EXPECT_EQ(raised, steep) << "steep pixels that received no light from their neighbours";
}

TEST(PhotoShadows, CastShadowsAreWhereTheGeometryPutsThemAndTheSphereHasNone) {
  const data::PhotoLight low = light_at(20, 1, 0, {0.84, 0.84, 0.84});  // from the right
  // A torus with a small hole (ring 0.25, tube 0.15): its near half shadows the far half's inner side.
  const ShadowCount fat = torus_shadows(0.25, 0.15, low);
  // The default torus (hole radius 0.15, tube 0.13): at 20 degrees the rays from the far inner side
  // along the x axis just clear the near tube (by about 5 px); the shadows fall on the grazing inner
  // sides of the top and bottom halves, on both sides of x = 0. At 12 degrees the far inner side is
  // shadowed all along.
  const ShadowCount standard = torus_shadows(0.28, 0.13, low);
  const ShadowCount lower = torus_shadows(0.28, 0.13, light_at(12, 1, 0, {0.84, 0.84, 0.84}));
  std::printf(
      "cast shadows (shadowed / far inner side / wrong): fat torus at 20 deg %d/%d/%d, torus at 20 deg "
      "%d/%d/%d, at 12 deg %d/%d/%d\n",
      fat.shadowed, fat.far_inner, fat.wrong, standard.shadowed, standard.far_inner, standard.wrong, lower.shadowed,
      lower.far_inner, lower.wrong);
  EXPECT_GT(fat.far_inner, 100);
  EXPECT_GT(standard.far_inner, 30);
  EXPECT_GT(lower.far_inner, 300);
  EXPECT_EQ(fat.wrong + standard.wrong + lower.wrong, 0);

  // The sphere is convex: from every direction, with and without cast shadows alike (1 px rim band).
  const data::PhotoSubject sphere = data::sphere_subject(kN);
  for (const auto& l : {light_at(20, 1, 0, {0.84, 0.84, 0.84}), light_at(10, -0.6, -0.8, {0.84, 0.84, 0.84}),
                        light_at(70, 0, 1, {0.84, 0.84, 0.84})}) {
    data::Shot s = exact_shot({l});
    s.camera.bits = 0;  // float: any blocked light shows
    const Image with = data::photograph(sphere, s);
    s.cast_shadows = false;
    const Image without = data::photograph(sphere, s);
    int differing = 0;
    for (int v = 0; v < kN; ++v)
      for (int u = 0; u < kN; ++u)
        if (glm::length(centre_offset(u, v)) < 0.4 * kN - 1 && !same_pixel(with, without, u, v)) ++differing;
    EXPECT_EQ(differing, 0) << "the sphere shadows itself, light (" << l.direction.x << ", " << l.direction.y << ", "
                            << l.direction.z << ")";
  }
}

TEST(PhotoCamera, NoiseIsSeededAndTheBackdropIsTheKeyColour) {
  const data::PhotoSubject sphere = data::sphere_subject(128);
  data::Shot shot = data::red_green_shot(45);
  const Image a = data::photograph(sphere, shot), b = data::photograph(sphere, shot);
  EXPECT_EQ(a.pixels, b.pixels) << "same seed, different photo";
  shot.seed = 2;
  const Image c = data::photograph(sphere, shot);
  EXPECT_NE(a.pixels, c.pixels) << "different seed, same photo";
  // Behind the subject, exactly the key colour (8 bits: rounded to a level), noise or not.
  shot.background = {0.2, 0.6, 0.4};
  const Image keyed = data::photograph(sphere, shot);
  int background = 0;
  for (int v = 0; v < 128; ++v)
    for (int u = 0; u < 128; ++u) {
      if (sphere.mask.at(u, v) > 0) continue;
      ++background;
      for (int c2 = 0; c2 < 3; ++c2) {
        const float key = std::round(float(shot.background[std::size_t(c2)]) * 255.0f) / 255.0f;
        ASSERT_EQ(keyed.at(u, v, c2), key) << "pixel " << u << "," << v << " channel " << c2;
        ASSERT_EQ(a.at(u, v, c2), float(data::Shot{}.background[std::size_t(c2)])) << "default key, " << u << "," << v;
      }
    }
  EXPECT_GT(background, 0.45 * 128 * 128);  // 1 - 0.16 pi of the image
  // The noise has its standard deviation: flat pixels of a flat subject, linear, float camera.
  Image normal(64, 64, 3, 0.0f), height(64, 64, 1, 0.0f), coverage(64, 64, 1, 1.0f);
  for (std::size_t p = 0; p < normal.pixel_count(); ++p) normal.pixels[p * 3 + 2] = 1.0f;
  data::Shot flat = exact_shot({light_at(90, 0, 0, {0.4, 0.4, 0.4})});
  flat.camera.noise = 0.01;
  flat.camera.bits = 0;
  flat.camera.gamma = 1;
  const Image n = data::photograph(data::subject_from_maps(normal, height, coverage), flat);
  double sum = 0, sum2 = 0;
  for (float x : n.pixels) sum += double(x) - 0.41, sum2 += (double(x) - 0.41) * (double(x) - 0.41);
  const double count = double(n.pixels.size()), mean = sum / count;
  EXPECT_NEAR(mean, 0, 0.0005);
  EXPECT_NEAR(std::sqrt(sum2 / count - mean * mean), 0.01, 0.0005);
}

}  // namespace
}  // namespace mock3d
