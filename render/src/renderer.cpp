// The renderer: uploads a scene's images, keeps each layer's cached passes, and runs the passes
// the plan lists (plan.h), layer by layer, back to front. Each pass lives in a file of its own
// (pass_decode.cpp, pass_ao.cpp, pass_shadow.cpp, pass_shade.cpp, pass_composite.cpp) behind
// LayerPass (pass_context.h); this file owns the scene, the output targets and the loop.
#include "mock3d/render/renderer.h"

#include "mock3d/render/light_lines.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "mock3d/core/colour.h"
#include "mock3d/core/error.h"
#include "mock3d/core/glsl_math.h"
#include "depth_order.h"
#include "pass_context.h"
#include "passes.h"
#include "texture.h"

namespace mock3d::render {
namespace {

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
  PassContext ctx;
  Program blit{blit_program()};
  /// The layer passes by the plan's names.
  std::vector<std::unique_ptr<LayerPass>> passes;
  LayerPass* pass(const std::string& name) {
    for (auto& p : passes)
      if (name == p->name()) return p.get();
    return nullptr;
  }

  Scene scene;
  Plan plan;
  std::vector<LayerGpu> layers;
  double pending_env_mips_ms = -1;  ///< mips built at upload, reported with the next render
  int scene_w = 0, scene_h = 0;
  bool has_scene = false;

  int out_w = 0, out_h = 0;
  Texture ping, pong;
  Framebuffer fb_ping, fb_pong;
  /// What ping still holds from the last render: the first layer's composite reads the background
  /// there and writes into pong, so with one layer (and no depth order) a light move finds the
  /// background, and its mips, already in ping.
  enum class PingHolds { Nothing, Background, BackgroundMips } ping_holds = PingHolds::Nothing;
  /// Pong, which that composite writes, holds the background off the tiles of this cover
  /// (LayerGpu::cover_serial; 0: nothing known), so over a kept background the next one need not
  /// copy it there again.
  std::uint64_t pong_cover = 0;
  DepthOrderStage depth_order;  ///< a billboard scene's depth description (composite_in_depth_order)
  Texture frame;   ///< the last iteration's picture, for reflections between cards
  Framebuffer fb_frame;

  explicit Impl(GLContext& c) : ctx(c) {
    passes.push_back(make_decode_pass());
    passes.push_back(make_ao_pass());
    passes.push_back(make_shadow_pass());
    passes.push_back(make_cast_shadow_pass());
    passes.push_back(make_shade_pass());
    passes.push_back(make_behind_mips_pass());
    passes.push_back(make_composite_pass());
  }

  // Every texture of the layers and the output targets back to the pool.
  void pool_targets() {
    ping_holds = PingHolds::Nothing;
    pong_cover = 0;
    ctx.pool.give(std::move(ping));
    ctx.pool.give(std::move(pong));
    for (auto& p : passes) p->release_targets(ctx.pool);
    for (LayerGpu& g : layers)
      for (Texture* t : {&g.g_aux, &g.g_geo, &g.t_shade, &g.t_ao, &g.t_shadow, &g.t_detail, &g.t_cast_length, &g.t_cast})
        ctx.pool.give(std::move(*t));
  }

  // Where each layer's maps lie in the output and how its normals turn: a card's projected
  // rectangle and frame, or the whole output and the identity.
  void place_layers() {
    for (std::size_t i = 0; i < layers.size(); ++i) {
      LayerGpu& g = layers[i];
      const LayerPlacement p = layer_placement(scene.layers[i], scene_w, scene_h);
      for (int k = 0; k < 4; ++k) g.map_rect[k] = p.rect[std::size_t(k)];
      g.card_x = p.ex, g.card_y = p.ey, g.card_n = p.en, g.card_c = p.centre;
      g.card = p.card;
      for (int k = 0; k < 4; ++k) g.box[k] = g.map_rect[k % 2] + g.map_box[k] * g.map_rect[2 + k % 2];
      g.cast = plan.has("cast_shadow", int(i));
    }
  }

