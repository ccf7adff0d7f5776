// The shadow pass: two-sided self shadows of one layer toward each light (SPEC §3), either every
// pixel marching its own ray (`rays`, shadow.frag) or the `lines` method: heights sampled along a
// grid of light lines, prefix-scanned into shells, an interval pyramid marched per line, and the
// result gathered back onto the pixels, with exact marches where the gather cannot interpolate
// (lines.glsl, shadow_lines.glsl, light_lines.h). On a software device every step of it runs on
// the CPU (line_sweep.h) and the result is uploaded; only a light without a grid marches on the
// device. Light-dependent; a light that only rises or sinks reuses its lines' shells.
#include <algorithm>
#include <array>

#include "line_sweep.h"
#include "mock3d/render/light_lines.h"
#include "pass_context.h"
#include "rect_batch.h"

namespace mock3d::render {
namespace {

class ShadowPass final : public LayerPass {
 public:
  const char* name() const override { return "shadow"; }

  void scene_changed() override {
    for (std::string& k : grid.shell_key) k.clear();  // built from the old scene's shapes
    for (std::string& k : sweep_key) k.clear();
    texels.clear();
    clean_outside.clear();
  }
  void release_targets(TexturePool& pool) override {
    pool.give(std::move(shadow_depth));
    clean_outside.clear();
  }

  // Grows the grid targets to at least w x h and makes sure light k has a result target.
  void ensure_grid(int w, int h, int k) {
    LineTargets& t = grid;
    if (w > t.w || h > t.h) {
      auto round_up = [](int x, int to) { return (x + to - 1) / to * to; };
      t.w = round_up(std::max(w, t.w), 256);
      t.h = round_up(std::max(h, t.h), 256);
      allocate_grid();
    }
    if (!t.result[k]) {
      t.result[k] = Texture::target(t.w, t.h, GL_RGBA32F);
      t.fb_result[k] = Framebuffer::with({&t.result[k]});
      t.shell[k] = Texture::target(t.w, t.h, GL_RG32F);  // lines.glsl shell_pack: (hi, lo) of each sample
      t.front[k] = Texture::target(t.w, t.h, GL_RG32F);  // (front, status)
      t.fb_shell[k] = Framebuffer::with({&t.shell[k], &t.front[k]});
      t.shell_key[k].clear();
    }
  }

  void allocate_grid() {
    LineTargets& t = grid;
    t.info = Texture::target(t.w, t.h, GL_RGBA32F);
    t.surf = Texture::target(t.w, t.h, GL_RG32F);
    t.fb_sample = Framebuffer::with({&t.info, &t.surf});
    for (int k = 0; k < 2; ++k) {
      t.scan[k] = Texture::target(t.w, t.h, GL_RG32F);
      t.fb_scan[k] = Framebuffer::with({&t.scan[k]});
      t.pyramid[k] = Texture::target(t.w, t.h, GL_RG32F);
      t.fb_pyramid[k] = Framebuffer::with({&t.pyramid[k]});
    }
    for (int k = 0; k < kMaxLights; ++k) {  // per light, for the lights in use: reallocated on demand
      for (Texture* x : {&t.result[k], &t.shell[k], &t.front[k]}) *x = Texture();
      t.fb_result[k] = Framebuffer();
      t.fb_shell[k] = Framebuffer();
      t.shell_key[k].clear();
    }
  }

