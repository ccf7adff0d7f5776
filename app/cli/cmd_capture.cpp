// `mock3d capture red-green | lights`: photographs to shape maps (SPEC §8, docs/capture.md).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "progress.h"
#include "mock3d/capture/calibration.h"
#include "mock3d/capture/capture.h"
#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/capture_examples.h"
#include "staged_outputs.h"

namespace fs = std::filesystem;

namespace mock3d::app {
namespace {


std::string sibling(const std::string& base, const std::string& suffix, const std::string& ext) {
  const fs::path p(base);
  return (p.parent_path() / (p.stem().string() + "-" + suffix + ext)).string();
}

std::string relative_to(const std::string& path, const std::string& dir) {
  return fs::proximate(fs::absolute(path), fs::absolute(dir.empty() ? "." : dir)).generic_string();
}

capture::CaptureOptions options_of(const CaptureArgs& a) {
  capture::CaptureOptions o;
  capture::parse_key(a.key, o.key, "--key");
  if (!(a.key_tolerance >= 0 && a.key_tolerance <= 255)) fail("--key-tolerance", "must be 0 to 255 (of 255 per channel)");
  o.key.tolerance = a.key_tolerance / 255.0;
  if (a.segment != "key" && a.segment != "grabcut") fail("--segment", "\"" + a.segment + "\" is not key or grabcut");
  o.key.grabcut = a.segment == "grabcut";
  if (a.red_from != "right" && a.red_from != "left") fail("--red-from", "\"" + a.red_from + "\" is not right or left");
  if (a.green_from != "top" && a.green_from != "bottom") fail("--green-from", "\"" + a.green_from + "\" is not top or bottom");
  o.red_from_left = a.red_from == "left";
  o.green_from_bottom = a.green_from == "bottom";
  o.response = capture::parse_response(a.response, "--response");
  o.thickness = capture::parse_thickness(a.thickness, "--thickness");
  return o;
}

void check_outputs(const CaptureArgs& a) {
  std::string ext = fs::path(a.output).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext != ".png" && ext != ".tif" && ext != ".tiff" && ext != ".exr")
    fail(a.output, "the shape map is data: write it as 16-bit .png or .tif, or float .exr");
  for (const std::string* p : {&a.output, &a.render, &a.scene}) {
    if (p->empty()) continue;
    const fs::path dir = fs::path(*p).has_parent_path() ? fs::path(*p).parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) fail(*p, "directory " + dir.string() + " does not exist");
  }
  if (!a.render.empty()) check_image_target(a.render);  // its format, before the capture's work
}

Image read_photo(const std::string& path) {
  ReadOptions ro;
  ro.role = ImageRole::Colour;
  return read_image(path, ro);
}

/// The scene that renders a capture: the shape map, the albedo as the light control image (or
/// default colours), a directional light from the upper left, ambient occlusion and shadows.
Scene capture_scene(const std::string& shape, const std::string& albedo, const std::string& scene_path) {
  const std::string dir = fs::path(scene_path).parent_path().string();
  nlohmann::json layer = {{"name", fs::path(shape).stem().string()},
                          {"shape", relative_to(shape, dir)},
                          {"dark", "#221c28"},
                          {"light", albedo.empty() ? nlohmann::json("#f0e4d4") : nlohmann::json(relative_to(albedo, dir))},
                          {"ambient_occlusion", {{"radius", 4}}},
                          {"shadow", {{"thickness_scale", 0.1}}}};
  const nlohmann::json scene = {{"format", kSceneFormat},
                                {"background", "#e8e2d6"},
                                {"light", {{"type", "directional"}, {"direction", {-0.45, 0.55, 0.70}}}},
                                {"layers", nlohmann::json::array({layer})}};
  return parse_scene(scene.dump(), scene_path, dir.empty() ? "." : dir);
}

std::vector<std::string> write_outputs(const CaptureArgs& a, const capture::Capture& c, const capture::Calibration* cal) {
  StagedOutputs files;
  files.data_map(a.output, c.shape);
  const std::string ext = fs::path(a.output).extension().string();
  std::string albedo;
  if (!c.albedo.empty()) {
    albedo = sibling(a.output, "albedo", ext == ".exr" ? ".exr" : ".png");
    write_image(files.stage(albedo), c.albedo);
  }
  const std::string scene_path = a.scene.empty() ? sibling(a.output, "scene", ".json") : a.scene;
  const Scene scene = capture_scene(a.output, albedo, scene_path);
  write_text_file(files.stage(scene_path), scene_to_json(scene));
  if (cal) write_text_file(files.stage(sibling(a.output, "calibration", ".json")), capture::calibration_json(*cal));
  if (!a.render.empty()) files.render(scene, a.render);
  return files.commit();
}

