// Shape-map decoding (SPEC §1): the neutral colour, invariants of the normal reconstruction over
// every 8-bit input, the hard cases of SPEC §12 (|m| > 1, n2 = 0, all-zero and all-flat maps),
// flips, the domain (alpha versus thickness), plain normal maps, displacement and the gradient
// field's sign and bound.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>

#include "core/core_test_util.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/shape_map.h"
#include "mock3d/data/examples.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

// Small checks are plain functions grouped into one test each: every test runs in a process of
// its own, and starting one costs more than these checks.

using test::expect_error;

double norm3(const ShapeMap& s, int u, int v) {
  const double x = s.normal.at(u, v, 0), y = s.normal.at(u, v, 1), z = s.normal.at(u, v, 2);
  return std::sqrt(x * x + y * y + z * z);
}

// A 256 x 256 map holding every 8-bit (R, G) pair, thickness 1: R = u / 255, G = v / 255.
Image every_rg(int channels) {
  Image im(256, 256, channels, 1.0f);
  for (int v = 0; v < 256; ++v)
    for (int u = 0; u < 256; ++u) {
      im.at(u, v, 0) = float(u) / 255.0f;
      im.at(u, v, 1) = float(v) / 255.0f;
    }
  return im;
}

double slope_bound(double n2_min) {
  return std::sqrt(1.0 - n2_min * n2_min) / n2_min;
}

TEST(ShapeMap, Neutral128128255DecodesToUpThroughAn8BitPng) {
  Image im(3, 2, 3, 0.0f);
  for (std::size_t p = 0; p < im.pixel_count(); ++p) {
    im.pixels[p * 3 + 0] = 128.0f / 255.0f;
    im.pixels[p * 3 + 1] = 128.0f / 255.0f;
    im.pixels[p * 3 + 2] = 1.0f;
  }
  const std::string path = test::temp_dir() + "/neutral.png";
  write_image(path, im, {SampleFormat::U8});
  ASSERT_EQ(probe_image(path).bits, 8);
  const ShapeMap s = decode_shape_map(read_image(path, {ImageRole::Data, {}}));
  for (int v = 0; v < s.height; ++v)
    for (int u = 0; u < s.width; ++u) {
      ASSERT_TRUE(s.inside(u, v));
      EXPECT_NEAR(s.normal.at(u, v, 0), 0.0, 1.0 / 127) << "pixel (" << u << ", " << v << ")";
      EXPECT_NEAR(s.normal.at(u, v, 1), 0.0, 1.0 / 127) << "pixel (" << u << ", " << v << ")";
      EXPECT_NEAR(s.normal.at(u, v, 2), 1.0, 1.0 / 127) << "pixel (" << u << ", " << v << ")";
      EXPECT_FLOAT_EQ(s.thickness.at(u, v), 1.0f);
    }
}

TEST(ShapeMap, PartialCoverageDoesNotBendNormalsThroughAPng) {
  // A silhouette pixel: facing right (R = 0.95), a quarter covered. Alpha must not scale R, G, B.
  Image im(1, 1, 4, 0.0f);
  im.pixels = {0.95f, 0.5f, 0.6f, 0.25f};
  const std::string path = test::temp_dir() + "/edge.png";
  write_image(path, im);
  const ShapeMap s = decode_shape_map(read_image(path, {ImageRole::Data, {}}));
  EXPECT_NEAR(s.normal.at(0, 0, 0), 0.9, 1e-4);
  EXPECT_NEAR(s.normal.at(0, 0, 1), 0.0, 1e-4);
  EXPECT_NEAR(s.thickness.at(0, 0), 0.6, 1e-4);
  EXPECT_NEAR(s.coverage.at(0, 0), 0.25, 1e-4);
}