  // Builds light k's grid over layer `layer` and marches it (lines.glsl steps 1-4): into
  // grid.result[k] as device passes, or on the CPU into sweeps[k].
  void run_line_grid(PassContext& ctx, std::size_t layer, int k, const LineGrid& G, const Light& light, const Shadow& s,
                     int disp, float n2min, const std::array<double, 4>& box, const LayerGpu& g,
                     const std::string& shell_key) {
    if (shadow_lines_on_cpu(ctx.context.is_software()))
      return sweep_line_grid(ctx, layer, k, G, light, s, disp, n2min, box, g, shell_key);
    const int type = light.type == LightType::Point ? 0 : 1;
    const glm::dvec3 v = light.type == LightType::Point ? light.position : light.direction;
    const int levels = line_pyramid_levels(G.samples);
    std::vector<int> offsets(16, 0);  // level 0 (the samples' intervals) at column 0, the blocks after it
    for (int l = 1; l <= levels; ++l) offsets[std::size_t(l)] = G.samples + line_pyramid_offset(G.samples, l);
    auto frame_b = [&](Program& p) { p.set("u_frame_b", float(G.b[0]), float(G.b[1]), float(G.b[2]), float(G.b[3])); };
    auto frame = [&](Program& p, bool with_a) {
      if (with_a) {
        p.set("u_frame_a", float(G.a[0]), float(G.a[1]), float(G.a[2]), float(G.a[3]));
        frame_b(p);
        p.set("u_step", float(s.step));
      } else {
        p.set("u_light_vec", float(v.x), float(v.y), float(v.z));
        p.set_array("u_level_offset", offsets);
      }
    };
    const bool mirror = s.back == BackSide::Mirror;
    Program& lines_scan = ctx.program(lines_scan_program());
    Program& lines_sample = ctx.program(lines_sample_program(G.kind, disp));
    Program& lines_shell = ctx.program(lines_shell_program(mirror));
    Program& lines_pyramid = ctx.program(lines_pyramid_program(type));
    Program& lines_march = ctx.program(lines_march_program(type));
    const GLuint d = ctx.dummy.id();
    auto viewport = [&](const Framebuffer& fb) {
      fb.bind();
      glViewport(0, 0, G.samples, G.lines);
    };
    rects.upload(G.rects);  // every stage draws only the texels the lines use
    auto draw = [&](Program& p) { rects.draw(p, 1.0f, G.samples, G.lines); };
    // Steps 1-3 depend on the light's foot or direction, not on its height or elevation.
    const bool shell_cached = grid.shell_key[k] == shell_key;
    if (shell_cached) ctx.stats.line_shells_reused += 1;
    else ctx.stats.line_shells_built += 1;
    grid.shell_key[k] = shell_key;
    // 1. samples
    if (!shell_cached) ctx.stage("shadow: grid samples", [&] {
      viewport(grid.fb_sample);
      frame(lines_sample, true);
      lines_sample.set("u_s0", float(s.normal_scale));
      lines_sample.set("u_s3", float(s.thickness_lift));
      if (disp != 0) lines_sample.set("u_s1", float(s.displacement_scale));
      if (disp == 1) lines_sample.set("u_quantum", float(s.quantum));
      if (disp == 2) lines_sample.set("u_n2min", n2min);
      lines_sample.set("u_box", float(box[0]), float(box[1]), float(box[2]), float(box[3]));
      if (G.kind >= 1) lines_sample.set_array_vec4("u_frame_chain", std::vector<float>(G.chain.begin(), G.chain.end()));
      lines_sample.texture("g_geo", g.g_geo.id());
      lines_sample.texture("g_aux", g.g_aux.id());
      draw(lines_sample);
    });
    // 2. segmented prefix sum along the lines, radix-4 Hillis-Steele: log4(samples) passes
    GLuint src = grid.info.id();
    int dst = 0;
    if (!shell_cached) ctx.stage("shadow: scan", [&] {
      for (int off = 1; off < G.samples; off *= 4) {
        viewport(grid.fb_scan[dst]);
        lines_scan.set("u_offset", off);
        lines_scan.texture("t_in0", src);
        draw(lines_scan);
        src = grid.scan[dst].id();
        dst = 1 - dst;
      }
    });
    // 3. the shell
    if (!shell_cached) ctx.stage("shadow: shell", [&] {
      viewport(grid.fb_shell[k]);
      lines_shell.set("u_s2", float(s.thickness_scale));
      lines_shell.set("u_film", float(s.film));
      lines_shell.set("u_n2min", n2min);
      if (mirror) lines_shell.set("u_back_k", float(s.back_mirror));
      lines_shell.texture("t_in0", src);
      lines_shell.texture("t_in1", grid.info.id());
      lines_shell.texture("t_in2", grid.surf.id());
      draw(lines_shell);
    });
    // 4. interval pyramid: level 0 the samples' intervals, then the blocks; odd levels in
    // pyramid[1], even in pyramid[0] (the level being written is never bound for sampling), and
    // the odd ones copied into pyramid[0] at the end, so that the march reads one texture
    ctx.stage("shadow: pyramid", [&] {
      frame(lines_pyramid, false);
      lines_pyramid.set("u_frame_n", float(G.samples), float(G.lines));
      if (type == 0) {
        frame_b(lines_pyramid);
      } else {
        lines_pyramid.set("u_step", float(s.step));
      }
      for (int l = 0; l <= levels; ++l) {
        const int blocks = (G.samples + (1 << l) - 1) >> l;
        grid.fb_pyramid[l & 1].bind();
        glViewport(offsets[std::size_t(l)], 0, blocks, G.lines);
        lines_pyramid.set("u_level", l);
        if (type == 0) lines_pyramid.texture("g_aux", g.g_aux.id());
        lines_pyramid.texture("t_in0", grid.shell[k].id());
        lines_pyramid.texture("t_in1", (l & 1) ? d : grid.pyramid[1].id());
        lines_pyramid.texture("t_in2", (l & 1) ? grid.pyramid[0].id() : d);
        rects.draw(lines_pyramid, 1.0f / float(1 << l), blocks, G.lines);
      }
      glBindFramebuffer(GL_READ_FRAMEBUFFER, grid.fb_pyramid[1].id());
      glBindFramebuffer(GL_DRAW_FRAMEBUFFER, grid.fb_pyramid[0].id());
      for (int l = 1; l <= levels; l += 2) {
        const int x0 = offsets[std::size_t(l)], x1 = x0 + ((G.samples + (1 << l) - 1) >> l);
        glBlitFramebuffer(x0, 0, x1, G.lines, x0, 0, x1, G.lines, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      }
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
    });
    // 5. the march
    ctx.stage("shadow: grid march", [&] {
      viewport(grid.fb_result[k]);
      frame(lines_march, false);
      lines_march.set("u_frame_n", float(G.samples), float(G.lines));
      lines_march.set("u_step", float(s.step));
      if (type == 0) {
        frame_b(lines_march);
        lines_march.texture("g_aux", g.g_aux.id());
      }
      lines_march.set("u_levels", levels);
      lines_march.set("u_max_steps", s.max_steps);
      lines_march.texture("t_in0", grid.shell[k].id());
      lines_march.texture("t_in2", grid.pyramid[0].id());
      lines_march.texture("t_in3", grid.front[k].id());
      draw(lines_march);
    });
  }

  // Steps 1-4 of light k's grid on the CPU (line_sweep.h), kept in sweeps[k] for the CPU's
  // gather: the layer's decoded textures read back once per decode, the shells kept while only
  // the light's height changes.
  void sweep_line_grid(PassContext& ctx, std::size_t layer, int k, const LineGrid& G, const Light& light, const Shadow& s, int disp,
                       float n2min, const std::array<double, 4>& box, const LayerGpu& g, const std::string& shell_key) {
    LayerTexels& t = layer_texels(ctx, layer, g);
    const LineSweepSettings settings{s, disp, double(n2min), box};
    const bool shell_cached = sweep_key[k] == shell_key;
    if (shell_cached) ctx.stats.line_shells_reused += 1;
    else ctx.stats.line_shells_built += 1;
    sweep_key[k] = shell_key;
    if (!shell_cached) ctx.stage("shadow: shells on the CPU", [&] { sweeps[k].build_shells(G, t, settings); });
    ctx.stage("shadow: march on the CPU", [&] { sweeps[k].march(G, light, t, settings); });
  }

  // Step 5 of every light with a grid on the CPU, uploaded into the layer's shadow and detail
  // targets (lights without one keep c_S = 1 there, for the device's exact pass to overwrite).
  void gather_on_cpu(PassContext& ctx, std::size_t layer, const std::vector<LineGrid>& grids, const std::vector<Light>& lights,
                     const Shadow& s, int disp, float n2min, const std::array<double, 4>& box, LayerGpu& g, int w, int h) {
    LayerTexels& t = layer_texels(ctx, layer, g);
    std::vector<LineGatherLight> each(lights.size());
    for (std::size_t k = 0; k < lights.size(); ++k)
      if (grids[k].kind >= 0) each[k] = {&grids[k], &lights[k], &sweeps[k]};
    const LineSweepSettings settings{s, disp, double(n2min), box};
    ctx.stage("shadow: gather on the CPU", [&] { gather.interpolate(each, t, settings, w, h); });
    ctx.stage("shadow: exact marches on the CPU", [&] { gather.march(t, settings); });
    ctx.stage("shadow: upload", [&] {
      // c_S 1 and the detail 0 off the gather's region (the domain's box), its pixels over them;
      // the targets are cleared unless the last upload into them was of the same region.
      const auto [x0, y0, x1, y1] = gather.region();
      const std::array<int, 5> upload = {int(g.t_shadow.id()), x0, y0, x1, y1};
      if (clean_outside.size() <= layer) clean_outside.resize(layer + 1);
      if (clean_outside[layer] != upload) {
        g.fb_shadow.bind();
        const float one[4] = {1, 1, 1, 1}, zero[4] = {0, 0, 0, 0};
        glClearBufferfv(GL_COLOR, 0, one);
        glClearBufferfv(GL_COLOR, 1, zero);
      }
      glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
      if (x1 > x0 && y1 > y0)
        for (auto [tex, px] : {std::pair{&g.t_shadow, &gather.shadow()}, std::pair{&g.t_detail, &gather.detail()}}) {
          glBindTexture(GL_TEXTURE_2D, tex->id());
          glTexSubImage2D(GL_TEXTURE_2D, 0, x0, y0, x1 - x0, y1 - y0, GL_RGBA, GL_FLOAT, px->data());
        }
      glBindTexture(GL_TEXTURE_2D, 0);
      check_gl("uploading the shadows");
      clean_outside[layer] = upload;
    });
  }

  // Layer i's g_aux and g_geo on the CPU, read back when its decode changed.
  LayerTexels& layer_texels(PassContext& ctx, std::size_t i, const LayerGpu& g) {
    if (texels.size() <= i) texels.resize(i + 1);
    auto& [key, t] = texels[i];
    if (key == g.key_decode && !key.empty()) return t;
    ctx.stage("shadow: read back the layer", [&] {
      GLint w = 0, h = 0;
      glBindTexture(GL_TEXTURE_2D, g.g_aux.id());
      glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_WIDTH, &w);
      glGetTexLevelParameteriv(GL_TEXTURE_2D, 0, GL_TEXTURE_HEIGHT, &h);
      t.w = w;
      t.h = h;
      t.aux.resize(std::size_t(w) * std::size_t(h) * 4);
      t.geo.resize(t.aux.size());
      glPixelStorei(GL_PACK_ALIGNMENT, 4);
      glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, t.aux.data());
      glBindTexture(GL_TEXTURE_2D, g.g_geo.id());
      glGetTexImage(GL_TEXTURE_2D, 0, GL_RGBA, GL_FLOAT, t.geo.data());
      glBindTexture(GL_TEXTURE_2D, 0);
      check_gl("reading back the decoded layer");
    });
    key = g.key_decode;
    return t;
  }

