#include "sketch_raster.h"

#include <algorithm>
#include <cmath>

namespace mock3d::modeling::detail {

namespace {

glm::dvec2 unit_or(glm::dvec2 v, glm::dvec2 fallback) {
  const double l = std::hypot(v.x, v.y);
  return l > 1e-12 ? v / l : fallback;
}

/// Calls f(p0, p1, t0, t1, arc0, polyline index) for every segment, closing segments included.
template <class F>
void for_each_segment(const std::vector<Polyline>& polylines, F&& f) {
  for (std::size_t k = 0; k < polylines.size(); ++k) {
    const Polyline& pl = polylines[k];
    const std::size_t n = pl.points.size();
    double arc = 0;
    for (std::size_t i = 0; i < pl.segments(); ++i) {
      const glm::dvec2 p0 = pl.points[i], p1 = pl.points[(i + 1) % n];
      f(p0, p1, pl.tangents[i][0], pl.tangents[i][1], arc, int(k));
      arc += std::hypot(p1.x - p0.x, p1.y - p0.y);
    }
  }
}

/// The integers k with lo <= k + 0.5 < hi (lines at half-integer positions in the half-open span).
void half_integer_span(double lo, double hi, long& first, long& last) {
  first = long(std::ceil(lo - 0.5));
  last = long(std::ceil(hi - 0.5)) - 1;
}

struct RowCrossing {
  double x;
  int sign;
};

/// Crossings of every segment with the horizontal lines y = (row + offset) for rows in
/// [v0, v1) and `per_row` lines per row at offsets (k + 0.5) / per_row; bucketed by line.
std::vector<std::vector<RowCrossing>> line_crossings(const std::vector<Polyline>& closed, int v0, int v1, int per_row) {
  const int lines = (v1 - v0) * per_row;
  std::vector<std::vector<RowCrossing>> bucket(std::size_t(std::max(lines, 0)));
  for_each_segment(closed, [&](glm::dvec2 p0, glm::dvec2 p1, glm::dvec2, glm::dvec2, double, int) {
    if (p0.y == p1.y) return;
    const double lo = std::min(p0.y, p1.y), hi = std::max(p0.y, p1.y);
    // Line j lies at y = v0 + (j + 0.5) / per_row; the half-open rule lo <= y < hi.
    const long first = std::max(0L, long(std::ceil((lo - v0) * per_row - 0.5)));
    const long last = std::min(long(lines) - 1, long(std::ceil((hi - v0) * per_row - 0.5)) - 1);
    const int sign = p1.y > p0.y ? 1 : -1;
    for (long j = first; j <= last; ++j) {
      const double y = v0 + (double(j) + 0.5) / per_row;
      const double s = (y - p0.y) / (p1.y - p0.y);
      bucket[std::size_t(j)].push_back({p0.x + s * (p1.x - p0.x), sign});
    }
  });
  for (auto& b : bucket) std::sort(b.begin(), b.end(), [](const RowCrossing& a, const RowCrossing& c) { return a.x < c.x; });
  return bucket;
}

}  // namespace

std::vector<EdgeCrossing> edge_crossings(const std::vector<Polyline>& polylines, int width, int height) {
  std::vector<EdgeCrossing> out;
  for_each_segment(polylines, [&](glm::dvec2 p0, glm::dvec2 p1, glm::dvec2 t0, glm::dvec2 t1, double arc0, int k) {
    const glm::dvec2 d = p1 - p0;
    const double len = std::hypot(d.x, d.y);
    if (len == 0) return;
    const glm::dvec2 chord = d / len;
    auto tangent_at = [&](double s) { return unit_or((1 - s) * t0 + s * t1, chord); };
    long first, last;
    // Horizontal edges: lines y = v + 0.5.
    if (p0.y != p1.y) {
      half_integer_span(std::min(p0.y, p1.y), std::max(p0.y, p1.y), first, last);
      first = std::max(first, 0L);
      last = std::min(last, long(height) - 1);
      for (long v = first; v <= last; ++v) {
        const double y = double(v) + 0.5, s = (y - p0.y) / d.y, x = p0.x + s * d.x;
        const double fu = std::floor(x - 0.5);
        if (fu < 0 || fu + 1 >= width) continue;
        EdgeCrossing c;
        c.u = int(fu);
        c.v = int(v);
        c.vertical = false;
        c.t = x - 0.5 - fu;
        c.a_left = d.y < 0;
        c.point = {x, y};
        c.tangent = tangent_at(s);
        c.arc = arc0 + s * len;
        c.polyline = k;
        out.push_back(c);
      }
    }
    // Vertical edges: lines x = u + 0.5.
    if (p0.x != p1.x) {
      half_integer_span(std::min(p0.x, p1.x), std::max(p0.x, p1.x), first, last);
      first = std::max(first, 0L);
      last = std::min(last, long(width) - 1);
      for (long u = first; u <= last; ++u) {
        const double x = double(u) + 0.5, s = (x - p0.x) / d.x, y = p0.y + s * d.y;
        const double fv = std::floor(y - 0.5);
        if (fv < 0 || fv + 1 >= height) continue;
        EdgeCrossing c;
        c.u = int(u);
        c.v = int(fv);
        c.vertical = true;
        c.t = y - 0.5 - fv;
        c.a_left = d.x > 0;
        c.point = {x, y};
        c.tangent = tangent_at(s);
        c.arc = arc0 + s * len;
        c.polyline = k;
        out.push_back(c);
      }
    }
  });
  return out;
}

std::vector<Polyline> closed_outline(const std::vector<Polyline>& polylines) {
  std::vector<Polyline> out = polylines;
  for (Polyline& p : out) {
    if (p.closed || p.points.size() < 2) {
      p.closed = true;
      continue;
    }
    const glm::dvec2 a = p.points.back(), b = p.points.front();
    if (std::hypot(b.x - a.x, b.y - a.y) < 1e-9) {
      p.points.pop_back();  // already back at the start: the last segment ends there
      p.closed = true;
      continue;
    }
    const glm::dvec2 chord = unit_or(b - a, {1, 0});
    p.tangents.push_back({chord, chord});
    p.closed = true;
  }
  return out;
}

PixelBox outline_box(const std::vector<Polyline>& closed, int width, int height, int margin) {
  double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
  for (const Polyline& p : closed)
    for (const glm::dvec2& q : p.points) {
      x0 = std::min(x0, q.x);
      y0 = std::min(y0, q.y);
      x1 = std::max(x1, q.x);
      y1 = std::max(y1, q.y);
    }
  PixelBox b;
  if (!(x0 <= x1)) return b;
  auto clampi = [](double x, int lo, int hi) { return int(std::clamp(x, double(lo), double(hi))); };
  b.u0 = clampi(std::floor(x0) - margin, 0, width);
  b.v0 = clampi(std::floor(y0) - margin, 0, height);
  b.u1 = clampi(std::ceil(x1) + margin + 1, 0, width);
  b.v1 = clampi(std::ceil(y1) + margin + 1, 0, height);
  return b;
}

std::vector<std::uint8_t> fill_centres(const std::vector<Polyline>& closed, const PixelBox& box) {
  const int w = box.width(), h = box.height();
  std::vector<std::uint8_t> inside(std::size_t(std::max(w, 0)) * std::size_t(std::max(h, 0)), 0);
  if (box.empty()) return inside;
  const auto rows = line_crossings(closed, box.v0, box.v1, 1);
  for (int r = 0; r < h; ++r) {
    const auto& cs = rows[std::size_t(r)];
    int winding = 0;
    std::size_t k = 0;
    for (int u = box.u0; u < box.u1; ++u) {
      const double x = u + 0.5;
      while (k < cs.size() && cs[k].x < x) winding += cs[k++].sign;
      // A centre exactly on the outline is inside, whichever side the outline comes from (so a
      // mirrored outline fills the mirrored pixels).
      const bool on_outline = k < cs.size() && cs[k].x == x;
      inside[std::size_t(r) * std::size_t(w) + std::size_t(u - box.u0)] = winding != 0 || on_outline;
    }
  }
  return inside;
}

std::vector<float> distance_to_curve(const std::vector<Polyline>& polylines, const PixelBox& box) {
  const int w = box.width(), h = box.height();
  const std::size_t n = std::size_t(std::max(w, 0)) * std::size_t(std::max(h, 0));
  std::vector<glm::dvec2> nearest(n, glm::dvec2(HUGE_VAL));
  std::vector<double> dist(n, HUGE_VAL);
  auto centre = [&](int u, int v) { return glm::dvec2(box.u0 + u + 0.5, box.v0 + v + 0.5); };
  // Seeds: the exact nearest point of each segment for the centres within a pixel of it.
  for_each_segment(polylines, [&](glm::dvec2 p0, glm::dvec2 p1, glm::dvec2, glm::dvec2, double, int) {
    const glm::dvec2 d = p1 - p0;
    const double l2 = d.x * d.x + d.y * d.y;
    const int ua = std::max(0, int(std::floor(std::min(p0.x, p1.x) - 1.5)) - box.u0);
    const int ub = std::min(w - 1, int(std::ceil(std::max(p0.x, p1.x) + 0.5)) - box.u0);
    const int va = std::max(0, int(std::floor(std::min(p0.y, p1.y) - 1.5)) - box.v0);
    const int vb = std::min(h - 1, int(std::ceil(std::max(p0.y, p1.y) + 0.5)) - box.v0);
    for (int v = va; v <= vb; ++v)
      for (int u = ua; u <= ub; ++u) {
        const glm::dvec2 c = centre(u, v);
        const double s = l2 > 0 ? std::clamp(((c.x - p0.x) * d.x + (c.y - p0.y) * d.y) / l2, 0.0, 1.0) : 0.0;
        const glm::dvec2 q = p0 + s * d;
        const double e = std::sqrt((c.x - q.x) * (c.x - q.x) + (c.y - q.y) * (c.y - q.y));
        const std::size_t i = std::size_t(v) * std::size_t(w) + std::size_t(u);
        if (e < dist[i]) {
          dist[i] = e;
          nearest[i] = q;
        }
      }
  });
  // Squared distances while propagating; the root once at the end.
  for (double& d : dist) d = d * d;
  auto relax = [&](int u, int v, int du, int dv) {
    const int uu = u + du, vv = v + dv;
    if (uu < 0 || vv < 0 || uu >= w || vv >= h) return;
    const glm::dvec2 q = nearest[std::size_t(vv) * std::size_t(w) + std::size_t(uu)];
    if (!std::isfinite(q.x)) return;
    const glm::dvec2 c = centre(u, v);
    const double e = (c.x - q.x) * (c.x - q.x) + (c.y - q.y) * (c.y - q.y);
    const std::size_t i = std::size_t(v) * std::size_t(w) + std::size_t(u);
    if (e < dist[i]) {
      dist[i] = e;
      nearest[i] = q;
    }
  };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      relax(u, v, -1, -1);
      relax(u, v, 0, -1);
      relax(u, v, 1, -1);
      relax(u, v, -1, 0);
    }
    for (int u = w - 1; u >= 0; --u) relax(u, v, 1, 0);
  }
  for (int v = h - 1; v >= 0; --v) {
    for (int u = w - 1; u >= 0; --u) {
      relax(u, v, 1, 1);
      relax(u, v, 0, 1);
      relax(u, v, -1, 1);
      relax(u, v, 1, 0);
    }
    for (int u = 0; u < w; ++u) relax(u, v, -1, 0);
  }
  std::vector<float> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = float(std::sqrt(dist[i]));
  return out;
}