void print_report(const CaptureArgs& a, const capture::Capture& c, const capture::Calibration* cal) {
  if (cal && !a.quiet)
    std::fprintf(stderr, "calibration: %d sphere pixels, RMS residual %.4f (of 1; %.2f of 255), response %s, fit %.0f ms\n",
                 cal->samples, cal->rms_residual, 255.0 * cal->rms_residual, cal->response.describe().c_str(), cal->ms);
  if (!a.stats) return;
  const capture::CaptureReport& r = c.report;
  std::fprintf(stderr, "%s: %zu object pixels, %zu filled from neighbours, %zu from two lights, %zu samples dropped; %.1f ms\n",
               r.mode.c_str(), r.object_pixels, r.filled_pixels, r.two_light_pixels, r.dropped_samples, r.ms);
}

void add_common(CLI::App* cmd, CaptureArgs& a) {
  cmd->add_flag("--quiet", a.quiet, "No progress line (none anyway when stderr is not a terminal) and no calibration line");
  cmd->add_option("-o,--output", a.output,
                  "Shape map to write (16-bit .png/.tif or float .exr; R, G normal, B thickness, A the object's mask); "
                  "the scene, the albedo and the calibration are written beside it, named after it")
      ->required();
  cmd->add_option("--key", a.key, "Background colour: auto (from the image border), #rrggbb or r,g,b")->capture_default_str();
  cmd->add_option("--key-tolerance", a.key_tolerance, "Background: within this of the key in every channel (of 255)")
      ->capture_default_str();
  cmd->add_option("--segment", a.segment, "key (the key colour alone) | grabcut (refined by OpenCV's GrabCut)")->capture_default_str();
  cmd->add_option("--response", a.response, "The camera's response: srgb | linear | gamma=G (a sphere calibration refits it)")
      ->capture_default_str();
  cmd->add_option("--thickness", a.thickness, "Thickness in the object: a number T in [0, 1], inflate, or an image")
      ->capture_default_str();
  cmd->add_option("--render", a.render, "Also render the scene to this image");
  cmd->add_option("--scene", a.scene, "Scene file to write (default: <output>-scene.json)");
  cmd->add_flag("--stats", a.stats, "Print what the capture did and its time");
}

}  // namespace

std::vector<std::string> run_red_green(const CaptureArgs& a) {
  Progress progress(a.quiet);
  check_outputs(a);
  const capture::CaptureOptions o = options_of(a);
  const Image photo = read_photo(a.photos.at(0));
  std::unique_ptr<capture::Calibration> cal;
  if (!a.sphere.empty()) {
    capture::CalibrationOptions co;
    co.response = o.response;
    co.key = o.key;
    const Image sphere = read_photo(a.sphere);
    if (sphere.width != photo.width || sphere.height != photo.height)
      fail(a.sphere, "the sphere photo is " + std::to_string(sphere.width) + "x" + std::to_string(sphere.height) +
                         " but " + a.photos[0] + " is " + std::to_string(photo.width) + "x" + std::to_string(photo.height) +
                         ": take both with one camera and lens");
    progress.show("capture: calibrating from " + a.sphere);
    cal = std::make_unique<capture::Calibration>(capture::calibrate_red_green(sphere, co, a.sphere));
  }
  progress.show("capture: " + a.photos[0] + ", " + std::to_string(photo.width) + "x" + std::to_string(photo.height));
  const capture::Capture c = capture::capture_red_green(photo, o, cal.get(), a.photos[0]);
  progress.clear();
  print_report(a, c, cal.get());
  return write_outputs(a, c, cal.get());
}

namespace {
glm::dvec3 parse_dir(const std::string& text) {
  double v[3];
  parse_vec3(text, "--dirs", v);
  const glm::dvec3 d(v[0], v[1], v[2]);
  if (!(d.x * d.x + d.y * d.y + d.z * d.z > 0)) fail("--dirs", "\"" + text + "\" is the zero vector");
  return d;
}

}  // namespace