TEST(ShapeMap, EveryEightBitInputGivesAUnitNormalAboveTheFloor) {
  // Includes the corners where n0^2 + n1^2 = 2 > 1 with quality 1 (SPEC §12).
  const Image im = every_rg(3);
  for (double quality : {1.0, 0.7, 0.05})
    for (double n2_min : {0.05, 0.3, 0.9}) {
      ShapeMapOptions o;
      o.quality = quality;
      o.n2_min = n2_min;
      const ShapeMap s = decode_shape_map(im, o);
      ASSERT_TRUE(all_finite(s.normal));
      const Image g = gradient_field(s);
      ASSERT_TRUE(all_finite(g));
      for (int v = 0; v < 256; ++v)
        for (int u = 0; u < 256; ++u) {
          ASSERT_NEAR(norm3(s, u, v), 1.0, 1e-6)
              << "pixel (" << u << ", " << v << ") s=" << quality << " n2min=" << n2_min;
          ASSERT_GE(s.normal.at(u, v, 2), n2_min - 1e-6) << "pixel (" << u << ", " << v << ")";
          ASSERT_LE(std::hypot(g.at(u, v, 0), g.at(u, v, 1)), slope_bound(n2_min) * (1 + 1e-5))
              << "pixel (" << u << ", " << v << ")";
        }
    }
}

TEST(ShapeMap, InRangeNormalsAreReproducedAndQualityScalesTheirTilt) {
  const Image im = every_rg(3);
  ShapeMapOptions half;
  half.quality = 0.5;
  const ShapeMap full = decode_shape_map(im), scaled = decode_shape_map(im, half);
  for (int v = 0; v < 256; v += 5)
    for (int u = 0; u < 256; u += 5) {
      const double n0 = 2.0 * u / 255 - 1, n1 = 2.0 * v / 255 - 1;
      if (n0 * n0 + n1 * n1 > 1.0 - 0.05 * 0.05) continue;  // clamped, tested above
      EXPECT_NEAR(full.normal.at(u, v, 0), n0, 1e-6);
      EXPECT_NEAR(full.normal.at(u, v, 1), n1, 1e-6);
      EXPECT_NEAR(scaled.normal.at(u, v, 0), 0.5 * n0, 1e-6);
      EXPECT_NEAR(scaled.normal.at(u, v, 1), 0.5 * n1, 1e-6);
    }
}

void out_of_range_tilt_keeps_its_direction() {
  Image im(1, 1, 3, 1.0f);  // (R, G) = (1, 1): m = (1, 1), |m| = sqrt 2
  const ShapeMap s = decode_shape_map(im);
  EXPECT_NEAR(s.normal.at(0, 0, 0), s.normal.at(0, 0, 1), 1e-7);
  EXPECT_GT(s.normal.at(0, 0, 0), 0.0f);
  EXPECT_NEAR(s.normal.at(0, 0, 2), 0.05, 1e-6);
}

void silhouette_normals_with_n2_zero_stay_finite_at_the_floor() {
  // n = (cos a, sin a, 0) everywhere: with alpha the pixels are inside, n_z is floored at n2_min.
  Image im(16, 1, 4, 0.0f);
  for (int u = 0; u < 16; ++u) {
    const double a = 2 * M_PI * u / 16;
    im.at(u, 0, 0) = float(0.5 * (std::cos(a) + 1));
    im.at(u, 0, 1) = float(0.5 * (std::sin(a) + 1));
    im.at(u, 0, 2) = 0.0f;  // no thickness
    im.at(u, 0, 3) = 1.0f;
  }
  const ShapeMap s = decode_shape_map(im);
  const Image g = gradient_field(s);
  for (int u = 0; u < 16; ++u) {
    ASSERT_TRUE(s.inside(u, 0));
    EXPECT_NEAR(s.normal.at(u, 0, 2), 0.05, 1e-6);
    EXPECT_NEAR(norm3(s, u, 0), 1.0, 1e-6);
    EXPECT_NEAR(std::hypot(g.at(u, 0, 0), g.at(u, 0, 1)), slope_bound(0.05), 1e-3 * slope_bound(0.05));
    EXPECT_EQ(s.thickness.at(u, 0), 0.0f);
  }
  // The same without alpha: T = 0 is outside the domain.
  const ShapeMap rgb = decode_shape_map(extract_channels(im, 0, 3));
  for (int u = 0; u < 16; ++u) EXPECT_FALSE(rgb.inside(u, 0));
}

TEST(ShapeMap, TiltsBeyondTheFloorKeepTheirDirection) {
  {
    SCOPED_TRACE("out_of_range_tilt_keeps_its_direction");
    out_of_range_tilt_keeps_its_direction();
  }
  {
    SCOPED_TRACE("silhouette_normals_with_n2_zero_stay_finite_at_the_floor");
    silhouette_normals_with_n2_zero_stay_finite_at_the_floor();
  }
}

