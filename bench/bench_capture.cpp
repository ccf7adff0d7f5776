// Photo capture (capture/capture.h) against the truth and against time: synthetic 256^2 photos
// of a sphere, a torus and a baked mesh (data/photos.h: 8-bit sRGB, white matte, cast shadows,
// inter-reflection, a little noise, lights at 45 degrees) captured in every mode; the angle to the
// known normals and the masks' IoU; the error maps as a picture; and the time of each mode at
// 1 MP with the calibration fit apart. Writes the "capture-accuracy" section of DIR/capture.md,
// DIR/capture-error.png and the "capture" section of DIR/performance.md.
//
//   mock3d-bench-capture [--out DIR]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "bench_support.h"
#include "mock3d/capture/calibration.h"
#include "mock3d/capture/capture.h"
#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/memory.h"
#include "mock3d/core/mesh.h"
#include "mock3d/data/meshes.h"
#include "mock3d/data/photos.h"
#include "mock3d/modeling/mesh_raycast.h"

namespace fs = std::filesystem;
using namespace mock3d;
using mock3d::bench::fmt;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Measure {
  double median = 0, p90 = 0, iou = 0;
  Image error;  ///< degrees per pixel (-1 outside)
};

Measure measure(const capture::Capture& c, const data::PhotoSubject& truth) {
  Measure r;
  r.error = Image(truth.width, truth.height, 1, -1.0f);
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
      const double d = std::acos(std::clamp(glm::dot(glm::normalize(n), glm::normalize(e)), -1.0, 1.0)) * 180 / kPi;
      a.push_back(d);
      r.error.at(u, v) = float(d);
    }
  std::sort(a.begin(), a.end());
  r.median = a[a.size() / 2];
  r.p90 = a[std::size_t(0.9 * double(a.size()))];
  r.iou = inter / uni;
  return r;
}

data::PhotoSubject baked_subject(int n) {
  const Mesh mesh = data::example_mesh("blockout");
  BakeOptions o;
  o.width = o.height = n;
  o.supersample = 2;
  Mesh fitted = mesh;
  const MeshFit fit = fit_to_unit_cube(mesh_bounds(fitted), {n, n, 0.06});
  apply_fit(fitted, fit);
  const BakedMaps maps = modeling::raycast_bake(fitted, o);
  return data::subject_from_maps(maps.normal, maps.displacement, maps.coverage);
}

struct Mode {
  std::string name;
  std::function<capture::Capture(const data::PhotoSubject&, int n)> run;
};

// The modes: each photographs the subject (and a sphere for its calibration) and captures it.
std::vector<Mode> modes() {
  const std::vector<std::string> names = {"left.png", "right.png", "top.png", "bottom.png"};
  return {
      {"red/green, uncalibrated (the seed)",
       [](const data::PhotoSubject& s, int) {
         return capture::capture_red_green(data::photograph(s, data::red_green_shot(45)), {}, nullptr, "photo.png");
       }},
      {"red/green, sphere-calibrated",
       [](const data::PhotoSubject& s, int n) {
         const data::Shot shot = data::red_green_shot(45);
         const capture::Calibration cal =
             capture::calibrate_red_green(data::photograph(data::sphere_subject(n), shot), {}, "sphere.png");
         return capture::capture_red_green(data::photograph(s, shot), {}, &cal, "photo.png");
       }},
      {"four lights, given directions",
       [names](const data::PhotoSubject& s, int) {
         std::vector<Image> photos;
         std::vector<capture::FittedLight> lights;
         for (const data::Shot& shot : data::four_light_shots(45)) {
           photos.push_back(data::photograph(s, shot));
           lights.push_back({shot.lights[0].direction, 1.0});
         }
         return capture::capture_lights(photos, lights, {}, names);
       }},
      {"four lights, sphere-fitted",
       [names](const data::PhotoSubject& s, int n) {
         std::vector<Image> photos, spheres;
         for (const data::Shot& shot : data::four_light_shots(45)) {
           photos.push_back(data::photograph(s, shot));
           spheres.push_back(data::photograph(data::sphere_subject(n), shot));
         }
         const capture::Calibration cal = capture::calibrate_lights(spheres, {}, names);
         return capture::capture_lights(photos, cal.lights, {}, names, &cal.response, cal.ambient);
       }},
  };
}

// A heat map of the angle error: black 0, through red and yellow to white at 30 degrees; grey
// outside the object.
Image heat(const Image& err) {
  Image out(err.width, err.height, 3, 0.0f, Encoding::SRGB);
  for (int v = 0; v < err.height; ++v)
    for (int u = 0; u < err.width; ++u) {
      const float e = err.at(u, v);
      if (e < 0) {
        for (int c = 0; c < 3; ++c) out.at(u, v, c) = 0.85f;
        continue;
      }
      const float t = std::min(e / 30.0f, 1.0f);
      out.at(u, v, 0) = std::min(1.0f, 3 * t);
      out.at(u, v, 1) = std::clamp(3 * t - 1, 0.0f, 1.0f);
      out.at(u, v, 2) = std::clamp(3 * t - 2, 0.0f, 1.0f);
    }
  return out;
}

