// Sketch solves against closed forms (sketch.h): the harmonic extension of a circle's outward
// normals is a hemisphere's, two concentric circles give the logarithm, a full-height ridge gives
// two constant sides; constraints are kept, the maximum principle holds, a mirrored sketch gives
// a mirrored map, a blur of width w widens a step by w; a moved curve re-solves only its own
// solves, warm, to the same answer.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mock3d/core/error.h"
#include "mock3d/modeling/sketch.h"
#include "mock3d/modeling/sketch_file.h"

namespace mock3d {
namespace {

using modeling::Sketch;
using modeling::SketchMaps;

constexpr double kPi = 3.14159265358979323846;

std::string num(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

/// A circle as SVG path data: two arcs.
std::string circle(double cx, double cy, double r, bool clockwise = false) {
  const std::string sweep = clockwise ? "1" : "0";
  return "M " + num(cx + r) + " " + num(cy) + " A " + num(r) + " " + num(r) + " 0 0 " + sweep + " " + num(cx - r) + " " +
         num(cy) + " A " + num(r) + " " + num(r) + " 0 0 " + sweep + " " + num(cx + r) + " " + num(cy) + " Z";
}

Sketch sketch_of(int w, int h, const std::string& curves, const std::string& extra = "") {
  return modeling::parse_sketch("{\"format\": \"mock3d-sketch/1\", \"size\": [" + std::to_string(w) + ", " +
                                    std::to_string(h) + "], " + extra + "\"curves\": [" + curves + "]}",
                                "test.json");
}

modeling::SketchOptions tight(double tol = 1e-8) {
  modeling::SketchOptions o;
  o.tolerance = tol;
  o.max_iterations = 1000;
  return o;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
}

TEST(SketchSolver, CircleSilhouetteIsAHemisphere) {
  const int n = 512;
  const double cx = 256.3, cy = 255.7, r = 200.0;
  const Sketch s = sketch_of(n, n, "{\"type\": \"silhouette\", \"path\": \"" + circle(cx, cy, r) + "\"}");
  const SketchMaps m = modeling::solve_sketch(s);  // the default tolerance, 1e-4: what a user gets
  std::vector<double> angles;
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const double x = u + 0.5 - cx, y = -(v + 0.5 - cy), rho = std::hypot(x, y);
      if (rho > r - 2.0) continue;
      const double ex = x / r, ey = y / r, ez = std::sqrt(1 - ex * ex - ey * ey);
      const double gx = double(m.normal.at(u, v, 0)), gy = double(m.normal.at(u, v, 1)), gz = double(m.normal.at(u, v, 2));
      const double c = std::clamp(ex * gx + ey * gy + ez * gz, -1.0, 1.0);
      angles.push_back(std::acos(c) * 180.0 / kPi);
    }
  const double median = quantile(angles, 0.5), p95 = quantile(angles, 0.95);
  EXPECT_LE(median, 0.5) << "median angle to the hemisphere (degrees)";
  EXPECT_LE(p95, 2.0) << "95th percentile (degrees)";
  // The top of the circle faces up: G > 0.5 above the centre, R > 0.5 right of it.
  EXPECT_GT(m.shape.at(256, 100, 1), 0.85f);
  EXPECT_GT(m.shape.at(400, 256, 0), 0.85f);
  // Coverage: inside 1, outside 0, the rim anti-aliased; its sum is the disc's area.
  double area = 0;
  for (float c : m.coverage.pixels) area += double(c);
  // The polygon the arcs are flattened to lies within 0.01 px of the circle: so does its area
  // within 0.01 px times the perimeter.
  EXPECT_NEAR(area, kPi * r * r, 0.01 * 2 * kPi * r);
  std::printf("circle 512^2: median %.3f deg, p95 %.3f deg, area error %.3f px\n", median, p95, area - kPi * r * r);
}

TEST(SketchSolver, ConcentricCirclesGiveTheLogarithm) {
  const int n = 400;
  const double cx = 200.37, cy = 199.81, r1 = 60, r2 = 150, a = 0.8, b = -0.4;
  const Sketch s = sketch_of(
      n, n,
      "{\"type\": \"diffusion\", \"target\": \"displacement\", \"value\": " + num(a) + ", \"path\": \"" + circle(cx, cy, r1) +
          "\"}, {\"type\": \"diffusion\", \"target\": \"displacement\", \"value\": " + num(b) + ", \"path\": \"" +
          circle(cx, cy, r2, true) + "\"}");
  const SketchMaps m = modeling::solve_sketch(s);  // the default tolerance
  ASSERT_FALSE(m.displacement.empty());
  double worst = 0, inner = 0, outer = 0;
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const double rho = std::hypot(u + 0.5 - cx, v + 0.5 - cy);
      const double z = 2.0 * double(m.displacement.at(u, v)) - 1.0;
      if (rho > r1 && rho < r2) worst = std::max(worst, std::fabs(z - (a + (b - a) * std::log(rho / r1) / std::log(r2 / r1))));
      // (Within the flattening tolerance of a curve a centre may fall on either side of it.)
      if (rho < r1 - 0.1) inner = std::max(inner, std::fabs(z - a));
      if (rho > r2 + 0.1) outer = std::max(outer, std::fabs(z - b));
    }
  EXPECT_LE(worst, 5e-3 * std::fabs(b - a)) << "max error between the circles";
  // Inside the inner and outside the outer circle nothing else constrains: the value is the
  // circle's, to what the default tolerance leaves there (1.4e-3 of |b - a| measured; a tight
  // solve leaves 1e-7, see AMovedCurve... and the maximum-principle test).
  EXPECT_LE(inner, 5e-3 * std::fabs(b - a));
  EXPECT_LE(outer, 5e-3 * std::fabs(b - a));
  std::printf("log annulus: max error %.2e of |b - a|\n", worst / std::fabs(b - a));
}

TEST(SketchSolver, ConstraintsAreKeptAndTheMaximumPrincipleHolds) {
  // A curve along pixel centres (y = 40.5) pins them; crossing curves with other values.
  const Sketch s = sketch_of(
      200, 120,
      R"({"type": "diffusion", "target": "gloss", "value": 0.9, "path": "M 0.5 40.5 H 200.5"},
         {"type": "diffusion", "target": "gloss", "left": 0.1, "right": 0.35, "path": "M 20 5 C 80 200 140 -60 190 110"},
         {"type": "diffusion", "target": "gloss", "value": 0.6, "path": "M 150 10 L 60 115"})");
  const SketchMaps m = modeling::solve_sketch(s, tight());
  ASSERT_FALSE(m.gloss.empty());
  for (int u = 0; u < 200; ++u) {
    // Pixels whose centres lie on the first curve, away from where the others cross it.
    if (u > 40 && u < 150) continue;
    EXPECT_NEAR(m.gloss.at(u, 40), 0.9f, 1e-6f) << "pixel (" << u << ", 40)";
  }
  float lo = 1, hi = 0;
  for (float g : m.gloss.pixels) {
    lo = std::min(lo, g);
    hi = std::max(hi, g);
  }
  EXPECT_GE(lo, 0.1f - 1e-6f);
  EXPECT_LE(hi, 0.9f + 1e-6f);
}

// No strobing: a curve that moves by sub-pixel steps moves the map continuously. The inner of two
// concentric value curves grows by 0.05 px at a time across pixel centres; the value at a pixel
// between them follows the closed form's smooth change, with no jump at any step.
TEST(SketchSolver, AMovingCurveMovesTheMapContinuously) {
  const double cx = 128.4, cy = 127.6, r2 = 100, a = 1.0, b = 0.0;
  std::vector<double> probe, expect;
  for (int step = 0; step <= 40; ++step) {
    const double r1 = 30.0 + 0.05 * step;
    const Sketch s = sketch_of(
        256, 256,
        "{\"type\": \"diffusion\", \"target\": \"gloss\", \"value\": 1, \"path\": \"" + circle(cx, cy, r1) +
            "\"}, {\"type\": \"diffusion\", \"target\": \"gloss\", \"value\": 0, \"path\": \"" + circle(cx, cy, r2) + "\"}");
    const SketchMaps m = modeling::solve_sketch(s, tight());
    const int u = 128 + 50, v = 128;
    const double rho = std::hypot(u + 0.5 - cx, v + 0.5 - cy);
    probe.push_back(double(m.gloss.at(u, v)));
    expect.push_back(a + (b - a) * std::log(rho / r1) / std::log(r2 / r1));
  }
  for (std::size_t i = 1; i < probe.size(); ++i) {
    const double step = probe[i] - probe[i - 1], closed = expect[i] - expect[i - 1];
    EXPECT_NEAR(step, closed, 0.25 * std::fabs(closed)) << "step " << i << ": the map jumped";
  }
}

TEST(SketchSolver, AFullHeightRidgeGivesTwoConstantSides) {
  const Sketch s = sketch_of(64, 48, R"({"type": "crease", "kind": "ridge", "angle": 60, "path": "M 32.3 -1 L 32.3 49"})");
  const SketchMaps m = modeling::solve_sketch(s, tight());
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) {
      // Walking down the screen the left side is image-right (east); a ridge's sides face away.
      const double expect = u >= 32 ? 0.5 : -0.5;
      ASSERT_NEAR(double(m.normal.at(u, v, 0)), expect, 1e-5) << "pixel (" << u << ", " << v << ")";
      ASSERT_NEAR(double(m.normal.at(u, v, 1)), 0.0, 1e-5);
    }
}

