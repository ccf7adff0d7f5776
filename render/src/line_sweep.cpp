#include "line_sweep.h"

#include <algorithm>
#include <thread>

#include "cpu_lines.h"

namespace mock3d::glsl {
namespace {

// What the shared functions read, for the sweep running on this thread.
struct SweepView {
  const render::LayerTexels* layer = nullptr;
  const double* bounds = nullptr;   // (hi, lo, front, status) per sample, samples per line
  const double* pyramid = nullptr;  // the line being marched: (min A, max B, max A, min B) per block
  const double* rest = nullptr;     // and (min A, max B) over each sample and those after it
  int samples = 0;
  int offset[16] = {};              // where each pyramid level starts in the line's blocks
  const render::LineSweep* sweep = nullptr;  // step 4's result, for step 5
};
thread_local SweepView g_view;

// The texel reads are most of what sampling a surface costs: inlined into the shared functions.
ivec2 grid_size() { return ivec2(g_view.layer->w, g_view.layer->h); }
[[gnu::always_inline]] inline vec4 texel_of(const std::vector<float>& px, ivec2 t) {
  const render::LayerTexels& l = *g_view.layer;
  const std::size_t i = (std::size_t(std::clamp(t.y, 0, l.h - 1)) * std::size_t(l.w) + std::size_t(std::clamp(t.x, 0, l.w - 1))) * 4;
  return vec4(px[i], px[i + 1], px[i + 2], px[i + 3]);
}
[[gnu::always_inline]] inline vec4 texel_geo(ivec2 t) { return texel_of(g_view.layer->geo, t); }
[[gnu::always_inline]] inline vec4 texel_aux(ivec2 t) { return texel_of(g_view.layer->aux, t); }
vec4 line_bounds_at(ivec2 t) {
  const double* b = g_view.bounds + (std::size_t(t.y) * std::size_t(g_view.samples) + std::size_t(t.x)) * 4;
  return vec4(b[0], b[1], b[2], b[3]);
}
vec4 line_result_at(ivec2 t) {
  const float* r = g_view.sweep->result_at(t.x, t.y);
  return vec4(r[0], r[1], r[2], r[3]);
}
// Each thread builds the pyramid of one line at a time, the one it marches (`line` is that one).
vec2 line_block_at(int level, int block, int) {
  const double* p = g_view.pyramid + std::size_t(g_view.offset[level] + block) * 4;
  return vec2(p[0], p[1]);
}
vec4 line_block_both_at(int level, int block, int) {
  const double* p = g_view.pyramid + std::size_t(g_view.offset[level] + block) * 4;
  return vec4(p[0], p[1], p[2], p[3]);
}
vec2 line_rest_at(int sample, int) {
  const double* p = g_view.rest + std::size_t(sample) * 2;
  return vec2(p[0], p[1]);
}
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

ShadowParams params_of(const render::LineSweepSettings& s) {
  const Shadow& h = s.shadow;
  return {h.normal_scale, h.displacement_scale, h.thickness_scale, h.film, s.n2_min, h.quantum, h.step, h.max_steps,
          s.disp, h.back == BackSide::Mirror ? 1 : 0, h.back_mirror, vec4(s.box[0], s.box[1], s.box[2], s.box[3]),
          h.thickness_lift};
}

}  // namespace
}  // namespace mock3d::glsl

