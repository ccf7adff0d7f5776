#include "mock3d/modeling/fill.h"

#include <algorithm>
#include <array>
#include <vector>

#include "diffusion.h"
#include "mock3d/core/error.h"

namespace mock3d::modeling {

namespace {

// The same equations on a compact list of the unknown pixels, by Jacobi-preconditioned conjugate
// gradients: for a fill whose unknowns are few next to its box (a band along a silhouette), which
// pinned pixels surround closely, so few iterations do, and no box-sized arrays are needed.
// Returns false (nothing changed) when it does not reach the tolerance in its budget.
bool sparse_fill(Image& out, const Image& known, const Image& domain, const std::vector<int>& unknown_ids,
                 const std::vector<std::pair<int, int>>& pixels, double tolerance) {
  const int w = out.width, k = out.channels;
  const std::size_t n = pixels.size();
  auto id_of = [&](int u, int v) { return unknown_ids[std::size_t(v) * std::size_t(w) + std::size_t(u)]; };
  // Per unknown: its diagonal (in-domain neighbours), its unknown neighbours, and the right-hand
  // side from its known ones.
  std::vector<double> diag(n, 0.0), b(n * std::size_t(k), 0.0);
  std::vector<std::array<int, 4>> nb(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [u, v] = pixels[i];
    const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
    for (int q = 0; q < 4; ++q) {
      nb[i][std::size_t(q)] = -1;
      const int x = u + du[q], y = v + dv[q];
      if (x < 0 || y < 0 || x >= w || y >= out.height || !(domain.at(x, y) > 0)) continue;
      diag[i] += 1.0;
      if (known.at(x, y) > 0) {
        for (int c = 0; c < k; ++c) b[i * std::size_t(k) + std::size_t(c)] += double(out.at(x, y, c));
      } else {
        nb[i][std::size_t(q)] = id_of(x, y);
      }
    }
    if (diag[i] == 0) return false;  // an isolated pixel: leave it to the general solver
  }
  for (int c = 0; c < k; ++c) {
    std::vector<double> x(n), r(n), z(n), p(n), q(n);
    double bb = 0;
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = double(out.at(pixels[i].first, pixels[i].second, c));
      bb += b[i * std::size_t(k) + std::size_t(c)] * b[i * std::size_t(k) + std::size_t(c)];
    }
    auto apply = [&](const std::vector<double>& in, std::vector<double>& res) {
      for (std::size_t i = 0; i < n; ++i) {
        double y = diag[i] * in[i];
        for (int j : nb[i])
          if (j >= 0) y -= in[std::size_t(j)];
        res[i] = y;
      }
    };
    apply(x, q);
    double rz = 0, rr = 0;
    for (std::size_t i = 0; i < n; ++i) {
      r[i] = b[i * std::size_t(k) + std::size_t(c)] - q[i];
      z[i] = r[i] / diag[i];
      p[i] = z[i];
      rz += r[i] * z[i];
      rr += r[i] * r[i];
    }
    const double stop = tolerance * tolerance * std::max(bb, 1e-300);
    bool done = rr <= stop;
    for (int it = 0; it < 4000 && !done; ++it) {
      apply(p, q);
      double pq = 0;
      for (std::size_t i = 0; i < n; ++i) pq += p[i] * q[i];
      if (!(pq > 0)) break;
      const double alpha = rz / pq;
      double rz_new = 0;
      rr = 0;
      for (std::size_t i = 0; i < n; ++i) {
        x[i] += alpha * p[i];
        r[i] -= alpha * q[i];
        z[i] = r[i] / diag[i];
        rz_new += r[i] * z[i];
        rr += r[i] * r[i];
      }
      done = rr <= stop;
      const double beta = rz_new / rz;
      rz = rz_new;
      for (std::size_t i = 0; i < n; ++i) p[i] = z[i] + beta * p[i];
    }
    if (!done) return false;
    for (std::size_t i = 0; i < n; ++i) out.at(pixels[i].first, pixels[i].second, c) = float(x[i]);
  }
  return true;
}

}  // namespace

