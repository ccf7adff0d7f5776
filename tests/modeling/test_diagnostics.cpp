// Residual map and summary figures (diagnostics.h): zero for possible shapes, the whole field for
// a pure rotation, the rotation's share of a mixed field, regions around what was painted wrong.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mock3d/core/error.h"
#include "mock3d/modeling/diagnostics.h"
#include "mock3d/modeling/poisson.h"
#include "modeling/poisson_fields.h"

namespace mock3d {
namespace {

// k (-(y - cy), x - cx): divergence-free, tangent to circles about (cx, cy), curl 2k.
void add_rotation(Image& g, double k, double cx, double cy) {
  for (int v = 0; v < g.height; ++v)
    for (int u = 0; u < g.width; ++u) {
      double x, y;
      test::pixel_centre(u, v, g.width, g.height, x, y);
      g.at(u, v, 0) += float(-k * (y - cy));
      g.at(u, v, 1) += float(k * (x - cx));
    }
}

// A swirl k (1 - (r/R)^2)^2 (-(y - cy), x - cx) that vanishes beyond radius R: divergence-free
// and compactly supported, so no height absorbs any of it and the residual is the swirl itself.
void add_swirl(Image& g, double k, double cx, double cy, double radius) {
  for (int v = 0; v < g.height; ++v)
    for (int u = 0; u < g.width; ++u) {
      double x, y;
      test::pixel_centre(u, v, g.width, g.height, x, y);
      const double q = 1.0 - ((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (radius * radius);
      if (q <= 0) continue;
      g.at(u, v, 0) += float(-k * q * q * (y - cy));
      g.at(u, v, 1) += float(k * q * q * (x - cx));
    }
}

double energy(const Image& g, const Image& cov) {
  double e = 0;
  for (std::size_t i = 0; i < g.pixel_count(); ++i)
    if (cov.pixels[i] > 0) e += std::pow(double(g.pixels[2 * i]), 2) + std::pow(double(g.pixels[2 * i + 1]), 2);
  return e;
}

// A disc without holes (so a rotation about its centre is tangent to the whole boundary).
Image disc(int n, double radius) {
  Image c(n, n, 1);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      double x, y;
      test::pixel_centre(u, v, n, n, x, y);
      c.at(u, v) = std::hypot(x - 0.5, y - 0.5) < radius ? 1.0f : 0.0f;
    }
  return c;
}

TEST(Diagnostics, PossibleShapesHaveNoResidualNoRegionsAndNoCurl) {
  const int n = 80;
  const Image cov = test::disc_with_holes(n, n);
  const Image g = test::sample_gradient(test::gaussian_bumps(), n, n);
  const Image f = modeling::integrate(g, cov).height;
  const modeling::Diagnostics d = modeling::diagnose_field(g, cov, f);
  EXPECT_LT(d.non_integrable_share, 1e-5);
  EXPECT_LT(d.rms_residual, 1e-3 * d.rms_slope);
  EXPECT_EQ(d.region_count, 0u);
  EXPECT_LT(d.total_abs_curl, 1e-2);  // scene units: measured 9e-4 (O(h^2)); a rotation of this size gives ~1
  EXPECT_EQ(d.components, 1);
  const Image r = modeling::residual_map(g, cov, f);
  for (std::size_t i = 0; i < r.pixels.size(); ++i) ASSERT_LT(r.pixels[i], 0.01f * float(d.rms_slope)) << "pixel " << i;
}

TEST(Diagnostics, ShareIsTheRotationsPartOfTheEnergy) {
  const int n = 96;
  const Image cov = disc(n, 0.45);
  Image rot(n, n, 2);
  add_rotation(rot, 1.0, 0.5, 0.5);
  // A pure rotation about the disc's centre is all impossible: its height is flat.
  const modeling::Diagnostics pure = modeling::diagnose_field(rot, cov, modeling::integrate(rot, cov).height);
  EXPECT_GT(pure.non_integrable_share, 0.97);
  EXPECT_LE(pure.non_integrable_share, 1.0);
  EXPECT_NEAR(pure.net_curl, 2.0 * M_PI * 0.45 * 0.45, 0.05);  // curl 2 times the disc's area
  // Gradient plus rotation: they are orthogonal on the disc, so the share is the rotation's.
  Image mixed = test::sample_gradient(test::sphere_cap(), n, n);
  const double e_grad = energy(mixed, cov);
  Image small_rot(n, n, 2);
  add_rotation(small_rot, 0.6, 0.5, 0.5);
  const double e_rot = energy(small_rot, cov);
  for (std::size_t i = 0; i < mixed.pixels.size(); ++i) mixed.pixels[i] += small_rot.pixels[i];
  const modeling::Diagnostics d = modeling::diagnose_field(mixed, cov, modeling::integrate(mixed, cov).height);
  EXPECT_NEAR(d.non_integrable_share, e_rot / (e_rot + e_grad), 0.03 * e_rot / (e_rot + e_grad));
}

TEST(Diagnostics, RegionsSurroundWhatWasPaintedWrong) {
  const int n = 96;
  const Image cov(n, n, 1, 1.0f);
  Image g = test::sample_gradient(test::sphere_cap(), n, n);
  Image swirl(n, n, 2);
  add_swirl(swirl, 20.0, 0.7, 0.3, 0.08);  // centred on pixel (67, 67), radius 7.7 pixels
  for (std::size_t i = 0; i < g.pixels.size(); ++i) g.pixels[i] += swirl.pixels[i];
  const modeling::Diagnostics d = modeling::diagnose_field(g, cov, modeling::integrate(g, cov).height);
  ASSERT_EQ(d.region_count, 1u);
  const modeling::ImpossibleRegion& r = d.regions[0];
  EXPECT_GE(r.u0, 67 - 8);
  EXPECT_LE(r.u1, 67 + 8);
  EXPECT_GE(r.v0, 67 - 8);
  EXPECT_LE(r.v1, 67 + 8);
  EXPECT_GT(r.u1 - r.u0, 6);
  EXPECT_GT(r.v1 - r.v0, 6);
  // The swirl is all the impossibility there is, and its energy is the field's residual energy.
  const double share = energy(swirl, cov) / energy(g, cov);
  EXPECT_NEAR(d.non_integrable_share, share, 0.05 * share);
  EXPECT_GT(r.energy_share, 0.8 * d.non_integrable_share);
  EXPECT_LE(r.energy_share, d.non_integrable_share + 1e-9);
}

TEST(Diagnostics, OpaqueCoreLeavesOutAntialiasedPixelsOnly) {
  Image cov(4, 1, 1);
  cov.at(0, 0) = 1.0f;
  cov.at(1, 0) = 0.5f;
  cov.at(2, 0) = 0.0f;
  cov.at(3, 0) = 0.9995f;
  std::size_t left_out = 0;
  const Image core = modeling::opaque_core(cov, &left_out);
  EXPECT_EQ(left_out, 1u);
  EXPECT_EQ(core.at(0, 0), 1.0f);
  EXPECT_EQ(core.at(1, 0), 0.0f);
  EXPECT_EQ(core.at(3, 0), cov.at(3, 0));
  // A soft-alpha map with no opaque pixel keeps its domain.
  const Image soft(3, 3, 1, 0.4f);
  EXPECT_EQ(modeling::opaque_core(soft, &left_out).pixels, soft.pixels);
  EXPECT_EQ(left_out, 0u);
}

TEST(Diagnostics, PreviewsReadTheRightWayRound) {
  Image curl(3, 2, 1), cov(3, 2, 1, 1.0f);
  curl.at(0, 0) = 1.0f;   // counter-clockwise: red
  curl.at(1, 0) = -1.0f;  // clockwise: blue
  cov.at(0, 1) = 0.0f;
  const Image c = modeling::curl_preview(curl, cov, 1.0);
  EXPECT_EQ(c.encoding, Encoding::SRGB);
  EXPECT_GT(c.at(0, 0, 0), 2 * c.at(0, 0, 2));
  EXPECT_GT(c.at(1, 0, 2), 2 * c.at(1, 0, 0));
  EXPECT_NEAR(c.at(2, 0, 0), c.at(2, 0, 2), 0.01f);  // zero: neutral grey
  EXPECT_EQ(c.at(0, 1, 3), 0.0f);                    // outside D: transparent
  EXPECT_EQ(c.at(2, 0, 3), 1.0f);
  Image h(2, 1, 1);
  h.at(0, 0) = -0.3f;
  h.at(1, 0) = 0.2f;
  const Image hp = modeling::height_preview(h, Image(2, 1, 1, 1.0f));
  EXPECT_EQ(hp.at(0, 0, 0), 0.0f);
  EXPECT_EQ(hp.at(1, 0, 0), 1.0f);
}

TEST(Diagnostics, JsonReportHoldsTheFigures) {
  const int n = 32;
  Image g(n, n, 2);
  add_rotation(g, 1.0, 0.5, 0.5);
  const Image cov(n, n, 1, 1.0f);
  const modeling::Integration r = modeling::integrate(g, cov);
  const modeling::Diagnostics d = modeling::diagnose_field(g, cov, r.height);
  const auto j = nlohmann::json::parse(modeling::diagnostics_json(d, r.report, R"({"input": {"shape": "x.png"}})"));
  EXPECT_EQ(j["format"], "mock3d-diagnostics/1");
  EXPECT_EQ(j["input"]["shape"], "x.png");
  EXPECT_DOUBLE_EQ(j["integrability"]["non_integrable_share"].get<double>(), d.non_integrable_share);
  EXPECT_DOUBLE_EQ(j["curl"]["total_abs"].get<double>(), d.total_abs_curl);
  EXPECT_EQ(j["solver"]["name"], "dct");
  EXPECT_EQ(j["regions"]["worst"].size(), d.regions.size());
  EXPECT_THROW(modeling::diagnostics_json(d, r.report, "[1]"), Error);
  EXPECT_THROW(modeling::diagnose_field(g, cov, Image(n, n - 1, 1)), Error);
}

}  // namespace
}  // namespace mock3d