  // A billboard scene: for each depth rank j, each layer that takes rank j somewhere is
  // composited over the tiles where it does (composite.frag, K_RANKED; depth_order.h), between
  // the ping-pong targets.
  void composite_in_depth_order(int w, int h, const std::vector<Light>& lights, bool& in_ping) {
    const std::size_t n = layers.size();
    if (n > std::size_t(kMaxOrderedLayers))
      fail(scene.source_path, "a billboard scene composites at most " + std::to_string(kMaxOrderedLayers) + " layers in depth order, not " +
                                  std::to_string(n));
    // Each layer's front depth at each pixel, and where each layer takes each rank (the plan's
    // depth_order pass, depth_order.h).
    DepthOrder order = depth_order.update(ctx, scene.layers, layers, w, h);
    LayerPass* composite = pass("composite");
    LayerPass* behind_mips = pass("behind_mips");
    // With reflective cards the composite runs again on its own last picture (SPEC §4,
    // "Billboards"): what a reflected ray meets on another card shows in it, and so on.
    const int iterations = plan.optics_iterations;
    if (iterations > 1 && !frame.matches(w, h, GL_RGBA32F, 0)) {
      frame = Texture::target(w, h, GL_RGBA32F, true);  // with levels: a glossy mirror reads it blurred
      fb_frame = Framebuffer::with({&frame});
    }
    for (int it = 0; it < iterations; ++it) {
      if (it > 0) {
        // The last picture becomes what reflections see; the composite starts again from the background.
        const Framebuffer& last = in_ping ? fb_ping : fb_pong;
        glBindFramebuffer(GL_READ_FRAMEBUFFER, last.id());
        glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fb_frame.id());
        glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        glBindFramebuffer(GL_FRAMEBUFFER, 0);
        frame.build_target_mips();
        draw_background(w, h, fb_ping);
        ping_holds = PingHolds::Nothing;  // the composites below write into ping too
        in_ping = true;
      }
      order.frame = it > 0 ? &frame : nullptr;
      for (int rank = 0; rank < int(n); ++rank)
        for (std::size_t i = 0; i < n; ++i) {
          if ((*order.tiles)[i][std::size_t(rank)].empty()) continue;  // it takes that rank nowhere
          LayerPassInput in{i, scene.layers[i], layers[i], w, h, lights, in_ping ? &ping : &pong, in_ping ? &fb_pong : &fb_ping};
          in.behind_fb = in_ping ? &fb_ping : &fb_pong;
          in.order = &order;
          in.rank = rank;
          if (plan.has("behind_mips", int(i))) behind_mips->run(ctx, in);
          composite->run(ctx, in);
          in_ping = !in_ping;
        }
    }
  }

  void draw_background(int w, int h, const Framebuffer& target) {
    const float background_lod = ctx.lod_with_mips(ctx.background, w, h);
    ctx.timed("background", [&] {
      target.bind();
      blit.set("u_size", float(w), float(h));
      blit.set("u_lod", background_lod);
      blit.texture("t_source", ctx.background.id());
      blit.draw();
    });
  }

  void ensure_targets(int w, int h) {
    if (w == out_w && h == out_h) return;
    pool_targets();
    ping = ctx.pool.target(w, h, GL_RGBA32F, plan.behind_mips);  // translucency blurs through mips of what is behind
    pong = ctx.pool.target(w, h, GL_RGBA32F, plan.behind_mips);
    fb_ping = Framebuffer::with({&ping});
    fb_pong = Framebuffer::with({&pong});
    for (LayerGpu& g : layers) {
      g.g_aux = ctx.pool.target(w, h, GL_RGBA32F);
      g.g_geo = ctx.pool.target(w, h, GL_RGBA32F);
      g.t_shade = ctx.pool.target(w, h, GL_RGBA32F);
      g.fb_geometry = Framebuffer::with({&g.g_aux, &g.g_geo});
      g.fb_shade = Framebuffer::with({&g.t_shade});
      g.key_decode = g.key_ao = g.key_shadow = g.key_shade = g.key_cast = "";
    }
    out_w = w;
    out_h = h;
  }
};

