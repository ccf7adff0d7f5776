#include "mock3d/render/renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "mock3d/core/colour.h"
#include "mock3d/core/error.h"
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

struct LayerGpu {
  Texture shape;
  Texture controls;
  int images = 0, axes = 1, per_axis = 2;
  bool has_alpha = false;
};

}  // namespace

struct Renderer::Impl {
  GLContext& context;
  Program decode{decode_program()};
  Program shade{shade_program()};
  Program composite{composite_program()};
  Program blit{blit_program()};

  Scene scene;
  std::vector<LayerGpu> layers;
  Texture background;
  int scene_w = 0, scene_h = 0;
  bool has_scene = false;

  // Render targets at the current output size.
  int out_w = 0, out_h = 0;
  Texture g_normal, g_aux, t_shade, ping, pong;
  Framebuffer fb_geometry, fb_shade, fb_ping, fb_pong;

  RenderStats stats;

  explicit Impl(GLContext& c) : context(c) {}

  void ensure_targets(int w, int h) {
    if (w == out_w && h == out_h) return;
    g_normal = Texture::target(w, h, GL_RGBA32F);
    g_aux = Texture::target(w, h, GL_RGBA32F);
    t_shade = Texture::target(w, h, GL_RGBA32F);
    ping = Texture::target(w, h, GL_RGBA32F);
    pong = Texture::target(w, h, GL_RGBA32F);
    fb_geometry = Framebuffer::with({&g_normal, &g_aux});
    fb_shade = Framebuffer::with({&t_shade});
    fb_ping = Framebuffer::with({&ping});
    fb_pong = Framebuffer::with({&pong});
    out_w = w;
    out_h = h;
  }

  template <typename F>
  void timed(const std::string& name, F&& f) {
    const auto t0 = Clock::now();
    f();
    glFinish();
    const double ms = ms_since(t0);
    for (PassTiming& p : stats.passes)
      if (p.name == name) {
        p.runs += 1;
        p.gpu_ms += ms;
        return;
      }
    stats.passes.push_back({name, 1, ms});
  }
};

Renderer::Renderer(GLContext& context) : impl_(std::make_unique<Impl>(context)) {}
Renderer::~Renderer() = default;

const RenderStats& Renderer::stats() const { return impl_->stats; }

void Renderer::set_scene(const Scene& scene, const SceneAssets& assets) {
  Impl& m = *impl_;
  const auto t0 = Clock::now();
  if (assets.layers.size() != scene.layers.size()) fail(scene.source_path, "scene and its assets disagree on the layer count");
  m.layers.clear();
  for (std::size_t i = 0; i < scene.layers.size(); ++i) {
    const Layer& layer = scene.layers[i];
    const LayerAssets& la = assets.layers[i];
    LayerGpu g;
    g.shape = Texture::from_image(la.shape_encoded, true);
    g.has_alpha = la.shape_encoded.channels >= 4;
    std::vector<Image> controls;
    for (const Image& c : la.controls) controls.push_back(prepare_colour(c, scene.blend));
    g.controls = Texture::array_from_images(controls);
    g.images = int(controls.size());
    g.axes = layer.controls.axes;
    g.per_axis = layer.controls.per_axis();
    if (g.per_axis < 2) fail(scene.source_path, "layers[" + std::to_string(i) + "].controls: not K^axes images");
    m.layers.push_back(std::move(g));
  }
  m.background = Texture::from_image(prepare_colour(assets.background, scene.blend), true);
  m.scene = scene;
  m.scene_w = assets.width;
  m.scene_h = assets.height;
  m.has_scene = true;
  m.stats.upload_ms = ms_since(t0);
}

