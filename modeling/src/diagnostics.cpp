#include "mock3d/modeling/diagnostics.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "grid_problem.h"
#include "mock3d/core/error.h"

namespace mock3d::modeling {

namespace {

void check_height(const detail::GridProblem& p, const Image& height, const std::string& who) {
  if (height.width != p.w || height.height != p.h || height.channels < 1)
    fail(who, "the height is " + std::to_string(height.width) + "x" + std::to_string(height.height) +
                  " but the field is " + std::to_string(p.w) + "x" + std::to_string(p.h));
}

// Per-pixel residual magnitude from the edge residuals (see residual_map).
Image pixel_residuals(const detail::GridProblem& p, const detail::Vec& rx, const detail::Vec& ry) {
  Image out(p.w, p.h, 1);
  const std::size_t s = std::size_t(p.stride);
  for (int v = 0; v < p.h; ++v)
    for (int u = 0; u < p.w; ++u) {
      const std::size_t i = p.index(u, v);
      if (!p.inside[i]) continue;
      const double nx = p.wx[i] + p.wx[i - 1], ny = p.wy[i] + p.wy[i - s];  // unit weights: edge counts
      const double sx = nx > 0 ? (rx[i] * rx[i] + rx[i - 1] * rx[i - 1]) / nx : 0.0;
      const double sy = ny > 0 ? (ry[i] * ry[i] + ry[i - s] * ry[i - s]) / ny : 0.0;
      out.at(u, v) = float(std::sqrt(sx + sy));
    }
  return out;
}

// 8-connected components of the pixels with residual > threshold; labels (-1 elsewhere).
std::vector<int> label_regions(const Image& r, double threshold, int& count) {
  std::vector<int> label(r.pixel_count(), -1);
  std::vector<std::pair<int, int>> stack;
  count = 0;
  for (int v = 0; v < r.height; ++v)
    for (int u = 0; u < r.width; ++u) {
      const std::size_t i = std::size_t(v) * std::size_t(r.width) + std::size_t(u);
      if (label[i] >= 0 || !(double(r.at(u, v)) > threshold)) continue;
      label[i] = count;
      stack.emplace_back(u, v);
      while (!stack.empty()) {
        const auto [x, y] = stack.back();
        stack.pop_back();
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int a = x + dx, b = y + dy;
            if (a < 0 || b < 0 || a >= r.width || b >= r.height) continue;
            const std::size_t j = std::size_t(b) * std::size_t(r.width) + std::size_t(a);
            if (label[j] < 0 && double(r.at(a, b)) > threshold) {
              label[j] = count;
              stack.emplace_back(a, b);
            }
          }
      }
      ++count;
    }
  return label;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
  return v[k];
}

// Linear interpolation through colour stops (t in [0, 1], stops evenly spaced), sRGB-encoded.
void colour_ramp(const float (*stops)[3], int n, double t, float* rgb) {
  t = std::clamp(t, 0.0, 1.0) * double(n - 1);
  const int k = std::min(int(t), n - 2);
  const float f = float(t - k);
  for (int c = 0; c < 3; ++c) rgb[c] = stops[k][c] + f * (stops[k + 1][c] - stops[k][c]);
}

Image ramp_image(const Image& value, const Image& coverage, double lo, double hi, const float (*stops)[3], int n) {
  Image out(value.width, value.height, 4, 0.0f, Encoding::SRGB);
  const double span = hi > lo ? hi - lo : 1.0;
  for (int v = 0; v < value.height; ++v)
    for (int u = 0; u < value.width; ++u) {
      if (!(coverage.at(u, v, 0) > 0.0f)) continue;
      colour_ramp(stops, n, (double(value.at(u, v)) - lo) / span, &out.at(u, v, 0));
      out.at(u, v, 3) = 1.0f;
    }
  return out;
}

}  // namespace

Image opaque_core(const Image& coverage, std::size_t* left_out) {
  constexpr float kOpaque = 0.999f;
  Image core = coverage;
  std::size_t partial = 0, opaque = 0;
  for (int v = 0; v < coverage.height; ++v)
    for (int u = 0; u < coverage.width; ++u) {
      const float c = coverage.at(u, v, 0);
      if (c >= kOpaque) ++opaque;
      else if (c > 0.0f) ++partial;
    }
  if (opaque == 0) partial = 0;
  if (left_out) *left_out = partial;
  if (partial == 0) return core;
  for (int v = 0; v < coverage.height; ++v)
    for (int u = 0; u < coverage.width; ++u)
      if (coverage.at(u, v, 0) < kOpaque) core.at(u, v, 0) = 0.0f;
  return core;
}

