#include "grid_problem.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "mock3d/core/error.h"
#include "parallel.h"

namespace mock3d::modeling::detail {

namespace {

// Labels the 4-connected components of D (iterative flood fill).
void label_components(GridProblem& p) {
  p.component.assign(p.size(), -1);
  if (p.full_rectangle) {
    for (int v = 0; v < p.h; ++v) std::fill_n(p.component.begin() + std::ptrdiff_t(p.index(0, v)), p.w, 0);
    p.components = 1;
    return;
  }
  Buffer<std::size_t> stack;
  stack.reserve(p.domain_pixels);
  const std::size_t s = std::size_t(p.stride);
  for (int v = 0; v < p.h; ++v)
    for (int u = 0; u < p.w; ++u) {
      const std::size_t seed = p.index(u, v);
      if (!p.inside[seed] || p.component[seed] >= 0) continue;
      const int id = p.components++;
      p.component[seed] = id;
      stack.push_back(seed);
      while (!stack.empty()) {
        const std::size_t i = stack.back();
        stack.pop_back();
        for (std::size_t j : {i + 1, i - 1, i + s, i - s})
          if (p.inside[j] && p.component[j] < 0) {
            p.component[j] = id;
            stack.push_back(j);
          }
      }
    }
}

// Edge targets and unit weights for every edge with both ends in D.
void build_edges(GridProblem& p, const Image& field) {
  p.gx.assign(p.size(), 0.0);
  p.gy.assign(p.size(), 0.0);
  p.wx.assign(p.size(), 0.0);
  p.wy.assign(p.size(), 0.0);
  const double h = p.pixel;
  constexpr int kBlocks = 16;
  std::size_t edges[kBlocks] = {};
  parallel_blocks(p.h, p.w, kBlocks, [&](int block, int v0, int v1) {
    for (int v = v0; v < v1; ++v)
      for (int u = 0; u < p.w; ++u) {
        const std::size_t i = p.index(u, v);
        if (!p.inside[i]) continue;
        if (u + 1 < p.w && p.inside[i + 1]) {
          p.gx[i] = 0.5 * h * (double(field.at(u, v, 0)) + double(field.at(u + 1, v, 0)));
          p.wx[i] = 1.0;
          ++edges[block];
        }
        if (v + 1 < p.h && p.inside[i + std::size_t(p.stride)]) {
          p.gy[i] = -0.5 * h * (double(field.at(u, v, 1)) + double(field.at(u, v + 1, 1)));
          p.wy[i] = 1.0;
          ++edges[block];
        }
      }
  });
  for (std::size_t e : edges) p.edges += e;
}

}  // namespace

GridProblem make_problem(const Image& field, const Image& coverage, const std::string& who) {
  if (field.empty()) fail(who, "the field is an empty image");
  if (field.channels < 2) fail(who, "the field needs 2 channels (G_x, G_y), it has " + std::to_string(field.channels));
  if (coverage.width != field.width || coverage.height != field.height)
    fail(who, "the domain (coverage) is " + std::to_string(coverage.width) + "x" + std::to_string(coverage.height) +
                  " but the field is " + std::to_string(field.width) + "x" + std::to_string(field.height));
  if (coverage.channels < 1) fail(who, "the coverage image has no channel");
  GridProblem p;
  p.w = field.width;
  p.h = field.height;
  p.stride = p.w + 2;
  p.pixel = 1.0 / double(std::max(p.w, p.h));
  p.inside.assign(p.size(), 0);
  constexpr int kBlocks = 16;
  std::size_t inside[kBlocks] = {};
  long long bad[kBlocks];  // the first non-finite pixel inside D of each block (row-major), or -1
  std::fill(std::begin(bad), std::end(bad), -1LL);
  parallel_blocks(p.h, p.w, kBlocks, [&](int block, int v0, int v1) {
    for (int v = v0; v < v1 && bad[block] < 0; ++v)
      for (int u = 0; u < p.w; ++u) {
        const float c = coverage.at(u, v, 0);
        if (!(c > 0.0f)) continue;  // NaN coverage is outside too
        if (!std::isfinite(field.at(u, v, 0)) || !std::isfinite(field.at(u, v, 1))) {
          bad[block] = (long long)v * p.w + u;
          break;
        }
        p.inside[p.index(u, v)] = 1;
        ++inside[block];
      }
  });
  for (int b = 0; b < kBlocks; ++b)
    if (bad[b] >= 0)
      fail(who, "field pixel (" + std::to_string(bad[b] % p.w) + ", " + std::to_string(bad[b] / p.w) + ") inside the domain is not finite");
  for (std::size_t n : inside) p.domain_pixels += n;
  if (p.domain_pixels == 0) fail(who, "the domain is empty (no pixel has coverage > 0)");
  p.full_rectangle = p.domain_pixels == field.pixel_count();
  label_components(p);
  build_edges(p, field);
  return p;
}

void apply_laplacian(const GridProblem& p, const Vec& wx, const Vec& wy,
                     const Vec& x, Vec& y) {
  y.assign(p.size(), 0.0);
  const std::size_t s = std::size_t(p.stride);
  parallel_rows(p.h, p.w, [&](int, int v0, int v1) {
    for (int v = v0; v < v1; ++v) {
      std::size_t i = p.index(0, v);
      for (int u = 0; u < p.w; ++u, ++i) {
        const double e = wx[i], w = wx[i - 1], so = wy[i], n = wy[i - s];
        y[i] = (e + w + so + n) * x[i] - e * x[i + 1] - w * x[i - 1] - so * x[i + s] - n * x[i - s];
      }
    }
  });
}

Vec divergence(const GridProblem& p, const Vec& wx, const Vec& wy) {
  Vec b(p.size(), 0.0);
  const std::size_t s = std::size_t(p.stride);
  // Gathered per pixel (so rows can run apart), in the order a scatter over the edges would add:
  // the flux from above, then from the left, then out through the pixel's own two edges.
  parallel_rows(p.h, p.w, [&](int, int v0, int v1) {
    for (int v = v0; v < v1; ++v) {
      std::size_t i = p.index(0, v);
      for (int u = 0; u < p.w; ++u, ++i) {
        const double up = wy[i - s] * p.gy[i - s], left = wx[i - 1] * p.gx[i - 1];
        const double fx = wx[i] * p.gx[i], fy = wy[i] * p.gy[i];
        b[i] = (up + left) - (fx + fy);
      }
    }
  });
  return b;
}

double relative_residual(const GridProblem& p, const Vec& wx, const Vec& wy, const Vec& x, const Vec& b) {
  const std::size_t s = std::size_t(p.stride);
  return residual_ratio(parallel_sum<3>(p.h, p.w, [&](int v0, int v1) {
    std::array<double, 3> q{};  // |b - L x|^2, |b|^2, |L x|^2
    for (int v = v0; v < v1; ++v) {
      std::size_t i = p.index(0, v);
      for (int u = 0; u < p.w; ++u, ++i) {
        const double e = wx[i], w = wx[i - 1], so = wy[i], n = wy[i - s];
        const double ax = (e + w + so + n) * x[i] - e * x[i + 1] - w * x[i - 1] - so * x[i + s] - n * x[i - s];
        q[0] += (b[i] - ax) * (b[i] - ax);
        q[1] += b[i] * b[i];
        q[2] += ax * ax;
      }
    }
    return q;
  }));
}

double residual_ratio(const std::array<double, 3>& sums) {
  if (sums[1] == 0.0) return sums[2] == 0.0 ? 0.0 : 1.0;
  return std::sqrt(sums[0] / sums[1]);
}

void remove_component_means(const GridProblem& p, Vec& x) {
  Vec sum(std::size_t(p.components), 0.0);
  Vec count(std::size_t(p.components), 0.0);
  const int rows = p.h + 2;  // the padded rows
  if (p.components == 1) {  // the common case, summed in fixed blocks over the cores
    const std::array<double, 2> q = parallel_sum<2>(rows, p.stride, [&](int r0, int r1) {
      std::array<double, 2> s{};  // sum, count
      for (std::size_t i = std::size_t(r0) * std::size_t(p.stride); i < std::size_t(r1) * std::size_t(p.stride); ++i)
        if (p.component[i] >= 0) s[0] += x[i], s[1] += 1.0;
      return s;
    });
    sum[0] = q[0], count[0] = q[1];
  } else {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const int c = p.component[i];
      if (c < 0) continue;
      sum[std::size_t(c)] += x[i];
      count[std::size_t(c)] += 1.0;
    }
  }
  parallel_rows(rows, p.stride, [&](int, int r0, int r1) {
    for (std::size_t i = std::size_t(r0) * std::size_t(p.stride); i < std::size_t(r1) * std::size_t(p.stride); ++i) {
      const int c = p.component[i];
      x[i] = c < 0 ? 0.0 : x[i] - sum[std::size_t(c)] / count[std::size_t(c)];
    }
  });
}

