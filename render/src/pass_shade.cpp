// The shade pass: the shading parameters c of each light axis from c_D, c_A and c_S, combined and
// remapped (shade.frag, shading.glsl), over the tiles the layer covers (off it nothing reads them;
// the shading view shows 0 there). Light-dependent where the diffuse term or shadows are used.
#include "mock3d/render/plan.h"
#include "pass_context.h"
#include "rect_batch.h"

namespace mock3d::render {
namespace {

class ShadePass final : public LayerPass {
 public:
  const char* name() const override { return "shade"; }

  void run(PassContext& ctx, const LayerPassInput& in) override {
    const Layer& layer = in.layer;
    LayerGpu& g = in.gpu;
    const bool use_ao = layer.ao.enabled, use_shadow = layer.shadow.enabled, use_diffuse = layer_uses_diffuse(layer);
    std::vector<double> v = {double(use_ao), double(use_shadow), double(use_diffuse), layer.ao.gain,
                             double(int(layer.combine.mode)), layer.combine.weight_diffuse, layer.combine.weight_ao,
                             layer.combine.weight_shadow, layer.remap.center, layer.remap.width, double(layer.remap.bands),
                             double(g.axes)};
    const bool at_surface = diffuse_at_surface(layer, bool(g.displacement), g.card);
    const glm::dvec3 pc = g.card_c, pn = g.card_n;
    v.insert(v.end(), {double(at_surface), pc.x, pc.y, pc.z, pn.x, pn.y, pn.z, layer.shadow.displacement_scale});
    const std::vector<double> lv = light_values(in.lights);
    v.insert(v.end(), lv.begin(), lv.end());
    const bool cast = use_shadow && g.cast && g.t_cast;  // c_S with the shadows other layers cast (pass_cast.cpp)
    const std::string key = g.key_decode + (use_ao ? g.key_ao : "") + (use_shadow ? g.key_shadow : "") + (cast ? g.key_cast : "") + key_of(v);
    if (key == g.key_shade) return ctx.reused(name());
    const int combine = int(layer.combine.mode);
    Program& shade = ctx.program(shade_program({int(in.lights.size()), use_diffuse, use_ao, use_shadow, combine}));
    ctx.timed(name(), [&] {
      g.fb_shade.bind();
      shade.set("u_axes", g.axes);
      shade.set("u_remap", float(layer.remap.center), float(layer.remap.width), float(layer.remap.bands));
      if (use_diffuse) {
        shade.set("u_size", float(in.w), float(in.h));
        PassContext::light_uniforms(shade, in.lights, true, true);
        shade.texture("g_aux", g.g_aux.id());
        shade.texture("g_geo", g.g_geo.id());
        shade.set("u_at_surface", at_surface ? 1 : 0);
        shade.set("u_p_centre", float(pc.x), float(pc.y), float(pc.z));
        shade.set("u_p_normal", float(pn.x), float(pn.y), float(pn.z));
        shade.set("u_p_disp", displacement_code(layer, bool(g.displacement)));
        shade.set("u_p_s1", float(layer.shadow.displacement_scale));
      }
      if (use_ao) {
        shade.set("u_ao_gain", float(layer.ao.gain));
        shade.texture("t_ao", g.t_ao.id());
      }
      if (use_shadow) shade.texture("t_shadow", cast ? g.t_cast.id() : g.t_shadow.id());
      if (combine != 0 && (use_diffuse || use_ao || use_shadow))
        shade.set("u_weights", float(layer.combine.weight_diffuse), float(layer.combine.weight_ao),
                  float(layer.combine.weight_shadow));
      // The composite reads the shading only where the layer covers: where it covers less than
      // 9/10 of the output, only the tiles it covers are shaded (LayerGpu::cover).
      rects.upload(covers_part(g.cover, in.w, in.h) ? g.cover : std::vector<std::array<int, 4>>{{0, 0, in.w, in.h}});
      rects.draw(shade, 1.0f, in.w, in.h);
    });
    g.key_shade = key;
  }

 private:
  RectBatch rects;  ///< what the shading is drawn over: the output, or the tiles the layer covers
};

}  // namespace

std::unique_ptr<LayerPass> make_shade_pass() { return std::make_unique<ShadePass>(); }

}  // namespace mock3d::render
