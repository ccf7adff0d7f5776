// `mock3d diagnose` end to end: outputs, figures that tell an impossible map from a possible
// one, and bad input (no domain, one pixel, NaN pixels, mismatched mask, wrong solver).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mock3d/core/image_io.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/examples.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace mock3d {
namespace {


std::string write_shape(const std::string& dir, const std::string& name, const Image& img) {
  const std::string p = dir + "/" + name;
  write_image(p, img);
  return p;
}

nlohmann::json report(const std::string& out) { return nlohmann::json::parse(read_text_file(out + "/report.json")); }

const char* kFiles[] = {"curl.exr", "curl.png", "height.exr", "height.png", "residual.exr", "residual.png", "report.json"};

TEST(DiagnoseCli, ImpossibleRingIsReportedAndTheLeanFreeRingIsNot) {
  const std::string in = test::temp_dir(), out = in + "/ring-out", out2 = in + "/possible-out";
  const int n = 128;
  const std::string ring =
      write_shape(in, "ring.png", data::rasterise_shape(data::impossible_ring(0.28, 0.12, 0.45), n, n, {0.5, 0.5}));
  const std::string possible =
      write_shape(in, "possible.png", data::rasterise_shape(data::impossible_ring(0.28, 0.12, 0.0), n, n, {0.5, 0.5}));
  const test::CommandResult r = test::run_cli("diagnose '" + ring + "' -o '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : kFiles) EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  const auto j = report(out);
  EXPECT_GT(j["integrability"]["non_integrable_share"].get<double>(), 0.2);
  ASSERT_GE(j["regions"]["worst"].size(), 1u);
  const auto bbox = j["regions"]["worst"][0]["bbox"];
  // The ring spans pixels ~13..114: the worst region is the ring, not a speck.
  EXPECT_LT(bbox[0].get<int>(), 25);
  EXPECT_GT(bbox[2].get<int>(), 103);
  EXPECT_GT(j["input"]["partial_pixels_left_out"].get<int>(), 0);
  EXPECT_NE(r.err.find("non-integrable"), std::string::npos);

  ASSERT_EQ(test::run_cli("diagnose '" + possible + "' -o '" + out2 + "'").status, 0);
  const auto k = report(out2);
  EXPECT_LT(k["integrability"]["non_integrable_share"].get<double>(), 0.01);
  EXPECT_EQ(k["regions"]["count"].get<int>(), 0);
  EXPECT_GT(j["curl"]["total_abs"].get<double>(), 10 * k["curl"]["total_abs"].get<double>());

  // The curl map itself: mean |curl| over the tube, as written to curl.exr.
  auto tube_curl = [&](const std::string& dir) {
    const Image c = read_image(dir + "/curl.exr", {ImageRole::Data, {}});
    double s = 0;
    int m = 0;
    for (int v = 0; v < n; ++v)
      for (int u = 0; u < n; ++u) {
        const double rho = std::hypot((u + 0.5) / n - 0.5, (v + 0.5) / n - 0.5);
        if (std::fabs(rho - 0.28) < 0.09) {
          s += std::fabs(double(c.at(u, v)));
          ++m;
        }
      }
    return s / m;
  };
  EXPECT_GT(tube_curl(out), 100 * tube_curl(out2));
}

TEST(DiagnoseCli, RobustSolverWritesItsHeightBesideTheLeastSquaresFigures) {
  const std::string in = test::temp_dir(), out = in + "/out";
  const std::string ring =
      write_shape(in, "ring.png", data::rasterise_shape(data::impossible_ring(0.28, 0.12, 0.45), 64, 64, {0.5, 0.5}));
  const test::CommandResult r = test::run_cli("diagnose '" + ring + "' -o '" + out + "' --solver robust --max-iterations 5");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = report(out);
  EXPECT_EQ(j["height"]["solver"], "robust");
  EXPECT_EQ(j["height"]["iterations"], 5);
  EXPECT_EQ(j["solver"]["name"], "multigrid");
}

// The outputs of one run are written all or nothing: with report.json taken by a folder the run
// fails naming it before writing anything, and the earlier results in the folder stay as they were.
TEST(DiagnoseCli, AFailedRunLeavesTheOutputFolderAsItWas) {
  const std::string in = test::temp_dir(), out = in + "/out";
  const std::string ring =
      write_shape(in, "ring.png", data::rasterise_shape(data::impossible_ring(0.28, 0.12, 0.45), 48, 48, {0.5, 0.5}));
  fs::create_directories(out + "/report.json");
  write_text_file(out + "/curl.png", "an earlier result");
  const test::CommandResult r = test::run_cli("diagnose '" + ring + "' -o '" + out + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("report.json"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(read_text_file(out + "/curl.png"), "an earlier result");
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(out)) left.push_back(e.path().filename().string());
  std::sort(left.begin(), left.end());
  EXPECT_EQ(left, (std::vector<std::string>{"curl.png", "report.json"})) << "nothing new, no temporaries";
}

TEST(DiagnoseCli, BadInputGetsAClearErrorOrADocumentedResult) {
  const std::string in = test::temp_dir(), out = in + "/out";
  // No domain: every pixel transparent.
  const std::string empty = write_shape(in, "empty.png", Image(8, 8, 4, 0.0f));
  test::CommandResult r = test::run_cli("diagnose '" + empty + "' -o '" + out + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("mock3d: error: " + empty + ": the shape is empty"), std::string::npos) << r.err;

  // One pixel: height 0, curl 0, a note; not an error.
  Image one(8, 8, 4, 0.0f);
  one.at(3, 4, 0) = 0.8f;
  one.at(3, 4, 1) = 0.5f;
  one.at(3, 4, 2) = 1.0f;
  one.at(3, 4, 3) = 1.0f;
  r = test::run_cli("diagnose '" + write_shape(in, "one.png", one) + "' -o '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("nothing to integrate"), std::string::npos) << r.err;
  EXPECT_EQ(report(out)["domain"]["isolated_pixels"], 1);
  EXPECT_EQ(read_image(out + "/height.exr", {ImageRole::Data, {}}).at(3, 4), 0.0f);

  // NaN pixels: outside the domain, with a warning naming the first.
  const std::string nan_map = in + "/nan.pfm";
  {
    std::ofstream f(nan_map, std::ios::binary);
    f << "PF\n6 5\n-1.0\n";
    for (int row = 0; row < 5; ++row)
      for (int u = 0; u < 6; ++u) {
        const float px[3] = {(row == 2 && u == 4) ? NAN : 0.6f, 0.5f, 1.0f};
        f.write(reinterpret_cast<const char*>(px), sizeof px);
      }
  }
  r = test::run_cli("diagnose '" + nan_map + "' -o '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("1 pixel(s) with NaN/Inf (first at 4,2)"), std::string::npos) << r.err;
  EXPECT_EQ(report(out)["input"]["nonfinite_pixels"], 1);

  // A mask of another size.
  const std::string ring = write_shape(in, "ring.png", data::rasterise_shape(data::impossible_ring(0.28, 0.12, 0.45), 32, 32, {0.5, 0.5}));
  const std::string mask = write_shape(in, "mask.png", Image(16, 16, 1, 1.0f));
  r = test::run_cli("diagnose '" + ring + "' -o '" + out + "' --mask '" + mask + "'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(mask + ": the mask is 16x16 but"), std::string::npos) << r.err;

  r = test::run_cli("diagnose '" + ring + "' -o '" + out + "' --solver dct");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("multigrid"), std::string::npos) << r.err;
  r = test::run_cli("diagnose '" + ring + "' -o '" + out + "' --solver fastest");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--solver: \"fastest\" is not a solver"), std::string::npos) << r.err;
}

TEST(DiagnoseCli, HelpExplainsEveryOutput) {
  const test::CommandResult r = test::run_cli("diagnose --help");
  EXPECT_EQ(r.status, 0);
  for (const char* f : kFiles) EXPECT_NE(r.out.find(f), std::string::npos) << f;
  EXPECT_NE(r.out.find("non_integrable_share"), std::string::npos);
}

}  // namespace
}  // namespace mock3d

namespace mock3d {
namespace {

// The solvers spread their loops over the cores, and sum in fixed blocks: the heights are the
// same bit for bit with 1 thread and with 2 (MOCK3D_THREADS), for the DCT (a full rectangle) and
// for multigrid (a masked ring).
TEST(DiagnoseCli, HeightsDoNotDependOnTheNumberOfThreads) {
  const std::string dir = test::temp_dir();
  const int n = 384;
  Image full = data::rasterise_shape(data::sphere(0.9), n, n, {0.5, 0.5});  // covers the image
  for (std::size_t p = 0; p < full.pixel_count(); ++p) full.pixels[p * 4 + 3] = 1.0f;
  write_image(dir + "/full.png", full);
  write_image(dir + "/ring.png", data::rasterise_shape(data::impossible_ring(0.28, 0.12, 0.45), n, n, {0.5, 0.5}));
  for (const char* name : {"full", "ring"}) {
    std::vector<std::vector<float>> heights;
    for (const char* threads : {"1", "2"}) {
      const std::string out = dir + "/" + name + "-" + threads;
      const auto r = test::run_shell("MOCK3D_THREADS=" + std::string(threads) + " '" + MOCK3D_CLI + "' diagnose '" + dir + "/" +
                                     name + ".png' -o '" + out + "' --quiet");
      ASSERT_EQ(r.status, 0) << r.err;
      heights.push_back(read_image(out + "/height.exr", {ImageRole::Data, {}}).pixels);
    }
    EXPECT_EQ(heights[0], heights[1]) << name;
  }
}

}  // namespace
}  // namespace mock3d