  void run(PassContext& ctx, const LayerPassInput& in) override {
    const std::size_t i = in.index;
    const int w = in.w, h = in.h;
    const std::vector<Light>& lights = in.lights;
    const Layer& layer = in.layer;
    const Shadow& s = layer.shadow;
    LayerGpu& g = in.gpu;
    const int disp = displacement_code(layer, bool(g.displacement));
    std::vector<double> v = {double(int(s.method)), s.step, double(s.max_steps), s.normal_scale, s.displacement_scale,
                             s.thickness_scale, s.film, s.gain, s.quantum, double(int(s.back)), s.back_mirror, s.thickness_lift};
    const std::vector<double> lv = light_values(lights);
    v.insert(v.end(), lv.begin(), lv.end());
    // An empty shell (no thickness, no film, the back parallel to the front): the inside test
    // (H + f - H')(H - f - s2 T - H') is never negative, so c_S is exactly 1 (a floor card that
    // only receives shadows), and the march is skipped unless the height view wants its heights.
    // A mirrored back (-k H) leaves a shell wherever H > 0.
    const bool empty_shell = s.thickness_scale == 0.0 && s.film == 0.0 && s.back == BackSide::Parallel && !in.heights_wanted;
    v.push_back(double(empty_shell));
    const std::string key = g.key_decode + key_of(v);
    if (key == g.key_shadow) return ctx.reused(name());
    if (!g.t_shadow) {
      if (!shadow_depth) shadow_depth = ctx.pool.target(w, h, GL_DEPTH_COMPONENT32F);
      g.t_shadow = ctx.pool.target(w, h, GL_RGBA32F);
      g.t_detail = ctx.pool.target(w, h, GL_RGBA32F);
      g.fb_shadow = Framebuffer::with({&g.t_shadow, &g.t_detail}, &shadow_depth);
    }
    // The domain's box with the margin its decode can spread over (domain_box_margin): a map
    // shown larger than its texels covers up to half a map texel past its domain.
    const double scale = std::max(g.map_rect[2] * w / std::max(1, g.shape.width()), g.map_rect[3] * h / std::max(1, g.shape.height()));
    const double m = domain_box_margin(scale);
    const std::array<double, 4> box = {g.box[0] * w - m, g.box[1] * h - m, g.box[2] * w + m, g.box[3] * h + m};
    auto params = [&](Program& p, bool constants) {  // constants: disp and the back side are the variant's
      p.set("u_s0", float(s.normal_scale));
      p.set("u_s2", float(s.thickness_scale));
      p.set("u_s3", float(s.thickness_lift));
      p.set("u_film", float(s.film));
      p.set("u_n2min", float(layer.shape_options.n2_min));
      p.set("u_step", float(s.step));
      p.set("u_max_steps", s.max_steps);
      p.set("u_box", float(box[0]), float(box[1]), float(box[2]), float(box[3]));
      if (!constants) {
        p.set("u_disp_mode", disp);
        p.set("u_back_mirror", s.back == BackSide::Mirror ? 1 : 0);
      }
      if (!constants || disp != 0) p.set("u_s1", float(s.displacement_scale));
      if (!constants || disp == 1) p.set("u_quantum", float(s.quantum));
      if (!constants || s.back == BackSide::Mirror) p.set("u_back_k", float(s.back_mirror));
    };
    ctx.timed(name(), [&] {
      if (clean_outside.size() <= i) clean_outside.resize(i + 1);
      // Every way of writing the targets but the CPU gather's upload forgets what they hold.
      auto device_writes = [&] { clean_outside[i] = {}; };
      if (empty_shell) {
        device_writes();  // c_S 1; the heights and lengths (t_detail) 0, which nothing reads
        g.fb_shadow.bind();
        const float one[4] = {1, 1, 1, 1}, zero[4] = {0, 0, 0, 0};
        glClearBufferfv(GL_COLOR, 0, one);
        glClearBufferfv(GL_COLOR, 1, zero);
        return;
      }
      if (s.method == ShadowMethod::Rays) {
        device_writes();
        Program& shadow = ctx.program(shadow_program());
        ctx.stage("shadow: rays", [&] {
          g.fb_shadow.bind();
          PassContext::light_uniforms(shadow, lights, false);
          params(shadow, false);
          shadow.set("u_gain", float(s.gain));
          shadow.texture("g_geo", g.g_geo.id());
          shadow.texture("g_aux", g.g_aux.id());
          shadow.draw();
        });
        return;
      }
      GLint max_tex = 0;
      glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_tex);
      // Every light's grid first, so the shared targets grow (and lose their contents) only before any is used.
      std::vector<LineGrid> grids;
      int need_w = 0, need_h = 0;
      for (const Light& light : lights) {
        grids.push_back(light_line_grid(light, box, w, h, s.step, std::min(int(max_tex), kMaxLineGrid)));
        const LineGrid& G = grids.back();
        if (G.kind < 0) continue;
        need_w = std::max(need_w, G.samples + line_pyramid_offset(G.samples, line_pyramid_levels(G.samples) + 1));
        need_h = std::max(need_h, G.lines);
      }
      const bool on_cpu = shadow_lines_on_cpu(ctx.context.is_software());
      for (std::size_t k = 0; k < lights.size(); ++k) {
        if (grids[k].kind < 0) continue;
        if (!on_cpu) ensure_grid(need_w, need_h, int(k));
        const LineGrid& G = grids[k];
        std::vector<double> kv = {double(i), double(G.kind), double(G.samples), double(G.lines), s.step, s.normal_scale,
                                  s.displacement_scale, s.quantum, double(disp), layer.shape_options.n2_min,
                                  s.thickness_scale, s.film, double(int(s.back)), s.back_mirror, s.thickness_lift};
        for (const auto* arr : {&G.a, &G.b, &G.box}) kv.insert(kv.end(), arr->begin(), arr->end());
        kv.insert(kv.end(), G.chain.begin(), G.chain.end());
        run_line_grid(ctx, i, int(k), G, lights[k], s, disp, float(layer.shape_options.n2_min), box, g, g.key_decode + key_of(kv));
      }
      // The gather, light by light into channel k: interpolation everywhere, marking in the depth
      // buffer where a pixel needs its own march; then those marches, the depth test culling the
      // rest. On the CPU path all of it for the lights with a grid, uploaded.
      if (on_cpu) gather_on_cpu(ctx, i, grids, lights, s, disp, float(layer.shape_options.n2_min), box, g, w, h);
      g.fb_shadow.bind();
      if (!on_cpu) {
        device_writes();
        const float one[4] = {1, 1, 1, 1}, zero[4] = {0, 0, 0, 0};
        glClearBufferfv(GL_COLOR, 0, one);
        glClearBufferfv(GL_COLOR, 1, zero);
      }
      glEnable(GL_DEPTH_TEST);
      for (std::size_t k = 0; k < lights.size(); ++k) {
        const LineGrid& G = grids[k];
        if (on_cpu && G.kind >= 0) continue;
        device_writes();  // a light without a grid: the device's exact pass
        const Light& light = lights[k];
        const glm::dvec3 to_light = light.type == LightType::Point ? light.position : light.direction;
        const int type = light.type == LightType::Point ? 0 : 1;
        auto frame = [&](Program& p) {
          p.set("u_light_vec", float(to_light.x), float(to_light.y), float(to_light.z));
          if (G.kind >= 0) {
            p.set("u_frame_a", float(G.a[0]), float(G.a[1]), float(G.a[2]), float(G.a[3]));
            p.set("u_frame_b", float(G.b[0]), float(G.b[1]), float(G.b[2]), float(G.b[3]));
            p.set("u_frame_n", float(G.samples), float(G.lines));
            if (G.kind >= 1) p.set_array_vec4("u_frame_chain", std::vector<float>(G.chain.begin(), G.chain.end()));
            p.texture("t_lines", grid.result[k].id());
          }
          p.set("u_film", float(s.film));
          p.set("u_gain", float(s.gain));
          if (G.kind >= 1) p.set("u_box", float(box[0]), float(box[1]), float(box[2]), float(box[3]));
          p.texture("g_geo", g.g_geo.id());
          p.texture("g_aux", g.g_aux.id());
        };
        Program* interp = G.kind >= 0 ? &ctx.program(shadow_lines_interp_program(type, G.kind)) : nullptr;
        Program& exact = ctx.program(shadow_lines_exact_program(type, G.kind, disp, s.back == BackSide::Mirror));
        const GLboolean k0 = k == 0 ? GL_TRUE : GL_FALSE;
        glColorMaski(0, k0, k == 1 ? GL_TRUE : GL_FALSE, k == 2 ? GL_TRUE : GL_FALSE, k == 3 ? GL_TRUE : GL_FALSE);
        glColorMaski(1, k0, k0, k0, k0);
        if (G.kind >= 0) {
          ctx.stage("shadow: gather", [&] {
            glDepthFunc(GL_ALWAYS);
            glDepthMask(GL_TRUE);
            frame(*interp);
            interp->draw();
          });
        }
        ctx.stage("shadow: exact marches", [&] {
          glDepthFunc(G.kind >= 0 ? GL_GREATER : GL_ALWAYS);  // the pass draws at depth 1/2: marked pixels hold 0
          glDepthMask(GL_FALSE);
          frame(exact);
          params(exact, true);
          exact.draw();
        });
      }
      glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      glColorMaski(1, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      glDepthMask(GL_TRUE);
      glDisable(GL_DEPTH_TEST);
    });
    g.key_shadow = key;
    g.key_shade = "";
  }


