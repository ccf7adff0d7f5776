// Sphere calibration against analytic sphere photos (sphere_photo.h): the disc's centre and
// radius, the lights' directions and intensities, the response, and every refusal.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <vector>

#include "capture/sphere_photo.h"
#include "mock3d/capture/calibration.h"

namespace mock3d::capture {
namespace {

using test::render_sphere;
using test::SpherePhoto;

constexpr double kPi = 3.14159265358979323846;

double angle_degrees(const glm::dvec3& a, const glm::dvec3& b) {
  return std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0, 1.0)) * 180.0 / kPi;
}

/// Max over the 256 8-bit encoded values of |fitted.to_linear - truth.to_linear|.
double response_error(const Response& fitted, const Response& truth) {
  double worst = 0;
  for (int k = 0; k < 256; ++k)
    worst = std::max(worst, std::fabs(fitted.to_linear(k / 255.0) - truth.to_linear(k / 255.0)));
  return worst;
}

Response gamma(double g) {
  Response r;
  r.kind = Response::Kind::Gamma;
  r.gamma = g;
  return r;
}

/// A grey sphere under one light from the upper right (for finding discs).
SpherePhoto disc_photo(double cx, double cy, double r) {
  SpherePhoto s;
  s.width = 220;
  s.height = 180;
  s.cx = cx;
  s.cy = cy;
  s.r = r;
  for (auto& l : s.lights) l = {{0.5, 0.4, 0.77}, 0.6};
  return s;
}

/// Red light from the right, green light from the top, both raised toward the viewer.
SpherePhoto red_green_photo(const Response& truth) {
  SpherePhoto s;
  s.width = s.height = 200;
  s.cx = 101.3;
  s.cy = 98.6;
  s.r = 78.2;
  s.lights[0] = {{0.75, 0.12, 0.65}, 0.82};
  s.lights[1] = {{-0.1, 0.7, 0.7}, 0.68};
  s.lights[2] = {{0, 0, 1}, 0};
  s.ambient = 0.025;
  s.response = truth;
  return s;
}

void expect_disc(const SphereDisc& d, const SpherePhoto& s) {
  EXPECT_NEAR(d.cx, s.cx, 0.1);
  EXPECT_NEAR(d.cy, s.cy, 0.1);
  EXPECT_NEAR(d.r, s.r, 0.1);
  std::printf("    disc %.3f,%.3f r %.3f (truth %.3f,%.3f r %.3f), edge RMS %.3f px over %d points\n", d.cx, d.cy, d.r,
              s.cx, s.cy, s.r, d.rms_edge, d.edge_points);
}

TEST(FindSphere, RecoversCentreAndRadiusToATenthOfAPixel) {
  for (const auto& [cx, cy, r] : {std::array<double, 3>{101.3, 86.7, 63.4}, {120.55, 90.2, 40.8}, {60.3, 50.8, 12.2}}) {
    const SpherePhoto s = disc_photo(cx, cy, r);
    expect_disc(find_sphere(render_sphere(s), KeyOptions{}, "sphere.png"), s);
  }
}

TEST(FindSphere, ASphereTouchingTheFrameIsFine) {
  SpherePhoto s = disc_photo(59.4, 92.3, 60.4);  // 1 px beyond the left edge
  expect_disc(find_sphere(render_sphere(s), KeyOptions{}, "cut.png"), s);
  s = disc_photo(110.2, 121.7, 60.1);  // 1.8 px beyond the bottom edge
  expect_disc(find_sphere(render_sphere(s), KeyOptions{}, "cut.png"), s);
}