void all_zero_map_is_empty_and_flat() {
  for (int channels : {3, 4}) {
    const ShapeMap s = decode_shape_map(Image(7, 5, channels, 0.0f));
    const Image g = gradient_field(s);
    for (int v = 0; v < 5; ++v)
      for (int u = 0; u < 7; ++u) {
        EXPECT_FALSE(s.inside(u, v));
        EXPECT_EQ(s.normal.at(u, v, 2), 1.0f);
        EXPECT_EQ(s.thickness.at(u, v), 0.0f);
        EXPECT_EQ(g.at(u, v, 0), 0.0f);
        EXPECT_EQ(g.at(u, v, 1), 0.0f);
      }
  }
}

void all_flat_map_is_inside_with_up_normals_and_no_slope() {
  Image im(9, 4, 3, 0.5f);
  for (std::size_t p = 0; p < im.pixel_count(); ++p) im.pixels[p * 3 + 2] = 0.75f;
  const ShapeMap s = decode_shape_map(im);
  const Image g = gradient_field(s);
  for (int v = 0; v < 4; ++v)
    for (int u = 0; u < 9; ++u) {
      EXPECT_TRUE(s.inside(u, v));
      EXPECT_EQ(s.normal.at(u, v, 0), 0.0f);
      EXPECT_EQ(s.normal.at(u, v, 1), 0.0f);
      EXPECT_EQ(s.normal.at(u, v, 2), 1.0f);
      EXPECT_EQ(s.thickness.at(u, v), 0.75f);
      EXPECT_EQ(g.at(u, v, 0), 0.0f);
      EXPECT_EQ(g.at(u, v, 1), 0.0f);
    }
}

void tiny_and_thin_images_decode() {
  for (auto [w, h] : {std::pair{1, 1}, {1, 9}, {9, 1}}) {
    const ShapeMap s = decode_shape_map(Image(w, h, 3, 0.6f));
    EXPECT_EQ(s.width, w);
    EXPECT_EQ(s.height, h);
    EXPECT_TRUE(all_finite(s.normal));
  }
}

TEST(ShapeMap, DegenerateMapsDecodeFinite) {
  {
    SCOPED_TRACE("all_zero_map_is_empty_and_flat");
    all_zero_map_is_empty_and_flat();
  }
  {
    SCOPED_TRACE("all_flat_map_is_inside_with_up_normals_and_no_slope");
    all_flat_map_is_inside_with_up_normals_and_no_slope();
  }
  {
    SCOPED_TRACE("tiny_and_thin_images_decode");
    tiny_and_thin_images_decode();
  }
}

TEST(ShapeMap, FlipsNegateOneAxisEach) {
  const Image im = every_rg(3);
  ShapeMapOptions fx, fy, both;
  fx.flip_x = true;
  fy.flip_y = true;
  both.flip_x = both.flip_y = true;
  const ShapeMap s = decode_shape_map(im), sx = decode_shape_map(im, fx), sy = decode_shape_map(im, fy),
                 sxy = decode_shape_map(im, both);
  for (int v = 0; v < 256; v += 3)
    for (int u = 0; u < 256; u += 3) {
      ASSERT_EQ(sx.normal.at(u, v, 0), -s.normal.at(u, v, 0));
      ASSERT_EQ(sx.normal.at(u, v, 1), s.normal.at(u, v, 1));
      ASSERT_EQ(sy.normal.at(u, v, 0), s.normal.at(u, v, 0));
      ASSERT_EQ(sy.normal.at(u, v, 1), -s.normal.at(u, v, 1));
      ASSERT_EQ(sxy.normal.at(u, v, 0), -s.normal.at(u, v, 0));
      ASSERT_EQ(sxy.normal.at(u, v, 1), -s.normal.at(u, v, 1));
      ASSERT_EQ(sxy.normal.at(u, v, 2), s.normal.at(u, v, 2));
    }
}

