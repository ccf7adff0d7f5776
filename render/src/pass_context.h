#pragma once
// What the renderer's passes share (renderer.cpp runs them, one file per pass or family):
// - PassContext: the GL context, the program variants compiled so far, the texture pool, the
//   scene-wide textures, and the timing that becomes RenderStats;
// - LayerGpu: one layer's uploaded maps and its cached pass targets, each with the key of what it
//   was computed from (equal keys mean equal results, so a pass whose key is unchanged is skipped);
// - LayerPass: the interface the render loop calls for each pass the plan lists for a layer.
#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mock3d/core/scene.h"
#include "mock3d/render/context.h"
#include "mock3d/render/renderer.h"
#include "passes.h"
#include "texture.h"

namespace mock3d::render {

using Clock = std::chrono::steady_clock;
inline double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

/// A cache key: every parameter a pass reads, printed at full precision.
std::string key_of(const std::vector<double>& values);
/// The lights as key values (type, position or direction, falloff).
std::vector<double> light_values(const std::vector<Light>& lights);
/// The mip level that maps a src-texel image onto dst output pixels: 0 when magnifying, so a map
/// rendered at its own size is sampled exactly at its texels.
float lod_for(int src_w, int src_h, int dst_w, int dst_h);
/// 0 clamp, 1 mirror, 2 repeat (optics.glsl's wrap codes).
int wrap_code(Wrap w);
/// floor(log2(max(w, h))): the last mip level of a w x h texture.
int mip_levels(int w, int h);
/// The displacement mode as the shaders' K_DISP / u_disp_mode: 0 none (or no map), 1 relative, 2 absolute.
int displacement_code(const Layer& layer, bool has_map);

/// The side of the tiles in which the decode records where a layer covers the output (LayerGpu::cover).
inline constexpr int kCoverTile = 8;
/// The marked tiles (tiles[j tw + i] > 0, tile (i, j) of kCoverTile pixels) as rectangles of a
/// w x h output (x0, y0, x1, y1, clipped to it): each row's runs of marked tiles, a run grown over
/// the rows below while they have the same run.
std::vector<std::array<int, 4>> cover_rects(const std::vector<float>& tiles, int tw, int th, int w, int h);
/// Whether the rectangles (x0, y0, x1, y1; not overlapping) cover less than 9/10 of a w x h
/// output: then a pass drawn over the tiles a layer covers draws those rectangles, not the whole
/// output (on a software device a shader pays for every pixel it is drawn over).
bool covers_part(const std::vector<std::array<int, 4>>& rects, int w, int h);

struct LayerGpu {
  Texture shape, displacement, controls, gloss;
  int images = 0, axes = 1, per_axis = 2;
  bool has_alpha = false;
  bool controls_opaque = false;  ///< every control image has alpha 1 (the layer's alpha decides the rest)
  double map_box[4] = {0, 0, 1, 1};  ///< the domain's bounding box as fractions of the map (u0, v0, u1, v1)
  double box[4] = {0, 0, 1, 1};      ///< the same as fractions of the output (through map_rect)
  /// Where the maps lie, as fractions of the output (x0, y0, width, height; y down): the whole
  /// output for a simple layer, the card's projected rectangle in a billboard scene.
  double map_rect[4] = {0, 0, 1, 1};
  /// The card's frame (Billboard::frame): the identity for a simple layer; and a point of its
  /// plane (LayerPlacement::centre), so that card_depth(p, card_c, card_n) is its depth at p.
  glm::dvec3 card_x{1, 0, 0}, card_y{0, 1, 0}, card_n{0, 0, 1}, card_c{0.5, 0.5, 0.0};
  bool card = false;
  /// The maps' rectangle in pixels of a w x h output (u_map_rect).
  std::array<float, 4> map_rect_px(int w, int h) const {
    return {float(map_rect[0] * w), float(map_rect[1] * h), float(map_rect[2] * w), float(map_rect[3] * h)};
  }
  // Cached passes at the current output size, with the key they were computed for.
  Texture g_aux, g_geo, t_ao, t_shadow, t_detail, t_shade;  // g_aux (coverage, n_z, n_x, n_y), g_geo (decode.frag)
  Framebuffer fb_geometry, fb_ao, fb_shadow, fb_shade;
  std::string key_decode, key_ao, key_shadow, key_shade;
  /// The tiles of the output (kCoverTile pixels square) where the decoded layer has coverage,
  /// merged into rectangles (x0, y0, x1, y1) of output pixels, rows as OpenGL numbers them: off
  /// them the composite is what is behind the layer, so it shades only them (pass_decode.cpp
  /// finds them, pass_composite.cpp draws them).
  std::vector<std::array<int, 4>> cover;
  std::uint64_t cover_serial = 0;  ///< which finding of the cover it is (unique in the process; 0 none)
  /// A billboard scene: the ray lengths inside other layers and c_S with them (pass_cast.cpp);
  /// the shade pass reads t_cast instead of t_shadow when it is there.
  bool cast = false;  ///< the plan casts other layers' shadows onto this one
  Texture t_cast_length, t_cast;
  Framebuffer fb_cast_length, fb_cast;
  std::string key_cast;
};

struct PassContext {
  explicit PassContext(GLContext& c) : context(c) {}

