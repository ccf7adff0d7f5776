#include "mock3d/render/renderer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <functional>
#include <cmath>
#include <sstream>

#include <glm/geometric.hpp>

#include "mock3d/core/colour.h"
#include "mock3d/core/error.h"
#include "mock3d/render/light_lines.h"
#include "passes.h"
#include "texture.h"

namespace mock3d::render {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// Colour images go to the GPU premultiplied, in the scene's blend space.
Image prepare_colour(const Image& in, BlendSpace blend) {
  Image img = in;
  if (img.encoding == Encoding::Data) img.encoding = Encoding::SRGB;
  convert_encoding(img, blend == BlendSpace::Linear ? Encoding::Linear : Encoding::SRGB);
  if (blend == BlendSpace::Encoded && in.encoding == Encoding::Linear) img.encoding = Encoding::SRGB;
  for (std::size_t p = 0; p < img.pixel_count(); ++p) {
    float* px = &img.pixels[p * 4];
    for (int c = 0; c < 3; ++c) px[c] *= px[3];
  }
  return img;
}

// The mip level that maps a `src`-texel image onto `dst` output pixels: 0 when magnifying, so
// a map rendered at its own size is sampled exactly at its texels.
float lod_for(int src_w, int src_h, int dst_w, int dst_h) {
  const double r = std::max(double(src_w) / dst_w, double(src_h) / dst_h);
  return r <= 1.0 ? 0.0f : float(std::log2(r));
}

int wrap_code(Wrap w) { return w == Wrap::Clamp ? 0 : w == Wrap::Mirror ? 1 : 2; }

int mip_levels(int w, int h) { return int(std::floor(std::log2(double(std::max(w, h))))); }

// Cache keys: every parameter a pass reads, printed. Equal keys mean equal results.
std::string key_of(const std::vector<double>& values) {
  std::ostringstream s;
  s.precision(17);
  for (double v : values) s << v << ';';
  return s.str();
}

std::vector<double> light_values(const std::vector<Light>& lights) {
  std::vector<double> v;
  for (const Light& l : lights) {
    const glm::dvec3 x = l.type == LightType::Point ? l.position : l.direction;
    v.insert(v.end(), {double(l.type == LightType::Point), x.x, x.y, x.z, l.falloff_distance});
  }
  return v;
}

struct LayerGpu {
  Texture shape, displacement, controls, gloss;
  int images = 0, axes = 1, per_axis = 2;
  bool has_alpha = false;
  bool controls_opaque = false;  ///< every control image has alpha 1 (the layer's alpha decides the rest)
  double box[4] = {0, 0, 1, 1};  ///< the domain's bounding box as fractions of the map (u0, v0, u1, v1)
  // Cached passes at the current output size, with the key they were computed for.
  Texture g_aux, g_geo, t_ao, t_shadow, t_detail, t_shade;  // g_aux (coverage, n_z, n_x, n_y), g_geo (decode.frag)
  Framebuffer fb_geometry, fb_ao, fb_shadow, fb_shade;
  std::string key_decode, key_ao, key_shadow, key_shade;
};

}  // namespace

int RenderStats::runs(const std::string& pass) const {
  for (const PassTiming& p : passes)
    if (p.name == pass) return p.runs;
  return 0;
}
int RenderStats::reused(const std::string& pass) const {
  for (const PassTiming& p : passes)
    if (p.name == pass) return p.cached;
  return 0;
}

struct Renderer::Impl {
  GLContext& context;
  Program ao{ao_program()};
  Program shadow{shadow_program()};
  Program lines_scan{lines_scan_program()};
  Program blit{blit_program()};
  Texture dummy = Texture::from_image(Image(1, 1, 4, 0.0f), false);

  /// Programs with variants (passes.h), by ProgramInterface::variant(): each compiled, and
  /// checked against its declaration, the first time a scene needs it.
  std::map<std::string, std::unique_ptr<Program>> variants;
  Program& program(const ProgramInterface& decl) {
    std::unique_ptr<Program>& p = variants[decl.variant()];
    if (!p) {
      const auto t0 = Clock::now();
      p = std::make_unique<Program>(decl);
      stats.programs_compiled += 1;
      stats.compile_ms += ms_since(t0);
    }
    return *p;
  }

