#pragma once
// The grid of light lines that the `lines` shadow method marches on (mock3d/core/glsl/lines.glsl):
// for one light and one layer, which lines and samples cover the layer's domain. Built on the CPU
// for the GPU renderer and the CPU reference alike, so both march the same grid.
#include <array>
#include <vector>

#include "mock3d/core/scene.h"

namespace mock3d::render {

/// Mirrors glsl LineFrame. kind -1: no grid (the light is straight above, or the grid would
/// exceed `max_size`); the pixels then march their own rays.
struct LineGrid {
  int kind = -1;                 ///< 0 parallel lines, 1 a fan through the light's foot, 2 a fan all round
  std::array<double, 4> a{};     ///< kind 0: (origin u, v, e u, v); fans: (foot u, v, first edge, edges)
  std::array<double, 4> b{};     ///< (pixels between samples, pixels between lines, r0, j of the chain's start)
  std::array<double, 4> box{};   ///< the domain box in pixels (u0, v0, u1, v1)
  std::array<double, 16> chain{};  ///< fans: glsl fan_chain(), column-major (4 columns of 4)
  /// Texel rectangles (i0, j0, i1, j1), [i0, i1) x [j0, j1), that the grid stages draw: every
  /// sample a line has from 3 before it enters the domain box on, with a margin of 3 lines, so
  /// everything the march and the gather read. Each row's first drawn sample lies outside the box
  /// (a segment head for the scan); what lies left of it is never needed.
  std::vector<std::array<int, 4>> rects;
  int samples = 0;               ///< texels per line (grid width)
  int lines = 0;                 ///< lines (grid height)
  long long texels() const { return (long long)samples * lines; }
};

/// The largest grid side the renderer and the reference use.
constexpr int kMaxLineGrid = 8192;

/// The grid for `light` over the domain box `box_px` (u0, v0, u1, v1 in output pixels) of a W x H
/// output, samples `step` scene units apart along the lines, lines at most a pixel apart inside the
/// box (a fan's lines leave the box a pixel apart across their direction: lines.glsl edge_lines).
/// `max_size` bounds either side of the grid.
LineGrid light_line_grid(const Light& light, const std::array<double, 4>& box_px, int width, int height, double step,
                         int max_size = kMaxLineGrid);

/// Whether the renderer runs the `lines` method's steps (the grid's samples, scan, shell and
/// march, and the gather with its exact marches) on the CPU (render/src/line_sweep.h) rather than
/// as device passes: on a software device (llvmpipe), where they cost less as loops along each
/// line and per marked pixel, and on a GPU not. MOCK3D_SHADOW_LINES=device or =cpu
/// forces either (the tests run both on one machine); any other value is an Error naming it.
bool shadow_lines_on_cpu(bool software_device);

/// Levels of the block pyramid the GPU march skips with: log2 of the samples, at most 15.
int line_pyramid_levels(int samples);
/// Column where block level `level` (1-based) starts among the block levels. The renderer's
/// pyramid texture puts level 0 (the samples' intervals) in the first `samples` columns and the
/// block levels after it.
int line_pyramid_offset(int samples, int level);

}  // namespace mock3d::render