std::vector<float> fill_coverage(const std::vector<Polyline>& closed, const PixelBox& box, int subrows) {
  const int w = box.width(), h = box.height();
  std::vector<float> cover(std::size_t(std::max(w, 0)) * std::size_t(std::max(h, 0)), 0.0f);
  if (box.empty()) return cover;
  const auto lines = line_crossings(closed, box.v0, box.v1, subrows);
  std::vector<double> acc(static_cast<std::size_t>(w));
  for (int r = 0; r < h; ++r) {
    std::fill(acc.begin(), acc.end(), 0.0);
    for (int k = 0; k < subrows; ++k) {
      const auto& cs = lines[std::size_t(r * subrows + k)];
      int winding = 0;
      for (std::size_t i = 0; i + 1 < cs.size(); ++i) {
        winding += cs[i].sign;
        if (winding == 0) continue;
        // Covered span [cs[i].x, cs[i + 1].x) clipped to the box.
        const double xa = std::max(cs[i].x, double(box.u0)), xb = std::min(cs[i + 1].x, double(box.u1));
        if (xb <= xa) continue;
        for (int u = int(std::floor(xa)); u < int(std::ceil(xb)) && u < box.u1; ++u) {
          const double len = std::min(xb, u + 1.0) - std::max(xa, double(u));
          if (len > 0) acc[std::size_t(u - box.u0)] += len;
        }
      }
    }
    for (int u = 0; u < w; ++u) cover[std::size_t(r) * std::size_t(w) + std::size_t(u)] = float(std::min(1.0, acc[std::size_t(u)] / subrows));
  }
  return cover;
}

}  // namespace mock3d::modeling::detail