  Scene scene;
  Plan plan;
  std::vector<LayerGpu> layers;
  Texture background, environment;
  bool environment_mipped = false;
  double pending_env_mips_ms = -1;  ///< mips built at upload, reported with the next render
  int scene_w = 0, scene_h = 0;
  bool has_scene = false;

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

  int out_w = 0, out_h = 0;
  Texture shadow_depth;  ///< the `lines` gather's marks (which pixels march exactly), shared by the layers
  /// The last scene's textures and targets, until the next render has taken what it can use
  /// (a scene of the same size reuses their memory instead of faulting in new pages).
  TexturePool pool;
  Texture ping, pong;
  Framebuffer fb_ping, fb_pong;
  RenderStats stats;

  // The current light's grid rectangles for rects.vert: two triangles each, corners in texels.
  GLuint rect_vao = 0, rect_vbo = 0;
  int rect_vertices = 0;

  explicit Impl(GLContext& c) : context(c) {
    glGenVertexArrays(1, &rect_vao);
    glGenBuffers(1, &rect_vbo);
    glBindVertexArray(rect_vao);
    glBindBuffer(GL_ARRAY_BUFFER, rect_vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, GLsizei(2 * sizeof(float)), nullptr);
    glBindVertexArray(0);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
  }
  ~Impl() {
    glDeleteBuffers(1, &rect_vbo);
    glDeleteVertexArrays(1, &rect_vao);
  }

  void upload_rects(const LineGrid& G) {
    std::vector<float> v;
    v.reserve(G.rects.size() * 12);
    for (const auto& r : G.rects) {
      const float x0 = float(r[0]), y0 = float(r[1]), x1 = float(r[2]), y1 = float(r[3]);
      v.insert(v.end(), {x0, y0, x1, y0, x1, y1, x0, y0, x1, y1, x0, y1});
    }
    glBindBuffer(GL_ARRAY_BUFFER, rect_vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(v.size() * sizeof(float)), v.data(), GL_STREAM_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, 0);
    rect_vertices = int(v.size() / 2);
  }

  // Draws the grid rectangles with `p` into a viewport of vw x vh texels, x scaled by x_scale.
  void draw_rects(Program& p, float x_scale, int vw, int vh) {
    p.set("u_texel_scale", x_scale, 1.0f);
    p.set("u_viewport", float(vw), float(vh));
    p.draw_triangles(rect_vao, rect_vertices);
  }

  PassTiming& timing(const std::string& name) {
    for (PassTiming& p : stats.passes)
      if (p.name == name) return p;
    stats.passes.push_back({name, 0, 0.0, 0});
    return stats.passes.back();
  }

  template <typename F>
  void timed(const std::string& name, F&& f) {
    const auto t0 = Clock::now();
    const double compile0 = stats.compile_ms;
    f();
    glFinish();
    PassTiming& p = timing(name);
    p.runs += 1;
    p.gpu_ms += ms_since(t0) - (stats.compile_ms - compile0);  // a variant compiled on first use is not the pass's time
    stats.total_runs[name] += 1;
  }
  void reused(const std::string& name) { timing(name).cached += 1; }

  // The mip level at which `t` is sampled for a w x h output; its mip chain is built the first
  // time that level is above 0 (images are uploaded without one). Call outside other timed passes.
  float lod_with_mips(Texture& t, int w, int h) {
    const float lod = lod_for(t.width(), t.height(), w, h);
    if (lod > 0 && !t.mipmapped()) timed("mipmaps", [&] { t.ensure_mipmaps(); });
    return lod;
  }

  // A step inside a pass, timed on its own (finished before and after) when profiling.
  bool profile = false;
  template <typename F>
  void stage(const std::string& name, F&& f) {
    if (!profile) return f();
    glFinish();
    const auto t0 = Clock::now();
    f();
    glFinish();
    for (PassTiming& p : stats.stages)
      if (p.name == name) {
        p.runs += 1;
        p.gpu_ms += ms_since(t0);
        return;
      }
    stats.stages.push_back({name, 1, ms_since(t0), 0});
  }

