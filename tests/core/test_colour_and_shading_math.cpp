// colour.h (the sRGB transfer function and explicit conversions) and the shading math shared with
// the shaders (glsl_math.h): the cartoon/smooth remap and the tensor-product Bezier weights.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "core/core_test_util.h"
#include "mock3d/core/colour.h"
#include "mock3d/core/glsl_math.h"

namespace mock3d {
namespace {

// Small checks are plain functions grouped into one test each: every test runs in a process of
// its own, and starting one costs more than these checks.

void srgb_known_values() {
  // IEC 61966-2-1: 0 and 1 are fixed; the linear segment meets the power law at 0.04045.
  EXPECT_EQ(srgb_to_linear(0.0f), 0.0f);
  EXPECT_NEAR(srgb_to_linear(1.0f), 1.0f, 1e-6);
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041f, 1e-5);
  EXPECT_NEAR(srgb_to_linear(0.04045f), 0.04045f / 12.92f, 1e-7);
  EXPECT_NEAR(srgb_to_linear(0.0404501f), srgb_to_linear(0.0404499f), 1e-6) << "not continuous at the knee";
  EXPECT_NEAR(linear_to_srgb(0.18f), 0.461356f, 1e-5);  // middle grey
  EXPECT_NEAR(linear_to_srgb(0.0031308f), 0.04045f, 1e-5);
  EXPECT_NEAR(srgb_to_linear(128.0f / 255.0f), 0.215861f, 1e-5);
}

void srgb_round_trips_every_eight_bit_value_and_is_monotone() {
  float previous = -1.0f;
  for (int i = 0; i <= 255; ++i) {
    const float e = float(i) / 255.0f;
    const float l = srgb_to_linear(e);
    EXPECT_GT(l, previous) << "at " << i;
    previous = l;
    EXPECT_NEAR(linear_to_srgb(l), e, 2e-6) << "at " << i;
  }
}

void srgb_is_odd_and_extends_above_one() {
  EXPECT_EQ(srgb_to_linear(-0.5f), -srgb_to_linear(0.5f));
  EXPECT_EQ(linear_to_srgb(-0.2f), -linear_to_srgb(0.2f));
  EXPECT_GT(srgb_to_linear(1.5f), 1.0f);
  EXPECT_NEAR(linear_to_srgb(srgb_to_linear(1.5f)), 1.5f, 1e-5);
}

TEST(Colour, SrgbTransferFunction) {
  {
    SCOPED_TRACE("SrgbKnownValues");
    srgb_known_values();
  }
  {
    SCOPED_TRACE("SrgbRoundTripsEveryEightBitValueAndIsMonotone");
    srgb_round_trips_every_eight_bit_value_and_is_monotone();
  }
  {
    SCOPED_TRACE("SrgbIsOddAndExtendsAboveOne");
    srgb_is_odd_and_extends_above_one();
  }
}

void convert_encoding_touches_colour_but_not_alpha() {
  Image im(2, 1, 4, 0.5f, Encoding::SRGB);
  convert_encoding(im, Encoding::Linear);
  EXPECT_EQ(im.encoding, Encoding::Linear);
  EXPECT_NEAR(im.at(0, 0, 0), 0.214041f, 1e-5);
  EXPECT_EQ(im.at(0, 0, 3), 0.5f) << "alpha is not a colour";
  convert_encoding(im, Encoding::SRGB);
  EXPECT_NEAR(im.at(1, 0, 2), 0.5f, 1e-6);

  Image grey_alpha(1, 1, 2, 0.5f, Encoding::SRGB);
  convert_encoding(grey_alpha, Encoding::Linear);
  EXPECT_NEAR(grey_alpha.at(0, 0, 0), 0.214041f, 1e-5);
  EXPECT_EQ(grey_alpha.at(0, 0, 1), 0.5f);
}

void data_images_are_never_converted() {
  Image data(1, 1, 3, 0.5f, Encoding::Data);
  test::expect_error([&] { convert_encoding(data, Encoding::Linear); }, {"data images"});
  Image colour(1, 1, 3, 0.5f, Encoding::SRGB);
  test::expect_error([&] { convert_encoding(colour, Encoding::Data); }, {"data images"});
  EXPECT_EQ(data.pixels[0], 0.5f);
}

TEST(Colour, ExplicitConversions) {
  {
    SCOPED_TRACE("ConvertEncodingTouchesColourButNotAlpha");
    convert_encoding_touches_colour_but_not_alpha();
  }
  {
    SCOPED_TRACE("DataImagesAreNeverConverted");
    data_images_are_never_converted();
  }
}

void width_one_centre_zero_is_the_identity() {
  for (int i = 0; i <= 1000; ++i) {
    const double c = i / 1000.0;
    ASSERT_NEAR(glsl::remap_shading(c, 0.0, 1.0, 0), c, 1e-15) << "c = " << c;  // (c - 0.5) + 0.5 rounds
  }
}

void width_zero_is_a_hard_step_at_half_plus_centre() {
  for (double c0 : {0.0, 0.2, -0.3}) {
    const double edge = 0.5 + c0;
    for (int i = 0; i <= 1000; ++i) {
      const double c = i / 1000.0;
      const double r = glsl::remap_shading(c, c0, 0.0, 0);
      ASSERT_TRUE(std::isfinite(r));
      ASSERT_EQ(r, c >= edge ? 1.0 : 0.0) << "c = " << c << ", c0 = " << c0;
    }
  }
}

void narrow_width_approaches_the_step_and_centre_shifts_it() {
  // Width w maps [0.5 + c0 - w/2, 0.5 + c0 + w/2] linearly onto [0, 1], clamped outside.
  const double c0 = 0.1, w = 0.2;
  EXPECT_DOUBLE_EQ(glsl::remap_shading(0.6, c0, w, 0), 0.5);
  EXPECT_DOUBLE_EQ(glsl::remap_shading(0.5, c0, w, 0), 0.0);
  EXPECT_DOUBLE_EQ(glsl::remap_shading(0.7, c0, w, 0), 1.0);
  EXPECT_NEAR(glsl::remap_shading(0.65, c0, w, 0), 0.75, 1e-12);
  EXPECT_NEAR(glsl::remap_shading(0.61, 0.0, 1e-9, 0), 1.0, 0.0);
}

TEST(Remap, IdentityAtWidthOneAndStepAtWidthZero) {
  {
    SCOPED_TRACE("WidthOneCentreZeroIsTheIdentity");
    width_one_centre_zero_is_the_identity();
  }
  {
    SCOPED_TRACE("WidthZeroIsAHardStepAtHalfPlusCentre");
    width_zero_is_a_hard_step_at_half_plus_centre();
  }
  {
    SCOPED_TRACE("NarrowWidthApproachesTheStepAndCentreShiftsIt");
    narrow_width_approaches_the_step_and_centre_shifts_it();
  }
}

void is_monotone_and_bounded() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> centre(-1, 1), width(0, 3);
  for (int trial = 0; trial < 200; ++trial) {
    const double c0 = centre(rng), w = trial % 10 == 0 ? 0.0 : width(rng);
    const int bands = trial % 3 == 0 ? 0 : 2 + trial % 7;
    double previous = -1;
    for (int i = 0; i <= 200; ++i) {
      const double r = glsl::remap_shading(i / 200.0, c0, w, bands);
      ASSERT_GE(r, 0.0);
      ASSERT_LE(r, 1.0);
      ASSERT_GE(r, previous) << "c0 " << c0 << " width " << w << " bands " << bands;
      previous = r;
    }
  }
}