  GLContext& context;
  TexturePool pool;  ///< the last scene's textures, until the next render has taken what it can use
  Texture dummy = Texture::from_image(Image(1, 1, 4, 0.0f), false);
  Texture background, environment;
  bool environment_mipped = false;
  RenderStats stats;
  bool profile = false;  ///< time the steps inside passes (stage())

  /// A program variant (passes.h), compiled and checked against its declaration the first time a
  /// scene needs it; the compile time goes to stats.compile_ms, not to the pass.
  Program& program(const ProgramInterface& decl);
  /// Runs `f` as the pass `name`: finished (glFinish) and timed into stats.
  template <typename F>
  void timed(const std::string& name, F&& f) {
    const auto t0 = Clock::now();
    const double compile0 = stats.compile_ms;
    f();
    glFinish();
    PassTiming& p = timing(name);
    p.runs += 1;
    p.gpu_ms += ms_since(t0) - (stats.compile_ms - compile0);
    stats.total_runs[name] += 1;
  }
  /// A step inside a pass, timed on its own (finished before and after) when profiling.
  template <typename F>
  void stage(const std::string& name, F&& f) {
    if (!profile) return f();
    glFinish();
    const auto t0 = Clock::now();
    f();
    glFinish();
    add_stage(name, ms_since(t0));
  }
  /// The pass `name` was served by its cache.
  void reused(const std::string& name) { timing(name).cached += 1; }
  /// The mip level at which `t` is sampled for a w x h output; its mip chain is built (and timed
  /// as "mipmaps") the first time that level is above 0. Call outside other timed passes.
  float lod_with_mips(Texture& t, int w, int h);
  /// The light arrays and u_light_count, padded to kMaxLights; or, where the program's variant has
  /// the count as a constant (K_LIGHTS), arrays of exactly that size.
  static void light_uniforms(Program& p, const std::vector<Light>& lights, bool with_falloff, bool count_is_constant = false);

 private:
  PassTiming& timing(const std::string& name);
  void add_stage(const std::string& name, double ms);
  std::map<std::string, std::unique_ptr<Program>> variants_;
};

/// A billboard scene's depth description for compositing in depth order (composite.frag's
/// K_RANKED): a target array with each layer's front depth at each pixel, -1 where it does not
/// cover (layer_depth.frag).
struct DepthOrder {
  int count = 0;
  const Texture* depths = nullptr;
  /// (*tiles)[i][r]: the tiles where layer i takes rank r (depth_order.h rank_tiles); the
  /// composite of layer i at rank r is drawn there only, and not at all where there are none.
  const std::vector<std::vector<std::vector<std::array<int, 4>>>>* tiles = nullptr;
  /// (*bounds)[i]: what a reflected ray can meet of layer i (depth_order.h layer_bounds).
  const std::vector<std::array<float, 6>>* bounds = nullptr;
  /// From the second iteration of a scene with reflective cards: the last picture, which
  /// reflected rays that meet another layer show (composite.frag).
  const Texture* frame = nullptr;
};

/// What a layer pass reads and writes for layer `index`.
struct LayerPassInput {
  std::size_t index = 0;
  const Layer& layer;
  LayerGpu& gpu;
  int w = 0, h = 0;  ///< the output size
  const std::vector<Light>& lights;
  const Texture* behind = nullptr;       ///< composite, behind_mips: what is behind the layer
  const Framebuffer* target = nullptr;   ///< composite: where the layer goes over `behind`
  const Framebuffer* behind_fb = nullptr;  ///< composite: `behind` attached (copied off the tiles the layer covers)
  /// composite: off the layer's cover the target already holds `behind` (the last render's
  /// composite of this layer, over the same background), so it is not copied again.
  bool target_holds_behind = false;
  const DepthOrder* order = nullptr;     ///< composite in a billboard scene: draw only at depth rank `rank`
  int rank = -1;
  /// shadow: the render shows the height view, whose heights (t_detail) a shortcut that finds
  /// c_S without marching would leave out.
  bool heights_wanted = false;
  /// Every layer of the scene (the passes between layers read the others).
  const std::vector<Layer>* scene_layers = nullptr;
  std::vector<LayerGpu>* gpu_layers = nullptr;
};

/// One kind of pass the plan lists per layer (plan.h: "decode", "ambient_occlusion", "shadow",
/// "shade", "behind_mips", "composite"). Each decides from its key whether its cached result
/// still holds.
class LayerPass {
 public:
  virtual ~LayerPass() = default;
  virtual const char* name() const = 0;
  virtual void run(PassContext& ctx, const LayerPassInput& in) = 0;
  /// A new scene: forget anything built from the old one's layers.
  virtual void scene_changed() {}
  /// The output size or scene changes: give pass-owned targets back to the pool.
  virtual void release_targets(TexturePool&) {}
};

std::unique_ptr<LayerPass> make_decode_pass();      // pass_decode.cpp
std::unique_ptr<LayerPass> make_ao_pass();          // pass_ao.cpp
std::unique_ptr<LayerPass> make_shadow_pass();      // pass_shadow.cpp
std::unique_ptr<LayerPass> make_cast_shadow_pass(); // pass_cast.cpp
std::unique_ptr<LayerPass> make_shade_pass();       // pass_shade.cpp
std::unique_ptr<LayerPass> make_behind_mips_pass(); // pass_composite.cpp
std::unique_ptr<LayerPass> make_composite_pass();   // pass_composite.cpp

}  // namespace mock3d::render
