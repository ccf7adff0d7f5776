// Shadows cast between the layers of a billboard scene (SPEC §3, "Cast shadows between layers"):
// for a receiving layer with a shadow block, each other layer's shell is marched along the rays
// toward the lights (cast_march.frag, lengths added up by blending), and the receiver's c_S is
// multiplied by 1 / (1 + g L) (cast_combine.frag). Light-dependent; every layer's geometry is
// its own decode's, so nothing is lost where layers hide each other.
#include <algorithm>
#include <array>
#include <cmath>

#include "pass_context.h"

namespace mock3d::render {
namespace {

// The lowest back and highest front the shell of layer `c` (card centre and normal in c, its
// map rectangle `rect` in output pixels) can have (layer_front, layer_back): its plane's depth at
// the rectangle's corners, raised by an absolute displacement s1 (Z + 1), Z in [-1, 1], and its
// back s2 T below, T in [0, 1]; padded for the shader's float arithmetic.
std::array<double, 2> shell_depths(const LayerGpu& c, const std::array<float, 4>& rect, int w, int h, const Layer& layer) {
  const double S = double(std::max(w, h));
  const double rx = double(rect[0]), ry = double(rect[1]), rw = double(rect[2]), rh = double(rect[3]);
  const double x0 = rx / S, y0 = (h - ry - rh) / S, x1 = x0 + rw / S, y1 = y0 + rh / S;
  double lo = 1.0e30, hi = -1.0e30;
  for (const double x : {x0, x1})
    for (const double y : {y0, y1}) {
      const double z = c.card_c.z - (c.card_n.x * (x - c.card_c.x) + c.card_n.y * (y - c.card_c.y)) / c.card_n.z;
      lo = std::min(lo, z), hi = std::max(hi, z);
    }
  const bool absolute = displacement_code(layer, bool(c.displacement)) == 2;
  const double s1 = layer.shadow.displacement_scale, s2 = layer.shadow.thickness_scale;
  if (absolute) lo += std::min(0.0, 2.0 * s1), hi += std::max(0.0, 2.0 * s1);
  lo -= std::max(0.0, s2);
  const double pad = 1.0e-4 * (1.0 + std::abs(lo) + std::abs(hi));
  if (!(std::isfinite(lo) && std::isfinite(hi) && pad < 1.0)) return {-1.0e30, 1.0e30};  // a card seen edge on: no bound
  return {lo - pad, hi + pad};
}

class CastShadowPass final : public LayerPass {
 public:
  const char* name() const override { return "cast_shadow"; }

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
    }
    Program& march = ctx.program(cast_march_program());
    Program& combine = ctx.program(cast_combine_program());
    const int my_disp = displacement_code(in.layer, bool(g.displacement));
    ctx.timed(name(), [&] {
      g.fb_cast_length.bind();
      const float zero[4] = {0, 0, 0, 0};
      glClearBufferfv(GL_COLOR, 0, zero);
      glEnable(GL_BLEND);
      glBlendFunc(GL_ONE, GL_ONE);
      for (std::size_t j = 0; j < layers.size(); ++j) {
        if (j == in.index) continue;
        const LayerGpu& c = gpu[j];
        const std::array<float, 4> rect = c.map_rect_px(in.w, in.h);
        march.set("u_size", float(in.w), float(in.h));
        march.set("u_p_centre", float(g.card_c.x), float(g.card_c.y), float(g.card_c.z));
        march.set("u_p_normal", float(g.card_n.x), float(g.card_n.y), float(g.card_n.z));
        march.set("u_p_disp", my_disp);
        march.set("u_p_s1", float(s.displacement_scale));
        march.set("u_c_centre", float(c.card_c.x), float(c.card_c.y), float(c.card_c.z));
        march.set("u_c_normal", float(c.card_n.x), float(c.card_n.y), float(c.card_n.z));
        march.set("u_c_rect", rect[0], rect[1], rect[2], rect[3]);
        const std::array<double, 2> depths = shell_depths(c, rect, in.w, in.h, layers[j]);
        march.set("u_c_depths", float(depths[0]), float(depths[1]));
        march.set("u_c_disp", displacement_code(layers[j], bool(c.displacement)));
        march.set("u_c_s1", float(layers[j].shadow.displacement_scale));
        march.set("u_c_s2", float(layers[j].shadow.thickness_scale));
        march.set("u_step", float(s.step));
        march.set("u_max_steps", s.max_steps);
        PassContext::light_uniforms(march, in.lights, false);
        march.texture("g_aux_p", g.g_aux.id());
        march.texture("g_geo_p", g.g_geo.id());
        march.texture("g_aux_c", c.g_aux.id());
        march.texture("g_geo_c", c.g_geo.id());
        march.draw();
      }
      glDisable(GL_BLEND);
      g.fb_cast.bind();
      combine.set("u_gain", float(s.gain));
      combine.texture("t_own", g.t_shadow.id());
      combine.texture("t_length", g.t_cast_length.id());
      combine.draw();
    });
    g.key_cast = key;
    g.key_shade = "";
  }
};

}  // namespace

std::unique_ptr<LayerPass> make_cast_shadow_pass() { return std::make_unique<CastShadowPass>(); }

}  // namespace mock3d::render
