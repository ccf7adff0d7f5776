// `mock3d capture` through its command line (docs/capture.md): both modes write their documented
// outputs from synthetic photos; every degenerate photo and bad option is refused with status 2,
// one line naming the file, and nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "mock3d/core/image_io.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/photos.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace mock3d {
namespace {

using test::run_cli;

void expect_refusal(const test::CommandResult& r, const std::vector<std::string>& parts) {
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("mock3d: error: ", 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
  for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << "\"" << p << "\" missing in: " << r.err;
}

std::vector<std::string> files_in(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string q(const std::string& s) { return "'" + s + "'"; }

TEST(CaptureCli, HelpNamesBothModesAndTheirOptions) {
  const auto rg = run_cli("capture red-green --help");
  EXPECT_EQ(rg.status, 0);
  for (const char* f : {"capture red-green", "-o", "--sphere", "--key", "--segment", "--red-from", "--green-from",
                        "--response", "--thickness", "--render"})
    EXPECT_NE(rg.out.find(f), std::string::npos) << f;
  const auto li = run_cli("capture lights --help");
  EXPECT_EQ(li.status, 0);
  for (const char* f : {"capture lights", "--spheres", "--dirs", "--key-tolerance", "--segment", "--render"})
    EXPECT_NE(li.out.find(f), std::string::npos) << f;
}

TEST(CaptureCli, RedGreenWithASphereWritesTheShapeTheSceneAndTheCalibration) {
  const std::string dir = test::temp_dir();
  const data::Shot shot = data::red_green_shot(45);
  write_image(dir + "/photo.png", data::photograph(data::torus_subject(128), shot));
  write_image(dir + "/sphere.png", data::photograph(data::sphere_subject(128), shot));
  fs::create_directories(dir + "/out");
  const auto r = run_cli("capture red-green " + q(dir + "/photo.png") + " -o " + q(dir + "/out/shape.png") + " --sphere " +
                         q(dir + "/sphere.png") + " --thickness inflate --render " + q(dir + "/out/lit.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("RMS residual"), std::string::npos) << "the fitted residual is printed: " << r.err;
  EXPECT_EQ(files_in(dir + "/out"),
            (std::vector<std::string>{"lit.png", "shape-calibration.json", "shape-scene.json", "shape.png"}));
  const std::string cal = read_text_file(dir + "/out/shape-calibration.json");
  for (const char* k : {"mock3d-calibration/1", "lights", "direction", "response", "rms_residual"})
    EXPECT_NE(cal.find(k), std::string::npos) << k;
  ReadOptions ro;
  ro.role = ImageRole::Data;
  const Image shape = read_image(dir + "/out/shape.png", ro);
  EXPECT_EQ(shape.channels, 4);
  EXPECT_EQ(shape.at(2, 2, 3), 0.0f) << "background";
  EXPECT_EQ(shape.at(2, 2, 2), 0.0f) << "the background does not refract";
}

TEST(CaptureCli, LightsWithDirectionsWriteTheAlbedoToo) {
  const std::string dir = test::temp_dir();
  std::string photos, dirs;
  const char* names[] = {"left", "right", "top", "bottom"};
  int k = 0;
  for (const data::Shot& s : data::four_light_shots(45)) {
    const std::string p = dir + "/" + names[k++] + ".png";
    write_image(p, data::photograph(data::sphere_subject(96), s));
    photos += " " + q(p);
    const glm::dvec3 d = s.lights[0].direction;
    dirs += " " + std::to_string(d.x) + "," + std::to_string(d.y) + "," + std::to_string(d.z);
  }
  const auto r = run_cli("capture lights" + photos + " -o " + q(dir + "/shape.png") + " --dirs" + dirs + " --stats");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"shape.png", "shape-albedo.png", "shape-scene.json"}) EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  EXPECT_FALSE(fs::exists(dir + "/shape-calibration.json")) << "no calibration without spheres";
  const Image albedo = read_image(dir + "/shape-albedo.png");
  EXPECT_GT(albedo.at(48, 48, 0), 0.9f) << "a white object";
}

struct Refusal {
  const char* what;
  std::function<void(const std::string& dir)> make;  ///< writes photo.png (and sphere.png)
  std::string args;                                  ///< after "capture "
  std::vector<std::string> parts;
};

TEST(CaptureCli, DegeneratePhotosAndBadOptionsAreRefused) {
  const data::Shot shot = data::red_green_shot(45);
  auto photo = [&](const std::string& dir) { write_image(dir + "/photo.png", data::photograph(data::torus_subject(96), shot)); };
  auto sphere_of = [&](const data::PhotoSubject& s, const data::Shot& sh) {
    return [s, sh, photo](const std::string& dir) {
      photo(dir);
      write_image(dir + "/sphere.png", data::photograph(s, sh));
    };
  };
  data::Shot bright = shot, dark = shot, collinear = shot;
  bright.camera.exposure = 4.0;
  dark.camera.exposure = 0.0003;  // a mean of about 1 of 255 (sRGB lifts the darks)
  dark.camera.noise = 0;
  dark.ambient = 0;
  collinear.lights[1].direction = collinear.lights[0].direction;
  data::PhotoSubject blank = data::sphere_subject(96);
  for (float& m : blank.mask.pixels) m = 0.0f;
  // A sphere whose centre lies beyond the right edge of the frame.
  data::PhotoSubject beyond = data::sphere_subject(96, 0.3);
  {
    data::PhotoSubject moved = beyond;
    for (int v = 0; v < 96; ++v)
      for (int u = 0; u < 96; ++u) {
        const int src = u - 50;
        for (int c = 0; c < 3; ++c) moved.normal.at(u, v, c) = src >= 0 ? beyond.normal.at(src, v, c) : 0.0f;
        moved.mask.at(u, v) = src >= 0 ? beyond.mask.at(src, v) : 0.0f;
        moved.height_map.at(u, v) = src >= 0 ? beyond.height_map.at(src, v) : 0.0f;
      }
    beyond = moved;
  }
  const std::string rg = "red-green 'DIR/photo.png' -o 'DIR/shape.png' --sphere 'DIR/sphere.png'";
  const std::vector<Refusal> cases = {
      {"no sphere", sphere_of(blank, shot), rg, {"sphere.png", "no sphere"}},
      {"sphere beyond the frame", sphere_of(beyond, shot), rg, {"sphere.png", "frame"}},
      {"saturated", sphere_of(data::sphere_subject(96), bright), rg, {"sphere.png", "saturated"}},
      {"too dark", sphere_of(data::sphere_subject(96), dark), rg, {"sphere.png", "dark"}},
      {"collinear lights", sphere_of(data::sphere_subject(96), collinear), rg, {"sphere.png", "collinear"}},
      {"sphere of another size",
       [&](const std::string& dir) {
         photo(dir);
         write_image(dir + "/sphere.png", data::photograph(data::sphere_subject(80), shot));
       },
       rg, {"sphere.png"}},
      {"key tolerance", photo, "red-green 'DIR/photo.png' -o 'DIR/shape.png' --key-tolerance 300", {"--key-tolerance"}},
      {"bad key", photo, "red-green 'DIR/photo.png' -o 'DIR/shape.png' --key purple", {"--key"}},
      {"bad response", photo, "red-green 'DIR/photo.png' -o 'DIR/shape.png' --response gamma=x", {"--response"}},
      {"bad thickness", photo, "red-green 'DIR/photo.png' -o 'DIR/shape.png' --thickness 2", {"--thickness"}},
      {"bad red-from", photo, "red-green 'DIR/photo.png' -o 'DIR/shape.png' --red-from up", {"--red-from"}},
      {"too few photos", photo, "lights 'DIR/photo.png' 'DIR/photo.png' -o 'DIR/shape.png' --dirs 1,0,1 0,1,1", {"three"}},
      {"dirs and spheres", photo,
       "lights 'DIR/photo.png' 'DIR/photo.png' 'DIR/photo.png' -o 'DIR/shape.png' --dirs 1,0,1 0,1,1 0,0,1 --spheres 'DIR/photo.png'",
       {"--dirs"}},
      {"a direction too few", photo, "lights 'DIR/photo.png' 'DIR/photo.png' 'DIR/photo.png' -o 'DIR/shape.png' --dirs 1,0,1 0,1,1",
       {"--dirs", "2"}},
      {"a zero direction", photo, "lights 'DIR/photo.png' 'DIR/photo.png' 'DIR/photo.png' -o 'DIR/shape.png' --dirs 1,0,1 0,1,1 0,0,0",
       {"--dirs", "zero"}},
  };
  for (const Refusal& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string dir = test::temp_dir() + "/" + std::to_string(&c - &cases[0]);
    fs::create_directories(dir);
    c.make(dir);
    const std::vector<std::string> before = files_in(dir);
    std::string args = c.args;
    for (std::size_t at; (at = args.find("DIR")) != std::string::npos;) args.replace(at, 3, dir);
    expect_refusal(run_cli("capture " + args), c.parts);
    EXPECT_EQ(files_in(dir), before) << "nothing written";
  }
}

}  // namespace
}  // namespace mock3d