TEST(FindSphere, RefusesACentreBeyondTheFrameASquareAndAnEmptyPhoto) {
  const SpherePhoto beyond = disc_photo(55.0, 90.0, 60.0);  // reaches 5 px beyond the left edge
  test::expect_one_line_error([&] { find_sphere(render_sphere(beyond), KeyOptions{}, "beyond.png"); },
                              {"beyond.png: ", "beyond the frame"});
  const SpherePhoto mostly_out = disc_photo(-40.0, 90.0, 60.0);  // 27 % of the outline in the frame
  test::expect_one_line_error([&] { find_sphere(render_sphere(mostly_out), KeyOptions{}, "out.png"); },
                              {"out.png: ", "no sphere found", "a third"});
  SpherePhoto empty = disc_photo(100, 90, 0.0);
  const Image blank = render_sphere(empty);
  test::expect_one_line_error([&] { find_sphere(blank, KeyOptions{}, "empty.png"); },
                              {"empty.png: ", "no sphere found", "--key"});
  Image square = blank;
  for (int v = 50; v < 130; ++v)
    for (int u = 70; u < 150; ++u)
      for (int c = 0; c < 3; ++c) square.at(u, v, c) = 0.4f;
  test::expect_one_line_error([&] { find_sphere(square, KeyOptions{}, "square.png"); },
                              {"square.png: ", "no sphere found", "not round"});
}

void expect_red_green_fit(const Response& truth, const Response& start, const char* label) {
  const SpherePhoto s = red_green_photo(truth);
  CalibrationOptions o;
  o.response = start;
  const Calibration cal = calibrate_red_green(render_sphere(s), o, "rg.png");
  ASSERT_EQ(cal.lights.size(), 2u);
  const double a0 = angle_degrees(cal.lights[0].direction, s.lights[0].direction);
  const double a1 = angle_degrees(cal.lights[1].direction, s.lights[1].direction);
  const double i0 = cal.lights[0].intensity / s.lights[0].intensity - 1,
               i1 = cal.lights[1].intensity / s.lights[1].intensity - 1;
  const double re = response_error(cal.response, truth), start_error = response_error(start, truth);
  std::printf(
      "    %s: light errors %.3f, %.3f deg, intensity %+.2f %%, %+.2f %%, ambient %.4f (truth %.4f), response %.4f "
      "(start %.4f), RMS %.2f of 255, %d samples, %.0f ms\n",
      label, a0, a1, 100 * i0, 100 * i1, cal.ambient, s.ambient, re, start_error, 255 * cal.rms_residual, cal.samples,
      cal.ms);
  EXPECT_LT(a0, 1.0);
  EXPECT_LT(a1, 1.0);
  EXPECT_LT(std::fabs(i0), 0.02);
  EXPECT_LT(std::fabs(i1), 0.02);
  EXPECT_LT(re, 0.01);
  EXPECT_EQ(cal.response.kind, Response::Kind::Curve);
  EXPECT_LT(cal.rms_residual, 2.0 / 255);
}

TEST(CalibrateRedGreen, RecoversLightsAndResponseFromAnSrgbPhoto) {
  expect_red_green_fit(Response{}, Response{}, "srgb, from srgb");
  expect_red_green_fit(Response{}, gamma(2.2), "srgb, from gamma 2.2");
}

TEST(CalibrateRedGreen, RecoversLightsAndResponseFromAGamma22Photo) {
  expect_red_green_fit(gamma(2.2), gamma(2.2), "gamma 2.2, from gamma 2.2");
  expect_red_green_fit(gamma(2.2), Response{}, "gamma 2.2, from srgb");
}

TEST(CalibrateRedGreen, FitsTheResponseFromAFarStart) {
  // gamma 2.6 is 0.054 off sRGB in linear; the fit must come within 0.01 all the same.
  expect_red_green_fit(Response{}, gamma(2.6), "srgb, from gamma 2.6");
}

TEST(CalibrateRedGreen, KeepsTheGivenResponseWhenNotFittingIt) {
  const SpherePhoto s = red_green_photo(gamma(2.2));
  CalibrationOptions o;
  o.response = gamma(2.2);
  o.fit_response = false;
  const Calibration cal = calibrate_red_green(render_sphere(s), o, "rg.png");
  EXPECT_EQ(cal.response.kind, Response::Kind::Gamma);
  EXPECT_EQ(cal.response.gamma, 2.2);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_LT(angle_degrees(cal.lights[k].direction, s.lights[k].direction), 1.0);
    EXPECT_NEAR(cal.lights[k].intensity, s.lights[k].intensity, 0.02 * s.lights[k].intensity);
  }
  EXPECT_NEAR(cal.ambient, s.ambient, 0.002);
}

