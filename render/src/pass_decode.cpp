// The decode pass: the layer's shape map (and displacement) sampled at each output pixel and
// decoded into the geometry every later pass reads (decode.frag; the rule is shape.glsl's
// decode_sample). Light-independent: cached until the map, its options or the size change. With
// it, the tiles of the output the layer covers (cover_tiles.frag, LayerGpu::cover), which the
// composite draws.
#include <algorithm>
#include <atomic>

#include "pass_context.h"

namespace mock3d::render {
namespace {

class DecodePass final : public LayerPass {
 public:
  const char* name() const override { return "decode"; }

  void release_targets(TexturePool& pool) override {
    fb_tiles = Framebuffer();
    pool.give(std::move(tiles));
  }

  // LayerGpu::cover of the layer just decoded into g.g_aux: its covered tiles, found on the
  // device and read back (a texel per tile).
  void find_cover(PassContext& ctx, LayerGpu& g, int w, int h) {
    const int tw = (w + kCoverTile - 1) / kCoverTile, th = (h + kCoverTile - 1) / kCoverTile;
    if (!tiles.matches(tw, th, GL_R32F, 0)) {
      release_targets(ctx.pool);
      tiles = ctx.pool.target(tw, th, GL_R32F);
      fb_tiles = Framebuffer::with({&tiles});
    }
    Program& cover = ctx.program(cover_tiles_program());
    fb_tiles.bind();
    cover.set("u_tile", kCoverTile);
    cover.texture("g_aux", g.g_aux.id());
    cover.draw();
    std::vector<float> t(std::size_t(tw) * std::size_t(th));
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, tw, th, GL_RED, GL_FLOAT, t.data());
    check_gl("reading back the tiles a layer covers");
    g.cover = cover_rects(t, tw, th, w, h);
    static std::atomic<std::uint64_t> findings{0};
    g.cover_serial = ++findings;
  }

  void run(PassContext& ctx, const LayerPassInput& in) override {
    const ShapeMapOptions& o = in.layer.shape_options;
    LayerGpu& g = in.gpu;
    const int disp = displacement_code(in.layer, bool(g.displacement));
    const int blue = o.blue == BlueChannel::Thickness ? 0 : o.blue == BlueChannel::NormalZ ? 1 : 2;
    const std::string key = key_of({double(in.w), double(in.h), o.quality, o.n2_min, double(o.flip_x), double(o.flip_y),
                                    double(blue), double(disp), g.map_rect[0], g.map_rect[1], g.map_rect[2], g.map_rect[3],
                                    g.card_n.x, g.card_n.y, g.card_n.z});
    if (key == g.key_decode) return ctx.reused(name());
    const std::array<float, 4> rect = g.map_rect_px(in.w, in.h);
    const int rw = std::max(1, int(rect[2])), rh = std::max(1, int(rect[3]));  // the maps' footprint in pixels
    const float lod = ctx.lod_with_mips(g.shape, rw, rh);
    if (g.displacement) ctx.lod_with_mips(g.displacement, rw, rh);
    Program& decode = ctx.program(decode_program({blue, g.has_alpha, disp}));
    ctx.timed(name(), [&] {
      g.fb_geometry.bind();
      decode.set("u_map_rect", rect[0], rect[1], rect[2], rect[3]);
      decode.set("u_card_x", float(g.card_x.x), float(g.card_x.y), float(g.card_x.z));
      decode.set("u_card_y", float(g.card_y.x), float(g.card_y.y), float(g.card_y.z));
      decode.set("u_card_n", float(g.card_n.x), float(g.card_n.y), float(g.card_n.z));
      decode.set("u_flip", o.flip_x ? -1.f : 1.f, o.flip_y ? -1.f : 1.f);
      decode.set("u_quality", float(o.quality));
      decode.set("u_n2min", float(o.n2_min));
      decode.set("u_lod", lod);
      decode.texture("t_shape", g.shape.id());
      if (disp != 0) decode.texture("t_displacement", g.displacement.id());
      decode.draw();
      find_cover(ctx, g, in.w, in.h);
    });
    g.key_decode = key;
    g.key_ao = g.key_shadow = g.key_shade = "";  // everything after it reads the geometry
  }

 private:
  Texture tiles;  ///< find_cover's, a texel per tile
  Framebuffer fb_tiles;
};

}  // namespace

std::unique_ptr<LayerPass> make_decode_pass() { return std::make_unique<DecodePass>(); }

}  // namespace mock3d::render