void bands_quantise_to_even_levels_including_both_ends() {
  for (int bands = 2; bands <= 8; ++bands) {
    std::set<double> levels;
    for (int i = 0; i <= 1000; ++i) levels.insert(glsl::remap_shading(i / 1000.0, 0.0, 1.0, bands));
    ASSERT_EQ(int(levels.size()), bands) << bands << " bands";
    int k = 0;
    for (double l : levels) EXPECT_NEAR(l, double(k++) / (bands - 1), 1e-12);
  }
}

TEST(Remap, MonotoneBoundedAndBanded) {
  {
    SCOPED_TRACE("IsMonotoneAndBounded");
    is_monotone_and_bounded();
  }
  {
    SCOPED_TRACE("BandsQuantiseToEvenLevelsIncludingBothEnds");
    bands_quantise_to_even_levels_including_both_ends();
  }
}

glm::dvec4 random_c(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  return {u(rng), u(rng), u(rng), u(rng)};
}

int power(int k, int m) {
  int n = 1;
  for (int i = 0; i < m; ++i) n *= k;
  return n;
}

TEST(Bezier, WeightsAreAPartitionOfUnityAndNonNegative) {
  // The convex-hull property of SPEC §2, K = 2..6 images per axis, m = 1..3 axes.
  std::mt19937 rng(11);
  for (int m = 1; m <= 3; ++m)
    for (int K = 2; K <= 6; ++K) {
      std::vector<glm::dvec4> cs = {glm::dvec4(0), glm::dvec4(1), glm::dvec4(0.5), glm::dvec4(0, 1, 0, 1)};
      for (int i = 0; i < 50; ++i) cs.push_back(random_c(rng));
      for (const auto& c : cs) {
        double sum = 0;
        for (int i = 0; i < power(K, m); ++i) {
          const double w = glsl::control_weight(i, c, m, K);
          ASSERT_GE(w, 0.0) << "K " << K << " m " << m << " image " << i;
          sum += w;
        }
        ASSERT_NEAR(sum, 1.0, 1e-12) << "K " << K << " m " << m << " c " << c.x << "," << c.y << "," << c.z;
      }
    }
}