TEST(ShapeMap, DomainIsAlphaWhereThereIsAlphaElseThickness) {
  Image rgba(4, 1, 4, 0.5f);
  // (T, alpha): (0.8, 0) outside; (0, 1) inside with T = 0; (0.3, 0.25) partly covered; (0.6, 1).
  const float t[4] = {0.8f, 0.0f, 0.3f, 0.6f}, a[4] = {0.0f, 1.0f, 0.25f, 1.0f};
  for (int u = 0; u < 4; ++u) {
    rgba.at(u, 0, 2) = t[u];
    rgba.at(u, 0, 3) = a[u];
  }
  const ShapeMap s = decode_shape_map(rgba);
  EXPECT_FALSE(s.inside(0, 0));
  EXPECT_EQ(s.thickness.at(0, 0), 0.0f) << "outside D the thickness is 0";
  EXPECT_TRUE(s.inside(1, 0));
  EXPECT_EQ(s.thickness.at(1, 0), 0.0f);
  EXPECT_FLOAT_EQ(s.coverage.at(2, 0), 0.25f);
  EXPECT_FLOAT_EQ(s.thickness.at(2, 0), 0.3f);
  EXPECT_FLOAT_EQ(s.coverage.at(3, 0), 1.0f);

  const ShapeMap rgb = decode_shape_map(extract_channels(rgba, 0, 3));
  for (int u = 0; u < 4; ++u) {
    EXPECT_EQ(rgb.inside(u, 0), t[u] > 0.0f) << "pixel " << u;
    if (t[u] > 0.0f) {
      EXPECT_EQ(rgb.coverage.at(u, 0), 1.0f) << "without alpha coverage is 0 or 1";
    }
  }
}

// A plain normal map of a sphere: blue holds n_z, raw or as 0.5 (n_z + 1); flat outside.
Image plain_normal_map(bool encoded_blue) {
  const int n = 64;
  Image im(n, n, 3, 0.5f);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const double x = (u + 0.5) / n - 0.5, y = 0.5 - (v + 0.5) / n, r = 0.4;
      const double rho2 = (x * x + y * y) / (r * r);
      double nx = 0, ny = 0, nz = 1;
      if (rho2 < 1) {
        nx = x / r;
        ny = y / r;
        nz = std::sqrt(1 - rho2);
      }
      im.at(u, v, 0) = float(0.5 * (nx + 1));
      im.at(u, v, 1) = float(0.5 * (ny + 1));
      im.at(u, v, 2) = float(encoded_blue ? 0.5 * (nz + 1) : nz);
    }
  return im;
}

void plain_normal_maps_take_thickness_from_blue_in_both_modes() {
  for (bool encoded : {false, true}) {
    ShapeMapOptions o;
    o.blue = encoded ? BlueChannel::NormalZEncoded : BlueChannel::NormalZ;
    const Image im = plain_normal_map(encoded);
    const ShapeMap s = decode_shape_map(im, o);
    for (int v = 0; v < s.height; ++v)
      for (int u = 0; u < s.width; ++u) {
        const float nz = s.normal.at(u, v, 2);
        if (nz <= 0.06f) continue;  // at the floor n_z is no longer the painted one
        ASSERT_NEAR(s.thickness.at(u, v), nz, 1e-5)
            << "T = n2 at pixel (" << u << ", " << v << "), encoded " << encoded;
      }
  }
}

void encoded_blue_below_half_is_outside() {
  Image im(2, 1, 3, 0.5f);
  im.at(0, 0, 2) = 0.5f;  // n2 = 0
  im.at(1, 0, 2) = 0.2f;  // n2 < 0: a back-facing normal, not in D
  ShapeMapOptions o;
  o.blue = BlueChannel::NormalZEncoded;
  const ShapeMap s = decode_shape_map(im, o);
  EXPECT_FALSE(s.inside(0, 0));
  EXPECT_FALSE(s.inside(1, 0));
}

TEST(ShapeMap, PlainNormalMaps) {
  {
    SCOPED_TRACE("plain_normal_maps_take_thickness_from_blue_in_both_modes");
    plain_normal_maps_take_thickness_from_blue_in_both_modes();
  }
  {
    SCOPED_TRACE("encoded_blue_below_half_is_outside");
    encoded_blue_below_half_is_outside();
  }
}