Image to_image(const GridProblem& p, const Vec& x) {
  Image out(p.w, p.h, 1);
  parallel_rows(p.h, p.w, [&](int, int v0, int v1) {
    for (int v = v0; v < v1; ++v)
      for (int u = 0; u < p.w; ++u) {
        const std::size_t i = p.index(u, v);
        out.at(u, v) = p.inside[i] ? float(x[i]) : 0.0f;
      }
  });
  return out;
}

Vec from_image(const GridProblem& p, const Image& image) {
  Vec x(p.size(), 0.0);
  for (int v = 0; v < p.h; ++v)
    for (int u = 0; u < p.w; ++u) {
      const std::size_t i = p.index(u, v);
      if (p.inside[i]) x[i] = double(image.at(u, v, 0));
    }
  return x;
}

void edge_residuals(const GridProblem& p, const Vec& x, Vec& rx,
                    Vec& ry) {
  rx.assign(p.size(), 0.0);
  ry.assign(p.size(), 0.0);
  const std::size_t s = std::size_t(p.stride);
  const double inv_h = 1.0 / p.pixel;
  for (int v = 0; v < p.h; ++v) {
    std::size_t i = p.index(0, v);
    for (int u = 0; u < p.w; ++u, ++i) {
      if (p.wx[i] > 0) rx[i] = (x[i + 1] - x[i] - p.gx[i]) * inv_h;
      if (p.wy[i] > 0) ry[i] = (x[i + s] - x[i] - p.gy[i]) * inv_h;
    }
  }
}

void cell_circulation(const GridProblem& p, Vec& circulation, Buffer<std::uint8_t>& valid) {
  circulation.assign(p.size(), 0.0);
  valid.assign(p.size(), 0);
  const std::size_t s = std::size_t(p.stride);
  for (int v = 0; v + 1 < p.h; ++v) {
    std::size_t tl = p.index(0, v);
    for (int u = 0; u + 1 < p.w; ++u, ++tl) {
      const std::size_t tr = tl + 1, bl = tl + s;
      if (!(p.inside[tl] && p.inside[tr] && p.inside[bl] && p.inside[bl + 1])) continue;
      // Counter-clockwise with y up: bottom edge rightward, right edge upward, top edge leftward,
      // left edge downward. gx runs rightward and gy downward, hence the signs.
      circulation[tl] = p.gx[bl] - p.gy[tr] - p.gx[tl] + p.gy[tl];
      valid[tl] = 1;
    }
  }
}

}  // namespace mock3d::modeling::detail
