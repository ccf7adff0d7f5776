// Shadows cast between the layers of a billboard scene (SPEC §3, "Cast shadows between layers"):
// for a receiving layer with a shadow block, each other layer's shell is marched along the rays
// toward the lights (cast_march.frag, lengths added up by blending), and the receiver's c_S is
// multiplied by 1 / (1 + g L) (cast_combine.frag). Light-dependent; every layer's geometry is
// its own decode's, so nothing is lost where layers hide each other.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <glm/geometric.hpp>

#include "pass_context.h"
#include "rect_batch.h"

namespace mock3d::render {
namespace {

// A layer's map rectangle `rect` (output pixels, rows from the top) in scene units (x0, y0, x1,
// y1; y up), S = max(w, h) pixels a unit.
std::array<double, 4> scene_rect(const std::array<float, 4>& rect, int w, int h) {
  const double S = double(std::max(w, h));
  const double rx = double(rect[0]), ry = double(rect[1]), rw = double(rect[2]), rh = double(rect[3]);
  return {rx / S, (h - ry - rh) / S, (rx + rw) / S, (h - ry) / S};
}

// How far a layer's shell reaches above and below its plane: the extremes over its domain of
// its front's and back's heights above the plane (cast_lifts.frag).
struct ShellLifts {
  double back_lo = 0, front_lo = 0, front_hi = 0;
  bool any = false;  ///< the layer has a domain
};

// The depths layer `c` (card centre and normal in c) can reach over its map rectangle `rect`:
// its plane's at the rectangle's corners, raised by the extremes of its front (`lifts`), down to
// its back's with `shell`. Padded for the shaders' float arithmetic; (-1e30, 1e30) for a card
// seen edge on.
std::array<double, 2> layer_depths(const LayerGpu& c, const std::array<float, 4>& rect, int w, int h, const ShellLifts& lifts,
                                   bool shell) {
  const std::array<double, 4> r = scene_rect(rect, w, h);
  double lo = 1.0e30, hi = -1.0e30;
  for (const double x : {r[0], r[2]})
    for (const double y : {r[1], r[3]}) {
      const double z = c.card_c.z - (c.card_n.x * (x - c.card_c.x) + c.card_n.y * (y - c.card_c.y)) / c.card_n.z;
      lo = std::min(lo, z), hi = std::max(hi, z);
    }
  lo += shell ? lifts.back_lo : lifts.front_lo;
  hi += lifts.front_hi;
  const double pad = 1.0e-4 * (1.0 + std::abs(lo) + std::abs(hi));
  if (!(std::isfinite(lo) && std::isfinite(hi) && pad < 1.0)) return {-1.0e30, 1.0e30};
  return {lo - pad, hi + pad};
}

// The receiver's pixels (x0, y0, x1, y1, as gl_FragCoord counts them) whose rays toward the
// lights can cross the occluder's box (`box` in scene units, depths `depths`), the receiver's
// front lying at depths `front` below it; none where that is not so or a light is not above the
// box (every pixel may then reach it). A directional light's rays from depths [f0, f1] meet the
// box's depths after t in [(z0 - f1), (z1 - f0)] / d_z, so start within the box less t d_xy; a
// point light's, from the light through the box, land within the box's corners projected from
// the light onto depths f0 and f1.
std::optional<std::array<int, 4>> reaching_pixels(const std::array<double, 4>& box, const std::array<double, 2>& depths,
                                                   const std::array<double, 2>& front, const std::vector<Light>& lights,
                                                   int w, int h) {
  if (!(front[1] < depths[0]) || depths[1] > 1.0e29) return std::nullopt;
  double x0 = 1.0e30, y0 = 1.0e30, x1 = -1.0e30, y1 = -1.0e30;
  auto add = [&](double x, double y) { x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y); };
  for (const Light& l : lights) {
    if (l.type == LightType::Directional) {
      const glm::dvec3 d = glm::normalize(l.direction);
      if (!(d.z > 1.0e-6)) return std::nullopt;
      for (const double t : {(depths[0] - front[1]) / d.z, (depths[1] - front[0]) / d.z})
        for (const double x : {box[0], box[2]})
          for (const double y : {box[1], box[3]}) add(x - t * d.x, y - t * d.y);
    } else {
      const glm::dvec3 L = l.position;
      if (!(L.z > depths[1] + 1.0e-6)) return std::nullopt;
      for (const double f : front)
        for (const double z : depths)
          for (const double x : {box[0], box[2]})
            for (const double y : {box[1], box[3]}) {
              const double s = (f - L.z) / (z - L.z);
              add(L.x + (x - L.x) * s, L.y + (y - L.y) * s);
            }
    }
  }
  const double S = double(std::max(w, h));
  if (!(std::isfinite(x0) && std::isfinite(x1) && std::isfinite(y0) && std::isfinite(y1))) return std::nullopt;
  const double px0 = x0 * S - 2.0, px1 = x1 * S + 2.0, py0 = h - y1 * S - 2.0, py1 = h - y0 * S + 2.0;
  auto clampi = [](double v, int hi) { return int(std::clamp(v, 0.0, double(hi))); };
  return std::array<int, 4>{clampi(std::floor(px0), w), clampi(std::floor(py0), h), clampi(std::ceil(px1), w),
                            clampi(std::ceil(py1), h)};
}

// The box (x0, y0, x1, y1; output pixels, rows from the top) of the tiles in `cover` (a layer's
// LayerGpu::cover) within its map rectangle `rect` (x, y, width, height); none when they do not meet.
std::optional<std::array<float, 4>> cover_box(const std::vector<std::array<int, 4>>& cover, const std::array<float, 4>& rect) {
  float x0 = 1.0e30f, y0 = 1.0e30f, x1 = -1.0e30f, y1 = -1.0e30f;
  for (const auto& r : cover) {
    x0 = std::min(x0, float(r[0])), y0 = std::min(y0, float(r[1]));
    x1 = std::max(x1, float(r[2])), y1 = std::max(y1, float(r[3]));
  }
  x0 = std::max(x0, rect[0]), y0 = std::max(y0, rect[1]);
  x1 = std::min(x1, rect[0] + rect[2]), y1 = std::min(y1, rect[1] + rect[3]);
  if (!(x0 < x1 && y0 < y1)) return std::nullopt;
  return std::array<float, 4>{x0, y0, x1, y1};
}

// Whether every ray toward the lights rises from the receiver's front (depths `front`) and so
// never comes down to an occluder whose shell lies wholly below it (depths `depths`): then it
// casts nothing onto the receiver. A directional light's rays rise when it is above the horizon,
// a point light's when it is above the receiver.
bool rays_pass_above(const std::array<double, 2>& depths, const std::array<double, 2>& front, const std::vector<Light>& lights) {
  if (!(depths[1] < front[0])) return false;
  for (const Light& l : lights) {
    if (l.type == LightType::Directional ? !(glm::normalize(l.direction).z > 0.0) : !(l.position.z > front[1])) return false;
  }
  return true;
}

class CastShadowPass final : public LayerPass {
 public:
  const char* name() const override { return "cast_shadow"; }

