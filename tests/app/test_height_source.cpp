// The integrated height of `diagnose`, handed back to the renderer as an absolute displacement:
// the impossible ring then casts the shadows of its nearest possible shape (SPEC §7).
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mock3d/core/image_io.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/examples.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

TEST(HeightSource, DiagnoseHeightRendersAsTheNearestPossibleShape) {
  const std::string dir = test::temp_dir();
  write_image(dir + "/ring.png", data::rasterise_shape(data::impossible_ring(0.28, 0.12, 0.45), 96, 96, {0.5, 0.5}, 2));
  const auto d = test::run_cli("diagnose '" + dir + "/ring.png' -o '" + dir + "/diag'");
  ASSERT_EQ(d.status, 0) << d.err;
  const auto report = nlohmann::json::parse(read_text_file(dir + "/diag/report.json"));
  const auto keys = report.at("height_source").at("layer_keys");
  const double s1 = keys.at("shadow").at("displacement_scale").get<double>();
  EXPECT_GT(s1, 0.0);
  // Two scenes, the painted (impossible) heights and the integrated (possible) ones, side by side.
  nlohmann::json layer = {{"shape", "ring.png"}, {"shadow", {{"gain", 60}}}};
  const nlohmann::json painted = {{"format", "mock3d-scene/1"}, {"light", {{"type", "directional"}, {"direction", {-1, 0.3, 0.5}}}},
                                  {"layers", {layer}}};
  layer["displacement"] = "diag/" + keys.at("displacement").get<std::string>();
  layer["displacement_mode"] = keys.at("displacement_mode");
  layer["shadow"]["normal_scale"] = 0;
  layer["shadow"]["displacement_scale"] = s1;
  nlohmann::json possible = painted;
  possible["layers"] = {layer};
  write_text_file(dir + "/painted.json", painted.dump());
  write_text_file(dir + "/possible.json", possible.dump());
  for (const char* name : {"painted", "possible"}) {
    const auto r = test::run_cli("render '" + dir + "/" + name + ".json' -o '" + dir + "/" + name + ".png' --view shadow");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const Image a = read_image(dir + "/painted.png", {ImageRole::Data, {}});
  const Image b = read_image(dir + "/possible.png", {ImageRole::Data, {}});
  // Both are finite shadow terms in [0, 1], and the impossible heights shadow differently.
  EXPECT_GT(test::mean_abs_diff(a, b), 1e-3);
  for (float x : b.pixels) ASSERT_TRUE(x >= 0.0f && x <= 1.0f);
}

}  // namespace
}  // namespace mock3d
