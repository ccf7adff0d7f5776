// Least-squares integration (poisson.h): every solver returns a known height from its gradient,
// agrees with the others, keeps the free constant and the sign (domes, not bowls), scales, and
// reports what it reached; the robust solver keeps a step the least-squares ones smear.
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "mock3d/core/error.h"
#include "mock3d/core/shape_map.h"
#include "mock3d/data/examples.h"
#include "mock3d/modeling/poisson.h"
#include "modeling/poisson_fields.h"

namespace mock3d {
namespace {

using modeling::Integration;

struct NamedSolver {
  std::string name;
  bool masks;  ///< handles domains other than the full rectangle
  std::function<Integration(const Image&, const Image&)> run;
};

// Every solver, iterative ones run to a tight tolerance so that only the discretisation is left.
std::vector<NamedSolver> all_solvers() {
  return {
      {"dct", false, [](const Image& g, const Image& c) { return modeling::integrate_dct(g, c); }},
      {"cg", true, [](const Image& g, const Image& c) { return modeling::integrate_cg(g, c, {1e-10, 20000}); }},
      {"direct", true, [](const Image& g, const Image& c) { return modeling::integrate_direct(g, c); }},
      {"multigrid", true,
       [](const Image& g, const Image& c) { return modeling::integrate_multigrid(g, c, {1e-10, 100, true, 2, 2}); }},
      {"multigrid-vcycles", true,
       [](const Image& g, const Image& c) { return modeling::integrate_multigrid(g, c, {1e-10, 100, false, 2, 2}); }},
      {"robust", true, [](const Image& g, const Image& c) { return modeling::integrate_robust(g, c); }},
  };
}

// The discretisation's own error at 64 x 48 (trapezoid edge integrals, O(h^2)), for heights
// spanning ~0.1-0.3 scene units: measured RMS 8e-6 / 3e-6 (sphere cap, rectangle / masked),
// 5e-5 / 6e-5 (bumps), 5e-9 (ramp: exact but for float storage). The bounds leave a factor 2-3;
// the maximum error stays within 7x the RMS bound. The robust solver stops at a relative change
// of 1e-4 per round with inner solves to 1e-4, which leaves ~2e-7 on the ramp.
double rms_bound(const std::string& field, const std::string& solver) {
  if (field == "ramp") return solver == "robust" ? 1e-6 : 1e-7;
  if (field == "sphere cap") return 2e-5;
  return 1.5e-4;
}

TEST(Poisson, EverySolverReturnsKnownHeightsUpToAConstant) {
  const int w = 64, h = 48;
  for (const auto& hf : {test::sphere_cap(), test::gaussian_bumps(), test::ramp()}) {
    const Image g = test::sample_gradient(hf, w, h), truth = test::sample_height(hf, w, h);
    for (const bool masked : {false, true}) {
      const Image cov = masked ? test::disc_with_holes(w, h) : Image(w, h, 1, 1.0f);
      for (const NamedSolver& s : all_solvers()) {
        if (masked && !s.masks) continue;
        const Integration r = s.run(g, cov);
        double max_err, rms_err;
        test::diff_up_to_constant(r.height, truth, cov, max_err, rms_err);
        EXPECT_LT(rms_err, rms_bound(hf.name, s.name)) << s.name << " on " << hf.name << (masked ? " (masked)" : " (rectangle)");
        EXPECT_LT(max_err, 7 * rms_bound(hf.name, s.name)) << s.name << " on " << hf.name << (masked ? " (masked)" : " (rectangle)");
        EXPECT_TRUE(r.report.converged) << s.name << " on " << hf.name;
      }
    }
  }
}

TEST(Poisson, SolversAgreeWithEachOtherToRoundOff) {
  const int w = 40, h = 56;
  const Image g = test::sample_gradient(test::gaussian_bumps(), w, h);
  for (const bool masked : {false, true}) {
    const Image cov = masked ? test::disc_with_holes(w, h) : Image(w, h, 1, 1.0f);
    const Image reference = modeling::integrate_direct(g, cov).height;
    for (const NamedSolver& s : all_solvers()) {
      if ((masked && !s.masks) || s.name == "robust") continue;  // robust solves another problem
      const Image r = s.run(g, cov).height;
      double max_err, rms_err;
      test::diff_up_to_constant(r, reference, cov, max_err, rms_err);
      // Tolerance 1e-10 on the residual; heights are ~0.1, stored as float (6e-9 ulp).
      EXPECT_LT(max_err, 1e-7) << s.name << (masked ? " (masked)" : " (rectangle)");
    }
  }
}

TEST(Poisson, HemisphereMapIntegratesToADomeNotABowl) {
  const int n = 96;
  const ShapeMap shape = decode_shape_map(data::rasterise_shape(data::sphere(0.4), n, n, {0.5, 0.5}, 4));
  const Image g = gradient_field(shape);
  for (const modeling::Solver solver :
       {modeling::Solver::Multigrid, modeling::Solver::ConjugateGradient, modeling::Solver::Direct, modeling::Solver::Robust}) {
    modeling::IntegrationOptions o;
    o.solver = solver;
    const Image f = modeling::integrate(g, shape.coverage, o).height;
    // Along the ray from the centre to the right and upward, the height falls all the way.
    const int c = n / 2;
    for (int k = 1; k < 30; k += 4) {
      EXPECT_GT(f.at(c, c), f.at(c + k, c) - 1e-6f) << modeling::solver_name(solver) << " at +" << k;
      EXPECT_GT(f.at(c + k, c), f.at(c + k + 4, c)) << modeling::solver_name(solver) << " right, at +" << k;
      EXPECT_GT(f.at(c, c - k), f.at(c, c - k - 4)) << modeling::solver_name(solver) << " up, at +" << k;
    }
    // From pixel c (0.005 right of the centre) to c + 37 (0.391, 1.4 pixels inside the outline)
    // the sphere of radius 0.4 falls 0.313; the antialiased, slope-capped map keeps that to 0.01.
    auto sphere_z = [&](int u) {
      double x, y;
      test::pixel_centre(u, c, n, n, x, y);
      return std::sqrt(0.16 - (x - 0.5) * (x - 0.5) - (y - 0.5) * (y - 0.5));
    };
    const double expected = sphere_z(c) - sphere_z(c + 37);
    EXPECT_NEAR(f.at(c, c) - f.at(c + 37, c), expected, 0.01) << modeling::solver_name(solver);
  }
}

TEST(Poisson, EachComponentHasMeanZeroAndIsolatedPixelsAreZero) {
  const int w = 30, h = 20;
  Image cov(w, h, 1), g(w, h, 2);
  for (int v = 2; v < 18; ++v)
    for (int u = 0; u < 30; ++u) {
      if (u < 12 || u >= 15) cov.at(u, v) = 1.0f;  // two pieces, columns 0-11 and 15-29
      g.at(u, v, 0) = u < 12 ? 0.5f : -0.25f;
      g.at(u, v, 1) = 0.1f;
    }
  cov.at(13, 0) = 1.0f;  // an isolated pixel: no neighbour in D
  g.at(13, 0, 0) = 3.0f;
  for (const NamedSolver& s : all_solvers()) {
    if (!s.masks) continue;
    const Integration r = s.run(g, cov);
    EXPECT_EQ(r.report.components, 3) << s.name;
    double sum[2] = {0, 0};
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u)
        if (cov.at(u, v) > 0 && !(u == 13 && v == 0)) sum[u < 12 ? 0 : 1] += double(r.height.at(u, v));
    EXPECT_NEAR(sum[0] / (12 * 16), 0.0, 1e-7) << s.name;
    EXPECT_NEAR(sum[1] / (15 * 16), 0.0, 1e-7) << s.name;
    EXPECT_EQ(r.height.at(13, 0), 0.0f) << s.name;
    EXPECT_EQ(r.height.at(13, 1), 0.0f) << s.name << ": outside D";
    // Each piece is its own ramp: slope 0.5 per scene unit = 0.5 / 30 per pixel on the left.
    EXPECT_NEAR(r.height.at(11, 5) - r.height.at(0, 5), 11 * 0.5 / 30, 1e-6) << s.name;
    EXPECT_NEAR(r.height.at(29, 5) - r.height.at(15, 5), -14 * 0.25 / 30, 1e-6) << s.name;
  }
}

TEST(Poisson, OnePixelAndOnePixelWideImages) {
  const Image one_g(1, 1, 2, 0.7f), one_c(1, 1, 1, 1.0f);
  for (const NamedSolver& s : all_solvers()) {
    const Integration r = s.run(one_g, one_c);
    EXPECT_EQ(r.height.at(0, 0), 0.0f) << s.name << ": a single pixel has nothing to integrate";
    EXPECT_TRUE(r.report.converged) << s.name;
  }
  // 1 x N and N x 1 strips of a ramp: F = 0.3 x - 0.2 y exactly, up to the constant.
  for (const auto& [w, h] : {std::pair{1, 37}, std::pair{45, 1}}) {
    const Image g = test::sample_gradient(test::ramp(), w, h), truth = test::sample_height(test::ramp(), w, h);
    const Image cov(w, h, 1, 1.0f);
    for (const NamedSolver& s : all_solvers()) {
      double max_err, rms_err;
      test::diff_up_to_constant(s.run(g, cov).height, truth, cov, max_err, rms_err);
      EXPECT_LT(max_err, 1e-6) << s.name << " on " << w << "x" << h;
    }
  }
}

// A height with a step that dies out: 0.1 x^2 plus, right of x = 0.5 and above y0, a jump
// growing from 0 (at y0) to 0.2 (at the top). G is its gradient sampled pointwise, which knows
// nothing of the jump: the field is non-integrable along the step (edges across it are wrong),
// and exact everywhere else (the trapezoid rule is exact for this piecewise-linear G). The true
// height is then the L1 optimum, as every point of the step is nearer the top than the sides.
constexpr double kStep = 0.2, kY0 = 0.625;
double step_height(double x, double y) { return 0.1 * x * x + ((x > 0.5 && y > kY0) ? kStep * (y - kY0) / (1 - kY0) : 0.0); }
Image step_field(int n) {
  Image g(n, n, 2);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      double x, y;
      test::pixel_centre(u, v, n, n, x, y);
      g.at(u, v, 0) = float(0.2 * x);
      g.at(u, v, 1) = float((x > 0.5 && y > kY0) ? kStep / (1 - kY0) : 0.0);
    }
  return g;
}