namespace mock3d::render {

void LineSweep::build_shells(const LineGrid& G, const LayerTexels& layer, const LineSweepSettings& s, int threads) {
  samples_ = G.samples;
  lines_ = G.lines;
  first_.assign(std::size_t(lines_), samples_);
  for (const auto& r : G.rects)
    for (int j = r[1]; j < r[3]; ++j) first_[std::size_t(j)] = std::min(first_[std::size_t(j)], r[0]);
  // Samples before a line's first drawn one stop rays (no march reads them: it runs toward the light).
  bounds_.resize(std::size_t(samples_) * std::size_t(lines_) * 4);
  const glsl::LineFrame F = glsl::frame_of(G);
  const glsl::ShadowParams P = glsl::params_of(s);
  parallel_rows(lines_, threads, [&](int j) {
    glsl::g_view = {};
    glsl::g_view.layer = &layer;
    double* row = bounds_.data() + std::size_t(j) * std::size_t(samples_) * 4;
    const int i0 = first_[std::size_t(j)];
    for (int i = 0; i < i0; ++i) {
      double* b = row + std::size_t(i) * 4;
      b[0] = -1.0e30, b[1] = 1.0e30, b[2] = 0.0, b[3] = -1.0;
    }
    // Steps 1-3: each sample's increment (line_sample, its surface sampled once and handed on to
    // the next sample), their running segmented sum (what the device's scan passes compute), and
    // the shell. Nothing before a line's first drawn sample counts: it lies outside the box, or is
    // the line's first.
    const double jz = glsl::jump_z(P);
    const glsl::vec2 u = glsl::line_step_dir(F, double(j));
    glsl::vec2 sum(0.0, 0.0);
    bool prev_in = false;
    glsl::Surface prev = glsl::surface_from(glsl::vec4(0.0, 0.0, -1.0, 0.0));
    for (int i = i0; i < samples_; ++i) {
      glsl::vec4 surf(0.0, 1.0, 0.0, 0.0), x(0.0, 1.0, -1.0, 0.0);
      glsl::vec2 pos;
      const bool goes_on = glsl::line_sample_pos(F, glsl::ivec2(i, j), u, P, pos);
      // As line_sample judges the sample before: in the domain whether or not rays stop there.
      const bool in_domain = glsl::in_grid(pos) && glsl::inside_at(pos);
      const glsl::Surface cur = in_domain ? glsl::sample_surface(pos, jz, 0.25) : prev;
      if (goes_on && !in_domain) x = glsl::vec4(0.0, 1.0, 0.0, 0.0);
      if (goes_on && in_domain) x = glsl::line_sample_from(pos, u, cur, prev_in, prev, pos - u * F.b.x, P, surf);
      prev = cur;
      prev_in = in_domain;
      sum = glsl::scan_combine(sum, glsl::vec2(x.x, x.y));
      const glsl::vec4 b = glsl::line_shell(sum.x, x, surf, P);
      double* o = row + std::size_t(i) * 4;
      o[0] = b.x, o[1] = b.y, o[2] = b.z, o[3] = b.w;
    }
  });
}

void LineSweep::march(const LineGrid& G, const Light& light, const LayerTexels& layer, const LineSweepSettings& s, int threads) {
  const int levels = line_pyramid_levels(samples_);
  int offset[16] = {};
  for (int l = 1; l <= levels; ++l) offset[l] = samples_ + line_pyramid_offset(samples_, l);
  const std::size_t entries = std::size_t(samples_ + line_pyramid_offset(samples_, levels + 1));
  tiles_x_ = (samples_ + kTile - 1) / kTile;
  result_.resize(std::size_t(tiles_x_) * std::size_t((lines_ + kTile - 1) / kTile) * kTile * kTile * 4);
  const glsl::LineFrame F = glsl::frame_of(G);
  const glsl::ShadowParams P = glsl::params_of(s);
  const int type = light.type == LightType::Point ? 0 : 1;
  const glsl::vec3 v = light.type == LightType::Point ? light.position : light.direction;
  parallel_rows(lines_, threads, [&](int j) {
    glsl::SweepView& view = glsl::g_view;
    thread_local std::vector<double> pyramid, rest;  // this thread's line (line_block_both_at, line_rest_at)
    pyramid.resize(entries * 4);
    rest.resize(std::size_t(samples_) * 2);
    view = {&layer, bounds_.data(), pyramid.data(), rest.data(), samples_, {}, nullptr};
    std::copy(offset, offset + 16, view.offset);
    const int i0 = first_[std::size_t(j)];
    for (int i = 0; i < i0; ++i) std::fill_n(result_.data() + result_index(i, j), 4, 0.0f);  // undrawn: invalid
    if (i0 >= samples_) return;
    double* pyr = pyramid.data();
    // Level 0, each sample's interval (A, B, A, B); then each level's blocks from the level below
    // (lines_pyramid.frag, in one pass along the line), their union and their intersection.
    // A block past the line's end is empty for the union and stops rays for the intersection
    // (no inside skip reaches past it).
    for (int i = 0; i < samples_; ++i) {
      const glsl::vec2 iv = glsl::line_interval(F, glsl::ivec2(i, j), glsl::line_bounds_at(glsl::ivec2(i, j)), type, v, P);
      double* o = pyr + std::size_t(i) * 4;
      o[0] = o[2] = iv.x, o[1] = o[3] = iv.y;
    }
    glsl::vec2 after(1.0e30, -1.0e30);
    for (int i = samples_ - 1; i >= 0; --i) {
      after = glsl::interval_union(after, glsl::vec2(pyr[std::size_t(i) * 4], pyr[std::size_t(i) * 4 + 1]));
      rest[std::size_t(i) * 2] = after.x, rest[std::size_t(i) * 2 + 1] = after.y;
    }
    for (int l = 1; l <= levels; ++l) {
      const int below = (samples_ + (1 << (l - 1)) - 1) >> (l - 1), blocks = (samples_ + (1 << l) - 1) >> l;
      const double* in = pyr + std::size_t(offset[l - 1]) * 4;
      double* out = pyr + std::size_t(offset[l]) * 4;
      for (int b = 0; b < blocks; ++b) {
        const double* x = in + std::size_t(2 * b) * 4;
        double* o = out + std::size_t(b) * 4;
        if (2 * b + 1 < below) {
          o[0] = std::min(x[0], x[4]), o[1] = std::max(x[1], x[5]);
          o[2] = std::max(x[2], x[6]), o[3] = std::min(x[3], x[7]);
        } else {
          o[0] = x[0], o[1] = x[1], o[2] = 3.0e30, o[3] = -3.0e30;
        }
      }
    }
    // Step 4: every drawn sample's march, skipping with the pyramid.
    for (int i = i0; i < samples_; ++i) {
      const glsl::vec4 r = glsl::line_march(F, glsl::ivec2(i, j), type, v, P, levels);
      float* x = result_.data() + result_index(i, j);
      x[0] = float(r.x), x[1] = float(r.y), x[2] = float(r.z), x[3] = float(r.w);
    }
  });
}

std::size_t LineGather::interpolate(const std::vector<LineGatherLight>& lights, const LayerTexels& layer,
                                    const LineSweepSettings& s, int w, int h, int threads) {
  // The pixels the domain's box touches (its margin holds every pixel inside the domain).
  auto clampi = [](double v, int hi) { return int(std::clamp(v, 0.0, double(hi))); };
  region_ = {clampi(std::floor(s.box[0]), w), clampi(std::floor(s.box[1]), h), clampi(std::ceil(s.box[2]) + 1.0, w),
             clampi(std::ceil(s.box[3]) + 1.0, h)};
  const int x0 = region_[0], y0 = region_[1], rw = std::max(0, region_[2] - x0), rh = std::max(0, region_[3] - y0);
  rw_ = rw;
  const std::size_t n = std::size_t(rw) * std::size_t(rh) * 4;
  shadow_.assign(n, 1.0f);
  detail_.assign(n, 0.0f);
  const glsl::ShadowParams P = glsl::params_of(s);
  const double gain = s.shadow.gain;
  struct Each {
    int k;
    glsl::LineFrame F;
    const LineSweep* sweep;
  };
  std::vector<Each> todo;
  for (std::size_t k = 0; k < lights.size() && k < 4; ++k) {
    const LineGatherLight& L = lights[k];
    if (!L.grid || L.grid->kind < 0) continue;
    const bool point = L.light->type == LightType::Point;
    const glm::dvec3 v = point ? L.light->position : L.light->direction;
    rays_[k] = {point ? 0 : 1, {v.x, v.y, v.z}};
    todo.push_back({int(k), glsl::frame_of(*L.grid), L.sweep});
  }
  const int t = std::clamp(threads > 0 ? threads : int(std::thread::hardware_concurrency()), 1, 64);
  marks_.resize(std::size_t(t));
  for (auto& m : marks_) m.clear();
  if (todo.empty()) return 0;
  const glsl::vec2 size(layer.w, layer.h);
  // Flattened: the shared functions a pixel calls inlined into its loop (7% of the gather).
  parallel_rows(rh, t, [&](int row) __attribute__((flatten)) {
    glsl::SweepView& view = glsl::g_view;
    view = {};
    view.layer = &layer;
    std::vector<Mark>& marks = marks_[std::size_t(row % t)];  // parallel_rows: thread row mod t
    const int y = y0 + row;
    float* srow = shadow_.data() + std::size_t(row) * std::size_t(rw) * 4;
    float* drow = detail_.data() + std::size_t(row) * std::size_t(rw) * 4;
    for (int i = 0; i < rw; ++i) {
      const int x = x0 + i;
      const glsl::vec2 px(x + 0.5, y + 0.5);
      if (!glsl::inside_at(px)) {  // lines_interpolate's l = 0: c_S 1, detail 0, as filled
        continue;
      }
      const glsl::vec2 p = glsl::pixel_to_scene(px, size);
      for (const Each& e : todo) {
        view.sweep = e.sweep;
        const Ray& r = rays_[e.k];
        glsl::vec3 l;
        const int path = glsl::lines_interpolate(px, e.F, glsl::light_above(p, r.type, glsl::vec3(r.v[0], r.v[1], r.v[2])), P,
                                                 gain, glsl::kLinesEdge, l);
        if (path != 0) {
          marks.push_back({row * rw + i, e.k, path, l.y, l.z});
          continue;
        }
        srow[std::size_t(i) * 4 + std::size_t(e.k)] = float(glsl::shadow_term(glsl::vec2(l.x, l.y), P.film, gain));
        if (e.k == 0) {
          float* d = drow + std::size_t(i) * 4;
          d[0] = float(l.z), d[1] = float(l.x), d[2] = float(l.y);
        }
      }
    }
  });
  std::size_t marked = 0;
  for (const auto& m : marks_) marked += m.size();
  return marked;
}

void LineGather::march(const LayerTexels& layer, const LineSweepSettings& s, int threads) {
  const glsl::ShadowParams P = glsl::params_of(s);
  const double gain = s.shadow.gain;
  std::vector<const Mark*> all;
  for (const auto& m : marks_)
    for (const Mark& k : m) all.push_back(&k);
  const glsl::vec2 size(layer.w, layer.h);
  constexpr int kChunk = 64;  // marks in a row of work, interleaved over the threads
  // Flattened as the gather is (7% of the exact marches).
  parallel_rows(int((all.size() + kChunk - 1) / kChunk), threads, [&](int c) __attribute__((flatten)) {
    glsl::g_view = {};
    glsl::g_view.layer = &layer;
    const std::size_t end = std::min(all.size(), std::size_t(c + 1) * kChunk);
    for (std::size_t q = std::size_t(c) * kChunk; q < end; ++q) {
      const Mark& m = *all[q];
      const int x = region_[0] + m.pixel % rw_, y = region_[1] + m.pixel / rw_;
      const glsl::vec2 px(x + 0.5, y + 0.5);
      const Ray& r = rays_[m.light];
      const glsl::LightRay ray = glsl::light_ray(glsl::pixel_to_scene(px, size), r.type, glsl::vec3(r.v[0], r.v[1], r.v[2]));
      const glsl::vec3 l = m.path == 1 ? glsl::march_shadow(px, ray, P)
                                       : glsl::vec3(glsl::march_from(px, ray, P, m.h0, true).x, m.l_cast, m.h0);
      const std::size_t o = std::size_t(m.pixel) * 4;
      shadow_[o + std::size_t(m.light)] = float(glsl::shadow_term(glsl::vec2(l.x, l.y), P.film, gain));
      if (m.light == 0) detail_[o] = float(l.z), detail_[o + 1] = float(l.x), detail_[o + 2] = float(l.y);
    }
  });
}

}  // namespace mock3d::render
