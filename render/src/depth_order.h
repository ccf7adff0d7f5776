#pragma once
// A billboard scene's depth order (composite.frag's K_RANKED): each layer's front depth at each
// pixel (layer_depth.frag), and, read back from it, where each layer takes each depth rank, so
// that the composite of a layer at rank r is drawn only over the tiles where it takes rank r
// (a backdrop behind every card takes rank 0 everywhere, and is composited once, not once for
// each card over it). Light-independent: kept while no layer's decode, plane or shell changes.
#include <array>
#include <string>
#include <vector>

#include "pass_context.h"

namespace mock3d::render {

/// Rectangles of the output (x0, y0, x1, y1; rows as OpenGL numbers them).
using Rects = std::vector<std::array<int, 4>>;

/// Where each of n layers takes each rank: out[i][r] the tiles (kCoverTile pixels square, as
/// rectangles) holding a pixel where layer i covers and has rank r. fronts[i] holds layer i's
/// front depth at each of the w x h pixels (row-major, rows as OpenGL numbers them), < 0 where
/// it does not cover. A layer's rank at a pixel is how many of the other covering layers lie
/// behind its front there, d_j < d_i, ties going by layer order (j < i): composite.frag's rule,
/// on the same float values.
std::vector<std::vector<Rects>> rank_tiles(const std::vector<std::vector<float>>& fronts, int w, int h);

/// What a reflected ray can meet of each layer (composite.frag's march through the cube, K_RANKED
/// with K_REFLECT): (x0, y0, x1, y1, z0, z1), the box in scene units (y up) of the pixels it covers
/// and the depths between its shell's back (less 0.03, the least depth a mirror's ray meets) and
/// its front there; an empty box (x0 > x1) for a layer that covers nothing. fronts and backs as
/// rank_tiles' fronts, S = max(w, h) pixels a unit.
std::vector<std::array<float, 6>> layer_bounds(const std::vector<std::vector<float>>& fronts,
                                               const std::vector<std::vector<float>>& backs, int w, int h);

/// The depth description of the scene's layers and their rank tiles, brought up to date.
class DepthOrderStage {
 public:
  /// Draws the depth description where a layer's decode, plane or shell changed since the last
  /// call (else reuses it, counted as "depth_order" reused) and returns it, tiles included.
  const DepthOrder& update(PassContext& ctx, const std::vector<Layer>& layers, const std::vector<LayerGpu>& gpu, int w, int h);
  /// A new scene: what is kept was made from the old one's layers.
  void forget() { key_.clear(); }

 private:
  Texture depths_;         ///< RG32F array: (front, back) per layer, -1 off it
  std::string key_;        ///< what depths_ and tiles_ were made from
  std::vector<std::vector<Rects>> tiles_;
  std::vector<std::array<float, 6>> bounds_;
  std::vector<std::vector<float>> fronts_, backs_;  ///< read back: each layer's (front, back) at each pixel
  std::vector<float> rg_;
  DepthOrder order_;
};

}  // namespace mock3d::render