TEST(ShapeMap, NonFinitePixelsAreOutsideAndCounted) {
  Image im(5, 3, 4, 0.5f);
  im.at(3, 1, 0) = std::nanf("");
  im.at(1, 2, 2) = INFINITY;
  im.at(4, 2, 3) = -INFINITY;
  const ShapeMap s = decode_shape_map(im);
  EXPECT_EQ(s.nonfinite_pixels, 3u);
  EXPECT_EQ(s.first_nonfinite_u, 3);
  EXPECT_EQ(s.first_nonfinite_v, 1);
  EXPECT_FALSE(s.inside(3, 1));
  EXPECT_FALSE(s.inside(1, 2));
  EXPECT_FALSE(s.inside(4, 2));
  EXPECT_TRUE(s.inside(0, 0));
  EXPECT_TRUE(all_finite(s.normal));
  EXPECT_TRUE(all_finite(s.thickness));
  EXPECT_TRUE(all_finite(s.coverage));
  EXPECT_TRUE(all_finite(gradient_field(s)));
}

TEST(ShapeMap, BadInputAndOptionsAreErrors) {
  expect_error([] { decode_shape_map(Image(), {}, "m.png"); }, {"m.png", "empty"});
  expect_error([] { decode_shape_map(Image(2, 2, 2, 0.5f), {}, "m.png"); }, {"m.png", "2 channel"});
  ShapeMapOptions o;
  o.quality = 0.0;
  expect_error([&] { decode_shape_map(Image(2, 2, 3, 0.5f), o, "m.png"); }, {"m.png", "quality"});
  o.quality = 1.5;
  expect_error([&] { decode_shape_map(Image(2, 2, 3, 0.5f), o, "m.png"); }, {"m.png", "quality"});
  o = {};
  o.n2_min = 1.0;
  expect_error([&] { decode_shape_map(Image(2, 2, 3, 0.5f), o, "m.png"); }, {"m.png", "n2_min"});
  o.n2_min = 0.0;
  expect_error([&] { decode_shape_map(Image(2, 2, 3, 0.5f), o, "m.png"); }, {"m.png", "n2_min"});
}

TEST(ShapeMap, EncodeThenDecodeGivesTheNormalsBack) {
  const Image enc = data::rasterise_shape(data::sphere(0.35), 48, 32, {0.5, 0.33}, 2);
  const ShapeMap s = decode_shape_map(enc);
  const ShapeMap again = decode_shape_map(encode_shape_map(s.normal, s.thickness, s.coverage));
  std::string where;
  EXPECT_LE(test::max_abs_diff(again.normal, s.normal, &where), 1e-6) << where;
  EXPECT_LE(test::max_abs_diff(again.thickness, s.thickness, &where), 0.0) << where;
  EXPECT_LE(test::max_abs_diff(again.coverage, s.coverage, &where), 0.0) << where;
}

void values_map_to_minus_one_to_one_and_non_finite_to_the_documented_value() {
  ShapeMap s = decode_shape_map(Image(4, 1, 3, 0.5f));
  Image d(4, 1, 1, 0.0f);
  d.at(1, 0) = 0.5f;
  d.at(2, 0) = 1.0f;
  d.at(3, 0) = std::nanf("");
  attach_displacement(s, d, DisplacementMode::Relative);
  EXPECT_EQ(s.displacement_mode, DisplacementMode::Relative);
  EXPECT_EQ(s.displacement.at(0, 0), -1.0f);
  EXPECT_EQ(s.displacement.at(1, 0), 0.0f);
  EXPECT_EQ(s.displacement.at(2, 0), 1.0f);
  EXPECT_EQ(s.displacement.at(3, 0), 0.0f) << "relative: no jump";
  attach_displacement(s, d, DisplacementMode::Absolute);
  EXPECT_EQ(s.displacement.at(3, 0), -1.0f) << "absolute: the back of the cube";
  attach_displacement(s, d, DisplacementMode::None);
  EXPECT_TRUE(s.displacement.empty());
}

void size_mismatch_is_an_error_that_suggests_resampling() {
  ShapeMap s = decode_shape_map(Image(4, 4, 3, 0.5f));
  expect_error([&] { attach_displacement(s, Image(4, 3, 1, 0.5f), DisplacementMode::Relative, "z.png"); },
               {"z.png", "4x3", "4x4", "resample"});
}

