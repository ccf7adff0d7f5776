// Every bundled example through the command line, each command on the inputs `make-examples`
// writes: render every scene (and a light path), sketch every sketch, capture both capture
// examples, import both layered files and export one, bake a generated mesh and the bundled
// scanned one, diagnose a shape map. In `make test-asan` this is the AddressSanitizer +
// UndefinedBehaviorSanitizer run of the CLI on every example (every UB report is fatal there:
// -fno-sanitize-recover), which docs/reliability.md states; here it checks that each command
// accepts its own examples and writes what it says. Sizes are small: what is run matters, not
// the pixels (the examples' pixels are tested in tests/render/test_examples.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mock3d/core/image_io.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace mock3d {
namespace {

struct CliRun {
  std::string what, args;
  std::vector<std::string> writes;  ///< files the command must leave
};

TEST(EveryExample, RunsThroughTheCommandLine) {
  const std::string ex = test::temp_dir() + "/examples", out = test::temp_dir() + "/out";
  fs::create_directories(out);
  const test::CommandResult made = test::run_cli("make-examples " + ex);
  ASSERT_EQ(made.status, 0) << made.err;
  std::vector<CliRun> runs;
  int k = 0;
  std::vector<fs::path> scenes;
  for (const auto& e : fs::recursive_directory_iterator(ex)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".json" && (name == "scene.json" || name.find("-scene.json") != std::string::npos)) scenes.push_back(e.path());
  }
  std::sort(scenes.begin(), scenes.end());
  ASSERT_GE(scenes.size(), 20u) << "make-examples writes every scene";
  for (const fs::path& s : scenes) {
    const std::string o = out + "/scene" + std::to_string(k++) + ".png";
    runs.push_back({"render " + s.string(), "render " + s.string() + " --size 96x72 -o " + o, {o}});
  }
  const std::string path = out + "/orbit.json";
  {
    std::ofstream f(path);
    f << R"({"format": "mock3d-light-path/1", "keys": [{"frame": 1, "light": {"position": [0.1, 0.8, 0.6]}},)"
      << R"({"frame": 3, "light": {"position": [0.9, 0.8, 0.6]}}]})";
  }
  runs.push_back({"a light path", "render " + ex + "/torus/scene.json --size 64x64 --light-path " + path + " -o " + out + "/f_#.png",
                  {out + "/f_1.png", out + "/f_2.png", out + "/f_3.png"}});
  for (const std::string n : {"leaf", "pillow", "bottle", "head"}) {
    const std::string o = out + "/sketch_" + n + ".png";
    runs.push_back({"sketch " + n, "sketch " + ex + "/sketch_" + n + "/" + n + ".json --threads 2 -o " + o, {o}});
  }
  const std::string rg = ex + "/capture_red_green", li = ex + "/capture_lights";
  runs.push_back({"capture red-green", "capture red-green " + rg + "/photo.png --sphere " + rg + "/sphere.png -o " + out + "/rg.png",
                  {out + "/rg.png", out + "/rg-scene.json"}});
  runs.push_back({"capture lights",
                  "capture lights " + li + "/left.png " + li + "/right.png " + li + "/top.png " + li + "/bottom.png --spheres " + li +
                      "/sphere-left.png " + li + "/sphere-right.png " + li + "/sphere-top.png " + li + "/sphere-bottom.png -o " + out +
                      "/li.png",
                  {out + "/li.png", out + "/li-albedo.png"}});
  runs.push_back({"import-ora", "import-ora " + ex + "/layered/still_life.ora -o " + out + "/ora/scene.json", {out + "/ora/scene.json"}});
  runs.push_back({"import-psd", "import-psd " + ex + "/layered/still_life.psd -o " + out + "/psd/scene.json", {out + "/psd/scene.json"}});
  runs.push_back({"export-ora", "export-ora " + ex + "/two_layers/scene.json " + out + "/two.ora", {out + "/two.ora"}});
  runs.push_back({"make-mesh", "make-mesh teapot -o " + out + "/teapot.obj", {out + "/teapot.obj"}});
  runs.push_back({"bake", "bake " + out + "/teapot.obj --size 64 -o " + out + "/teapot.png", {out + "/teapot.png"}});
  runs.push_back({"bake a scanned mesh", "bake " + std::string(MOCK3D_SOURCE_DIR) + "/data/meshes/bunny00.off --size 48 -o " + out + "/bunny.png",
                  {out + "/bunny.png"}});
  runs.push_back({"diagnose", "diagnose " + ex + "/impossible_ring/shape.png -o " + out + "/diag", {out + "/diag"}});
  for (const CliRun& r : runs) {
    const bool quiet = r.args.rfind("make-mesh", 0) != 0;
    const test::CommandResult c = test::run_cli(r.args + (quiet ? " --quiet" : ""));
    EXPECT_EQ(c.status, 0) << r.what << ": " << c.err;
    EXPECT_EQ(c.err.find("runtime error"), std::string::npos) << r.what << ": " << c.err;  // an UndefinedBehaviorSanitizer report
    for (const std::string& w : r.writes) EXPECT_TRUE(fs::exists(w)) << r.what << " did not write " << w;
  }
}

}  // namespace
}  // namespace mock3d