  // Every texture of the layers and the output targets back to the pool.
  void pool_targets() {
    pool.give(std::move(ping));
    pool.give(std::move(pong));
    pool.give(std::move(shadow_depth));
    for (LayerGpu& g : layers)
      for (Texture* t : {&g.g_aux, &g.g_geo, &g.t_shade, &g.t_ao, &g.t_shadow, &g.t_detail}) pool.give(std::move(*t));
  }

  void ensure_targets(int w, int h) {
    if (w == out_w && h == out_h) return;
    pool_targets();
    ping = pool.target(w, h, GL_RGBA32F, plan.behind_mips);  // translucency blurs through mips of what is behind
    pong = pool.target(w, h, GL_RGBA32F, plan.behind_mips);
    fb_ping = Framebuffer::with({&ping});
    fb_pong = Framebuffer::with({&pong});
    for (LayerGpu& g : layers) {
      g.g_aux = pool.target(w, h, GL_RGBA32F);
      g.g_geo = pool.target(w, h, GL_RGBA32F);
      g.t_shade = pool.target(w, h, GL_RGBA32F);
      g.fb_geometry = Framebuffer::with({&g.g_aux, &g.g_geo});
      g.fb_shade = Framebuffer::with({&g.t_shade});
      g.key_decode = g.key_ao = g.key_shadow = g.key_shade = "";
    }
    out_w = w;
    out_h = h;
  }

  void run_decode(std::size_t i, int w, int h) {
    const Layer& layer = scene.layers[i];
    LayerGpu& g = layers[i];
    const ShapeMapOptions& o = layer.shape_options;
    const int disp = g.displacement ? (layer.displacement_mode == DisplacementMode::Absolute ? 2 : 1) : 0;
    const std::string key = key_of({double(w), double(h), o.quality, o.n2_min, double(o.flip_x), double(o.flip_y),
                                    double(int(o.blue)), double(disp)});
    if (key == g.key_decode) return reused("decode");
    const float lod = lod_with_mips(g.shape, w, h);
    if (g.displacement) lod_with_mips(g.displacement, w, h);
    Program& decode =
        program(decode_program({o.blue == BlueChannel::Thickness ? 0 : o.blue == BlueChannel::NormalZ ? 1 : 2, g.has_alpha, disp}));
    timed("decode", [&] {
      g.fb_geometry.bind();
      decode.set("u_size", float(w), float(h));
      decode.set("u_flip", o.flip_x ? -1.f : 1.f, o.flip_y ? -1.f : 1.f);
      decode.set("u_quality", float(o.quality));
      decode.set("u_n2min", float(o.n2_min));
      decode.set("u_lod", lod);
      decode.texture("t_shape", g.shape.id());
      if (disp != 0) decode.texture("t_displacement", g.displacement.id());
      decode.draw();
    });
    g.key_decode = key;
    g.key_ao = g.key_shadow = g.key_shade = "";
  }

  void run_ao(std::size_t i, int w, int h) {
    const AmbientOcclusion& a = scene.layers[i].ao;
    LayerGpu& g = layers[i];
    const std::string key = g.key_decode + key_of({double(a.radius), a.spacing, double(a.gaussian)});
    if (key == g.key_ao) return reused("ambient_occlusion");
    if (!g.t_ao) {
      g.t_ao = pool.target(w, h, GL_RGBA32F);
      g.fb_ao = Framebuffer::with({&g.t_ao});
    }
    timed("ambient_occlusion", [&] {
      g.fb_ao.bind();
      ao.set("u_radius", a.radius);
      ao.set("u_spacing_px", float(a.spacing * std::max(w, h)));
      ao.set("u_gaussian", a.gaussian ? 1 : 0);
      ao.texture("g_aux", g.g_aux.id());
      ao.draw();
    });
    g.key_ao = key;
    g.key_shade = "";
  }

