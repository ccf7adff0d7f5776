#pragma once
// The `lines` shadow method (mock3d/core/glsl/lines.glsl) on the CPU, for software devices: the
// same shared functions the stages' shaders run (line_sample, scan_combine, line_shell,
// line_interval, line_march, lines_interpolate, march_shadow), compiled as C++ (glsl_math.h,
// double).
// - Steps 1-4 (LineSweep) run one line at a time. Along a line the segmented scan is a running
//   sum and the interval pyramid one pass, where llvmpipe runs log4(samples) scan passes and one
//   draw per pyramid level over every texel; and the march's loop runs without SIMD lanes
//   waiting on each other.
// - Step 5 (LineGather) interpolates every pixel, then marches the pixels it marked, each on its
//   own: on llvmpipe every 4x4 block a shadow edge crosses paid for its longest exact march.
//
// Only the rows and samples the grid draws (LineGrid::rects) are computed; everything else of the
// march's result is 0 (invalid), which is what the gather may find there.
#include <array>
#include <vector>

#include "mock3d/core/scene.h"
#include "mock3d/render/light_lines.h"

namespace mock3d::render {

/// A layer's decoded textures as the shadow stages read them: g_aux (coverage, n_z, n_x, n_y) and
/// g_geo (G_x, G_y, T or -1 outside, Z), RGBA floats, texel (x, y) at (y w + x) 4, rows as OpenGL
/// numbers them.
struct LayerTexels {
  int w = 0, h = 0;
  std::vector<float> aux, geo;
};

/// What the stages read of a layer's shadow settings (the shaders' uniforms).
struct LineSweepSettings {
  Shadow shadow;
  int disp = 0;                    ///< 0 none, 1 relative, 2 absolute displacement
  double n2_min = 0.05;            ///< the layer's ShapeMapOptions::n2_min
  std::array<double, 4> box{};     ///< the domain box in pixels, with its margin (as the pass has it)
};

/// One light's grid: its shells (steps 1-3), kept while only the light's height changes, and
/// the march (step 4) of every drawn sample, (L_own, L_cast, h0, valid).
class LineSweep {
 public:
  /// Steps 1-3 of grid G over the layer. `threads` <= 0: the machine's cores.
  void build_shells(const LineGrid& G, const LayerTexels& layer, const LineSweepSettings& s, int threads = 0);
  /// Step 4 toward `light` (whose grid G is, its shells built): the pyramid and every drawn
  /// sample's march, into result_at.
  void march(const LineGrid& G, const Light& light, const LayerTexels& layer, const LineSweepSettings& s, int threads = 0);

  /// The march's (L_own, L_cast, h0, valid) of sample i of line j, 4 floats: 0 (invalid) where
  /// the grid draws nothing.
  const float* result_at(int i, int j) const { return result_.data() + result_index(i, j); }

 private:
  /// Where sample (i, j) lies in result_, which is stored in tiles of kTile x kTile samples
  /// (4 KiB each): the gather reads a few neighbouring samples of many lines per pixel row, and
  /// a fan's lines, row after row, would each be a page of their own.
  std::size_t result_index(int i, int j) const {
    return ((std::size_t(j / kTile) * std::size_t(tiles_x_) + std::size_t(i / kTile)) * (kTile * kTile) +
            std::size_t(j % kTile) * kTile + std::size_t(i % kTile)) * 4;
  }
  static constexpr int kTile = 16;

  int samples_ = 0, lines_ = 0;
  std::vector<int> first_;        ///< each line's first drawn sample (samples_: none)
  std::vector<double> bounds_;    ///< (hi, lo, front, status) per sample (line_shell)
  int tiles_x_ = 0;               ///< result_'s tiles per kTile lines
  std::vector<float> result_;     ///< step 4's, tiled (result_index)
};

/// One light of the CPU's step 5: its grid and its march.
struct LineGatherLight {
  const LineGrid* grid = nullptr;      ///< nullptr (or no grid): the light is left alone (c_S stays 1)
  const Light* light = nullptr;
  const LineSweep* sweep = nullptr;    ///< marched over `grid` toward `light`
};

/// Step 5 of the `lines` method (lines.glsl lines_shadow) on the CPU, for up to 4 lights over a
/// w x h output, in the two halves the device runs as two passes: interpolate() everywhere, then
/// march() the pixels it marked. Only the pixels of region() are computed: those the domain's box
/// (LineSweepSettings::box) touches, outside which no pixel is in the domain, so that c_S is 1 and
/// the detail 0 there. Results: c_S of light k in channel k of `shadow`, light 0's
/// (h0, L_own, L_cast, 0) in `detail` (RGBA floats over region(), its rows as OpenGL numbers
/// them; `shadow` 1 and `detail` 0 where no light writes).
class LineGather {
 public:
  /// The interpolating half, over every pixel; returns how many pixels need an exact march.
  std::size_t interpolate(const std::vector<LineGatherLight>& lights, const LayerTexels& layer, const LineSweepSettings& s,
                          int w, int h, int threads = 0);
  /// The exact marches interpolate() asked for (whole rays, or own film stretches).
  void march(const LayerTexels& layer, const LineSweepSettings& s, int threads = 0);

  const std::vector<float>& shadow() const { return shadow_; }
  const std::vector<float>& detail() const { return detail_; }
  /// The pixels shadow() and detail() hold: (x0, y0, x1, y1), half-open, within the output.
  const std::array<int, 4>& region() const { return region_; }

 private:
  struct Mark {
    int pixel, light, path;  ///< path: lines_interpolate's 1 (whole ray) or 2 (film stretch)
    double l_cast, h0;       ///< the interpolated values path 2 keeps
  };
  struct Ray {
    int type = 0;
    double v[3] = {};
  };
  std::array<int, 4> region_{};
  int rw_ = 0;  ///< region_'s width: mark pixel p is (x0 + p % rw_, y0 + p / rw_)
  Ray rays_[4];
  std::vector<float> shadow_, detail_;
  std::vector<std::vector<Mark>> marks_;  ///< per thread of interpolate()
};

}  // namespace mock3d::render