  void release_targets(TexturePool& pool) override {
    pool.give(std::move(lift_tiles));
    lifts.clear();
  }
  void scene_changed() override { lifts.clear(); }

  void run(PassContext& ctx, const LayerPassInput& in) override {
    const std::vector<Layer>& layers = *in.scene_layers;
    std::vector<LayerGpu>& gpu = *in.gpu_layers;
    LayerGpu& g = in.gpu;
    const Shadow& s = in.layer.shadow;
    // The key: this layer's own shadow, every layer's geometry and shell, the lights.
    std::vector<double> v = {s.step, double(s.max_steps), s.gain};
    std::string key = g.key_shadow;
    for (std::size_t j = 0; j < layers.size(); ++j) {
      const LayerGpu& c = gpu[j];
      key += c.key_decode;
      v.insert(v.end(), {c.card_c.x, c.card_c.y, c.card_c.z, c.card_n.x, c.card_n.y, c.card_n.z,
                         layers[j].shadow.displacement_scale, layers[j].shadow.thickness_scale, double(int(layers[j].displacement_mode))});
    }
    const std::vector<double> lv = light_values(in.lights);
    v.insert(v.end(), lv.begin(), lv.end());
    key += key_of(v);
    if (key == g.key_cast) return ctx.reused(name());
    if (!g.t_cast) {
      g.t_cast_length = ctx.pool.target(in.w, in.h, GL_RGBA32F);
      g.t_cast = ctx.pool.target(in.w, in.h, GL_RGBA32F);
      g.fb_cast_length = Framebuffer::with({&g.t_cast_length});
      g.fb_cast = Framebuffer::with({&g.t_cast});
      g.fb_cast.bind();  // c_S 1 off the tiles the layer covers, where nothing draws it
      const float one[4] = {1, 1, 1, 1};
      glClearBufferfv(GL_COLOR, 0, one);
    }
    Program& march = ctx.program(cast_march_program());
    Program& combine = ctx.program(cast_combine_program());
    const int my_disp = displacement_code(in.layer, bool(g.displacement));
    ctx.timed(name(), [&] {
      const float zero[4] = {0, 0, 0, 0};
      for (std::size_t j = 0; j < layers.size(); ++j) update_lifts(ctx, j, gpu[j], layers[j], in.w, in.h);
      g.fb_cast_length.bind();
      glClearBufferfv(GL_COLOR, 0, zero);
      glEnable(GL_BLEND);
      glBlendFunc(GL_ONE, GL_ONE);
      const std::array<double, 2> front = layer_depths(g, in.gpu.map_rect_px(in.w, in.h), in.w, in.h, lifts[in.index].value, false);
      rects.upload(g.cover);
      for (std::size_t j = 0; j < layers.size(); ++j) {
        if (j == in.index) continue;
        const LayerGpu& c = gpu[j];
        const std::array<float, 4> rect = c.map_rect_px(in.w, in.h);
        // Only where the occluder covers can a step count: the box of its cover's tiles within
        // its rectangle (output pixels, rows from the top).
        const std::optional<std::array<float, 4>> box = cover_box(c.cover, rect);
        if (!box || !lifts[j].value.any) continue;  // it covers no pixel: it casts nothing
        march.set("u_size", float(in.w), float(in.h));
        march.set("u_p_centre", float(g.card_c.x), float(g.card_c.y), float(g.card_c.z));
        march.set("u_p_normal", float(g.card_n.x), float(g.card_n.y), float(g.card_n.z));
        march.set("u_p_disp", my_disp);
        march.set("u_p_s1", float(s.displacement_scale));
        march.set("u_c_centre", float(c.card_c.x), float(c.card_c.y), float(c.card_c.z));
        march.set("u_c_normal", float(c.card_n.x), float(c.card_n.y), float(c.card_n.z));
        march.set("u_c_rect", rect[0], rect[1], rect[2], rect[3]);
        march.set("u_c_box", (*box)[0], (*box)[1], (*box)[2], (*box)[3]);
        const std::array<float, 4> box_rect = {(*box)[0], (*box)[1], (*box)[2] - (*box)[0], (*box)[3] - (*box)[1]};
        const std::array<double, 2> depths = layer_depths(c, box_rect, in.w, in.h, lifts[j].value, true);
        if (rays_pass_above(depths, front, in.lights)) continue;  // an occluder behind the receiver
        march.set("u_c_depths", float(depths[0]), float(depths[1]));
        march.set("u_c_disp", displacement_code(layers[j], bool(c.displacement)));
        march.set("u_c_s1", float(layers[j].shadow.displacement_scale));
        march.set("u_c_s2", float(layers[j].shadow.thickness_scale));
        march.set("u_step", float(s.step));
        march.set("u_max_steps", s.max_steps);
        PassContext::light_uniforms(march, in.lights, false);
        march.texture("g_geo_p", g.g_geo.id());
        march.texture("g_geo_c", c.g_geo.id());
        // Only the receiver's pixels whose rays can reach the occluder's box march (the others add 0).
        const std::optional<std::array<int, 4>> reach =
            reaching_pixels(scene_rect(box_rect, in.w, in.h), depths, front, in.lights, in.w, in.h);
        if (reach) {
          const auto [x0, y0, x1, y1] = *reach;
          if (x1 <= x0 || y1 <= y0) continue;
          glEnable(GL_SCISSOR_TEST);
          glScissor(x0, y0, x1 - x0, y1 - y0);
        }
        rects.draw(march, 1.0f, in.w, in.h);
        glDisable(GL_SCISSOR_TEST);
      }
      glDisable(GL_BLEND);
      // Over the tiles the layer covers, as the march (nothing reads c_S off them: the shade
      // pass and the views read it where the layer covers).
      g.fb_cast.bind();
      combine.set("u_gain", float(s.gain));
      combine.texture("t_own", g.t_shadow.id());
      combine.texture("t_length", g.t_cast_length.id());
      rects.draw(combine, 1.0f, in.w, in.h);
    });
    g.key_cast = key;
    g.key_shade = "";
  }