TEST(CalibrateRedGreen, RefusesSaturatedDarkAndCollinear) {
  SpherePhoto bright = red_green_photo(Response{});
  bright.lights[0].intensity = 2.0;
  test::expect_one_line_error([&] { calibrate_red_green(render_sphere(bright), {}, "bright.png"); },
                              {"bright.png: ", "red channel", "saturated"});
  SpherePhoto dark = red_green_photo(Response{});
  dark.ambient = 0;
  dark.lights[1].intensity = 0.001;
  test::expect_one_line_error([&] { calibrate_red_green(render_sphere(dark), {}, "dark.png"); },
                              {"dark.png: ", "green channel", "too dark"});
  SpherePhoto collinear = red_green_photo(Response{});
  collinear.lights[1] = {{0.72, 0.2, 0.66}, 0.6};
  test::expect_one_line_error([&] { calibrate_red_green(render_sphere(collinear), {}, "same.png"); },
                              {"same.png: ", "lights nearly collinear", "degrees apart"});
}

std::vector<Image> four_light_photos(std::vector<glm::dvec3>& directions) {
  const double c = std::sqrt(0.5);
  directions = {{-c, 0, c}, {c, 0, c}, {0, c, c}, {0, -c, c}};  // left, right, top, bottom at 45 degrees
  std::vector<Image> photos;
  for (std::size_t k = 0; k < directions.size(); ++k) {
    SpherePhoto s;
    s.cx = 99.4;
    s.cy = 101.7;
    s.r = 76.5;
    for (auto& l : s.lights) l = {directions[k], 0.8};
    s.seed = unsigned(11 + k);
    photos.push_back(render_sphere(s));
  }
  return photos;
}

TEST(CalibrateLights, FourLightsAt45DegreesElevation) {
  std::vector<glm::dvec3> truth;
  const std::vector<Image> photos = four_light_photos(truth);
  const Calibration cal = calibrate_lights(photos, {}, {"left.png", "right.png", "top.png", "bottom.png"});
  ASSERT_EQ(cal.lights.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    const double a = angle_degrees(cal.lights[k].direction, truth[k]);
    std::printf("    light %zu: %.3f deg off, intensity %.4f (truth 0.8)\n", k, a, cal.lights[k].intensity);
    EXPECT_LT(a, 1.0) << "light " << k;
    EXPECT_NEAR(cal.lights[k].intensity, 0.8, 0.016) << "light " << k;
  }
  std::printf("    response %.4f, RMS %.2f of 255, %d samples, %.0f ms\n", response_error(cal.response, Response{}),
              255 * cal.rms_residual, cal.samples, cal.ms);
  const std::string json = calibration_json(cal);
  EXPECT_NE(json.find("\"format\": \"mock3d-calibration/1\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"kind\": \"curve\""), std::string::npos) << json;
}

TEST(CalibrateLights, RefusesPhotosOfDifferentSizesNamingTheOddOne) {
  std::vector<glm::dvec3> truth;
  std::vector<Image> photos = four_light_photos(truth);
  photos[2] = Image(120, 100, 3, 0.5f);
  test::expect_one_line_error(
      [&] {
        calibrate_lights(photos, {}, {"left.png", "right.png", "top.png", "bottom.png"});
      },
      {"top.png: ", "120x100", "left.png is 200x200", "one size"});
}

TEST(CalibrateLights, RefusesLightsInOnePlaneThroughTheViewer) {
  std::vector<glm::dvec3> truth;
  std::vector<Image> photos = four_light_photos(truth);
  photos.resize(2);  // left and right only: n_y cannot be told
  CalibrationOptions o;
  o.fit_response = false;
  test::expect_one_line_error(
      [&] {
        calibrate_lights(photos, o, {"left.png", "right.png"});
      },
      {"left.png, right.png: ", "lights nearly collinear", "plane through the viewer"});
}

TEST(CalibrationJson, NamesItsFormatAndKeepsAGivenResponse) {
  Calibration cal;
  cal.lights = {{{0, 0, 1}, 0.9}};
  cal.response = gamma(2.2);
  const std::string json = calibration_json(cal);
  EXPECT_NE(json.find("\"format\": \"mock3d-calibration/1\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"gamma\": 2.2"), std::string::npos) << json;
  EXPECT_NE(json.find("\"direction\": [0, 0, 1]"), std::string::npos) << json;
}

}  // namespace
}  // namespace mock3d::capture