 private:
  // The light-line grids of the `lines` shadow method, shared by all layers (grow-only): sample
  // info and surface, the scan's two buffers and the pyramid's odd and even levels; per light, the
  // shell (packed) and the samples' fronts, and the march result the gather reads.
  struct LineTargets {
    int w = 0, h = 0;
    Texture info, surf, scan[2], pyramid[2], shell[kMaxLights], front[kMaxLights], result[kMaxLights];
    Framebuffer fb_sample, fb_scan[2], fb_pyramid[2], fb_shell[kMaxLights], fb_result[kMaxLights];
    /// What light k's shell was built from (the layer, its geometry, the grid, the shadow's
    /// shell parameters): none of it is the light's height or elevation, so a light that only
    /// rises or sinks reuses the shell and re-runs only the pyramid and the march.
    std::string shell_key[kMaxLights];
  } grid;

  // The CPU's `lines` shadows (software devices): per light its grid's shells, what they were
  // built from (as shell_key) and its march; step 5 with its result for upload; and each layer's
  // decoded textures with the decode they came from (by the layer's index).
  LineSweep sweeps[kMaxLights];
  std::string sweep_key[kMaxLights];
  LineGather gather;
  std::vector<std::pair<std::string, LayerTexels>> texels;

  Texture shadow_depth;  ///< the `lines` gather's marks (which pixels march exactly), shared by the layers
  /// Per layer, the target (its t_shadow's id) and the region of the CPU gather's last upload into
  /// it: off that region it still holds c_S 1 and detail 0, so an upload of the same region need
  /// not clear it again. Zero: not known to.
  std::vector<std::array<int, 5>> clean_outside;
  RectBatch rects;  ///< the current light's grid rectangles, in texels
};

}  // namespace

std::unique_ptr<LayerPass> make_shadow_pass() { return std::make_unique<ShadowPass>(); }

}  // namespace mock3d::render