TEST(SketchSolver, AMirroredSketchGivesAMirroredMap) {
  // A leaf and its midrib, symmetric about x = 150; mirroring flips n_x and keeps n_y, T and A.
  const std::string leaf = "M 150 20 C 250 80 230 200 150 280 C 70 200 50 80 150 20 Z";
  const Sketch s = sketch_of(300, 300,
                             "{\"type\": \"silhouette\", \"path\": \"" + leaf +
                                 "\"}, {\"type\": \"crease\", \"kind\": \"valley\", \"angle\": 40, \"path\": \"M 150 40 L 150 250\"}");
  const SketchMaps m = modeling::solve_sketch(s, tight(1e-9));
  double worst = 0;
  for (int v = 0; v < 300; ++v)
    for (int u = 0; u < 300; ++u) {
      const int w = 299 - u;
      worst = std::max({worst, double(std::fabs(m.normal.at(u, v, 0) + m.normal.at(w, v, 0))),
                        double(std::fabs(m.normal.at(u, v, 1) - m.normal.at(w, v, 1))),
                        double(std::fabs(m.thickness.at(u, v) - m.thickness.at(w, v))),
                        double(std::fabs(m.coverage.at(u, v) - m.coverage.at(w, v)))});
    }
  EXPECT_LE(worst, 2e-5);
  // The valley: left of the crease the normals lean toward it (right), right of it toward the left.
  EXPECT_GT(m.normal.at(140, 150, 0), 0.05f);
  EXPECT_LT(m.normal.at(159, 150, 0), -0.05f);
}