TEST(Displacement, ValuesAndSizes) {
  {
    SCOPED_TRACE("values_map_to_minus_one_to_one_and_non_finite_to_the_documented_value");
    values_map_to_minus_one_to_one_and_non_finite_to_the_documented_value();
  }
  {
    SCOPED_TRACE("size_mismatch_is_an_error_that_suggests_resampling");
    size_mismatch_is_an_error_that_suggests_resampling();
  }
}

// Hemisphere of radius r centred at scene c in an n x n map, at full resolution (no supersampling).
struct Hemisphere {
  int n = 128;
  double r = 0.4;
  glm::dvec2 c{0.5, 0.5};
  ShapeMap map() const { return decode_shape_map(data::rasterise_shape(data::sphere(r), n, n, c, 1)); }
  glm::dvec2 scene(int u, int v) const { return {(u + 0.5) / n, (n - (v + 0.5)) / n}; }
};

TEST(GradientField, HemisphereSlopesPointUphillTowardTheTop) {
  // G = grad F points uphill: on a dome, toward the centre. With y up, a pixel in the upper half
  // of the image has G_y < 0 (the dome falls toward image-up there).
  const Hemisphere h;
  const ShapeMap s = h.map();
  const Image g = gradient_field(s);
  int checked = 0;
  for (int v = 0; v < h.n; ++v)
    for (int u = 0; u < h.n; ++u) {
      const glm::dvec2 p = h.scene(u, v), d = p - h.c;
      const double rho = glm::length(d);
      if (rho > 0.95 * h.r || rho < 0.05) continue;
      const glm::dvec2 gv(g.at(u, v, 0), g.at(u, v, 1));
      ASSERT_LT(glm::dot(gv, d), 0.0) << "G points outward at pixel (" << u << ", " << v << ")";
      // Exactly: F = sqrt(r^2 - rho^2), grad F = -d / F.
      const glm::dvec2 exact = -d / std::sqrt(h.r * h.r - rho * rho);
      ASSERT_NEAR(gv.x, exact.x, 1e-4 * (1 + glm::length(exact))) << "pixel (" << u << ", " << v << ")";
      ASSERT_NEAR(gv.y, exact.y, 1e-4 * (1 + glm::length(exact))) << "pixel (" << u << ", " << v << ")";
      if (v < h.n / 2 - 2) {
        ASSERT_LT(gv.y, 0.0) << "pixel (" << u << ", " << v << ") in the upper half";
      }
      ++checked;
    }
  EXPECT_GT(checked, 7000);
}

TEST(GradientField, IntegratesToADomeAcrossTheCentreRow) {
  // Summing G_x dx from 0.9 r left of the centre to the centre climbs sqrt(r^2) - sqrt(r^2 - (0.9 r)^2).
  const Hemisphere h;
  const Image g = gradient_field(h.map());
  const int v = h.n / 2;  // pixel centre at y = 0.5 - 0.5/n, close to the centre line
  const double y = h.scene(0, v).y - h.c.y;
  const double x0 = -0.9 * h.r;
  double height = 0;
  int u0 = int(std::ceil((h.c.x + x0) * h.n - 0.5)), u1 = int(std::floor(h.c.x * h.n - 0.5));
  for (int u = u0; u < u1; ++u) height += 0.5 * double(g.at(u, v, 0) + g.at(u + 1, v, 0)) / h.n;
  const double xa = h.scene(u0, v).x - h.c.x, xb = h.scene(u1, v).x - h.c.x;
  const double exact = std::sqrt(h.r * h.r - xb * xb - y * y) - std::sqrt(h.r * h.r - xa * xa - y * y);
  EXPECT_GT(height, 0.0) << "the field integrates to a bowl, not a dome";
  EXPECT_NEAR(height, exact, 0.01 * exact);
}

TEST(GradientField, IsZeroOutsideTheDomain) {
  const Hemisphere h;
  const ShapeMap s = h.map();
  const Image g = gradient_field(s);
  for (int v = 0; v < h.n; ++v)
    for (int u = 0; u < h.n; ++u)
      if (!s.inside(u, v)) {
        ASSERT_EQ(g.at(u, v, 0), 0.0f);
        ASSERT_EQ(g.at(u, v, 1), 0.0f);
      }
}

}  // namespace
}  // namespace mock3d
