// Properties of the `lines` shadow method's grid and kernels (render/light_lines.h,
// mock3d/core/glsl/lines.glsl), on the CPU in double:
//   - line_coords inverts line_position, and every pixel of the domain box lands inside the grid;
//   - neighbouring lines are at most a pixel apart inside the box, and run toward the light;
//   - the texel rectangles the stages draw hold everything the gather reads, and every row's
//     first drawn sample is outside the box;
//   - the segmented scan (radix-4 Hillis-Steele, as the GPU runs it) equals sequential per-segment sums;
//   - the march that skips blocks with the min/max pyramid gives exactly what visiting every
//     sample gives, on random shells.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "mock3d/core/glsl_math.h"
#include <glm/gtc/type_ptr.hpp>
#include "mock3d/render/light_lines.h"
#include "cpu_lines.h"
#include "render/line_march_cases.h"

namespace mock3d::glsl {
namespace {

// The accessors lines.glsl needs, over small arrays (the grid is W x H texels of `bounds`).
struct Arrays {
  int w = 0, h = 0;
  std::vector<vec4> bounds;
  std::vector<std::vector<vec2>> levels;  // levels[l][line * blocks + block]; level 0 the samples
};
const Arrays* g_arrays = nullptr;
vec4 line_bounds_at(ivec2 t) { return g_arrays->bounds[std::size_t(t.y * g_arrays->w + t.x)]; }
vec2 line_block_at(int level, int block, int line) {
  const int blocks = (g_arrays->w + (1 << level) - 1) >> level;
  return g_arrays->levels[std::size_t(level)][std::size_t(line * blocks + block)];
}

#define INOUT(T) T&
#define OUT(T) T&
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "mock3d/core/glsl/effects.glsl"
#include "mock3d/core/glsl/lines.glsl"
#pragma GCC diagnostic pop
#undef INOUT
#undef OUT

TEST(LightLines, CoordsInvertPositionsAndCoverTheBox) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(kBox[0], kBox[2]), v(kBox[1], kBox[3]);
  for (const Light& l : lights()) {
    const render::LineGrid G = render::light_line_grid(l, kBox, 256, 256, 1.0 / 256);
    ASSERT_GE(G.kind, 0);
    const LineFrame F = frame_of(G);
    for (int n = 0; n < 2000; ++n) {
      const vec2 p(u(rng), v(rng));
      const vec2 c = line_coords(F, p);
      const vec2 q = line_position(F, c.x, c.y);
      ASSERT_LT(length(q - p), 1e-6) << "kind " << G.kind << " at (" << p.x << ", " << p.y << ")";
      EXPECT_GE(c.x, 0.0);
      EXPECT_LE(c.x, G.samples - 1.0);
      EXPECT_GE(c.y, 0.0);
      EXPECT_LE(c.y, G.kind == 2 ? double(G.lines) : G.lines - 1.0);
    }
  }
}

TEST(LightLines, NeighbouringLinesAreAtMostAPixelApartAndRunTowardTheLight) {
  for (const Light& l : lights()) {
    const render::LineGrid G = render::light_line_grid(l, kBox, 256, 256, 1.0 / 256);
    const LineFrame F = frame_of(G);
    for (int j = 0; j + 1 < G.lines; ++j) {
      for (int i = 0; i < G.samples; i += 7) {
        const vec2 a = line_position(F, i, j), b = line_position(F, i, j + 1);
        auto in_box = [](vec2 p) { return p.x >= kBox[0] && p.x <= kBox[2] && p.y >= kBox[1] && p.y <= kBox[3]; };
        if (in_box(a) && in_box(b)) {
          ASSERT_LE(length(a - b), 1.0 + 1e-6) << "kind " << G.kind << " line " << j << " sample " << i;
        }
      }
      // Toward the light: the next sample is one step closer to it (or along its direction).
      const vec2 a = line_position(F, 3, j), b = line_position(F, 4, j);
      const vec2 step_scene(b.x - a.x, -(b.y - a.y));
      if (l.type == LightType::Directional) {
        const vec2 d = normalize(vec2(l.direction.x, l.direction.y));
        EXPECT_NEAR(dot(normalize(step_scene), d), 1.0, 1e-9);
      } else {
        const vec2 foot(l.position.x * 256, 256 - l.position.y * 256);
        EXPECT_NEAR(length(a - foot) - length(b - foot), G.b[0], 1e-6);
      }
      EXPECT_NEAR(dot(line_dir_scene(F, j), normalize(step_scene)), 1.0, 1e-9);
    }
  }
}

// The stages draw only LineGrid::rects. Everything read must lie inside them: the gather's
// footprint (the 4 x 4 samples around every pixel of the box), and each row's first drawn sample
// must be outside the box (a segment head, so the scan never sums what lies left of it).
TEST(LightLines, DrawnRectanglesHoldEverythingReadAndStartOutsideTheBox) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(kBox[0], kBox[2]), v(kBox[1], kBox[3]);
  for (const Light& l : lights()) {
    const render::LineGrid G = render::light_line_grid(l, kBox, 256, 256, 1.0 / 256);
    const LineFrame F = frame_of(G);
    ASSERT_FALSE(G.rects.empty());
    std::vector<int> first(std::size_t(G.lines), G.samples);  // each row's first drawn sample
    long long drawn = 0;
    for (const auto& r : G.rects) {
      for (int j = r[1]; j < r[3]; ++j) first[std::size_t(j)] = std::min(first[std::size_t(j)], r[0]);
      drawn += (long long)(r[2] - r[0]) * (r[3] - r[1]);
    }
    EXPECT_LE(drawn, G.texels());
    const bool oblique = l.type == LightType::Point || (l.direction.x != 0 && l.direction.y != 0);
    if (oblique) {
      EXPECT_LT(drawn, G.texels()) << "kind " << G.kind << ": the rectangles save nothing";
    }
    for (int j = 0; j < G.lines; ++j) {
      if (first[std::size_t(j)] >= G.samples) continue;
      const vec2 p = line_position(F, first[std::size_t(j)], j);
      EXPECT_FALSE(p.x >= kBox[0] && p.x <= kBox[2] && p.y >= kBox[1] && p.y <= kBox[3])
          << "kind " << G.kind << " line " << j << " starts inside the box";
    }
    for (int n = 0; n < 4000; ++n) {
      const vec2 c = line_coords(F, vec2(u(rng), v(rng)));
      const int fi = int(std::floor(c.x)), fj = int(std::floor(c.y));
      for (int dj = -1; dj <= 2; ++dj)
        for (int di = -1; di <= 2; ++di) {
          int ii = fi + di, jj = fj + dj;
          if (G.kind == 2) jj = ((jj % G.lines) + G.lines) % G.lines;
          if (ii < 0 || jj < 0 || ii >= G.samples || jj >= G.lines) continue;
          ASSERT_GE(ii, first[std::size_t(jj)]) << "kind " << G.kind << ": sample " << ii << " of line " << jj
                                                << " is read by the gather but not drawn";
        }
    }
  }
}