// The bi-harmonic option passes smoothly through an interior curve: a vertical normal curve pinned
// to (0, 0) across a disc gives the harmonic field a kink (its slope jumps across the curve), the
// bi-harmonic one none to speak of; both keep the pinned value and reach their tolerance.
TEST(SketchSolver, BiharmonicPassesSmoothlyThroughInteriorCurves) {
  auto kink = [](const char* interpolation, double* pinned) {
    const Sketch s = sketch_of(256, 256,
                               std::string("{\"type\": \"silhouette\", \"interpolation\": \"") + interpolation +
                                   "\", \"path\": \"" + circle(128, 128, 100) +
                                   "\"}, {\"type\": \"diffusion\", \"target\": \"normal\", \"value\": [0, 0], "
                                   "\"path\": \"M 128 40 L 128 216\"}");
    const SketchMaps m = modeling::solve_sketch(s, tight(1e-8));
    for (const auto& r : m.solves) EXPECT_TRUE(r.converged) << r.what;
    // Above the centre n_y would be y / r everywhere; the curve pins it to 0 along x = 128, which
    // lies between pixels 127 and 128. Its slope along row 80, three pixels out on each side:
    auto ny = [&](int u) { return double(m.normal.at(u, 80, 1)); };
    *pinned = std::max(std::fabs(ny(127)), std::fabs(ny(128)));
    const double left = (ny(126) - ny(123)) / 3, right = (ny(132) - ny(129)) / 3;
    return std::fabs(right - left);
  };
  double pin_h = 0, pin_b = 0;
  const double harmonic = kink("harmonic", &pin_h), biharmonic = kink("biharmonic", &pin_b);
  EXPECT_GT(harmonic, 0.01) << "the harmonic field has a kink on the curve";
  EXPECT_LT(biharmonic, 0.35 * harmonic) << "the bi-harmonic one passes through smoothly (what is left is its curvature)";
  EXPECT_LT(pin_h, 0.05);
  EXPECT_LT(pin_b, 0.05);
  std::printf("kink across a pinned curve: harmonic %.4f, biharmonic %.4f per pixel\n", harmonic, biharmonic);
}

// Width of the 10-90 % rise of a step along row v, by linear interpolation of the crossings.
double rise_width(const Image& z, int v) {
  std::vector<double> row;
  for (int u = 0; u < z.width; ++u) row.push_back(double(z.at(u, v)));
  const double lo = row.front(), hi = row.back();
  auto crossing = [&](double f) {
    const double level = lo + f * (hi - lo);
    for (std::size_t u = 0; u + 1 < row.size(); ++u)
      if ((row[u] - level) * (row[u + 1] - level) <= 0 && row[u] != row[u + 1])
        return double(u) + 0.5 + (level - row[u]) / (row[u + 1] - row[u]);
    return double(NAN);
  };
  return std::fabs(crossing(0.9) - crossing(0.1));
}