std::vector<std::string> run_lights(const CaptureArgs& a) {
  Progress progress(a.quiet);
  check_outputs(a);
  const capture::CaptureOptions o = options_of(a);
  const std::size_t m = a.photos.size();
  if (m < 3) fail(a.photos.empty() ? "capture lights" : a.photos[0], "photometric stereo needs three or more photos");
  if (a.spheres.empty() == a.dirs.empty())
    fail(a.spheres.empty() ? "--dirs" : "--spheres", "give the lights either as --dirs (one x,y,z per photo) or as --spheres "
                                                      "(one sphere photo per photo), not both and not neither");
  if (!a.dirs.empty() && a.dirs.size() != m)
    fail("--dirs", std::to_string(a.dirs.size()) + " direction(s) for " + std::to_string(m) + " photos: give one per photo, in their order");
  if (!a.spheres.empty() && a.spheres.size() != m)
    fail("--spheres", std::to_string(a.spheres.size()) + " sphere photo(s) for " + std::to_string(m) +
                          " photos: give one per photo, in their order");
  std::vector<capture::FittedLight> lights;
  for (const std::string& d : a.dirs) lights.push_back({parse_dir(d), 1.0});
  std::vector<Image> photos;
  for (const std::string& p : a.photos) photos.push_back(read_photo(p));
  std::unique_ptr<capture::Calibration> cal;
  if (!a.spheres.empty()) {
    std::vector<Image> spheres;
    for (const std::string& p : a.spheres) spheres.push_back(read_photo(p));
    capture::CalibrationOptions co;
    co.response = o.response;
    co.key = o.key;
    progress.show("capture: calibrating from " + std::to_string(a.spheres.size()) + " sphere photos");
    cal = std::make_unique<capture::Calibration>(capture::calibrate_lights(spheres, co, a.spheres));
    lights = cal->lights;
  }
  progress.show("capture: " + std::to_string(photos.size()) + " photos");
  const capture::Capture c =
      capture::capture_lights(photos, lights, o, a.photos, cal ? &cal->response : nullptr, cal ? cal->ambient : 0.0);
  progress.clear();
  print_report(a, c, cal.get());
  return write_outputs(a, c, cal.get());
}

std::string capture_example(const data::CaptureExample& e) {
  CaptureArgs a;
  a.photos = e.photos;
  a.output = (fs::path(e.folder) / "shape.png").string();
  a.thickness = "inflate";
  a.quiet = true;  // make-examples lists the scenes it wrote and nothing else
  if (e.photos.size() == 1) {
    a.sphere = e.spheres.at(0);
    run_red_green(a);
  } else {
    a.spheres = e.spheres;
    run_lights(a);
  }
  return sibling(a.output, "scene", ".json");
}

void register_capture(CLI::App& app) {
  CLI::App* cap = app.add_subcommand("capture", "Photographs to shape maps: red/green light, or several white lights");
  cap->require_subcommand(1);
  {
    auto a = std::make_shared<CaptureArgs>();
    CLI::App* cmd = cap->add_subcommand(
        "red-green", "One photo under a red light (right) and a green light (top): the seed's set-up, calibrated by a sphere photo");
    cmd->add_option("photo", a->photos, "The photo (sRGB-encoded unless --response says otherwise)")->required()->expected(1);
    cmd->add_option("--sphere", a->sphere, "A photo of a matte sphere under the same lights and camera: fits the lights and response");
    cmd->add_option("--red-from", a->red_from, "right | left: where the red light stood (uncalibrated)")->capture_default_str();
    cmd->add_option("--green-from", a->green_from, "top | bottom: where the green light stood (uncalibrated)")->capture_default_str();
    add_common(cmd, *a);
    cmd->footer("\nWithout --sphere each channel is normalised over the object and taken as n0, n1 (the seed's method;\n"
                "exact only for lights in the image plane). docs/capture.md compares the methods.");
    cmd->callback([a] {
      for (const std::string& t : run_red_green(*a)) std::printf("%s\n", t.c_str());
    });
  }
  {
    auto a = std::make_shared<CaptureArgs>();
    CLI::App* cmd = cap->add_subcommand("lights", "Three or more photos, each under one white light: photometric stereo");
    cmd->add_option("photos", a->photos, "The photos, one per light")->required();
    cmd->add_option("--spheres", a->spheres, "One sphere photo per photo, in their order: fits the lights and response");
    cmd->add_option("--dirs", a->dirs, "One light direction x,y,z per photo, in their order (scene axes: x right, y up, z toward "
                                       "you; from the object toward the light; any length)");
    add_common(cmd, *a);
    cmd->callback([a] {
      for (const std::string& t : run_lights(*a)) std::printf("%s\n", t.c_str());
    });
  }
}

}  // namespace mock3d::app