Image side_by_side(const std::vector<Image>& images) {
  int w = 0, h = 0;
  for (const Image& i : images) {
    w += i.width + 4;
    h = std::max(h, i.height);
  }
  Image out(w, h, 3, 1.0f, Encoding::SRGB);
  int x = 0;
  for (const Image& i : images) {
    for (int v = 0; v < i.height; ++v)
      for (int u = 0; u < i.width; ++u)
        for (int c = 0; c < 3; ++c) out.at(x + u, v, c) = i.at(u, v, c);
    x += i.width + 4;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  mock3d::keep_freed_memory();
  std::string out = "docs";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--out DIR]\n", argv[0]);
      return 2;
    }
  }
  try {
    fs::create_directories(out);
    const int n = 256;
    const std::vector<std::pair<std::string, data::PhotoSubject>> subjects = {
        {"sphere", data::sphere_subject(n)}, {"torus", data::torus_subject(n)}, {"baked block-out mesh", baked_subject(n)}};
    std::vector<std::vector<std::string>> rows;
    std::vector<Image> maps;
    for (const Mode& m : modes())
      for (const auto& [name, subject] : subjects) {
        const capture::Capture c = m.run(subject, n);
        const Measure e = measure(c, subject);
        rows.push_back({m.name, name, fmt("%.2f", e.median), fmt("%.2f", e.p90), fmt("%.4f", e.iou),
                        fmt("%zu", c.report.filled_pixels), fmt("%zu", c.report.two_light_pixels)});
        std::fprintf(stderr, "%-38s %-22s median %6.2f p90 %6.2f IoU %.4f\n", m.name.c_str(), name.c_str(), e.median, e.p90, e.iou);
        if (name == "torus") maps.push_back(heat(e.error));
      }
    write_image((fs::path(out) / "capture-error.png").string(), side_by_side(maps));
    std::ostringstream md;
    md << "Measured by `mock3d-bench-capture` on " << n << " x " << n
       << " photos made by `data/photos.h`: white matte subjects, 8-bit sRGB, sensor noise 0.004, cast shadows, "
          "5 % inter-reflection, ambient 0.01, lights 45 degrees above the image plane (red/green: red from the right, "
          "green from the top; four lights: left, right, top, bottom). The angle is to the subject's true normals over "
          "the pixels both masks call the object; IoU is the captured mask against the true silhouette.\n\n"
       << bench::markdown_table({"mode", "subject", "median (deg)", "p90 (deg)", "mask IoU", "filled pixels", "two-light pixels"}, rows)
       << "\n![angle error on the torus](capture-error.png)\n\n"
          "The torus's error in each mode, left to right as in the table (black 0, red, yellow, white 30 degrees and "
          "more; grey outside).\n";
    bench::write_section((fs::path(out) / "capture.md").string(), "capture-accuracy", md.str());

    // Time at 1 MP, the calibration fit apart.
    const int big = 1024;
    const data::PhotoSubject s = data::sphere_subject(big);
    std::vector<std::vector<std::string>> times;
    {
      const data::Shot shot = data::red_green_shot(45);
      const Image photo = data::photograph(s, shot);
      capture::Calibration cal;
      const double fit_ms = bench::median_ms([&] { cal = capture::calibrate_red_green(photo, {}, "sphere.png"); }, 3);
      const double unc = bench::median_ms([&] { capture::capture_red_green(photo, {}, nullptr, "p.png"); }, 3);
      const double calib = bench::median_ms([&] { capture::capture_red_green(photo, {}, &cal, "p.png"); }, 3);
      times.push_back({"red/green, uncalibrated", fmt("%.0f", unc), "-"});
      times.push_back({"red/green, calibrated", fmt("%.0f", calib), fmt("%.0f", fit_ms)});
    }
    {
      std::vector<Image> photos;
      std::vector<capture::FittedLight> lights;
      for (const data::Shot& shot : data::four_light_shots(45)) {
        photos.push_back(data::photograph(s, shot));
        lights.push_back({shot.lights[0].direction, 1.0});
      }
      const std::vector<std::string> names = {"l", "r", "t", "b"};
      capture::Calibration cal;
      const double fit_ms = bench::median_ms([&] { cal = capture::calibrate_lights(photos, {}, names); }, 3);
      const double given = bench::median_ms([&] { capture::capture_lights(photos, lights, {}, names); }, 3);
      times.push_back({"four lights", fmt("%.0f", given), fmt("%.0f", fit_ms)});
    }
    std::ostringstream perf;
    perf << "## Photo capture (`mock3d capture`)\n\nMachine: " << bench::machine_description()
         << ". A 1024 x 1024 photo of a sphere (docs/capture.md has the accuracy); medians of 3 after a warm-up. The "
            "capture is everything after the photos are in memory: keying, the per-pixel solve, the fills, thickness "
            "and the shape map; the calibration fit (a sphere photo of the same size) is apart.\n\n"
         << bench::markdown_table({"mode", "capture ms", "calibration fit ms"}, times);
    bench::write_section((fs::path(out) / "performance.md").string(), "capture", perf.str());
    std::printf("%s\n%s\n", (fs::path(out) / "capture.md").string().c_str(), (fs::path(out) / "performance.md").string().c_str());
  } catch (const mock3d::Error& e) {
    std::fprintf(stderr, "mock3d-bench-capture: %s\n", e.what());
    return 2;
  }
  return 0;
}