Image residual_map(const Image& field, const Image& coverage, const Image& height) {
  const detail::GridProblem p = detail::make_problem(field, coverage, "residual_map");
  check_height(p, height, "residual_map");
  detail::Vec rx, ry;
  detail::edge_residuals(p, detail::from_image(p, height), rx, ry);
  return pixel_residuals(p, rx, ry);
}

Diagnostics diagnose_field(const Image& field, const Image& coverage, const Image& height, const DiagnosticsOptions& o) {
  const detail::GridProblem p = detail::make_problem(field, coverage, "diagnose");
  check_height(p, height, "diagnose");
  Diagnostics d;
  d.width = p.w;
  d.height = p.h;
  d.domain_pixels = p.domain_pixels;
  d.components = p.components;
  d.edges = p.edges;
  const std::size_t s = std::size_t(p.stride);
  double g2 = 0, r2 = 0;
  detail::Vec rx, ry;
  detail::edge_residuals(p, detail::from_image(p, height), rx, ry);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.inside[i] && p.wx[i] + p.wx[i - 1] + p.wy[i] + p.wy[i - s] == 0) ++d.isolated_pixels;
    g2 += (p.gx[i] * p.gx[i] + p.gy[i] * p.gy[i]) / (p.pixel * p.pixel);
    r2 += rx[i] * rx[i] + ry[i] * ry[i];
  }
  if (p.edges > 0) {
    d.rms_slope = std::sqrt(g2 / double(p.edges));
    d.rms_residual = std::sqrt(r2 / double(p.edges));
  }
  d.non_integrable_share = g2 > 0 ? r2 / g2 : 0.0;

  detail::Vec circ;
  detail::Buffer<std::uint8_t> valid;
  detail::cell_circulation(p, circ, valid);
  std::vector<double> abs_curl;
  const double area = p.pixel * p.pixel;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (valid[i]) {
      ++d.cells;
      d.total_abs_curl += std::fabs(circ[i]);
      d.net_curl += circ[i];
      abs_curl.push_back(std::fabs(circ[i]) / area);
    }
  d.max_abs_curl = abs_curl.empty() ? 0.0 : *std::max_element(abs_curl.begin(), abs_curl.end());
  d.p99_abs_curl = percentile(abs_curl, 0.99);

  const Image res = pixel_residuals(p, rx, ry);
  for (float r : res.pixels) d.max_residual = std::max(d.max_residual, double(r));
  d.region_threshold = o.region_threshold * d.rms_slope;
  int count = 0;
  const std::vector<int> label = label_regions(res, d.region_threshold, count);
  std::vector<ImpossibleRegion> regions(static_cast<std::size_t>(count));
  for (auto& r : regions) {
    r.u0 = p.w;
    r.v0 = p.h;
    r.u1 = r.v1 = -1;
  }
  for (int v = 0; v < p.h; ++v)
    for (int u = 0; u < p.w; ++u) {
      const int l = label[std::size_t(v) * std::size_t(p.w) + std::size_t(u)];
      if (l < 0) continue;
      ImpossibleRegion& r = regions[std::size_t(l)];
      r.u0 = std::min(r.u0, u);
      r.v0 = std::min(r.v0, v);
      r.u1 = std::max(r.u1, u);
      r.v1 = std::max(r.v1, v);
      ++r.pixels;
      const double e = double(res.at(u, v));
      r.max_residual = std::max(r.max_residual, e);
      r.energy_share += e * e;
    }
  // A cell's in-region corners are 8-neighbours of each other, so they share one region.
  for (int v = 0; v + 1 < p.h; ++v)
    for (int u = 0; u + 1 < p.w; ++u) {
      if (!valid[p.index(u, v)]) continue;
      for (const auto& [a, b] : {std::pair{u, v}, {u + 1, v}, {u, v + 1}, {u + 1, v + 1}}) {
        const int l = label[std::size_t(b) * std::size_t(p.w) + std::size_t(a)];
        if (l < 0) continue;
        regions[std::size_t(l)].circulation += circ[p.index(u, v)];
        break;
      }
    }
  // Summed over pixels, residual_map^2 counts each edge about once (half at each end).
  for (auto& r : regions) r.energy_share = g2 > 0 ? r.energy_share / g2 : 0.0;
  regions.erase(std::remove_if(regions.begin(), regions.end(),
                               [&](const ImpossibleRegion& r) { return r.energy_share < o.min_region_share; }),
                regions.end());
  d.region_count = regions.size();
  std::sort(regions.begin(), regions.end(),
            [](const ImpossibleRegion& a, const ImpossibleRegion& b) { return a.energy_share > b.energy_share; });
  if (regions.size() > o.max_regions) regions.resize(o.max_regions);
  d.regions = std::move(regions);
  return d;
}

