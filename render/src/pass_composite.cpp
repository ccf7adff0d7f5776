// The composite family: the layer's control images composited over what is behind it, with
// reflection of the environment, refraction of what is behind, Fresnel and gloss (composite.frag,
// optics.glsl, SPEC §4); and, before it where the layer is translucent, the mip chain of what is
// behind (behind_mips). Light-dependent through the shading parameters and the light's direction.
#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "mock3d/render/plan.h"
#include "pass_context.h"
#include "rect_batch.h"

namespace mock3d::render {
namespace {

class BehindMipsPass final : public LayerPass {
 public:
  const char* name() const override { return "behind_mips"; }

  void run(PassContext& ctx, const LayerPassInput& in) override {
    ctx.timed(name(), [&] { in.behind->build_target_mips(); });
  }
};

class CompositePass final : public LayerPass {
 public:
  const char* name() const override { return "composite"; }

  void run(PassContext& ctx, const LayerPassInput& in) override {
    const Layer& layer = in.layer;
    const int w = in.w, h = in.h;
    const std::vector<Light>& lights = in.lights;
    const Texture& behind = *in.behind;
    const Framebuffer& target = *in.target;
    const std::array<float, 4> rect = in.gpu.map_rect_px(w, h);
    const float controls_lod = ctx.lod_with_mips(in.gpu.controls, std::max(1, int(rect[2])), std::max(1, int(rect[3])));
    const LayerGpu& g = in.gpu;
    const bool opaque = layer_is_opaque(layer, g.controls_opaque);
    const bool reflect = layer.reflection.enabled && !opaque;
    const bool refract = layer.refraction.enabled && !opaque;
    const Reflection& rf = layer.reflection;
    const Refraction& rr = layer.refraction;
    const Fresnel& fr = layer.fresnel;
    if (!(refract && rr.translucency > 0)) {  // else the behind_mips pass has set it up
      glBindTexture(GL_TEXTURE_2D, behind.id());
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, refract ? GL_LINEAR : GL_NEAREST);
      glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, refract ? GL_LINEAR : GL_NEAREST);
    }
    CompositeVariant variant;
    variant.reflect = reflect;
    variant.refract = refract;
    variant.gloss_image = bool(g.gloss);
    variant.fresnel_curves = fr.constant < 0;
    variant.translucent = rr.translucency > 0;
    variant.ranked = in.order != nullptr;
    Program& composite = ctx.program(composite_program(variant));
    ctx.timed(name(), [&] {
      target.bind();
      composite.set("u_axes", g.axes);
      composite.set("u_per_axis", g.per_axis);
      composite.set("u_images", g.images);
      composite.set("u_alpha_global", float(layer.alpha));
      composite.set("u_lod", controls_lod);
      composite.set("u_map_rect", rect[0], rect[1], rect[2], rect[3]);
      if (variant.ranked) {
        composite.set("u_rank", in.rank);
        composite.set("u_self", int(in.index));
        composite.set("u_layer_count", in.order->count);
        composite.texture("t_depths", in.order->depths->id());
        if (reflect) {
          composite.set("u_frame_valid", in.order->frame ? 1 : 0);
          std::vector<float> box(4 * kMaxOrderedLayers, 0.0f), depths(2 * kMaxOrderedLayers, 0.0f);
          for (std::size_t j = 0; j < in.order->bounds->size() && j < std::size_t(kMaxOrderedLayers); ++j) {
            const std::array<float, 6>& b = (*in.order->bounds)[j];
            std::copy(b.begin(), b.begin() + 4, box.begin() + std::ptrdiff_t(j * 4));
            depths[j * 2] = b[4], depths[j * 2 + 1] = b[5];
          }
          composite.set_array_vec4("u_order_box", box);
          composite.set_array_vec2("u_order_depths", depths);
          composite.texture("t_frame", in.order->frame ? in.order->frame->id() : ctx.dummy.id());
        }
      }
      if (reflect || refract) {
        composite.set("u_size", float(w), float(h));
        // A card's depth scales its optics (SPEC §4, "Billboards").
        composite.set("u_card", g.card ? 1 : 0);
        composite.set("u_card_centre", float(g.card_c.x), float(g.card_c.y), float(g.card_c.z));
        composite.set("u_card_normal", float(g.card_n.x), float(g.card_n.y), float(g.card_n.z));
        const float S = float(std::max(w, h));
        composite.set("u_extent", float(w) / S, float(h) / S);
      }
      if (refract || (reflect && variant.fresnel_curves)) composite.set("u_a", float(std::log2(std::clamp(rr.ior, 0.5, 2.0))));
      if (reflect) {
        composite.set("u_refl_offset", float(rf.offset));
        composite.set("u_follow", float(rf.light_follow));
        const Light& l0 = lights[0];
        const glm::dvec3 lv = l0.type == LightType::Point ? l0.position : glm::normalize(l0.direction);
        composite.set("u_light_xy", float(lv.x), float(lv.y));
        composite.set("u_env_levels",
                      ctx.environment_mipped ? float(mip_levels(ctx.environment.width(), ctx.environment.height())) : 0.0f);
        composite.set("u_env_wrap", wrap_code(rf.wrap));
        composite.texture("t_env", ctx.environment.id());
        if (variant.gloss_image) composite.texture("t_gloss", g.gloss.id());
        else composite.set("u_gloss", float(rf.gloss));
        if (variant.fresnel_curves) {
          auto pack = [](const std::vector<std::array<double, 2>>& c) {
            std::vector<float> v(16, 0.0f);
            for (std::size_t k = 0; k < c.size() && k < 8; ++k) {
              v[k * 2] = float(c[k][0]);
              v[k * 2 + 1] = float(c[k][1]);
            }
            return v;
          };
          composite.set("u_fresnel_s", float(fr.sensitivity));
          composite.set_array_vec4("u_fresnel_minus", pack(fr.minus));
          composite.set_array_vec4("u_fresnel_plus", pack(fr.plus));
          composite.set("u_fresnel_minus_n", int(fr.minus.size()));
          composite.set("u_fresnel_plus_n", int(fr.plus.size()));
        } else {
          composite.set("u_fresnel_constant", float(fr.constant));
        }
      }
      if (refract) {
        composite.texture("g_geo", g.g_geo.id());
        composite.set("u_depth", float(rr.depth));
        composite.set("u_behind_wrap", wrap_code(rr.wrap));
        if (variant.translucent) composite.set("u_translucency", float(rr.translucency));
      }
      composite.texture("t_controls", g.controls.id());
      composite.texture("t_shade", g.t_shade.id());
      composite.texture("g_aux", g.g_aux.id());
      composite.texture("t_behind", behind.id());
      // Where the layer has no coverage (or, in depth order, another rank) the composite is what
      // is behind: where it covers less than 9/10 of the output, that is copied and only the tiles
      // it covers are shaded (LayerGpu::cover; in depth order the tiles where it takes this rank).
      // On a software device a shader pays for every pixel it is drawn over, whatever it
      // branches on.
      const std::vector<std::array<int, 4>>& cover =
          variant.ranked ? (*in.order->tiles)[in.index][std::size_t(in.rank)] : g.cover;
      const bool part = in.behind_fb && covers_part(cover, w, h);
      if (part) {
        if (!in.target_holds_behind) {
          glBindFramebuffer(GL_READ_FRAMEBUFFER, in.behind_fb->id());
          glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.id());
          glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        }
        target.bind();
        rects.upload(cover);
      } else {
        rects.upload({{0, 0, w, h}});
      }
      rects.draw(composite, 1.0f, w, h);
    });
  }

 private:
  RectBatch rects;  ///< what the composite is drawn over: the output, or the tiles the layer covers
};

}  // namespace

std::unique_ptr<LayerPass> make_behind_mips_pass() { return std::make_unique<BehindMipsPass>(); }
std::unique_ptr<LayerPass> make_composite_pass() { return std::make_unique<CompositePass>(); }

}  // namespace mock3d::render