void end_images_are_reproduced_exactly() {
  for (int m = 1; m <= 3; ++m)
    for (int K = 2; K <= 6; ++K) {
      const int n = power(K, m);
      EXPECT_EQ(glsl::control_weight(0, glm::dvec4(0), m, K), 1.0) << "K " << K << " m " << m;
      EXPECT_EQ(glsl::control_weight(n - 1, glm::dvec4(1), m, K), 1.0) << "K " << K << " m " << m;
    }
}

void two_images_blend_linearly() {
  // eq. 5.2: I = DI0 (1 - c) + DI1 c.
  for (int i = 0; i <= 10; ++i) {
    const double c = i / 10.0;
    EXPECT_NEAR(glsl::control_weight(0, glm::dvec4(c, 0, 0, 0), 1, 2), 1 - c, 1e-15);
    EXPECT_NEAR(glsl::control_weight(1, glm::dvec4(c, 0, 0, 0), 1, 2), c, 1e-15);
  }
}

void axis_zero_varies_slowest() {
  // Two axes, K = 2: index = 2 i0 + i1. c = (1, 0) selects (i0, i1) = (1, 0), image 2.
  EXPECT_EQ(glsl::control_weight(2, glm::dvec4(1, 0, 0, 0), 2, 2), 1.0);
  EXPECT_EQ(glsl::control_weight(1, glm::dvec4(0, 1, 0, 0), 2, 2), 1.0);
}

void parameters_outside_the_unit_interval_are_clamped() {
  EXPECT_EQ(glsl::control_weight(1, glm::dvec4(1.7, 0, 0, 0), 1, 3),
            glsl::control_weight(1, glm::dvec4(1, 0, 0, 0), 1, 3));
  EXPECT_EQ(glsl::control_weight(0, glm::dvec4(-2, 0, 0, 0), 1, 3), 1.0);
}

TEST(Bezier, KnownWeights) {
  {
    SCOPED_TRACE("EndImagesAreReproducedExactly");
    end_images_are_reproduced_exactly();
  }
  {
    SCOPED_TRACE("TwoImagesBlendLinearly");
    two_images_blend_linearly();
  }
  {
    SCOPED_TRACE("AxisZeroVariesSlowest");
    axis_zero_varies_slowest();
  }
  {
    SCOPED_TRACE("ParametersOutsideTheUnitIntervalAreClamped");
    parameters_outside_the_unit_interval_are_clamped();
  }
}

}  // namespace
}  // namespace mock3d
