// The ambient occlusion pass: A from the decoded normals over a (2M + 1)^2 window (ao.frag; the
// kernel is effects.glsl's, SPEC §3), or with method "heights" the open sky over the layer's
// heights (ao_heights.frag). Light-independent: cached with the geometry.
#include <cmath>

#include "ao_fft.h"
#include "mock3d/render/plan.h"
#include "pass_context.h"

namespace mock3d::render {
namespace {

class AmbientOcclusionPass final : public LayerPass {
 public:
  const char* name() const override { return "ambient_occlusion"; }

  void run(PassContext& ctx, const LayerPassInput& in) override {
    const AmbientOcclusion& a = in.layer.ao;
    LayerGpu& g = in.gpu;
    const bool heights = a.method == AoMethod::Heights;
    const int disp = displacement_code(in.layer, bool(g.displacement));
    const double s1 = in.layer.shadow.displacement_scale;
    const std::string key =
        g.key_decode + key_of({double(a.radius), a.spacing, double(a.gaussian), double(heights), a.reach, double(disp), s1});
    if (key == g.key_ao) return ctx.reused(name());
    if (!g.t_ao) {
      g.t_ao = ctx.pool.target(in.w, in.h, GL_RGBA32F);
      g.fb_ao = Framebuffer::with({&g.t_ao});
    }
    if (heights) {
      Program& ah = ctx.program(ao_heights_program());
      ctx.timed(name(), [&] {
        g.fb_ao.bind();
        ah.set("u_reach", float(a.reach));
        ah.set("u_scale", float(std::max(in.w, in.h)));
        ah.set("u_disp", disp);
        ah.set("u_s1", float(s1));
        ah.texture("g_aux", g.g_aux.id());
        ah.texture("g_geo", g.g_geo.id());
        ah.draw();
      });
      g.key_ao = key;
      g.key_shade = "";
      return;
    }
    const double spacing_px = a.spacing * std::max(in.w, in.h);
    if (ambient_occlusion_by_fft(in.layer, in.w, in.h, ctx.context.is_software())) {
      // Without a GPU the window's (2M + 1)^2 samples per pixel are the CPU's work: the same sums
      // as correlations by FFT cost the same for every M (ao_fft.h).
      ctx.timed(name(), [&] {
        const std::size_t n = std::size_t(in.w) * std::size_t(in.h);
        HugeBuffer<float> aux(n * 4), out(n);
        Framebuffer read = Framebuffer::with({&g.g_aux});
        read.bind();
        glPixelStorei(GL_PACK_ALIGNMENT, 4);
        glReadBuffer(GL_COLOR_ATTACHMENT0);
        glReadPixels(0, 0, in.w, in.h, GL_RGBA, GL_FLOAT, aux.data);
        ao_by_fft(aux.data, in.w, in.h, a.radius, int(std::lround(spacing_px)), a.gaussian, out.data);
        // A into the red channel (green and blue 0, alpha 1: what a red-only upload leaves).
        glBindTexture(GL_TEXTURE_2D, g.t_ao.id());
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, in.w, in.h, GL_RED, GL_FLOAT, out.data);
        check_gl("uploading ambient occlusion");
      });
      g.key_ao = key;
      g.key_shade = "";
      return;
    }
    Program& ao = ctx.program(ao_program());
    ctx.timed(name(), [&] {
      g.fb_ao.bind();
      ao.set("u_radius", a.radius);
      ao.set("u_spacing_px", float(spacing_px));
      ao.set("u_gaussian", a.gaussian ? 1 : 0);
      ao.texture("g_aux", g.g_aux.id());
      ao.draw();
    });
    g.key_ao = key;
    g.key_shade = "";
  }
};

}  // namespace

std::unique_ptr<LayerPass> make_ao_pass() { return std::make_unique<AmbientOcclusionPass>(); }

}  // namespace mock3d::render
