// The curl map (curl.h): 0 for gradient fields, 2 for the rotation (-y, x) at every size and
// scale, signed, zero along strips, and non-zero where the bundled impossible ring was painted.
#include <cmath>

#include <gtest/gtest.h>

#include "mock3d/core/error.h"
#include "mock3d/core/shape_map.h"
#include "mock3d/data/examples.h"
#include "mock3d/modeling/curl.h"
#include "mock3d/modeling/diagnostics.h"
#include "modeling/poisson_fields.h"

namespace mock3d {
namespace {

// G = k (-(y - c), x - c) about c = (0.5, 0.5) (curl 2k), sampled at pixel centres.
Image rotation(int w, int h, double k) {
  Image g(w, h, 2);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double x, y;
      test::pixel_centre(u, v, w, h, x, y);
      g.at(u, v, 0) = float(-k * (y - 0.5));
      g.at(u, v, 1) = float(k * (x - 0.5));
    }
  return g;
}

TEST(Curl, RotationHasCurlTwoAtEveryPixelSizeAndScale) {
  for (const auto& [w, h] : {std::pair{16, 16}, std::pair{128, 128}, std::pair{50, 30}})
    for (const bool masked : {false, true})
      for (const double k : {1.0, -1.0, 1e-6, 1e6}) {
        const Image cov = masked ? test::disc_with_holes(w, h) : Image(w, h, 1, 1.0f);
        const Image c = modeling::curl_of_field(rotation(w, h, k), cov);
        for (int v = 0; v < h; ++v)
          for (int u = 0; u < w; ++u) {
            if (!(cov.at(u, v) > 0)) {
              ASSERT_EQ(c.at(u, v), 0.0f) << "outside D at (" << u << ", " << v << ")";
              continue;
            }
            // Pixels of D in no 2x2 cell of D (single-pixel spurs of the masked disc) are 0.
            bool in_cell = false;
            for (int dv = -1; dv <= 0; ++dv)
              for (int du = -1; du <= 0; ++du) {
                bool all = true;
                for (int j = 0; j < 2; ++j)
                  for (int i = 0; i < 2; ++i) {
                    const int a = u + du + i, b = v + dv + j;
                    all = all && a >= 0 && b >= 0 && a < w && b < h && cov.at(a, b) > 0;
                  }
                in_cell = in_cell || all;
              }
            const double expected = in_cell ? 2.0 * k : 0.0;
            // Exact for a linear field up to float samples of G (|G| <= 0.7 k).
            ASSERT_NEAR(c.at(u, v), expected, 1e-5 * std::fabs(k) * std::max(w, h))
                << w << "x" << h << (masked ? " masked" : "") << " k = " << k << " at (" << u << ", " << v << ")";
          }
      }
}

TEST(Curl, GradientFieldsHaveNoCurl) {
  const int n = 96;
  const Image cov = test::disc_with_holes(n, n);
  for (const auto& hf : {test::sphere_cap(), test::gaussian_bumps(), test::ramp()}) {
    const Image c = modeling::curl_of_field(test::sample_gradient(hf, n, n), cov);
    const Image rot = modeling::curl_of_field(rotation(n, n, 1.0), cov);  // a field of the same size with curl 2
    double worst = 0;
    for (std::size_t i = 0; i < c.pixels.size(); ++i) worst = std::max(worst, std::fabs(double(c.pixels[i])));
    // The trapezoid rule's O(h^2) error: measured 0.006 (bumps), 1e-5 (sphere cap), 0 (ramp) at
    // 96^2, against 2 for the rotation.
    EXPECT_LT(worst, 0.02) << hf.name << ": a gradient field's curl must vanish (rotation: " << rot.at(n / 2, n / 2) << ")";
  }
}

TEST(Curl, StripsAndEmptyDomainsHaveNone) {
  // Along a 1-pixel strip any field is integrable: no cell, no curl.
  const Image strip_curl = modeling::curl_of_field(rotation(1, 40, 1.0), Image(1, 40, 1, 1.0f));
  for (float v : strip_curl.pixels) EXPECT_EQ(v, 0.0f);
  const Image empty = modeling::curl_of_field(rotation(8, 8, 1.0), Image(8, 8, 1, 0.0f));
  for (float v : empty.pixels) EXPECT_EQ(v, 0.0f);
  EXPECT_THROW(modeling::curl_of_field(rotation(8, 8, 1.0), Image(8, 7, 1, 1.0f)), Error);
  EXPECT_THROW(modeling::curl_of_field(Image(8, 8, 1), Image(8, 8, 1, 1.0f)), Error);
}

// The bundled impossible ring leans its normals along the loop; its torus-like twin without the
// lean is a possible shape. The curl of the ring is large inside the tube, the torus's is not.
TEST(Curl, ImpossibleRingShowsCurlWhereItWasPainted) {
  const int n = 128;
  auto interior_curl = [&](const data::ShapeFn& fn) {
    const ShapeMap s = decode_shape_map(data::rasterise_shape(fn, n, n, {0.5, 0.5}, 4));
    const Image core = modeling::opaque_core(s.coverage);
    const Image c = modeling::curl_of_field(gradient_field(s), core);
    double sum = 0;
    int count = 0;
    for (int v = 0; v < n; ++v)
      for (int u = 0; u < n; ++u) {
        double x, y;
        test::pixel_centre(u, v, n, n, x, y);
        const double rho = std::hypot(x - 0.5, y - 0.5);
        if (std::fabs(rho - 0.28) < 0.09) {  // the tube (half-width 0.12) less its rim
          sum += std::fabs(double(c.at(u, v)));
          ++count;
        }
      }
    return sum / count;
  };
  const double ring = interior_curl(data::impossible_ring(0.28, 0.12, 0.45));
  const double possible = interior_curl(data::impossible_ring(0.28, 0.12, 0.0));
  EXPECT_GT(ring, 1.0);             // mean |curl| per scene unit; measured 3.0
  EXPECT_GT(ring, 100 * possible);  // measured 0.005 for the lean-free ring
}

}  // namespace
}  // namespace mock3d