struct StepMeasure {
  double rms_error;  ///< against the true height, up to a constant
  double jump;       ///< across the step on the top row, smooth part removed, / true jump
  double sharpness;  ///< share of the rise over 16 columns about the step taken by the one edge
};
StepMeasure measure_step(const Image& f, int n) {
  Image truth(n, n, 1);
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      double x, y;
      test::pixel_centre(u, v, n, n, x, y);
      truth.at(u, v) = float(step_height(x, y));
    }
  StepMeasure m{};
  double max_err;
  test::diff_up_to_constant(f, truth, Image(n, n, 1, 1.0f), max_err, m.rms_error);
  const int a = n / 2 - 1, b = n / 2;  // the edge across x = 0.5
  auto smooth = [&](int u) { double x, y; test::pixel_centre(u, 0, n, n, x, y); return 0.1 * x * x; };
  const double truth_jump = double(truth.at(b, 0)) - double(truth.at(a, 0)) - (smooth(b) - smooth(a));
  const double jump = double(f.at(b, 0)) - double(f.at(a, 0)) - (smooth(b) - smooth(a));
  const double rise = double(f.at(b + 8, 0)) - double(f.at(a - 8, 0)) - (smooth(b + 8) - smooth(a - 8));
  m.jump = jump / truth_jump;
  m.sharpness = jump / rise;
  return m;
}

