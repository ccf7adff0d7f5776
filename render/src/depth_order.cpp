#include "depth_order.h"

#include <algorithm>

#include "mock3d/core/error.h"

namespace mock3d::render {

std::vector<std::vector<Rects>> rank_tiles(const std::vector<std::vector<float>>& fronts, int w, int h) {
  const std::size_t n = fronts.size();
  for (const auto& f : fronts)
    if (f.size() != std::size_t(w) * std::size_t(h)) fail("depth order", "a layer's depths are not " + std::to_string(w) + "x" + std::to_string(h));
  constexpr int T = kCoverTile;
  const int tw = (w + T - 1) / T, th = (h + T - 1) / T;
  // marks[i][r][tile] > 0: layer i takes rank r somewhere in the tile
  std::vector<std::vector<std::vector<float>>> marks(n, std::vector<std::vector<float>>(n));
  std::vector<std::size_t> covering;
  covering.reserve(n);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t p = std::size_t(y) * std::size_t(w) + std::size_t(x);
      covering.clear();
      for (std::size_t i = 0; i < n; ++i)
        if (fronts[i][p] >= 0.0f) covering.push_back(i);
      for (const std::size_t i : covering) {
        const float mine = fronts[i][p];
        std::size_t rank = 0;
        for (const std::size_t j : covering) {
          const float d = fronts[j][p];
          if (j != i && (d < mine || (d == mine && j < i))) ++rank;
        }
        std::vector<float>& m = marks[i][rank];
        if (m.empty()) m.assign(std::size_t(tw) * std::size_t(th), 0.0f);
        m[std::size_t(y / T) * std::size_t(tw) + std::size_t(x / T)] = 1.0f;
      }
    }
  std::vector<std::vector<Rects>> out(n, std::vector<Rects>(n));
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t r = 0; r < n; ++r)
      if (!marks[i][r].empty()) out[i][r] = cover_rects(marks[i][r], tw, th, w, h);
  return out;
}

std::vector<std::array<float, 6>> layer_bounds(const std::vector<std::vector<float>>& fronts,
                                               const std::vector<std::vector<float>>& backs, int w, int h) {
  if (fronts.size() != backs.size()) fail("depth order", "fronts and backs of different layer counts");
  const float S = float(std::max(w, h));
  std::vector<std::array<float, 6>> out;
  for (std::size_t i = 0; i < fronts.size(); ++i) {
    const std::vector<float>& f = fronts[i];
    const std::vector<float>& b = backs[i];
    if (f.size() != std::size_t(w) * std::size_t(h) || b.size() != f.size())
      fail("depth order", "a layer's depths are not " + std::to_string(w) + "x" + std::to_string(h));
    int x0 = w, y0 = h, x1 = -1, y1 = -1;
    float z0 = 1.0e30f, z1 = -1.0e30f;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t p = std::size_t(y) * std::size_t(w) + std::size_t(x);
        if (!(f[p] >= 0.0f)) continue;
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        z0 = std::min(z0, std::min(b[p], f[p] - 0.03f));  // composite.frag's test, in the same floats
        z1 = std::max(z1, f[p]);
      }
    if (x1 < 0) {
      out.push_back({1.0f, 1.0f, 0.0f, 0.0f, 1.0f, 0.0f});
      continue;
    }
    // Pixel rows from the top: row v spans scene y in [(h - v - 1) / S, (h - v) / S].
    out.push_back({float(x0) / S, float(h - y1 - 1) / S, float(x1 + 1) / S, float(h - y0) / S, z0, z1});
  }
  return out;
}

const DepthOrder& DepthOrderStage::update(PassContext& ctx, const std::vector<Layer>& layers, const std::vector<LayerGpu>& gpu,
                                          int w, int h) {
  const std::size_t n = gpu.size();
  // The key: each layer's decode (its cover's serial is new with every decode), plane and shell.
  std::vector<double> v = {double(w), double(h), double(n)};
  for (std::size_t i = 0; i < n; ++i) {
    const LayerGpu& g = gpu[i];
    const Layer& l = layers[i];
    v.insert(v.end(), {double(g.cover_serial), g.card_c.x, g.card_c.y, g.card_c.z, g.card_n.x, g.card_n.y, g.card_n.z,
                       double(displacement_code(l, bool(g.displacement))), l.shadow.displacement_scale, l.shadow.thickness_scale});
  }
  const std::string key = key_of(v);
  if (!depths_.matches(w, h, GL_RG32F, int(n))) {
    depths_ = Texture::target_array(w, h, int(n), GL_RG32F);
    key_.clear();
  }
  order_.count = int(n);
  order_.depths = &depths_;
  order_.tiles = &tiles_;
  order_.bounds = &bounds_;
  order_.frame = nullptr;
  if (key == key_) {
    ctx.reused("depth_order");
    return order_;
  }
  Program& depth = ctx.program(layer_depth_program());
  ctx.timed("depth_order", [&] {
    // The buffers are kept between updates: a card dragged in the studio redoes this every
    // frame, and new memory costs a page fault per 4 KiB at its first touch.
    const std::size_t pixels = std::size_t(w) * std::size_t(h);
    fronts_.resize(n), backs_.resize(n);
    for (std::size_t i = 0; i < n; ++i) fronts_[i].resize(pixels), backs_[i].resize(pixels);
    rg_.resize(pixels * 2);
    for (std::size_t i = 0; i < n; ++i) {
      const Layer& l = layers[i];
      const glm::dvec3 c = gpu[i].card_c, nn = gpu[i].card_n;
      Framebuffer fb = Framebuffer::with_layer(depths_, int(i));
      fb.bind();
      depth.set("u_size", float(w), float(h));
      depth.set("u_centre", float(c.x), float(c.y), float(c.z));
      depth.set("u_normal", float(nn.x), float(nn.y), float(nn.z));
      depth.set("u_disp", displacement_code(l, bool(gpu[i].displacement)));
      depth.set("u_s1", float(l.shadow.displacement_scale));
      depth.set("u_s2", float(l.shadow.thickness_scale));
      depth.texture("g_aux", gpu[i].g_aux.id());
      depth.texture("g_geo", gpu[i].g_geo.id());
      depth.draw();
      glPixelStorei(GL_PACK_ALIGNMENT, 4);
      glReadPixels(0, 0, w, h, GL_RG, GL_FLOAT, rg_.data());
      for (std::size_t p = 0; p < pixels; ++p) fronts_[i][p] = rg_[p * 2], backs_[i][p] = rg_[p * 2 + 1];
    }
    check_gl("reading back the layers' depths");
    tiles_ = rank_tiles(fronts_, w, h);
    bounds_ = layer_bounds(fronts_, backs_, w, h);
  });
  key_ = key;
  return order_;
}

}  // namespace mock3d::render
