#pragma once
// Laplace's equation with curve constraints on a box of the pixel grid (internal header): the
// linear problems a sketch is solved with (sketch.h, docs/sketch-format.md "How a sketch is
// solved").
//
// The unknowns u (1 to 4 channels) live at the centres of the domain's pixels. Energy
//   E(u) = sum over uncut edges a -> b of the domain   (u_b - u_a - j_ab)^2
//        + sum over links of pixel a to a value g at distance t (pixels)   (u_a - g)^2 / t
// j is a jump a crease asks for across the edge (0 elsewhere). A curve crossing an edge cuts it
// and links each pixel to its own side's value at the crossing, at its true distance t (or
// 1 - t): the symmetric second-order treatment of a Dirichlet boundary between grid points of
// Gibou, Fedkiw, Cheng and Kang (2002), exact for linear fields, so curves land to sub-pixel
// accuracy. A pixel whose centre lies within kPinDistance of a crossing takes the value
// outright (pinned). Edges to pixels outside the domain carry nothing: Neumann. The normal
// equations are an M-matrix system: the maximum principle holds, every value lies within the
// range of the constraints.
//
// The bi-harmonic variant (Interpolation::Biharmonic) pins the pixel next to every crossing on
// each constrained side instead, and minimises the squared graph Laplacian of u over every pixel
// of the domain, pinned ones included (the discrete thin-plate energy with natural boundary
// conditions): values pass smoothly through interior curves instead of forming a ridge on them.
//
// A piece of the domain that no constraint reaches takes `fallback` (its mean is set to it).
#include <array>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "large_buffer.h"
#include "sketch_raster.h"

namespace mock3d::modeling::detail {

constexpr double kPinDistance = 1e-3;  ///< pixels: a crossing this close to a centre pins it
constexpr int kMaxChannels = 4;

/// A problem on a box of the canvas, padded by one pixel on every side (stride w + 2, zero
/// weights in the pad), index i = (v - v0 + 1) * stride + (u - u0 + 1).
struct DiffusionProblem {
  PixelBox box;
  int w = 0, h = 0, stride = 0, channels = 1;
  Buffer<std::uint8_t> domain;  ///< 1 in the domain (pinned pixels included)
  Buffer<std::uint8_t> pinned;  ///< 1 where the value is fixed
  Vec wx, wy;                   ///< 1 for an uncut east / south edge with both pixels in the domain
  std::vector<Vec> pin_value;   ///< per channel
  std::vector<Vec> jx, jy;      ///< per channel jump targets on east / south edges (empty: none)
  Vec link_weight;              ///< sum of 1/t over the pixel's links
  std::vector<Vec> link_value;  ///< per channel: sum of g/t
  double fallback[kMaxChannels] = {0, 0, 0, 0};
  bool biharmonic = false;
  std::size_t unknowns = 0;
  std::uint64_t key = 0;         ///< fingerprint of everything the solution depends on
  std::uint64_t domain_key = 0;  ///< of the box and domain only: a solution of an equal one is a warm start

  std::size_t size() const { return std::size_t(stride) * std::size_t(h + 2); }
  std::size_t index(int u, int v) const {
    return std::size_t(v - box.v0 + 1) * std::size_t(stride) + std::size_t(u - box.u0 + 1);
  }
};

/// Collects a problem's constraints edge by edge, then builds it.
class DiffusionBuilder {
 public:
  /// `domain`: box-sized, row-major, 1 where a pixel is in the domain.
  DiffusionBuilder(const PixelBox& box, std::vector<std::uint8_t> domain, int channels);

  /// A curve crosses edge c and fixes its sides: pixel a's side to a_value, b's to b_value (null:
  /// that side stays free). Each pixel heeds only the crossing nearest to it on the edge.
  void cut(const EdgeCrossing& c, const double* a_value, const double* b_value);
  /// A curve crosses edge c asking u_b - u_a = jump (summed over the curves that cross it).
  void jump(const EdgeCrossing& c, const double* jump);
  void set_fallback(const double* value);
  /// Fixes pixel (u, v) of the domain at `value` (a pixel-level constraint, as a crossing at its centre).
  void pin(int u, int v, const double* value);

  bool in_domain(int u, int v) const {
    return box_.contains(u, v) &&
           domain_[std::size_t(v - box_.v0) * std::size_t(box_.width()) + std::size_t(u - box_.u0)];
  }
  const PixelBox& box() const { return box_; }

  DiffusionProblem build(bool biharmonic) const;

 private:
  struct Edge {
    double ta = 2, tb = -1;  ///< nearest crossing to a (smallest t) and to b (largest t)
    bool has_a = false, has_b = false, cut = false, has_jump = false;
    double va[kMaxChannels] = {}, vb[kMaxChannels] = {}, jump[kMaxChannels] = {};
  };
  std::uint64_t edge_key(const EdgeCrossing& c) const;
  PixelBox box_;
  std::vector<std::uint8_t> domain_;
  int channels_;
  double fallback_[kMaxChannels] = {0, 0, 0, 0};
  std::unordered_map<std::uint64_t, Edge> edges_;
  std::vector<std::pair<std::uint64_t, std::array<double, kMaxChannels>>> pins_;  ///< (pixel, value)
};

struct DiffusionSolution {
  std::vector<Vec> x;  ///< per channel, padded like the problem; pinned values filled in; 0 outside
  int iterations = 0;
  double relative_residual = 0;
  bool converged = true;
  PixelBox box;                 ///< the problem's box and domain, to warm-start a changed one
  Buffer<std::uint8_t> domain;
};

/// Solves the problem to `tolerance` (relative residual of its normal equations) with multigrid-
/// preconditioned conjugate gradients, each channel on its own thread when `threads` > 1.
/// `warm`: a previous solution to start from, or null: each unknown starts from its value there
/// where the previous domain had its pixel, else from the fallback (a moved curve changes only a
/// few pixels' starting values). Its channel count must match.
DiffusionSolution solve_diffusion(const DiffusionProblem& problem, const DiffusionSolution* warm, double tolerance,
                                  int max_iterations, int threads);

/// Runs f(0) ... f(n - 1) on up to `threads` threads (0: the hardware's), each index once.
void run_parallel(int n, int threads, const std::function<void(int)>& f);

}  // namespace mock3d::modeling::detail