  // The light arrays and u_light_count, padded to kMaxLights; or, where the program's variant has
  // the count as a constant (K_LIGHTS), arrays of exactly that size.
  void light_uniforms(Program& p, const std::vector<Light>& lights, bool with_falloff, bool count_is_constant = false) {
    const std::size_t slots = count_is_constant ? lights.size() : std::size_t(kMaxLights);
    std::vector<int> types;
    std::vector<float> vecs, falloff;
    for (const Light& l : lights) {
      types.push_back(l.type == LightType::Point ? 0 : 1);
      const glm::dvec3 v = l.type == LightType::Point ? l.position : l.direction;
      vecs.insert(vecs.end(), {float(v.x), float(v.y), float(v.z)});
      falloff.push_back(float(l.falloff_distance));
    }
    while (types.size() < slots) {
      types.push_back(0);
      vecs.insert(vecs.end(), {0.f, 0.f, 1.f});
      falloff.push_back(0.f);
    }
    if (!count_is_constant) p.set("u_light_count", int(lights.size()));
    p.set_array("u_light_type", types);
    p.set_array_vec3("u_light_vec", vecs);
    if (with_falloff) p.set_array("u_light_falloff", falloff);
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

  // Builds light k's grid and marches it (lines.glsl steps 1-4) into grid.result[k].
  void run_line_grid(int k, const LineGrid& G, const Light& light, const Shadow& s, int disp, float n2min,
                     const std::array<double, 4>& box, const LayerGpu& g, const std::string& shell_key) {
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
    Program& lines_sample = program(lines_sample_program(G.kind, disp));
    Program& lines_shell = program(lines_shell_program(mirror));
    Program& lines_pyramid = program(lines_pyramid_program(type));
    Program& lines_march = program(lines_march_program(type));
    const GLuint d = dummy.id();
    auto viewport = [&](const Framebuffer& fb) {
      fb.bind();
      glViewport(0, 0, G.samples, G.lines);
    };
    upload_rects(G);  // every stage draws only the texels the lines use
    auto draw = [&](Program& p) { draw_rects(p, 1.0f, G.samples, G.lines); };
    // Steps 1-3 depend on the light's foot or direction, not on its height or elevation.
    const bool shell_cached = grid.shell_key[k] == shell_key;
    if (shell_cached) stats.line_shells_reused += 1;
    else stats.line_shells_built += 1;
    grid.shell_key[k] = shell_key;
    // 1. samples
    if (!shell_cached) stage("shadow: grid samples", [&] {
      viewport(grid.fb_sample);
      frame(lines_sample, true);
      lines_sample.set("u_s0", float(s.normal_scale));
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
    if (!shell_cached) stage("shadow: scan", [&] {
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
    if (!shell_cached) stage("shadow: shell", [&] {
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
    stage("shadow: pyramid", [&] {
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
        draw_rects(lines_pyramid, 1.0f / float(1 << l), blocks, G.lines);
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
    stage("shadow: grid march", [&] {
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

  void run_shadow(std::size_t i, int w, int h, const std::vector<Light>& lights) {
    const Layer& layer = scene.layers[i];
    const Shadow& s = layer.shadow;
    LayerGpu& g = layers[i];
    const int disp = g.displacement ? (layer.displacement_mode == DisplacementMode::Absolute ? 2 : 1) : 0;
    std::vector<double> v = {double(int(s.method)), s.step, double(s.max_steps), s.normal_scale, s.displacement_scale,
                             s.thickness_scale, s.film, s.gain, s.quantum, double(int(s.back)), s.back_mirror};
    const std::vector<double> lv = light_values(lights);
    v.insert(v.end(), lv.begin(), lv.end());
    const std::string key = g.key_decode + key_of(v);
    if (key == g.key_shadow) return reused("shadow");
    if (!g.t_shadow) {
      if (!shadow_depth) shadow_depth = pool.target(w, h, GL_DEPTH_COMPONENT32F);
      g.t_shadow = pool.target(w, h, GL_RGBA32F);
      g.t_detail = pool.target(w, h, GL_RGBA32F);
      g.fb_shadow = Framebuffer::with({&g.t_shadow, &g.t_detail}, &shadow_depth);
    }
    // One pixel of margin for bilinear footprints and resampling.
    const std::array<double, 4> box = {g.box[0] * w - 1, g.box[1] * h - 1, g.box[2] * w + 1, g.box[3] * h + 1};
    auto params = [&](Program& p, bool constants) {  // constants: disp and the back side are the variant's
      p.set("u_s0", float(s.normal_scale));
      p.set("u_s2", float(s.thickness_scale));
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
    timed("shadow", [&] {
      if (s.method == ShadowMethod::Rays) {
        stage("shadow: rays", [&] {
          g.fb_shadow.bind();
          light_uniforms(shadow, lights, false);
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
      for (std::size_t k = 0; k < lights.size(); ++k) {
        if (grids[k].kind < 0) continue;
        ensure_grid(need_w, need_h, int(k));
        const LineGrid& G = grids[k];
        std::vector<double> kv = {double(i), double(G.kind), double(G.samples), double(G.lines), s.step, s.normal_scale,
                                  s.displacement_scale, s.quantum, double(disp), layer.shape_options.n2_min,
                                  s.thickness_scale, s.film, double(int(s.back)), s.back_mirror};
        for (const auto* arr : {&G.a, &G.b, &G.box}) kv.insert(kv.end(), arr->begin(), arr->end());
        kv.insert(kv.end(), G.chain.begin(), G.chain.end());
        run_line_grid(int(k), G, lights[k], s, disp, float(layer.shape_options.n2_min), box, g, g.key_decode + key_of(kv));
      }
      // The gather, light by light into channel k: interpolation everywhere, marking in the depth
      // buffer where a pixel needs its own march; then those marches, the depth test culling the rest.
      g.fb_shadow.bind();
      const float one[4] = {1, 1, 1, 1}, zero[4] = {0, 0, 0, 0};
      glClearBufferfv(GL_COLOR, 0, one);
      glClearBufferfv(GL_COLOR, 1, zero);
      glEnable(GL_DEPTH_TEST);
      for (std::size_t k = 0; k < lights.size(); ++k) {
        const LineGrid& G = grids[k];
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
        Program* interp = G.kind >= 0 ? &program(shadow_lines_interp_program(type, G.kind)) : nullptr;
        Program& exact = program(shadow_lines_exact_program(type, G.kind, disp, s.back == BackSide::Mirror));
        const GLboolean k0 = k == 0 ? GL_TRUE : GL_FALSE;
        glColorMaski(0, k0, k == 1 ? GL_TRUE : GL_FALSE, k == 2 ? GL_TRUE : GL_FALSE, k == 3 ? GL_TRUE : GL_FALSE);
        glColorMaski(1, k0, k0, k0, k0);
        if (G.kind >= 0) {
          stage("shadow: gather", [&] {
            glDepthFunc(GL_ALWAYS);
            glDepthMask(GL_TRUE);
            frame(*interp);
            interp->draw();
          });
        }
        stage("shadow: exact marches", [&] {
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

  void run_shade(std::size_t i, int w, int h, const std::vector<Light>& lights) {
    const Layer& layer = scene.layers[i];
    LayerGpu& g = layers[i];
    const bool use_ao = layer.ao.enabled, use_shadow = layer.shadow.enabled, use_diffuse = layer_uses_diffuse(layer);
    std::vector<double> v = {double(use_ao), double(use_shadow), double(use_diffuse), layer.ao.gain,
                             double(int(layer.combine.mode)), layer.combine.weight_diffuse, layer.combine.weight_ao,
                             layer.combine.weight_shadow, layer.remap.center, layer.remap.width, double(layer.remap.bands),
                             double(g.axes)};
    const std::vector<double> lv = light_values(lights);
    v.insert(v.end(), lv.begin(), lv.end());
    const std::string key = g.key_decode + (use_ao ? g.key_ao : "") + (use_shadow ? g.key_shadow : "") + key_of(v);
    if (key == g.key_shade) return reused("shade");
    const int combine = int(layer.combine.mode);
    Program& shade = program(shade_program({int(lights.size()), use_diffuse, use_ao, use_shadow, combine}));
    timed("shade", [&] {
      g.fb_shade.bind();
      shade.set("u_axes", g.axes);
      shade.set("u_remap", float(layer.remap.center), float(layer.remap.width), float(layer.remap.bands));
      if (use_diffuse) {
        shade.set("u_size", float(w), float(h));
        light_uniforms(shade, lights, true, true);
        shade.texture("g_aux", g.g_aux.id());
      }
      if (use_ao) {
        shade.set("u_ao_gain", float(layer.ao.gain));
        shade.texture("t_ao", g.t_ao.id());
      }
      if (use_shadow) shade.texture("t_shadow", g.t_shadow.id());
      if (combine != 0 && (use_diffuse || use_ao || use_shadow))
        shade.set("u_weights", float(layer.combine.weight_diffuse), float(layer.combine.weight_ao),
                  float(layer.combine.weight_shadow));
      shade.draw();
    });
    g.key_shade = key;
  }

  void run_composite(std::size_t i, int w, int h, const std::vector<Light>& lights, const Texture& behind,
                     const Framebuffer& target) {
    const Layer& layer = scene.layers[i];
    const float controls_lod = lod_with_mips(layers[i].controls, w, h);
    const LayerGpu& g = layers[i];
    const bool opaque = layer_is_opaque(layer, g.controls_opaque);
    const bool reflect = layer.reflection.enabled && !opaque;
    const bool refract = layer.refraction.enabled && !opaque;
    const Reflection& rf = layer.reflection;
    const Refraction& rr = layer.refraction;
    const Fresnel& fr = layer.fresnel;
    if (refract && rr.translucency > 0) {
      timed("behind_mips", [&] {
        glBindTexture(GL_TEXTURE_2D, behind.id());
        glGenerateMipmap(GL_TEXTURE_2D);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      });
    } else {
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
    Program& composite = program(composite_program(variant));
    timed("composite", [&] {
      target.bind();
      composite.set("u_size", float(w), float(h));
      composite.set("u_axes", g.axes);
      composite.set("u_per_axis", g.per_axis);
      composite.set("u_images", g.images);
      composite.set("u_alpha_global", float(layer.alpha));
      composite.set("u_lod", controls_lod);
      if (reflect || refract) {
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
                      environment_mipped ? float(mip_levels(environment.width(), environment.height())) : 0.0f);
        composite.set("u_env_wrap", wrap_code(rf.wrap));
        composite.texture("t_env", environment.id());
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
      composite.draw();
    });
  }
};

Renderer::Renderer(GLContext& context) : impl_(std::make_unique<Impl>(context)) {}
Renderer::~Renderer() = default;

const RenderStats& Renderer::stats() const { return impl_->stats; }
const Plan& Renderer::plan() const { return impl_->plan; }

void Renderer::set_scene(const Scene& scene, const SceneAssets& assets) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  if (assets.layers.size() != scene.layers.size()) fail(scene.source_path, "scene and its assets disagree on the layer count");
  m.pool.created = m.pool.reused = 0;
  m.pool_targets();  // the new scene reuses what it can of the old one's textures
  for (LayerGpu& g : m.layers)
    for (Texture* t : {&g.shape, &g.displacement, &g.controls, &g.gloss}) m.pool.give(std::move(*t));
  m.pool.give(std::move(m.background));
  m.pool.give(std::move(m.environment));
  m.layers.clear();
  m.out_w = m.out_h = 0;  // targets are made for the new layers at the next render
  for (std::string& k : m.grid.shell_key) k.clear();  // built from the old scene's shapes
  m.plan = plan_render(scene, assets);
  for (std::size_t i = 0; i < scene.layers.size(); ++i) {
    const Layer& layer = scene.layers[i];
    const LayerAssets& la = assets.layers[i];
    LayerGpu g;
    g.shape = m.pool.image(la.shape_encoded, false);  // mip chains: when first needed (lod_with_mips)
    g.has_alpha = la.shape_encoded.channels >= 4;
    if (la.shape.displacement_mode != DisplacementMode::None && !la.shape.displacement.empty()) {
      Image raw = la.shape.displacement;  // back to the file's [0, 1] encoding
      for (float& z : raw.pixels) z = 0.5f * (z + 1.0f);
      g.displacement = m.pool.image(raw, false);
    }
    if (!la.gloss.empty()) g.gloss = m.pool.image(la.gloss, false);
    std::vector<Image> controls;
    for (const Image& c : la.controls) controls.push_back(prepare_colour(c, scene.blend));
    g.controls = m.pool.image_array(controls, false);
    g.images = int(controls.size());
    g.axes = layer.controls.axes;
    g.per_axis = layer.controls.per_axis();
    g.controls_opaque = controls_are_opaque(la);
    const std::array<int, 4> b = domain_bounds(la.shape);
    for (int k = 0; k < 4; ++k) g.box[k] = double(b[std::size_t(k)]) / (k % 2 == 0 ? la.shape.width : la.shape.height);
    if (g.per_axis < 2) fail(scene.source_path, "layers[" + std::to_string(i) + "].controls: not K^axes images");
    m.layers.push_back(std::move(g));
  }
  m.background = m.pool.image(prepare_colour(assets.background, scene.blend), false);
  const auto t_env = Clock::now();
  m.environment = m.pool.image(prepare_colour(assets.environment, scene.blend), m.plan.environment_mips);
  if (m.plan.environment_mips) {
    glFinish();
    m.pending_env_mips_ms = ms_since(t_env);
  }
  m.environment_mipped = m.plan.environment_mips;
  glBindTexture(GL_TEXTURE_2D, m.environment.id());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  m.scene = scene;
  m.scene_w = assets.width;
  m.scene_h = assets.height;
  m.has_scene = true;
  m.stats = RenderStats{};
  if (m.plan.environment_mips) m.stats.total_runs["environment_mips"] += 1;
  m.stats.upload_ms = ms_since(t0);
}

void Renderer::set_parameters(const Scene& scene) {
  Impl& m = *impl_;
  if (!m.has_scene) fail("render", "set_parameters before set_scene");
  if (scene.layers.size() != m.scene.layers.size()) fail(scene.source_path, "set_parameters: the layer count changed; call set_scene");
  for (std::size_t i = 0; i < scene.layers.size(); ++i)
    if (scene.layers[i].controls.images.size() != m.scene.layers[i].controls.images.size() ||
        scene.layers[i].controls.axes != m.scene.layers[i].controls.axes)
      fail(scene.source_path, "set_parameters: layer " + std::to_string(i) + "'s control images changed; call set_scene");
  const bool env_mips = m.plan.environment_mips;
  m.scene = scene;
  // Re-plan from what the uploaded layers know of their control images.
  std::vector<bool> controls_opaque;
  for (const LayerGpu& g : m.layers) controls_opaque.push_back(g.controls_opaque);
  m.plan = plan_render(scene, controls_opaque);
  if (m.plan.environment_mips && !env_mips) {
    glBindTexture(GL_TEXTURE_2D, m.environment.id());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    m.environment_mipped = true;
    m.stats.total_runs["environment_mips"] += 1;
  }
}

Image Renderer::render(const RenderOptions& options) {
  Impl& m = *impl_;
  if (!m.has_scene) fail("render", "no scene set");
  const auto t_start = Clock::now();
  m.stats.passes.clear();
  m.stats.stages.clear();
  m.stats.programs_compiled = 0;
  m.stats.compile_ms = 0;
  m.stats.line_shells_built = m.stats.line_shells_reused = 0;
  m.profile = options.profile;
  if (m.pending_env_mips_ms >= 0) {  // built at upload: reported once, with the first render
    m.stats.passes.push_back({"environment_mips", 1, m.pending_env_mips_ms, 0});
    m.pending_env_mips_ms = -1;
  }
  const int w = options.width > 0 ? options.width : m.scene_w;
  const int h = options.height > 0 ? options.height : m.scene_h;
  const auto t_targets = Clock::now();
  m.ensure_targets(w, h);
  glFinish();
  m.stats.targets_ms = ms_since(t_targets);
  const std::vector<Light>& lights = options.lights ? *options.lights : m.scene.lights;
  if (lights.empty() || int(lights.size()) > kMaxLights)
    fail("render", "1 to " + std::to_string(kMaxLights) + " lights are supported, not " + std::to_string(lights.size()));

  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);

  const float background_lod = m.lod_with_mips(m.background, w, h);
  m.timed("background", [&] {
    m.fb_ping.bind();
    m.blit.set("u_size", float(w), float(h));
    m.blit.set("u_lod", background_lod);
    m.blit.texture("t_source", m.background.id());
    m.blit.draw();
  });
  bool in_ping = true;

  for (std::size_t i = 0; i < m.layers.size(); ++i) {
    const Layer& layer = m.scene.layers[i];
    if (m.layers[i].axes > int(lights.size()))
      fail("render", "layers[" + std::to_string(i) + "] has " + std::to_string(m.layers[i].axes) +
                         " shading axes but only " + std::to_string(lights.size()) + " light(s) are given");
    m.run_decode(i, w, h);
    if (layer.ao.enabled) m.run_ao(i, w, h);
    if (layer.shadow.enabled) m.run_shadow(i, w, h, lights);
    m.run_shade(i, w, h, lights);
    m.run_composite(i, w, h, lights, in_ping ? m.ping : m.pong, in_ping ? m.fb_pong : m.fb_ping);
    in_ping = !in_ping;
  }

  const auto t_read = Clock::now();
  const LayerGpu& last = m.layers.back();
  auto need = [&](const Texture& t, const char* what) -> const Texture& {
    if (!t) fail("--view", std::string(what) + " is not computed for this scene's last layer (enable it in the scene)");
    return t;
  };
  Image out;
  switch (options.view) {
    case View::Shading: out = read_texture(last.t_shade, 4, Encoding::Data); break;
    case View::Normal: {  // (n, T) from g_aux (coverage, n_z, n_x, n_y) and g_geo (G, T or -1, Z)
      const Image aux = read_texture(last.g_aux, 4, Encoding::Data), geo = read_texture(last.g_geo, 4, Encoding::Data);
      out = Image(aux.width, aux.height, 4, 0.0f, Encoding::Data);
      for (std::size_t p = 0; p < out.pixel_count(); ++p) {
        const float* a = &aux.pixels[p * 4];
        float* o = &out.pixels[p * 4];
        o[0] = a[2], o[1] = a[3], o[2] = a[1], o[3] = std::max(geo.pixels[p * 4 + 2], 0.0f);
      }
      break;
    }
    case View::Coverage: out = read_texture(last.g_aux, 1, Encoding::Data); break;
    case View::AmbientOcclusion: out = read_texture(need(last.t_ao, "ambient occlusion"), 1, Encoding::Data); break;
    case View::Shadow: out = read_texture(need(last.t_shadow, "shadow"), 4, Encoding::Data); break;
    case View::Height: out = read_texture(need(last.t_detail, "shadow"), 4, Encoding::Data); break;
    case View::Composite: {
      out = read_texture(in_ping ? m.ping : m.pong, 4, m.scene.blend == BlendSpace::Linear ? Encoding::Linear : Encoding::SRGB);
      for (std::size_t p = 0; p < out.pixel_count(); ++p) {  // premultiplied -> straight alpha
        float* px = &out.pixels[p * 4];
        if (px[3] > 0.0f)
          for (int c = 0; c < 3; ++c) px[c] /= px[3];
      }
      if (out.encoding == Encoding::Linear) convert_encoding(out, Encoding::SRGB);
      break;
    }
  }
  m.stats.readback_ms = ms_since(t_read);
  m.stats.textures_created = m.pool.created;
  m.stats.textures_reused = m.pool.reused;
  m.pool.clear();  // what this scene did not reuse of the last one's
  m.stats.total_ms = ms_since(t_start);
  return out;
}

}  // namespace mock3d::render
