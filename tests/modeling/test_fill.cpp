// Smooth fills (fill.h): a linear field is harmonic, so a fill reproduces it from any known
// pixels around the gap, by both of its solvers (a thin band: the compact one; a large hole: the
// multigrid one); fills stay within the known values' range; a piece no known pixel reaches
// takes their mean.
#include <gtest/gtest.h>

#include <cmath>

#include "mock3d/core/error.h"
#include "mock3d/modeling/fill.h"

namespace mock3d {
namespace {

double linear(int u, int v) { return 0.3 + 0.004 * u - 0.0025 * v; }

void expect_linear_fill(bool thin_band) {
  const int w = 120, h = 90;
  Image values(w, h, 1), known(w, h, 1), domain(w, h, 1, 1.0f);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double r = std::hypot(u - 60.0, v - 45.0);
      const bool gap = thin_band ? std::fabs(r - 30.0) < 2.0 : r < 35.0;
      known.at(u, v) = gap ? 0.0f : 1.0f;
      values.at(u, v) = gap ? 0.0f : float(linear(u, v));
    }
  const Image f = modeling::harmonic_fill(values, known, domain, 1e-9);
  double worst = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) worst = std::max(worst, std::fabs(double(f.at(u, v)) - linear(u, v)));
  EXPECT_LT(worst, 2e-5) << (thin_band ? "band" : "hole");
}

TEST(HarmonicFill, ReproducesALinearFieldThroughABandAndAHole) {
  expect_linear_fill(true);
  expect_linear_fill(false);
}

TEST(HarmonicFill, StaysInRangeAndGivesUnreachedPiecesTheMean) {
  const int w = 40, h = 30;
  Image values(w, h, 2), known(w, h, 1), domain(w, h, 1, 1.0f);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (u == 20) domain.at(u, v) = 0.0f;  // a wall: the right half reaches no known pixel
      if (u < 3) {
        known.at(u, v) = 1.0f;
        values.at(u, v, 0) = (v % 2) ? 0.2f : 0.8f;
        values.at(u, v, 1) = 0.5f;
      }
    }
  const Image f = modeling::harmonic_fill(values, known, domain);
  for (int v = 0; v < h; ++v)
    for (int u = 3; u < 20; ++u) {
      EXPECT_GE(f.at(u, v, 0), 0.2f - 1e-5f);
      EXPECT_LE(f.at(u, v, 0), 0.8f + 1e-5f);
    }
  EXPECT_NEAR(f.at(30, 15, 0), 0.5f, 1e-4f) << "the mean of the known values";
  EXPECT_NEAR(f.at(30, 15, 1), 0.5f, 1e-4f);
  EXPECT_THROW(modeling::harmonic_fill(values, Image(3, 3, 1), domain), Error);
}

}  // namespace
}  // namespace mock3d