TEST(SketchSolver, ABlurOfWidthWWidensAStepByW) {
  for (const double w : {0.0, 6.0, 16.0, 40.0}) {  // 40: the box-filter path of wide blurs
    const Sketch s = sketch_of(512, 40,
                               "{\"type\": \"diffusion\", \"target\": \"displacement\", \"left\": -0.5, \"right\": 0.5, "
                               "\"blur\": " + num(w) + ", \"path\": \"M 256.5 50 L 256.5 -10\"}");
    const SketchMaps m = modeling::solve_sketch(s, tight());
    const double width = rise_width(m.displacement, 20);
    if (w == 0) EXPECT_LE(width, 1.0) << "a sharp step rises within a pixel";
    else EXPECT_NEAR(width, w, 0.35) << "blur " << w;
  }
}

TEST(SketchSolver, AMovedCurveResolvesOnlyItsOwnSolvesWarm) {
  auto make = [](double x) {
    return sketch_of(256, 256,
                     "{\"type\": \"silhouette\", \"name\": \"a\", \"path\": \"" + circle(80, 80, 50) +
                         "\"}, {\"type\": \"silhouette\", \"name\": \"b\", \"path\": \"" + circle(x, 170, 60) +
                         "\"}, {\"type\": \"diffusion\", \"target\": \"displacement\", \"value\": 0.3, \"path\": \"M 10 240 L 240 200\"}");
  };
  modeling::SketchSolver solver(tight(1e-7));
  solver.solve(make(170));
  const SketchMaps& m = solver.solve(make(171.25));
  int solved = 0;
  for (const auto& r : m.solves) {
    const bool mine = r.what.find("'b'") != std::string::npos;
    EXPECT_EQ(r.reused, !mine) << r.what;
    solved += !r.reused;
  }
  EXPECT_GE(solved, 1);
  const SketchMaps cold = modeling::solve_sketch(make(171.25), tight(1e-7));
  double worst = 0;
  for (std::size_t i = 0; i < cold.shape.pixels.size(); ++i)
    worst = std::max(worst, double(std::fabs(cold.shape.pixels[i] - m.shape.pixels[i])));
  EXPECT_LE(worst, 1e-5) << "the incremental solve equals a cold one";
}

}  // namespace
}  // namespace mock3d

namespace mock3d {
namespace {

// A sketch file with a key twice in one object is refused with its path, as a scene file is.
TEST(SketchFile, DuplicateKeysAreRefusedWithTheirPath) {
  try {
    modeling::parse_sketch(R"({"format": "mock3d-sketch/1", "size": [8, 8], "curves": [
        {"type": "silhouette", "path": "M 1 1 L 7 1 L 7 7 Z", "path": "M 0 0 L 1 0 Z"}]})",
                           "leaf.json");
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), "leaf.json: curves[0].path: duplicate key");
  }
}

TEST(SketchSolver, ASilhouetteThatEnclosesNoPixelCentreSolvesWithAThicknessOfZero) {
  // Found by the sketch fuzzer: an open silhouette (a line, with anti-aliased coverage but no
  // pixel centre inside) had its thickness read from distances it never computed.
  std::ifstream in(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/sketch/sliver_silhouette.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const Sketch sketch = modeling::scaled_sketch(modeling::parse_sketch(text, "sliver.json"), 0.125);
  modeling::SketchOptions o;
  o.threads = 1;
  const modeling::SketchMaps maps = modeling::solve_sketch(sketch, o);
  ASSERT_EQ(maps.shape.width, 64);
  for (float v : maps.shape.pixels) ASSERT_TRUE(std::isfinite(v));
  // The line runs from (104, 408) to (150, 372) on the 512-pixel canvas: (14, 49) at an eighth.
  EXPECT_GT(maps.shape.at(14, 49, 3), 0.0f) << "the sliver's coverage";
  EXPECT_GT(maps.shape.at(32, 32, 2), 0.2f) << "the pillow's own thickness";
}

TEST(SketchSolver, ACurveFarOffTheCanvasIsRefusedBeforeItIsRasterised) {
  // Found by the sketch fuzzer: a control point at 1e98 overflowed the rasteriser's pixel indices.
  const std::string json = R"({"format": "mock3d-sketch/1", "size": [64, 64], "curves": [
    {"type": "silhouette", "path": "M 10 10 L 50 10 L 2e98 50 Z"}]})";
  std::string m;
  try {
    modeling::parse_sketch(json, "far.json");
  } catch (const Error& e) {
    m = e.what();
  }
  EXPECT_EQ(m, "far.json: curves[0].path: the point (2e+98, 50) lies more than 1048576 pixels off the 64 x 64 canvas");
  std::ifstream in(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/sketch/curve_far_off_canvas.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THROW(modeling::parse_sketch(text, "found.json"), Error);
}

}  // namespace
}  // namespace mock3d
