#pragma once
// Steps 1-4 of the `lines` shadow method (mock3d/core/glsl/lines.glsl) on the CPU, for software
// devices: the same shared functions the stages' shaders run (line_sample, scan_combine,
// line_shell, line_interval, line_march), compiled as C++ (glsl_math.h, double), one line at a
// time. Along a line the segmented scan is a running sum and the interval pyramid one pass,
// where llvmpipe runs log4(samples) scan passes and one draw per pyramid level over every texel;
// and the march's loop runs without SIMD lanes waiting on each other. The gather and the exact
// marches (step 5) stay on the device, reading the march's result as an uploaded texture.
//
// Only the rows and samples the grid draws (LineGrid::rects) are computed; everything else of the
// result is 0 (invalid), which is what the gather may find there.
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

/// One light's grid: its shells (steps 1-3), kept while only the light's height changes, and the
/// march (step 4) into RGBA floats of (L_own, L_cast, h0, valid), samples x lines.
class LineSweep {
 public:
  /// Steps 1-3 of grid G over the layer. `threads` <= 0: the machine's cores.
  void build_shells(const LineGrid& G, const LayerTexels& layer, const LineSweepSettings& s, int threads = 0);
  /// Step 4 toward `light` (whose grid G is, its shells built): the pyramid and every drawn
  /// sample's march, into `result` (G.samples x G.lines RGBA, resized).
  void march(const LineGrid& G, const Light& light, const LayerTexels& layer, const LineSweepSettings& s,
             std::vector<float>& result, int threads = 0);

 private:
  int samples_ = 0, lines_ = 0;
  std::vector<int> first_;        ///< each line's first drawn sample (samples_: none)
  std::vector<double> bounds_;    ///< (hi, lo, front, status) per sample (line_shell)
  std::vector<double> pyramid_;   ///< per line: level 0 and the block levels, (min A, max B) each
  int stride_ = 0;                ///< pyramid_ pairs per line
};

}  // namespace mock3d::render