TEST(LightLines, SegmentedScanEqualsSequentialSums) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  const int n = 300;
  std::vector<vec2> x(n);
  for (int i = 0; i < n; ++i) x[std::size_t(i)] = vec2(value(rng), (i == 0 || rng() % 17 == 0) ? 1.0 : 0.0);
  std::vector<vec2> scan = x;
  for (int off = 1; off < n; off *= 4) {  // as lines_scan.frag runs it: radix 4
    std::vector<vec2> next = scan;
    for (int i = 0; i < n; ++i) {
      vec2 sum(0.0, 0.0);
      for (int m = 3; m >= 1; --m)
        if (i >= m * off) sum = scan_combine(sum, scan[std::size_t(i - m * off)]);
      next[std::size_t(i)] = scan_combine(sum, scan[std::size_t(i)]);
    }
    scan = next;
  }
  double running = 0;
  for (int i = 0; i < n; ++i) {
    running = x[std::size_t(i)].y > 0.5 ? x[std::size_t(i)].x : running + x[std::size_t(i)].x;
    ASSERT_NEAR(scan[std::size_t(i)].x, running, 1e-12) << "sample " << i;
  }
}

TEST(LightLines, SkippingMarchEqualsFullMarch) {
  std::mt19937 rng(11);
  for (const bool rough : {true, false})
    for (const Light& l : lights()) {
      const auto [F, type, v] = march_light(l);
      ShadowParams P{1, 0.1, 0.1, 0.004, 0.05, 0, 1.0 / 256, 4096, 0, 0, 0.1, vec4(kBox[0], kBox[1], kBox[2], kBox[3]), 0.0};
      Arrays A;
      A.w = F.n.x;
      A.h = F.n.y;
      A.bounds = march_shells(A.w, A.h, rough, rng);
      const int levels = render::line_pyramid_levels(A.w);
      A.levels.resize(std::size_t(levels + 1));
      for (int lv = 0; lv <= levels; ++lv) {
        const int blocks = (A.w + (1 << lv) - 1) >> lv;
        A.levels[std::size_t(lv)].assign(std::size_t(blocks * A.h), vec2(1e30, -1e30));
        for (int j = 0; j < A.h; ++j)
          for (int b = 0; b < blocks; ++b)
            for (int i = b << lv; i < std::min(A.w, (b + 1) << lv); ++i)
              A.levels[std::size_t(lv)][std::size_t(j * blocks + b)] =
                  interval_union(A.levels[std::size_t(lv)][std::size_t(j * blocks + b)],
                                 line_interval(F, ivec2(i, j), A.bounds[std::size_t(j * A.w + i)], type, v, P));
      }
      g_arrays = &A;
      for (int j = 0; j < A.h; ++j)
        for (int i = 0; i < A.w; ++i) {
          const vec4 full = line_march(F, ivec2(i, j), type, v, P, 0);
          const vec4 skip = line_march(F, ivec2(i, j), type, v, P, levels);
          ASSERT_NEAR(full.x, skip.x, 1e-12) << "L_own, sample " << i << " line " << j << (rough ? ", rough" : ", smooth");
          ASSERT_NEAR(full.y, skip.y, 1e-12) << "L_cast, sample " << i << " line " << j << (rough ? ", rough" : ", smooth");
        }
      g_arrays = nullptr;
    }
}

}  // namespace
}  // namespace mock3d::glsl
