// Photographs to shape maps (capture.h) against the truth: synthetic photos of known shapes
// (data/photos.h: 256^2, 8-bit sRGB, white matte, cast shadows, some inter-reflection, lights at
// 45 degrees) captured in every mode, the angle to the known normals measured and held to the
// targets of docs/capture.md; the masks against the true silhouettes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "mock3d/capture/calibration.h"
#include "mock3d/capture/capture.h"
#include "mock3d/core/error.h"
#include "mock3d/data/meshes.h"
#include "mock3d/data/photos.h"
#include "mock3d/core/mesh.h"
#include "mock3d/modeling/mesh_raycast.h"

namespace mock3d {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Angles {
  double median = 0, p90 = 0, iou = 0;
};

// Angle (degrees) between the captured and the true normals over the pixels both call the object;
// IoU of the masks (the truth's > 0.5).
Angles measure(const capture::Capture& c, const data::PhotoSubject& truth) {
  std::vector<double> a;
  double inter = 0, uni = 0;
  for (int v = 0; v < truth.height; ++v)
    for (int u = 0; u < truth.width; ++u) {
      const bool t = truth.mask.at(u, v) > 0.5f, m = c.mask.at(u, v) > 0.5f;
      inter += t && m;
      uni += t || m;
      if (!(t && m)) continue;
      const glm::dvec3 n(c.normal.at(u, v, 0), c.normal.at(u, v, 1), c.normal.at(u, v, 2));
      const glm::dvec3 e(truth.normal.at(u, v, 0), truth.normal.at(u, v, 1), truth.normal.at(u, v, 2));
      a.push_back(std::acos(std::clamp(glm::dot(glm::normalize(n), glm::normalize(e)), -1.0, 1.0)) * 180 / kPi);
    }
  std::sort(a.begin(), a.end());
  Angles r;
  r.median = a[a.size() / 2];
  r.p90 = a[std::size_t(0.9 * double(a.size()))];
  r.iou = inter / uni;
  return r;
}

capture::CaptureOptions default_options() { return capture::CaptureOptions{}; }

// The block-out mesh (a base, a tower, an arch-like overhang, a sphere, a torus) baked by the
// CPU ray caster: flat faces seen head-on and long cast shadows.
data::PhotoSubject baked_subject(int n) {
  Mesh fitted = data::example_mesh("blockout");
  BakeOptions o;
  o.width = o.height = n;
  o.supersample = 2;
  apply_fit(fitted, fit_to_unit_cube(mesh_bounds(fitted), {n, n, 0.06}));
  const BakedMaps maps = modeling::raycast_bake(fitted, o);
  return data::subject_from_maps(maps.normal, maps.displacement, maps.coverage);
}

std::vector<data::PhotoSubject> subjects() { return {data::sphere_subject(256), data::torus_subject(256), baked_subject(256)}; }

TEST(Capture, CalibratedRedGreenMeetsItsTargets) {
  for (const auto& subject : subjects()) {
    const data::Shot shot = data::red_green_shot(45);
    const Image photo = data::photograph(subject, shot);
    // The sphere photographed the same way, and the fit from it.
    const Image sphere = data::photograph(data::sphere_subject(256), shot);
    capture::CalibrationOptions co;
    const capture::Calibration cal = capture::calibrate_red_green(sphere, co, "sphere.png");
    const capture::Capture c = capture::capture_red_green(photo, default_options(), &cal, "photo.png");
    const Angles a = measure(c, subject);
    std::printf("red/green calibrated: median %.2f, p90 %.2f deg, IoU %.4f (%zu filled)\n", a.median, a.p90, a.iou,
                c.report.filled_pixels);
    EXPECT_LE(a.median, 4.0);
    EXPECT_LE(a.p90, 30.0);
    EXPECT_GE(a.iou, 0.97);
  }
}

TEST(Capture, UncalibratedRedGreenIsTheBaselineAndFarBehind) {
  const data::PhotoSubject subject = data::sphere_subject(256);
  const Image photo = data::photograph(subject, data::red_green_shot(45));
  const capture::Capture c = capture::capture_red_green(photo, default_options(), nullptr, "photo.png");
  const Angles a = measure(c, subject);
  std::printf("red/green uncalibrated: median %.2f, p90 %.2f deg, IoU %.4f\n", a.median, a.p90, a.iou);
  EXPECT_GE(a.iou, 0.97);
  // With the lights at 45 degrees its channels are not n0 and n1: measured, not a target, but it
  // must stay a shape (the top faces up, the right faces right).
  EXPECT_GT(c.normal.at(128, 40, 1), 0.3f);
  EXPECT_GT(c.normal.at(215, 128, 0), 0.3f);
  // The seed's flips: red from the left mirrors n0.
  capture::CaptureOptions o = default_options();
  o.red_from_left = true;
  const capture::Capture f = capture::capture_red_green(photo, o, nullptr, "photo.png");
  EXPECT_NEAR(f.normal.at(215, 128, 0), -c.normal.at(215, 128, 0), 1e-6f);
}

TEST(Capture, FourLightsMeetTheirTargetsWithGivenAndFittedDirections) {
  const std::vector<data::Shot> shots = data::four_light_shots(45);
  for (const auto& subject : subjects()) {
    std::vector<Image> photos, spheres;
    std::vector<capture::FittedLight> given;
    for (const data::Shot& s : shots) {
      photos.push_back(data::photograph(subject, s));
      spheres.push_back(data::photograph(data::sphere_subject(256), s));
      given.push_back({s.lights[0].direction, 1.0});
    }
    const std::vector<std::string> names = {"left.png", "right.png", "top.png", "bottom.png"};
    {
      const capture::Capture c = capture::capture_lights(photos, given, default_options(), names);
      const Angles a = measure(c, subject);
      std::printf("four lights, given directions: median %.2f, p90 %.2f deg, IoU %.4f (%zu samples dropped)\n", a.median,
                  a.p90, a.iou, c.report.dropped_samples);
      EXPECT_LE(a.median, 1.5);
      EXPECT_LE(a.p90, 8.0);
      EXPECT_GE(a.iou, 0.97);
    }
    {
      capture::CalibrationOptions co;
      const capture::Calibration cal = capture::calibrate_lights(spheres, co, names);
      const capture::Capture c = capture::capture_lights(photos, cal.lights, default_options(), names, &cal.response, cal.ambient);
      const Angles a = measure(c, subject);
      std::printf("four lights, sphere-fitted: median %.2f, p90 %.2f deg, IoU %.4f\n", a.median, a.p90, a.iou);
      EXPECT_LE(a.median, 1.5);
      EXPECT_LE(a.p90, 8.0);
      EXPECT_GE(a.iou, 0.97);
    }
  }
}

TEST(Capture, TheBackgroundHasNoThicknessAndTheObjectItsOwn) {
  const data::PhotoSubject subject = data::sphere_subject(128);
  const Image photo = data::photograph(subject, data::red_green_shot(45));
  capture::CaptureOptions o = default_options();
  o.thickness = capture::parse_thickness("0.7");
  const capture::Capture c = capture::capture_red_green(photo, o, nullptr, "photo.png");
  EXPECT_EQ(c.shape.at(2, 2, 2), 0.0f) << "the background does not refract";
  EXPECT_EQ(c.shape.at(2, 2, 3), 0.0f);
  EXPECT_NEAR(c.shape.at(64, 64, 2), 0.7f, 1e-6f);
  o.thickness = capture::parse_thickness("inflate");
  const capture::Capture inflated = capture::capture_red_green(photo, o, nullptr, "photo.png");
  EXPECT_GT(inflated.shape.at(64, 64, 2), 0.95f) << "thickest in the middle";
  EXPECT_LT(inflated.shape.at(64, 64 - 48, 2), 0.6f);
  EXPECT_THROW(capture::parse_thickness("1.5"), Error);
  EXPECT_THROW(capture::parse_thickness("no-such-thickness.png"), Error);
}

TEST(Capture, PhotometricStereoRefusesWhatCannotWork) {
  const data::PhotoSubject subject = data::sphere_subject(64);
  const std::vector<data::Shot> shots = data::four_light_shots(45);
  std::vector<Image> photos;
  std::vector<capture::FittedLight> lights;
  for (const data::Shot& s : shots) {
    photos.push_back(data::photograph(subject, s));
    lights.push_back({s.lights[0].direction, 1.0});
  }
  const std::vector<std::string> names = {"a.png", "b.png", "c.png", "d.png"};
  EXPECT_THROW(capture::capture_lights({photos[0], photos[1]}, {lights[0], lights[1]}, default_options(), {"a.png", "b.png"}),
               Error);
  std::vector<Image> odd = photos;
  odd[2] = data::photograph(data::sphere_subject(80), shots[2]);
  try {
    capture::capture_lights(odd, lights, default_options(), names);
    ADD_FAILURE() << "photos of different sizes accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("c.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mock3d
