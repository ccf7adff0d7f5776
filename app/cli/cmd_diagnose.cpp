// `mock3d diagnose`: where and how much a shape map is an impossible shape (SPEC §7).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

#include "commands.h"
#include "progress.h"
#include "mock3d/core/error.h"
#include "mock3d/core/output_set.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/shape_map.h"
#include "mock3d/core/text_file.h"
#include "mock3d/modeling/curl.h"
#include "mock3d/modeling/diagnostics.h"
#include "mock3d/modeling/poisson.h"

namespace mock3d::app {

namespace {

struct DiagnoseArgs {
  std::string shape, out_dir, solver = "auto", mask, blue = "thickness", robust_loss = "l1";
  double tolerance = 1e-6, n2_min = 0.05, quality = 1.0, region_threshold = 0.1, robust_threshold = 0.05;
  int max_iterations = 0;
  bool flip_x = false, flip_y = false, keep_partial = false, quiet = false;
};

const char* kOutputs[][2] = {
    {"curl.exr", "curl G = dGy/dx - dGx/dy per scene unit, signed float (0 outside the shape)"},
    {"curl.png", "the curl in colour: red = counter-clockwise, blue = clockwise, grey = 0 (possible)"},
    {"height.exr", "the integrated height F in scene units (mean 0 per piece), float"},
    {"height.png", "the height in grey levels, black = lowest, white = highest"},
    {"height-displacement.png", "the height as an absolute displacement map (16-bit): a layer with it casts the shadows "
                                "of the nearest possible shape (report.json height_source says how)"},
    {"residual.exr", "|grad F - G| per pixel in slope units: what the height could not follow"},
    {"residual.png", "the residual, black = followed exactly, yellow = off by the field's RMS slope or more"},
    {"report.json", "how impossible the map is, and where: see docs/diagnostics.md"},
};

BlueChannel parse_blue(const std::string& b) {
  if (b == "thickness") return BlueChannel::Thickness;
  if (b == "normal-z") return BlueChannel::NormalZ;
  if (b == "normal-z-encoded") return BlueChannel::NormalZEncoded;
  fail("--blue", "\"" + b + "\" is not one of thickness, normal-z, normal-z-encoded");
}

modeling::RobustLoss parse_loss(const std::string& l) {
  if (l == "l1") return modeling::RobustLoss::L1;
  if (l == "huber") return modeling::RobustLoss::Huber;
  fail("--robust-loss", "\"" + l + "\" is not one of l1, huber");
}

// D restricted to the mask (channel: alpha where there is one, else the first; > 0.5 is in).
void apply_mask(Image& coverage, const std::string& mask_path, const std::string& shape_path) {
  ReadOptions ro;
  ro.role = ImageRole::Data;
  const Image m = read_image(mask_path, ro);
  if (m.width != coverage.width || m.height != coverage.height)
    fail(mask_path, "the mask is " + std::to_string(m.width) + "x" + std::to_string(m.height) + " but " + shape_path +
                        " is " + std::to_string(coverage.width) + "x" + std::to_string(coverage.height));
  const int c = (m.channels == 2 || m.channels == 4) ? m.channels - 1 : 0;
  for (int v = 0; v < m.height; ++v)
    for (int u = 0; u < m.width; ++u)
      if (!(m.at(u, v, c) > 0.5f)) coverage.at(u, v) = 0.0f;
}

std::string input_json(const DiagnoseArgs& a, const ShapeMap& s, std::size_t partial) {
  std::ostringstream j;
  auto quoted = [](const std::string& t) {
    std::string q = "\"";
    for (char ch : t) {
      if (ch == '"' || ch == '\\') q += '\\';
      q += ch;
    }
    return q + "\"";
  };
  j << "{\"input\": {\"shape\": " << quoted(a.shape) << ", \"mask\": " << (a.mask.empty() ? "null" : quoted(a.mask))
    << ", \"width\": " << s.width << ", \"height\": " << s.height << ", \"nonfinite_pixels\": " << s.nonfinite_pixels
    << ", \"partial_pixels_left_out\": " << partial << ", \"first_nonfinite\": ";
  if (s.nonfinite_pixels) j << "[" << s.first_nonfinite_u << ", " << s.first_nonfinite_v << "]";
  else j << "null";
  j << ", \"flip_x\": " << (a.flip_x ? "true" : "false") << ", \"flip_y\": " << (a.flip_y ? "true" : "false")
    << ", \"n2_min\": " << a.n2_min << ", \"quality\": " << a.quality << ", \"blue\": " << quoted(a.blue) << "}, ";
  j << "\"outputs\": {";
  for (std::size_t i = 0; i < std::size(kOutputs); ++i) j << (i ? ", " : "") << quoted(kOutputs[i][0]) << ": " << quoted(kOutputs[i][1]);
  j << "}}";
  return j.str();
}

// The written height's own figures (the report's other figures describe the field).
std::string height_json(const modeling::Diagnostics& h, const modeling::IntegrationReport& r) {
  std::ostringstream j;
  j.precision(9);
  j << "{\"height\": {\"solver\": \"" << r.solver << "\", \"iterations\": " << r.iterations
    << ", \"converged\": " << (r.converged ? "true" : "false") << ", \"rms_residual\": " << h.rms_residual
    << ", \"max_residual\": " << h.max_residual << "}}";
  return j.str();
}

std::string merge_objects(const std::string& a, const std::string& b) {
  return a.substr(0, a.size() - 1) + ", " + b.substr(1);
}

void run_diagnose(const DiagnoseArgs& a) {
  check_folder_target(a.out_dir);  // the output folder, made at the end, is found impossible before the work
  ShapeMapOptions so;
  so.flip_x = a.flip_x;
  so.flip_y = a.flip_y;
  so.n2_min = a.n2_min;
  so.quality = a.quality;
  so.blue = parse_blue(a.blue);
  modeling::IntegrationOptions io;
  io.solver = modeling::parse_solver(a.solver);
  io.tolerance = a.tolerance;
  io.max_iterations = a.max_iterations;
  io.robust.loss = parse_loss(a.robust_loss);
  io.robust.threshold = a.robust_threshold;
  if (a.max_iterations > 0) io.robust.max_rounds = a.max_iterations;
  if (!(a.tolerance > 0 && a.tolerance < 1)) fail("--tolerance", "must be in (0, 1)");
  if (a.max_iterations < 0) fail("--max-iterations", "must be >= 0 (0: the solver's default)");
  if (!(a.region_threshold > 0 && std::isfinite(a.region_threshold))) fail("--region-threshold", "must be a finite number > 0");
  if (!(a.robust_threshold > 0 && std::isfinite(a.robust_threshold))) fail("--robust-threshold", "must be a finite number > 0");

  ReadOptions ro;
  ro.role = ImageRole::Data;
  const ShapeMap shape = decode_shape_map(read_image(a.shape, ro), so, a.shape);
  if (shape.nonfinite_pixels > 0)
    std::fprintf(stderr, "mock3d: warning: %s: %zu pixel(s) with NaN/Inf (first at %d,%d) treated as outside the shape\n",
                 a.shape.c_str(), shape.nonfinite_pixels, shape.first_nonfinite_u, shape.first_nonfinite_v);
  std::size_t partial = 0;
  Image coverage = a.keep_partial ? shape.coverage : modeling::opaque_core(shape.coverage, &partial);
  if (!a.mask.empty()) apply_mask(coverage, a.mask, a.shape);
  std::size_t inside = 0;
  for (float c : coverage.pixels) inside += c > 0.0f;
  if (inside == 0)
    fail(a.shape, a.mask.empty() ? "the shape is empty: no pixel has alpha > 0 (or, without alpha, thickness B > 0)"
                                 : "no pixel of the shape lies inside the mask " + a.mask);
  const Image field = gradient_field(shape);

  // The figures describe the field, so they come from the least-squares height; the robust
  // solver's height is written beside them.
  modeling::IntegrationOptions ls = io;
  if (io.solver == modeling::Solver::Robust) ls.solver = modeling::Solver::Auto;
  Progress progress(a.quiet);
  progress.show("diagnose: integrating " + std::to_string(coverage.width) + "x" + std::to_string(coverage.height) +
                (io.solver == modeling::Solver::Robust ? " (least squares, then robust)" : ""));
  const modeling::Integration least_squares = modeling::integrate(field, coverage, ls);
  const modeling::Integration written =
      io.solver == modeling::Solver::Robust ? modeling::integrate(field, coverage, io) : least_squares;
  modeling::DiagnosticsOptions dopt;
  dopt.region_threshold = a.region_threshold;
  const modeling::Diagnostics d = modeling::diagnose_field(field, coverage, least_squares.height, dopt);
  const modeling::Diagnostics dh = io.solver == modeling::Solver::Robust
                                       ? modeling::diagnose_field(field, coverage, written.height, dopt)
                                       : d;
  progress.clear();
  const Image curl = modeling::curl_of_field(field, coverage);
  const Image residual = modeling::residual_map(field, coverage, written.height);

  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(a.out_dir, ec);
  if (ec) fail(a.out_dir, "cannot create the output folder: " + ec.message());
  const fs::path dir(a.out_dir);
  WriteOptions exr;
  exr.format = SampleFormat::Float;
  auto out = [&](const char* name) { return (dir / name).string(); };
  // All eight files or none: each is written beside its target and renamed once all are complete,
  // so a failure on the way leaves the folder as it was (core/output_set.h).
  OutputSet files;
  auto staged = [&](const char* name) { return files.stage(out(name)); };
  write_image(staged("curl.exr"), curl, exr);
  write_image(staged("curl.png"), modeling::curl_preview(curl, coverage, modeling::curl_preview_scale(d)));
  write_image(staged("height.exr"), written.height, exr);
  write_image(staged("height.png"), modeling::height_preview(written.height, coverage));
  // The height source: Z = 2 v - 1 with v = (F - F_min) / (2 s1), so that the renderer's absolute
  // height s1 (Z + 1) is F - F_min in scene units.
  double f_lo = HUGE_VAL, f_hi = -HUGE_VAL;
  for (int v = 0; v < coverage.height; ++v)
    for (int u = 0; u < coverage.width; ++u)
      if (coverage.at(u, v) > 0.0f) {
        f_lo = std::min(f_lo, double(written.height.at(u, v)));
        f_hi = std::max(f_hi, double(written.height.at(u, v)));
      }
  const double s1 = std::isfinite(f_lo) && f_hi > f_lo ? 0.5 * (f_hi - f_lo) : 0.5;
  Image disp(coverage.width, coverage.height, 1);
  for (int v = 0; v < coverage.height; ++v)
    for (int u = 0; u < coverage.width; ++u)
      if (coverage.at(u, v) > 0.0f) disp.at(u, v) = float((double(written.height.at(u, v)) - f_lo) / (2.0 * s1));
  write_image(staged("height-displacement.png"), disp);
  write_image(staged("residual.exr"), residual, exr);
  write_image(staged("residual.png"), modeling::residual_preview(residual, coverage, d.rms_slope));
  std::ostringstream hs;
  hs.precision(9);
  hs << "{\"height_source\": {\"file\": \"height-displacement.png\", \"layer_keys\": {\"displacement\": "
        "\"height-displacement.png\", \"displacement_mode\": \"absolute\", \"shadow\": {\"normal_scale\": 0, "
        "\"displacement_scale\": " << s1 << "}}}}";
  const std::string extra =
      merge_objects(merge_objects(input_json(a, shape, partial), height_json(dh, written.report)), hs.str());
  write_text_file(staged("report.json"), modeling::diagnostics_json(d, least_squares.report, extra));
  files.commit();
  for (const auto& o : kOutputs) std::printf("%s\n", out(o[0]).c_str());

  if (d.edges == 0) {
    std::fprintf(stderr, "%s: no two pixels of the shape are neighbours: nothing to integrate (height 0, curl 0)\n",
                 a.shape.c_str());
    return;
  }
  std::fprintf(stderr, "%s: %.1f%% of the slope energy is non-integrable; total |curl| %.4g scene units; %zu region(s)",
               a.shape.c_str(), 100.0 * d.non_integrable_share, d.total_abs_curl, d.region_count);
  if (!d.regions.empty())
    std::fprintf(stderr, ", worst at u %d..%d, v %d..%d", d.regions[0].u0, d.regions[0].u1, d.regions[0].v0, d.regions[0].v1);
  std::fprintf(stderr, "\n");
  if (!written.report.converged)
    std::fprintf(stderr, "mock3d: warning: the %s solver stopped at relative residual %.3g after %d iteration(s) (not converged)\n",
                 written.report.solver.c_str(), written.report.relative_residual, written.report.iterations);
}

}  // namespace

void register_diagnose(CLI::App& app) {
  auto a = std::make_shared<DiagnoseArgs>();
  CLI::App* cmd = app.add_subcommand(
      "diagnose", "Show where and how much a shape map is an impossible shape: curl, nearest height field, residual");
  cmd->add_option("shape", a->shape, "Shape map image (R, G = normal, B = thickness, optional alpha)")->required();
  cmd->add_option("-o,--output", a->out_dir, "Output folder (created)")->required();
  cmd->add_flag("--quiet", a->quiet, "No progress line (there is none anyway when stderr is not a terminal)");
  cmd->add_option("--solver", a->solver,
                  "auto (dct on a full rectangle, else multigrid) | dct | cg | direct | multigrid | robust")
      ->capture_default_str();
  cmd->add_option("--tolerance", a->tolerance, "Relative residual cg and multigrid stop at")->capture_default_str();
  cmd->add_option("--max-iterations", a->max_iterations, "Iteration budget: cg iterations, multigrid cycles, robust rounds (0: the solver's default)")->capture_default_str();
  cmd->add_option("--mask", a->mask, "Restrict the domain to this mask (same size; alpha, else first channel > 0.5)");
  cmd->add_flag("--keep-partial", a->keep_partial,
               "Keep partially covered (antialiased silhouette) pixels in the domain; by default they are left out");
  cmd->add_flag("--flip-x", a->flip_x, "The map was painted with the red light on the left");
  cmd->add_flag("--flip-y", a->flip_y, "The map is Y- (DirectX): green faces image-down");
  cmd->add_option("--n2-min", a->n2_min, "Floor of n_z; bounds the slope |G| by sqrt(1 - n2^2)/n2")->capture_default_str();
  cmd->add_option("--quality", a->quality, "s in (0, 1]: normals are decoded from s (n0, n1)")->capture_default_str();
  cmd->add_option("--blue", a->blue, "What blue holds: thickness | normal-z | normal-z-encoded")->capture_default_str();
  cmd->add_option("--region-threshold", a->region_threshold,
                  "A region is where the residual exceeds this times the field's RMS slope")
      ->capture_default_str();
  cmd->add_option("--robust-loss", a->robust_loss, "Loss of the robust solver: l1 | huber")->capture_default_str();
  cmd->add_option("--robust-threshold", a->robust_threshold,
                  "Robust threshold, relative to the field's median slope")
      ->capture_default_str();
  std::string footer = "\nOutputs in the folder:\n";
  std::size_t column = 0;
  for (const auto& o : kOutputs) column = std::max(column, std::string(o[0]).size() + 2);
  for (const auto& o : kOutputs) footer += std::string("  ") + o[0] + std::string(column - std::string(o[0]).size(), ' ') + o[1] + "\n";
  footer +=
      "The report's figures describe the field (from its least-squares height): non_integrable_share is the part of\n"
      "the slope energy no height field has (0 = possible), curl.total_abs the height mismatch summed over all small\n"
      "loops (scene units), regions the worst places with bounding boxes in pixels. The written height is the\n"
      "chosen solver's; use --solver robust to keep painted steps sharp instead of smearing them.";
  cmd->footer(footer);
  cmd->callback([a] { run_diagnose(*a); });
}

}  // namespace mock3d::app