 private:
  // Layer j's ShellLifts, found again when its decode or its shell's scales changed (light moves
  // and a card's moves keep them): per tile on the device, the extremes over the tiles here.
  void update_lifts(PassContext& ctx, std::size_t j, const LayerGpu& c, const Layer& layer, int w, int h) {
    if (lifts.size() <= j) lifts.resize(j + 1);
    Lifts& l = lifts[j];
    const int disp = displacement_code(layer, bool(c.displacement));
    const std::string key = key_of({double(c.cover_serial), double(w), double(h), double(disp), layer.shadow.displacement_scale,
                                    layer.shadow.thickness_scale});
    if (l.key == key && c.cover_serial != 0) return;
    const int tw = (w + kCoverTile - 1) / kCoverTile, th = (h + kCoverTile - 1) / kCoverTile;
    if (!lift_tiles.matches(tw, th, GL_RGBA32F, 0)) {
      ctx.pool.give(std::move(lift_tiles));
      lift_tiles = ctx.pool.target(tw, th, GL_RGBA32F);
      fb_lift_tiles = Framebuffer::with({&lift_tiles});
    }
    Program& p = ctx.program(cast_lifts_program());
    fb_lift_tiles.bind();
    p.set("u_tile", kCoverTile);
    p.set("u_disp", disp);
    p.set("u_s1", float(layer.shadow.displacement_scale));
    p.set("u_s2", float(layer.shadow.thickness_scale));
    p.texture("g_geo", c.g_geo.id());
    p.draw();
    std::vector<float> t(std::size_t(tw) * std::size_t(th) * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, tw, th, GL_RGBA, GL_FLOAT, t.data());
    check_gl("reading back a layer's shell heights");
    ShellLifts v;
    double back_lo = 1.0e30, front_lo = 1.0e30, front_hi = -1.0e30;
    for (std::size_t k = 0; k + 3 < t.size(); k += 4) {
      if (!(t[k + 3] > 0.0f)) continue;
      back_lo = std::min(back_lo, double(t[k])), front_hi = std::max(front_hi, double(t[k + 1]));
      front_lo = std::min(front_lo, double(t[k + 2]));
      v.any = true;
    }
    if (v.any) v.back_lo = back_lo, v.front_lo = front_lo, v.front_hi = front_hi;
    l.key = key;
    l.value = v;
  }

  struct Lifts {
    std::string key;
    ShellLifts value;
  };
  std::vector<Lifts> lifts;  ///< per layer
  Texture lift_tiles;        ///< update_lifts', a texel per tile
  Framebuffer fb_lift_tiles;
  RectBatch rects;  ///< the tiles the receiver covers (LayerGpu::cover)
};

}  // namespace

std::unique_ptr<LayerPass> make_cast_shadow_pass() { return std::make_unique<CastShadowPass>(); }

}  // namespace mock3d::render
