#pragma once
// What the CPU's uses of the light-line kernels share (internal header): the grid as the shared
// GLSL's LineFrame, and rows split over threads. glsl_math.h gives every translation unit its own
// LineFrame (the GLSL is compiled with internal linkage), so frame_of is defined here for each.
#include <algorithm>
#include <functional>
#include <thread>
#include <vector>

#include "mock3d/core/glsl_math.h"
#include "mock3d/render/light_lines.h"
#include <glm/gtc/type_ptr.hpp>

namespace mock3d::glsl {
namespace {

[[maybe_unused]] LineFrame frame_of(const render::LineGrid& G) {
  return {G.kind, vec4(G.a[0], G.a[1], G.a[2], G.a[3]), vec4(G.b[0], G.b[1], G.b[2], G.b[3]),
          vec4(G.box[0], G.box[1], G.box[2], G.box[3]), ivec2(G.samples, G.lines), glm::make_mat4(G.chain.data())};
}

}  // namespace
}  // namespace mock3d::glsl

namespace mock3d::render {

/// Calls row(0) .. row(n - 1) on `threads` threads (<= 0: the machine's cores), interleaved:
/// thread t takes rows t, t + threads, ... (a fan's lines, an image's rows, differ in cost).
inline void parallel_rows(int n, int threads, const std::function<void(int)>& row) {
  const int t = std::clamp(threads > 0 ? threads : int(std::thread::hardware_concurrency()), 1, 64);
  std::vector<std::thread> pool;
  for (int k = 1; k < t; ++k)
    pool.emplace_back([&, k] {
      for (int j = k; j < n; j += t) row(j);
    });
  for (int j = 0; j < n; j += t) row(j);
  for (std::thread& th : pool) th.join();
}

}  // namespace mock3d::render