Image curl_preview(const Image& curl, const Image& coverage, double scale) {
  // Moreland's cool-warm diverging map (sRGB), its neutral middle at 0.
  static const float stops[5][3] = {{0.230f, 0.299f, 0.754f}, {0.552f, 0.690f, 0.996f}, {0.866f, 0.866f, 0.866f},
                                    {0.956f, 0.604f, 0.486f}, {0.706f, 0.016f, 0.150f}};
  const double k = scale > 0 ? scale : 1.0;
  return ramp_image(curl, coverage, -k, k, stops, 5);
}

Image height_preview(const Image& height, const Image& coverage) {
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (int v = 0; v < height.height; ++v)
    for (int u = 0; u < height.width; ++u)
      if (coverage.at(u, v, 0) > 0.0f) {
        lo = std::min(lo, double(height.at(u, v)));
        hi = std::max(hi, double(height.at(u, v)));
      }
  static const float stops[2][3] = {{0.0f, 0.0f, 0.0f}, {1.0f, 1.0f, 1.0f}};
  if (!(hi > lo)) hi = lo + 1.0;  // flat: mid-grey would lie, black says "lowest everywhere"
  return ramp_image(height, coverage, lo, hi, stops, 2);
}

Image residual_preview(const Image& residual, const Image& coverage, double scale) {
  // An inferno-like sequential map: black, purple, red-orange, yellow.
  static const float stops[5][3] = {{0.0f, 0.0f, 0.016f}, {0.341f, 0.063f, 0.431f}, {0.733f, 0.216f, 0.329f},
                                    {0.976f, 0.557f, 0.035f}, {0.988f, 1.0f, 0.643f}};
  return ramp_image(residual, coverage, 0.0, scale > 0 ? scale : 1.0, stops, 5);
}

double curl_preview_scale(const Diagnostics& d) {
  const double s = 0.02 * d.rms_slope * double(std::max(d.width, d.height));
  return s > 0 ? s : 1.0;
}

std::string diagnostics_json(const Diagnostics& d, const IntegrationReport& solver, const std::string& extra) {
  using nlohmann::json;
  json j = json::object();
  if (!extra.empty()) {
    const json e = json::parse(extra, nullptr, false);
    if (!e.is_object()) fail("diagnostics_json", "`extra` is not a JSON object");
    j.update(e);
  }
  j["format"] = "mock3d-diagnostics/1";
  j["domain"] = {{"width", d.width},           {"height", d.height},
                 {"pixels", d.domain_pixels},  {"components", d.components},
                 {"isolated_pixels", d.isolated_pixels}, {"edges", d.edges},
                 {"cells", d.cells}};
  j["integrability"] = {{"non_integrable_share", d.non_integrable_share},
                        {"rms_slope", d.rms_slope},
                        {"rms_residual", d.rms_residual},
                        {"max_residual", d.max_residual}};
  j["curl"] = {{"total_abs", d.total_abs_curl}, {"net", d.net_curl}, {"max_abs", d.max_abs_curl},
               {"p99_abs", d.p99_abs_curl}, {"preview_scale", curl_preview_scale(d)}};
  json regions = json::array();
  for (const ImpossibleRegion& r : d.regions)
    regions.push_back({{"bbox", {r.u0, r.v0, r.u1, r.v1}},
                       {"pixels", r.pixels},
                       {"max_residual", r.max_residual},
                       {"energy_share", r.energy_share},
                       {"circulation", r.circulation}});
  j["regions"] = {{"threshold", d.region_threshold}, {"count", d.region_count}, {"worst", regions}};
  j["solver"] = {{"name", solver.solver},
                 {"iterations", solver.iterations},
                 {"inner_iterations", solver.inner_iterations},
                 {"relative_residual", solver.relative_residual},
                 {"converged", solver.converged}};
  if (solver.solver == "robust") j["solver"]["robust_scale"] = solver.robust_scale;
  return j.dump(2) + "\n";
}

}  // namespace mock3d::modeling