Image Renderer::render(const RenderOptions& options) {
  Impl& m = *impl_;
  if (!m.has_scene) fail("render", "no scene set");
  const auto t_start = Clock::now();
  for (PassTiming& p : m.stats.passes) p = {p.name, 0, 0.0};
  const int w = options.width > 0 ? options.width : m.scene_w;
  const int h = options.height > 0 ? options.height : m.scene_h;
  m.ensure_targets(w, h);
  const std::vector<Light>& lights = options.lights ? *options.lights : m.scene.lights;
  if (lights.empty() || int(lights.size()) > kMaxLights)
    fail("render", "1 to " + std::to_string(kMaxLights) + " lights are supported, not " + std::to_string(lights.size()));

  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);

  m.timed("background", [&] {
    m.fb_ping.bind();
    m.blit.set("u_size", float(w), float(h));
    m.blit.set("u_lod", lod_for(m.background.width(), m.background.height(), w, h));
    m.blit.texture("t_source", m.background.id());
    m.blit.draw();
  });
  bool in_ping = true;

  std::vector<int> types;
  std::vector<float> vecs, falloff;
  for (const Light& l : lights) {
    types.push_back(l.type == LightType::Point ? 0 : 1);
    const glm::dvec3 v = l.type == LightType::Point ? l.position : l.direction;
    vecs.insert(vecs.end(), {float(v.x), float(v.y), float(v.z)});
    falloff.push_back(float(l.falloff_distance));
  }
  while (types.size() < std::size_t(kMaxLights)) {
    types.push_back(0);
    vecs.insert(vecs.end(), {0.f, 0.f, 1.f});
    falloff.push_back(0.f);
  }

  for (std::size_t i = 0; i < m.layers.size(); ++i) {
    const Layer& layer = m.scene.layers[i];
    const LayerGpu& g = m.layers[i];
    if (g.axes > int(lights.size()))
      fail("render", "layers[" + std::to_string(i) + "] has " + std::to_string(g.axes) + " shading axes but only " +
                         std::to_string(lights.size()) + " light(s) are given");
    m.timed("decode", [&] {
      m.fb_geometry.bind();
      m.decode.set("u_size", float(w), float(h));
      m.decode.set("u_flip", layer.shape_options.flip_x ? -1.f : 1.f, layer.shape_options.flip_y ? -1.f : 1.f);
      m.decode.set("u_quality", float(layer.shape_options.quality));
      m.decode.set("u_n2min", float(layer.shape_options.n2_min));
      m.decode.set("u_blue", layer.shape_options.blue == BlueChannel::Thickness ? 0
                             : layer.shape_options.blue == BlueChannel::NormalZ ? 1 : 2);
      m.decode.set("u_has_alpha", g.has_alpha ? 1 : 0);
      m.decode.set("u_lod", lod_for(g.shape.width(), g.shape.height(), w, h));
      m.decode.texture("t_shape", g.shape.id());
      m.decode.draw();
    });
    m.timed("diffuse", [&] {
      m.fb_shade.bind();
      m.shade.set("u_size", float(w), float(h));
      m.shade.set("u_light_count", int(lights.size()));
      m.shade.set_array("u_light_type", types);
      m.shade.set_array_vec3("u_light_vec", vecs);
      m.shade.set_array("u_light_falloff", falloff);
      m.shade.set("u_axes", g.axes);
      m.shade.set("u_remap", float(layer.remap.center), float(layer.remap.width), float(layer.remap.bands));
      m.shade.texture("g_normal", m.g_normal.id());
      m.shade.draw();
    });
    m.timed("composite", [&] {
      (in_ping ? m.fb_pong : m.fb_ping).bind();
      m.composite.set("u_size", float(w), float(h));
      m.composite.set("u_axes", g.axes);
      m.composite.set("u_per_axis", g.per_axis);
      m.composite.set("u_images", g.images);
      m.composite.set("u_alpha_global", float(layer.alpha));
      m.composite.set("u_lod", lod_for(g.controls.width(), g.controls.height(), w, h));
      m.composite.texture("t_controls", g.controls.id());
      m.composite.texture("t_shade", m.t_shade.id());
      m.composite.texture("g_aux", m.g_aux.id());
      m.composite.texture("t_behind", (in_ping ? m.ping : m.pong).id());
      m.composite.draw();
    });
    in_ping = !in_ping;
  }

  const auto t_read = Clock::now();
  Image out;
  switch (options.view) {
    case View::Shading: out = read_texture(m.t_shade, 4, Encoding::Data); break;
    case View::Normal: out = read_texture(m.g_normal, 4, Encoding::Data); break;
    case View::Coverage: out = read_texture(m.g_aux, 1, Encoding::Data); break;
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
  m.stats.total_ms = ms_since(t_start);
  return out;
}

}  // namespace mock3d::render