Renderer::Renderer(GLContext& context) {
  shadow_lines_on_cpu(context.is_software());  // a bad MOCK3D_SHADOW_LINES is refused before anything is allocated
  impl_ = std::make_unique<Impl>(context);
}
Renderer::~Renderer() = default;

const RenderStats& Renderer::stats() const { return impl_->ctx.stats; }
const Plan& Renderer::plan() const { return impl_->plan; }

void Renderer::set_scene(const Scene& scene, const SceneAssets& assets) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  if (assets.layers.size() != scene.layers.size()) fail(scene.source_path, "scene and its assets disagree on the layer count");
  m.ctx.pool.created = m.ctx.pool.reused = 0;
  m.pool_targets();  // the new scene reuses what it can of the old one's textures
  for (LayerGpu& g : m.layers)
    for (Texture* t : {&g.shape, &g.displacement, &g.controls, &g.gloss}) m.ctx.pool.give(std::move(*t));
  m.ctx.pool.give(std::move(m.ctx.background));
  m.ctx.pool.give(std::move(m.ctx.environment));
  m.layers.clear();
  m.out_w = m.out_h = 0;  // targets are made for the new layers at the next render
  for (auto& p : m.passes) p->scene_changed();
  m.depth_order.forget();
  m.plan = plan_render(scene, assets);
  for (std::size_t i = 0; i < scene.layers.size(); ++i) {
    const Layer& layer = scene.layers[i];
    const LayerAssets& la = assets.layers[i];
    LayerGpu g;
    g.shape = m.ctx.pool.image(la.shape_encoded, false);  // mip chains: when first needed (lod_with_mips)
    g.has_alpha = la.shape_encoded.channels >= 4;
    if (la.shape.displacement_mode != DisplacementMode::None && !la.shape.displacement.empty()) {
      Image raw = la.shape.displacement;  // back to the file's [0, 1] encoding
      for (float& z : raw.pixels) z = 0.5f * (z + 1.0f);
      g.displacement = m.ctx.pool.image(raw, false);
    }
    if (!la.gloss.empty()) g.gloss = m.ctx.pool.image(la.gloss, false);
    std::vector<Image> controls;
    for (const Image& c : la.controls) controls.push_back(prepare_colour(c, scene.blend));
    g.controls = m.ctx.pool.image_array(controls, false);
    g.images = int(controls.size());
    g.axes = layer.controls.axes;
    g.per_axis = layer.controls.per_axis();
    g.controls_opaque = controls_are_opaque(la);
    const std::array<int, 4> b = domain_bounds(la.shape);
    for (int k = 0; k < 4; ++k) g.map_box[k] = double(b[std::size_t(k)]) / (k % 2 == 0 ? la.shape.width : la.shape.height);
    if (g.per_axis < 2) fail(scene.source_path, "layers[" + std::to_string(i) + "].controls: not K^axes images");
    m.layers.push_back(std::move(g));
  }
  m.ctx.background = m.ctx.pool.image(prepare_colour(assets.background, scene.blend), false);
  const auto t_env = Clock::now();
  m.ctx.environment = m.ctx.pool.image(prepare_colour(assets.environment, scene.blend), m.plan.environment_mips);
  if (m.plan.environment_mips) {
    glFinish();
    m.pending_env_mips_ms = ms_since(t_env);
  }
  m.ctx.environment_mipped = m.plan.environment_mips;
  glBindTexture(GL_TEXTURE_2D, m.ctx.environment.id());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  m.scene = scene;
  m.scene_w = assets.width;
  m.scene_h = assets.height;
  m.place_layers();
  m.has_scene = true;
  m.ctx.stats = RenderStats{};
  if (m.plan.environment_mips) m.ctx.stats.total_runs["environment_mips"] += 1;
  m.ctx.stats.upload_ms = ms_since(t0);
}

