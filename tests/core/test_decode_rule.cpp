// The decode rule (shape.glsl: decode_domain, decode_height, decode_sample), which the CPU decode,
// the GPU's decode pass and the reference renderer share, against the rule as SPEC §1 states it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mock3d/core/glsl_math.h"
#include "mock3d/core/shape_map.h"

namespace mock3d {
namespace {

using glsl::vec2;
using glsl::vec4;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN(), kInf = std::numeric_limits<double>::infinity();

TEST(DecodeRule, ThicknessFromBlueForEachMeaningOfBlue) {
  // blue 0 (thickness) and 1 (n_z): T = B; blue 2 (0.5(n_z + 1)): T = 2B - 1; clamped to [0, 1].
  EXPECT_DOUBLE_EQ(glsl::decode_domain(vec4(0.5, 0.5, 0.3, 1.0), 0, true).y, 0.3);
  EXPECT_DOUBLE_EQ(glsl::decode_domain(vec4(0.5, 0.5, 0.3, 1.0), 1, true).y, 0.3);
  EXPECT_NEAR(glsl::decode_domain(vec4(0.5, 0.5, 0.8, 1.0), 2, true).y, 0.6, 1e-15);
  EXPECT_DOUBLE_EQ(glsl::decode_domain(vec4(0.5, 0.5, 0.3, 1.0), 2, true).y, 0.0);  // 2(0.3) - 1 < 0
  EXPECT_DOUBLE_EQ(glsl::decode_domain(vec4(0.5, 0.5, 1.7, 1.0), 0, true).y, 1.0);
}

TEST(DecodeRule, CoverageFromAlphaOrElseFromThickness) {
  EXPECT_DOUBLE_EQ(glsl::decode_domain(vec4(0.5, 0.5, 0.0, 0.25), 0, true).x, 0.25);  // alpha decides, even at T = 0
  EXPECT_DOUBLE_EQ(glsl::decode_domain(vec4(0.5, 0.5, 0.9, 1.5), 0, true).x, 1.0);
  EXPECT_DOUBLE_EQ(glsl::decode_domain(vec4(0.5, 0.5, 0.9, -0.5), 0, true).x, 0.0);
  EXPECT_DOUBLE_EQ(glsl::decode_domain(vec4(0.5, 0.5, 0.01, 0.0), 0, false).x, 1.0);  // no alpha: T > 0
  EXPECT_DOUBLE_EQ(glsl::decode_domain(vec4(0.5, 0.5, 0.0, 1.0), 0, false).x, 0.0);
}

TEST(DecodeRule, ANonFiniteChannelPutsTheSampleOutside) {
  for (int c = 0; c < 4; ++c)
    for (double bad : {kNaN, kInf, -kInf}) {
      vec4 e(0.6, 0.4, 0.5, 1.0);
      e[c] = bad;
      const vec2 d = glsl::decode_domain(e, 0, true);
      EXPECT_EQ(d.x, 0.0) << "channel " << c;
      EXPECT_EQ(d.y, 0.0) << "channel " << c;
    }
}

TEST(DecodeRule, HeightFromTheDisplacementSample) {
  EXPECT_DOUBLE_EQ(glsl::decode_height(0.75, 0), 0.0);  // no displacement
  EXPECT_DOUBLE_EQ(glsl::decode_height(0.75, 1), 0.5);
  EXPECT_DOUBLE_EQ(glsl::decode_height(0.75, 2), 0.5);
  EXPECT_DOUBLE_EQ(glsl::decode_height(1.4, 2), 1.0);
  EXPECT_DOUBLE_EQ(glsl::decode_height(kNaN, 1), 0.0);
  EXPECT_DOUBLE_EQ(glsl::decode_height(kNaN, 2), -1.0);  // absolute: the back of the cube
  EXPECT_DOUBLE_EQ(glsl::decode_height(kInf, 2), -1.0);
}

TEST(DecodeRule, SampleInsideAndOutside) {
  vec4 aux, geo;
  // (R, G) = (0.8, 0.5): n = (0.6, 0, 0.8), G = (-0.75, 0).
  glsl::decode_sample(vec4(0.8, 0.5, 0.4, 1.0), 0.75, 0, true, 2, vec2(1, 1), 1.0, 0.05, aux, geo);
  EXPECT_NEAR(aux.x, 1.0, 1e-15);
  EXPECT_NEAR(aux.y, 0.8, 1e-12);
  EXPECT_NEAR(aux.z, 0.6, 1e-12);
  EXPECT_NEAR(aux.w, 0.0, 1e-12);
  EXPECT_NEAR(geo.x, -0.75, 1e-12);
  EXPECT_NEAR(geo.y, 0.0, 1e-12);
  EXPECT_NEAR(geo.z, 0.4, 1e-15);
  EXPECT_NEAR(geo.w, 0.5, 1e-15);
  // Outside: no normal, T = -1, and Z = -1 for an absolute displacement (0.75 is not read).
  glsl::decode_sample(vec4(0.8, 0.5, 0.4, 0.0), 0.75, 0, true, 2, vec2(1, 1), 1.0, 0.05, aux, geo);
  EXPECT_EQ(aux, vec4(0, 1, 0, 0));
  EXPECT_EQ(geo, vec4(0, 0, -1, -1));
  glsl::decode_sample(vec4(0.8, 0.5, 0.4, 0.0), 0.75, 0, true, 1, vec2(1, 1), 1.0, 0.05, aux, geo);
  EXPECT_EQ(geo, vec4(0, 0, -1, 0.5));  // relative: the height stays
}

TEST(DecodeRule, TheCpuDecodeOfAMapFollowsIt) {
  Image enc(3, 1, 4);
  const float px[3][4] = {{0.8f, 0.5f, 0.4f, 1.0f}, {0.5f, 0.5f, 0.9f, 0.0f}, {0.5f, std::nanf(""), 0.9f, 1.0f}};
  for (int u = 0; u < 3; ++u)
    for (int c = 0; c < 4; ++c) enc.at(u, 0, c) = px[u][c];
  const ShapeMap s = decode_shape_map(enc);
  EXPECT_FLOAT_EQ(s.coverage.at(0, 0), 1.0f);
  EXPECT_NEAR(s.normal.at(0, 0, 0), 0.6f, 1e-6);
  EXPECT_FLOAT_EQ(s.thickness.at(0, 0), 0.4f);
  EXPECT_FLOAT_EQ(s.coverage.at(1, 0), 0.0f);
  EXPECT_FLOAT_EQ(s.coverage.at(2, 0), 0.0f);
  EXPECT_EQ(s.nonfinite_pixels, 1u);
}

}  // namespace
}  // namespace mock3d
