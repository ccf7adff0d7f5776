// The grid march as the CPU's sweep runs it (mock3d/core/glsl/lines.glsl with
// LINES_SKIP_BOTH_WAYS, render/src/line_sweep.cpp): blocks skipped where the ray runs inside the
// shell as well as outside it, with the margin at a skipped block's end read from its last sample,
// and a march ended where the ray stays outside the shell to its line's end.
// It must give exactly what visiting every sample gives (lines.glsl's loop at level 0, which the
// reference renderer runs), on shells whose own-film and cast stretches are long (the smooth ones)
// and on shells the ray crosses every few samples (the rough ones), with the march's length
// limited and not.
#include <algorithm>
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

// The accessors lines.glsl needs, over small arrays: levels[l][line * blocks + block] holds
// (min A, max B, max A, min B) over the block's samples (level 0: each sample's interval twice).
struct Arrays {
  int w = 0, h = 0;
  std::vector<vec4> bounds;
  std::vector<std::vector<vec4>> levels;
  std::vector<vec2> rest;  // rest[line * w + sample]: the union of the intervals from the sample to the line's end
};
const Arrays* g_arrays = nullptr;
vec4 line_bounds_at(ivec2 t) { return g_arrays->bounds[std::size_t(t.y * g_arrays->w + t.x)]; }
vec4 line_block_both_at(int level, int block, int line) {
  const int blocks = (g_arrays->w + (1 << level) - 1) >> level;
  return g_arrays->levels[std::size_t(level)][std::size_t(line * blocks + block)];
}
vec2 line_block_at(int level, int block, int line) {
  const vec4 b = line_block_both_at(level, block, line);
  return vec2(b.x, b.y);
}
vec2 line_rest_at(int sample, int line) { return g_arrays->rest[std::size_t(line * g_arrays->w + sample)]; }

#define LINES_SKIP_BOTH_WAYS 1
#define INOUT(T) T&
#define OUT(T) T&
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "mock3d/core/glsl/effects.glsl"
#include "mock3d/core/glsl/lines.glsl"
#pragma GCC diagnostic pop
#undef INOUT
#undef OUT

TEST(LineMarchBothWays, EqualsTheMarchThatVisitsEverySample) {
  std::mt19937 rng(23);
  int long_own = 0, long_cast = 0;  // rays whose stretches the test needs: tens of samples inside
  for (const bool rough : {true, false})
    for (const int max_steps : {4096, 37})
      for (const Light& l : lights()) {
        const auto [F, type, v] = march_light(l);
        const ShadowParams P{1, 0.1, 0.1, 0.004, 0.05, 0, 1.0 / 256, max_steps, 0, 0, 0.1,
                             vec4(kBox[0], kBox[1], kBox[2], kBox[3]), 0.0};
        Arrays A;
        A.w = F.n.x;
        A.h = F.n.y;
        A.bounds = march_shells(A.w, A.h, rough, rng);
        const int levels = render::line_pyramid_levels(A.w);
        A.levels.resize(std::size_t(levels + 1));
        for (int lv = 0; lv <= levels; ++lv) {
          const int blocks = (A.w + (1 << lv) - 1) >> lv;
          A.levels[std::size_t(lv)].assign(std::size_t(blocks * A.h), vec4(1e30, -1e30, -1e30, 1e30));
          for (int j = 0; j < A.h; ++j)
            for (int b = 0; b < blocks; ++b)
              for (int i = b << lv; i < std::min(A.w, (b + 1) << lv); ++i) {
                const vec2 iv = line_interval(F, ivec2(i, j), A.bounds[std::size_t(j * A.w + i)], type, v, P);
                vec4& o = A.levels[std::size_t(lv)][std::size_t(j * blocks + b)];
                o = vec4(std::min(o.x, iv.x), std::max(o.y, iv.y), std::max(o.z, iv.x), std::min(o.w, iv.y));
              }
        }
        A.rest.assign(std::size_t(A.w * A.h), vec2(1e30, -1e30));
        for (int j = 0; j < A.h; ++j)
          for (int i = A.w - 1; i >= 0; --i)
            for (int k = i; k < A.w; ++k) {
              const vec4& iv = A.levels[0][std::size_t(j * A.w + k)];
              A.rest[std::size_t(j * A.w + i)] = interval_union(A.rest[std::size_t(j * A.w + i)], vec2(iv.x, iv.y));
            }
        g_arrays = &A;
        for (int j = 0; j < A.h; ++j)
          for (int i = 0; i < A.w; ++i) {
            const vec4 full = line_march(F, ivec2(i, j), type, v, P, 0);
            const vec4 skip = line_march(F, ivec2(i, j), type, v, P, levels);
            const char* kind = rough ? ", rough" : ", smooth";
            ASSERT_NEAR(full.x, skip.x, 1e-12) << "L_own, sample " << i << " line " << j << kind << ", max_steps " << max_steps;
            ASSERT_NEAR(full.y, skip.y, 1e-12) << "L_cast, sample " << i << " line " << j << kind << ", max_steps " << max_steps;
            ASSERT_EQ(full.w, skip.w);
            long_own += full.x > 16 * P.step;
            long_cast += full.y > 16 * P.step;
          }
        g_arrays = nullptr;
      }
  EXPECT_GT(long_own, 100);
  EXPECT_GT(long_cast, 100);
}

}  // namespace
}  // namespace mock3d::glsl