void Renderer::set_parameters(const Scene& scene) {
  Impl& m = *impl_;
  if (!m.has_scene) fail("render", "set_parameters before set_scene");
  if (scene.layers.size() != m.scene.layers.size()) fail(scene.source_path, "set_parameters: the layer count changed; call set_scene");
  for (std::size_t i = 0; i < scene.layers.size(); ++i)
    if (scene.layers[i].controls.images.size() != m.scene.layers[i].controls.images.size() ||
        scene.layers[i].controls.axes != m.scene.layers[i].controls.axes)
      fail(scene.source_path, "set_parameters: layer " + std::to_string(i) + "'s control images changed; call set_scene");
  // What the uploads were prepared with: the images premultiplied in the blend space, the
  // domain's box found with the map's blue channel, the displacement attached in its mode.
  if (scene.blend != m.scene.blend) fail(scene.source_path, "set_parameters: the blend space changed; call set_scene");
  for (std::size_t i = 0; i < scene.layers.size(); ++i)
    if (scene.layers[i].shape_options.blue != m.scene.layers[i].shape_options.blue ||
        scene.layers[i].displacement_mode != m.scene.layers[i].displacement_mode)
      fail(scene.source_path, "set_parameters: layer " + std::to_string(i) + "'s map decoding (blue channel or displacement mode) changed; call set_scene");
  check_billboards(scene, m.scene_w, m.scene_h);
  const bool env_mips = m.plan.environment_mips;
  m.scene = scene;
  m.ping_holds = Impl::PingHolds::Nothing;  // the plan may change what is drawn into ping
  // Re-plan from what the uploaded layers know of their control images.
  std::vector<bool> controls_opaque;
  for (const LayerGpu& g : m.layers) controls_opaque.push_back(g.controls_opaque);
  m.plan = plan_render(scene, controls_opaque);
  m.place_layers();
  if (m.plan.environment_mips && !env_mips) {
    glBindTexture(GL_TEXTURE_2D, m.ctx.environment.id());
    glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    m.ctx.environment_mipped = true;
    m.ctx.stats.total_runs["environment_mips"] += 1;
  }
}