Image harmonic_fill(const Image& values, const Image& known, const Image& domain, double tolerance) {
  if (values.channels < 1 || values.channels > detail::kMaxChannels)
    fail("harmonic_fill", "values need 1 to 4 channels, not " + std::to_string(values.channels));
  if (known.width != values.width || known.height != values.height || domain.width != values.width ||
      domain.height != values.height)
    fail("harmonic_fill", "values, known and domain must have one size");
  const int w = values.width, h = values.height, k = values.channels;
  // The domain's bounding box.
  detail::PixelBox box{w, h, 0, 0};
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if (domain.at(u, v) > 0) {
        box.u0 = std::min(box.u0, u);
        box.v0 = std::min(box.v0, v);
        box.u1 = std::max(box.u1, u + 1);
        box.v1 = std::max(box.v1, v + 1);
      }
  Image out = values;
  if (box.empty()) return out;
  // Few unknowns, each with a known pixel near: the compact solve (every unknown must reach a
  // known pixel for it; a piece that reaches none falls to the general solver's fallback).
  {
    std::vector<int> ids(std::size_t(w) * std::size_t(h), -1);
    std::vector<std::pair<int, int>> unknown;
    bool next_to_known = false;
    for (int v = box.v0; v < box.v1; ++v)
      for (int u = box.u0; u < box.u1; ++u)
        if (domain.at(u, v) > 0 && !(known.at(u, v) > 0)) {
          ids[std::size_t(v) * std::size_t(w) + std::size_t(u)] = int(unknown.size());
          unknown.emplace_back(u, v);
          next_to_known = next_to_known || (u + 1 < w && known.at(u + 1, v) > 0) || (u > 0 && known.at(u - 1, v) > 0) ||
                          (v + 1 < h && known.at(u, v + 1) > 0) || (v > 0 && known.at(u, v - 1) > 0);
        }
    if (unknown.empty()) return out;
    if (next_to_known && double(unknown.size()) < 0.1 * double(box.width()) * box.height()) {
      // Start from the mean of the known values; a solve that fails to converge (a piece no known
      // pixel reaches) leaves `out` to the general solver below.
      Image trial = out;
      double mean[detail::kMaxChannels] = {};
      std::size_t count = 0;
      for (int v = box.v0; v < box.v1; ++v)
        for (int u = box.u0; u < box.u1; ++u)
          if (domain.at(u, v) > 0 && known.at(u, v) > 0) {
            for (int c = 0; c < k; ++c) mean[c] += double(values.at(u, v, c));
            ++count;
          }
      for (const auto& [u, v] : unknown)
        for (int c = 0; c < k; ++c) trial.at(u, v, c) = float(count ? mean[c] / double(count) : 0.0);
      if (sparse_fill(trial, known, domain, ids, unknown, tolerance)) return trial;
    }
  }
  std::vector<std::uint8_t> in(std::size_t(box.width()) * std::size_t(box.height()));
  for (int v = box.v0; v < box.v1; ++v)
    for (int u = box.u0; u < box.u1; ++u)
      in[std::size_t(v - box.v0) * std::size_t(box.width()) + std::size_t(u - box.u0)] = domain.at(u, v) > 0;
  detail::DiffusionBuilder b(box, std::move(in), k);
  double mean[detail::kMaxChannels] = {};
  std::size_t count = 0;
  for (int v = box.v0; v < box.v1; ++v)
    for (int u = box.u0; u < box.u1; ++u) {
      if (!(known.at(u, v) > 0) || !(domain.at(u, v) > 0)) continue;
      double value[detail::kMaxChannels] = {};
      for (int c = 0; c < k; ++c) {
        value[c] = double(values.at(u, v, c));
        mean[c] += value[c];
      }
      b.pin(u, v, value);
      ++count;
    }
  if (count > 0)
    for (int c = 0; c < k; ++c) mean[c] /= double(count);
  b.set_fallback(mean);
  const detail::DiffusionProblem p = b.build(false);
  const detail::DiffusionSolution s = detail::solve_diffusion(p, nullptr, tolerance, 500, 1);
  for (int v = box.v0; v < box.v1; ++v)
    for (int u = box.u0; u < box.u1; ++u) {
      if (!(domain.at(u, v) > 0)) continue;
      const std::size_t i = p.index(u, v);
      for (int c = 0; c < k; ++c) out.at(u, v, c) = float(s.x[std::size_t(c)][i]);
    }
  return out;
}

}  // namespace mock3d::modeling