TEST(Poisson, RobustKeepsAStepThatLeastSquaresSmears) {
  const int n = 64;
  const Image g = step_field(n), cov(n, n, 1, 1.0f);
  const StepMeasure ls = measure_step(modeling::integrate_dct(g, cov).height, n);
  for (const modeling::RobustLoss loss : {modeling::RobustLoss::L1, modeling::RobustLoss::Huber}) {
    modeling::RobustOptions o;
    o.loss = loss;
    o.max_rounds = 100;  // 64^2 is a single level: no coarser one hands it the step
    const StepMeasure robust = measure_step(modeling::integrate_robust(g, cov, o).height, n);
    const char* name = loss == modeling::RobustLoss::L1 ? "L1" : "Huber";
    // Measured (100 rounds): least squares keeps 5 % of the step at the top and spreads it (12 %
    // of the rise in the step's edge), the robust losses keep 97 %, 98 % in one edge, and come
    // 40x closer to the true height (RMS 6e-4 against 2.5e-2).
    EXPECT_LT(ls.jump, 0.2) << "least squares";
    EXPECT_LT(ls.sharpness, 0.5) << "least squares";
    EXPECT_GT(robust.jump, 0.9) << name;
    EXPECT_GT(robust.sharpness, 0.9) << name;
    EXPECT_LT(robust.rms_error, 0.1 * ls.rms_error) << name;
  }
}

// Coarse to fine, the default budget keeps the step at higher resolutions too (measured 93 % at
// 128^2, 99 % at 512^2), where IRLS started from least squares needs ever more rounds.
TEST(Poisson, RobustKeepsTheStepAtHigherResolutionWithTheDefaultBudget) {
  const int n = 128;
  const Image g = step_field(n), cov(n, n, 1, 1.0f);
  const modeling::Integration r = modeling::integrate_robust(g, cov);
  const StepMeasure robust = measure_step(r.height, n);
  const StepMeasure ls = measure_step(modeling::integrate_dct(g, cov).height, n);
  EXPECT_GT(robust.jump, 0.9);
  EXPECT_GT(robust.sharpness, 0.9);
  EXPECT_LT(robust.rms_error, 0.1 * ls.rms_error);
  EXPECT_LE(r.report.iterations, modeling::RobustOptions{}.max_rounds);
}