Image Renderer::render(const RenderOptions& options) {
  Impl& m = *impl_;
  if (!m.has_scene) fail("render", "no scene set");
  const auto t_start = Clock::now();
  m.ctx.stats.passes.clear();
  m.ctx.stats.stages.clear();
  m.ctx.stats.programs_compiled = 0;
  m.ctx.stats.compile_ms = 0;
  m.ctx.stats.line_shells_built = m.ctx.stats.line_shells_reused = 0;
  m.ctx.profile = options.profile;
  if (m.pending_env_mips_ms >= 0) {  // built at upload: reported once, with the first render
    m.ctx.stats.passes.push_back({"environment_mips", 1, m.pending_env_mips_ms, 0});
    m.pending_env_mips_ms = -1;
  }
  const int w = options.width > 0 ? options.width : m.scene_w;
  const int h = options.height > 0 ? options.height : m.scene_h;
  const auto t_targets = Clock::now();
  m.ensure_targets(w, h);
  glFinish();
  m.ctx.stats.targets_ms = ms_since(t_targets);
  const std::vector<Light>& lights = options.lights ? *options.lights : m.scene.lights;
  if (lights.empty() || int(lights.size()) > kMaxLights)
    fail("render", "1 to " + std::to_string(kMaxLights) + " lights are supported, not " + std::to_string(lights.size()));

  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);

  if (m.ping_holds == Impl::PingHolds::Nothing) {
    m.draw_background(w, h, m.fb_ping);
    m.ping_holds = Impl::PingHolds::Background;
  } else {
    m.ctx.reused("background");
  }
  bool in_ping = true;

  for (std::size_t i = 0; i < m.layers.size(); ++i)
    if (m.layers[i].axes > int(lights.size()))
      fail("render", "layers[" + std::to_string(i) + "] has " + std::to_string(m.layers[i].axes) +
                         " shading axes but only " + std::to_string(lights.size()) + " light(s) are given");
  // The plan's layer passes in its order (back to front; each layer's composite goes over what
  // the layers behind it made, ping-ponging between two targets).
  for (const PlannedPass& planned : m.plan.passes) {
    if (planned.layer < 0) continue;  // the background above; environment mips at upload; the depth order below
    if (m.plan.depth_order && (planned.name == "composite" || planned.name == "behind_mips")) continue;
    LayerPass* pass = m.pass(planned.name);
    if (!pass) fail("render", "the plan names a pass the renderer does not have: " + planned.name);
    const std::size_t i = std::size_t(planned.layer);
    LayerPassInput in{i, m.scene.layers[i], m.layers[i], w, h, lights, in_ping ? &m.ping : &m.pong, in_ping ? &m.fb_pong : &m.fb_ping};
    in.behind_fb = in_ping ? &m.fb_ping : &m.fb_pong;
    in.scene_layers = &m.scene.layers;
    in.gpu_layers = &m.layers;
    in.heights_wanted = options.view == View::Height;
    const bool on_ping = in_ping;  // this pass reads ping (composite: writes pong)
    if (planned.name == "behind_mips" && on_ping && m.ping_holds == Impl::PingHolds::BackgroundMips) {
      m.ping.filter_trilinear();  // the last render built them; the composite may have set other filters
      m.ctx.reused(planned.name);
      continue;
    }
    if (planned.name == "composite" && !on_ping) m.ping_holds = Impl::PingHolds::Nothing;  // it writes into ping
    // The first composite reads the background in ping and writes into pong. (A background drawn
    // again is the same picture: it changes only with set_scene, which starts the targets afresh.)
    const bool over_background = planned.name == "composite" && on_ping && m.ping_holds != Impl::PingHolds::Nothing;
    in.target_holds_behind = over_background && m.layers[i].cover_serial != 0 && m.pong_cover == m.layers[i].cover_serial;
    pass->run(m.ctx, in);
    if (planned.name == "composite" && on_ping) m.pong_cover = over_background ? m.layers[i].cover_serial : 0;
    if (planned.name == "behind_mips" && on_ping && m.ping_holds == Impl::PingHolds::Background)
      m.ping_holds = Impl::PingHolds::BackgroundMips;
    if (planned.name == "composite") in_ping = !in_ping;
  }
  if (m.plan.depth_order) {
    m.ping_holds = Impl::PingHolds::Nothing;
    m.pong_cover = 0;
    m.composite_in_depth_order(w, h, lights, in_ping);
  }

  const auto t_read = Clock::now();
  // One layer's pass view (not the composite): where the layer lacks the pass, AO 0, c_S 1, heights 0.
  // What the plan computes for layer i now (a pass turned off by set_parameters leaves its last
  // targets behind, which must not show).
  auto planned_ao = [&](std::size_t i) { return m.plan.has("ambient_occlusion", int(i)) && bool(m.layers[i].t_ao); };
  auto planned_shadow = [&](std::size_t i) { return m.plan.has("shadow", int(i)) && bool(m.layers[i].t_shadow); };
  auto layer_view = [&](std::size_t i) -> Image {
    const LayerGpu& g = m.layers[i];
    switch (options.view) {
      case View::Shading: {  // computed only where the layer covers (pass_shade.cpp): 0 off it
        Image o = read_texture(g.t_shade, 4, Encoding::Data);
        const Image cov = read_texture(g.g_aux, 1, Encoding::Data);
        for (std::size_t p = 0; p < cov.pixel_count(); ++p)
          if (!(cov.pixels[p] > 0.0f)) std::fill_n(o.pixels.begin() + std::ptrdiff_t(p * 4), 4, 0.0f);
        return o;
      }
      case View::Normal: {  // (n, T) from g_aux (coverage, n_z, n_x, n_y) and g_geo (G, T or -1, Z)
        const Image aux = read_texture(g.g_aux, 4, Encoding::Data), geo = read_texture(g.g_geo, 4, Encoding::Data);
        Image o(aux.width, aux.height, 4, 0.0f, Encoding::Data);
        for (std::size_t p = 0; p < o.pixel_count(); ++p) {
          const float* x = &aux.pixels[p * 4];
          float* y = &o.pixels[p * 4];
          y[0] = x[2], y[1] = x[3], y[2] = x[1], y[3] = std::max(geo.pixels[p * 4 + 2], 0.0f);
        }
        return o;
      }
      case View::Coverage: return read_texture(g.g_aux, 1, Encoding::Data);
      case View::AmbientOcclusion: return planned_ao(i) ? read_texture(g.t_ao, 1, Encoding::Data) : Image(w, h, 1, 0.0f, Encoding::Data);
      case View::Shadow:  // with the shadows other layers cast onto it, where the plan casts them
        if (!planned_shadow(i)) return Image(w, h, 4, 1.0f, Encoding::Data);
        return g.cast && g.t_cast ? read_texture(g.t_cast, 4, Encoding::Data) : read_texture(g.t_shadow, 4, Encoding::Data);
      case View::Height:
        return planned_shadow(i) && g.t_detail ? read_texture(g.t_detail, 4, Encoding::Data) : Image(w, h, 4, 0.0f, Encoding::Data);
      case View::Composite: break;
    }
    return Image();
  };
  auto check_computed = [&](const std::vector<std::size_t>& of) {
    auto has = [&](std::size_t i) {
      return options.view == View::AmbientOcclusion ? planned_ao(i)
             : options.view == View::Shadow || options.view == View::Height ? planned_shadow(i) : true;
    };
    if (std::none_of(of.begin(), of.end(), has))
      fail("--view", std::string(options.view == View::AmbientOcclusion ? "ambient occlusion" : "shadow") +
                         " is not computed for this scene's " + (of.size() > 1 ? "layers" : "last layer") + " (enable it in the scene)");
  };
  Image out;
  if (options.view != View::Composite && m.plan.depth_order) {
    // At each pixel the front-most layer covering it (nearest depth; ties: the later layer).
    std::vector<std::size_t> all;
    for (std::size_t i = 0; i < m.layers.size(); ++i) all.push_back(i);
    check_computed(all);
    const float none = options.view == View::Shadow ? 1.0f : 0.0f;  // where no layer covers
    std::vector<double> best(std::size_t(w) * std::size_t(h), -1e300);
    for (std::size_t i = 0; i < m.layers.size(); ++i) {
      const Image v = layer_view(i);
      const Image cov = read_texture(m.layers[i].g_aux, 1, Encoding::Data);
      const Image geo = read_texture(m.layers[i].g_geo, 4, Encoding::Data);
      const int disp = displacement_code(m.scene.layers[i], bool(m.layers[i].displacement));
      if (out.empty()) out = Image(w, h, v.channels, none, Encoding::Data);
      const Layer& l = m.scene.layers[i];
      const LayerGpu& g = m.layers[i];
      const double So = std::max(w, h);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const std::size_t p = std::size_t(y) * std::size_t(w) + std::size_t(x);
          if (cov.pixels[p] <= 0.0f) continue;
          // The front surface's depth, as the depth order ranks it (layer_depth.frag).
          const double plane = glsl::card_depth(glsl::vec2((x + 0.5) / So, (h - y - 0.5) / So), g.card_c, g.card_n);
          const double d = glsl::layer_front(plane, double(geo.pixels[p * 4 + 3]), disp, l.shadow.displacement_scale);
          if (d < best[p]) continue;  // equal: the later layer is in front
          best[p] = d;
          for (int c = 0; c < v.channels; ++c) out.pixels[p * std::size_t(v.channels) + std::size_t(c)] = v.pixels[p * std::size_t(v.channels) + std::size_t(c)];
        }
    }
  }
  if (options.view != View::Composite && out.empty()) {
    check_computed({m.layers.size() - 1});
    out = layer_view(m.layers.size() - 1);
  }
  switch (options.view) {
    default: break;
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
  m.ctx.stats.readback_ms = ms_since(t_read);
  m.ctx.stats.textures_created = m.ctx.pool.created;
  m.ctx.stats.textures_reused = m.ctx.pool.reused;
  m.ctx.pool.clear();  // what this scene did not reuse of the last one's
  m.ctx.stats.total_ms = ms_since(t_start);
  return out;
}

}  // namespace mock3d::render
