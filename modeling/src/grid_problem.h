#pragma once
// The discrete least-squares problem every Poisson solver of mock3d solves (internal header).
//
// Unknowns: the height F at the centre of every pixel of the domain D (coverage > 0).
// Data: one target per *edge* between two 4-neighbouring pixels a -> b that are both in D,
//   horizontal edge (u, v) -> (u + 1, v):  F_b - F_a ~ gx = h (G_x(a) + G_x(b)) / 2,
//   vertical edge   (u, v) -> (u, v + 1):  F_b - F_a ~ gy = -h (G_y(a) + G_y(b)) / 2
// (h = 1/S scene units per pixel; rows grow downward while y grows upward, hence the minus).
// Energy E(F) = sum_e w_e (F_b - F_a - g_e)^2; its normal equations L F = b are the graph
// Laplacian of D with natural (Neumann) boundary conditions, the 5-point Poisson equation
// div grad F = div G wherever the 4 neighbours are in D. Every solver solves these same
// equations, so solvers can be compared with each other to round-off.
//
// Storage is padded by one pixel on every side (stride w + 2), with zero weights in the pad, so
// stencil loops need no bounds checks. A padded index is i = (v + 1) * stride + (u + 1).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "large_buffer.h"
#include "mock3d/core/image.h"

namespace mock3d::modeling::detail {

struct GridProblem {
  int w = 0, h = 0;          ///< image size in pixels
  int stride = 0;            ///< w + 2
  double pixel = 1.0;        ///< h: scene units per pixel, 1 / max(w, h)
  Buffer<std::uint8_t> inside;  ///< padded; 1 in D
  Vec gx, gy;        ///< padded edge targets in scene units (east / south edge of i), 0 where absent
  Vec wx, wy;        ///< padded edge weights (east / south edge of i), 0 where absent
  Buffer<int> component;        ///< padded; 4-connected component id in D, -1 outside
  int components = 0;
  std::size_t domain_pixels = 0;
  std::size_t edges = 0;
  bool full_rectangle = false;       ///< every pixel is in D

  std::size_t size() const { return std::size_t(stride) * std::size_t(h + 2); }
  std::size_t index(int u, int v) const { return std::size_t(v + 1) * std::size_t(stride) + std::size_t(u + 1); }
};

/// Builds the problem from a field G (>= 2 channels: G_x, G_y, scene space, y up) and a coverage
/// image (channel 0 > 0 is D). Errors name `who`: size mismatch, fewer than 2 channels, an empty
/// image, an empty domain, or a non-finite G inside D (naming the pixel).
GridProblem make_problem(const Image& field, const Image& coverage, const std::string& who);

/// y = L x for the weighted graph Laplacian with weights (wx, wy) (padded vectors).
void apply_laplacian(const GridProblem& p, const Vec& wx, const Vec& wy,
                     const Vec& x, Vec& y);

/// b = D^T W g: the right-hand side of the normal equations for weights (wx, wy).
Vec divergence(const GridProblem& p, const Vec& wx, const Vec& wy);

/// ||b - L x|| / ||b|| (0 when b = 0 and L x = 0; 1 when b = 0 but x is not in the null space).
double relative_residual(const GridProblem& p, const Vec& wx, const Vec& wy,
                         const Vec& x, const Vec& b);
/// The same from the sums (|b - L x|^2, |b|^2, |L x|^2).
double residual_ratio(const std::array<double, 3>& sums);

/// Subtracts from x its mean over each connected component of D; sets x = 0 outside D.
void remove_component_means(const GridProblem& p, Vec& x);

/// The padded vector as a 1-channel image (0 outside D).
Image to_image(const GridProblem& p, const Vec& x);
/// A 1-channel image as a padded vector (0 outside D).
Vec from_image(const GridProblem& p, const Image& image);

/// Per-edge residuals (F_b - F_a - g_e) / h in slope units, padded (0 where an edge is absent).
void edge_residuals(const GridProblem& p, const Vec& x, Vec& rx,
                    Vec& ry);

/// Circulation of the edge targets around every 2x2 cell whose 4 pixels are in D, counter-
/// clockwise in scene space (y up), in scene units: the line integral of G around the cell, by
/// Stokes the integral of curl G over it. Indexed by the cell's top-left pixel (padded); `valid`
/// marks the cells that exist. Exactly 0 when the targets are differences of any height.
void cell_circulation(const GridProblem& p, Vec& circulation, Buffer<std::uint8_t>& valid);

}  // namespace mock3d::modeling::detail