// Scaling G by k scales F by k for every solver: robust thresholds are relative to the field.
TEST(Poisson, ScalingTheFieldScalesTheHeight) {
  const int n = 48;
  const Image steps = step_field(n), bumps = test::sample_gradient(test::gaussian_bumps(), n, n);
  for (const NamedSolver& s : all_solvers()) {
    const Image& g = s.name == "robust" ? steps : bumps;
    const Image cov = s.masks ? test::disc_with_holes(n, n) : Image(n, n, 1, 1.0f);
    const Image base = s.run(g, cov).height;
    double range = 0;
    for (float v : base.pixels) range = std::max(range, std::fabs(double(v)));
    for (const double k : {1e-6, 1e6}) {
      Image scaled = g;
      for (float& v : scaled.pixels) v = float(double(v) * k);
      const Image f = s.run(scaled, cov).height;
      double worst = 0;
      for (std::size_t i = 0; i < f.pixels.size(); ++i)
        worst = std::max(worst, std::fabs(double(f.pixels[i]) / k - double(base.pixels[i])));
      EXPECT_LT(worst, 1e-5 * range) << s.name << " with G scaled by " << k;
    }
  }
}

TEST(Poisson, SolversReportTheirBudgetAndWhatTheyReached) {
  const int n = 64;
  const Image g = test::sample_gradient(test::gaussian_bumps(), n, n), cov = test::disc_with_holes(n, n);
  const modeling::Integration short_cg = modeling::integrate_cg(g, cov, {1e-10, 3});
  EXPECT_EQ(short_cg.report.iterations, 3);
  EXPECT_FALSE(short_cg.report.converged);
  EXPECT_GT(short_cg.report.relative_residual, 1e-3);
  const modeling::Integration short_mg = modeling::integrate_multigrid(g, cov, {1e-12, 1, true, 2, 2});
  EXPECT_EQ(short_mg.report.iterations, 1);
  EXPECT_FALSE(short_mg.report.converged);
  // Tighter tolerances reach what they promise and bring the height closer to the exact one.
  const Image exact = modeling::integrate_direct(g, cov).height;
  double previous = INFINITY;
  for (const double tol : {1e-2, 1e-4, 1e-6, 1e-8}) {
    for (const bool krylov : {true, false}) {
      const modeling::Integration r = modeling::integrate_multigrid(g, cov, {tol, 100, krylov, 2, 2});
      EXPECT_TRUE(r.report.converged) << tol;
      EXPECT_LE(r.report.relative_residual, tol);
    }
    const modeling::Integration c = modeling::integrate_cg(g, cov, {tol, 20000});
    EXPECT_TRUE(c.report.converged) << tol;
    EXPECT_LE(c.report.relative_residual, tol * 1.01);
    double max_err, rms_err;
    test::diff_up_to_constant(c.height, exact, cov, max_err, rms_err);
    EXPECT_LT(rms_err, previous) << tol;
    previous = rms_err;
  }
  const modeling::Integration rob = modeling::integrate_robust(step_field(n), Image(n, n, 1, 1.0f), {modeling::RobustLoss::L1, 0.05, 3, 1e-4, {}});
  EXPECT_EQ(rob.report.iterations, 3);
  EXPECT_FALSE(rob.report.converged);
  EXPECT_GT(rob.report.robust_scale, 0.0);
}

TEST(Poisson, BadInputGetsAClearError) {
  const Image g(8, 6, 2, 0.1f), cov(8, 6, 1, 1.0f);
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message([&] { modeling::integrate_multigrid(g, Image(8, 6, 1, 0.0f)); }).find("domain is empty"), std::string::npos);
  EXPECT_NE(message([&] { modeling::integrate_cg(g, Image(8, 5, 1, 1.0f)); }).find("8x5"), std::string::npos);
  EXPECT_NE(message([&] { modeling::integrate_direct(Image(8, 6, 1), cov); }).find("2 channels"), std::string::npos);
  Image nan_field = g;
  nan_field.at(3, 2, 1) = NAN;
  EXPECT_NE(message([&] { modeling::integrate(nan_field, cov); }).find("(3, 2)"), std::string::npos);
  Image hole = cov;
  hole.at(3, 2) = 0.0f;  // the NaN pixel outside D is never read
  EXPECT_EQ(message([&] { modeling::integrate(nan_field, hole); }), "(no error)");
  EXPECT_NE(message([&] { modeling::integrate_dct(g, hole); }).find("multigrid"), std::string::npos);
  EXPECT_NE(message([&] { modeling::parse_solver("fast"); }).find("auto, dct, cg, direct, multigrid, robust"), std::string::npos);
  EXPECT_NE(message([&] { modeling::integrate_cg(g, cov, {0.0, 10}); }).find("tolerance"), std::string::npos);
  // Auto picks DCT on the full rectangle and multigrid on a masked one.
  EXPECT_EQ(modeling::integrate(g, cov).report.solver, "dct");
  EXPECT_EQ(modeling::integrate(g, hole).report.solver, "multigrid");
}

}  // namespace
}  // namespace mock3d
