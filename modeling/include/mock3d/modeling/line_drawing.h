#pragma once
// Raster line drawings (dark ink on light paper, scanned or painted) to closed regions: the
// outlines a sketch's silhouettes are made of (docs/sketch-format.md, "Raster drawings").
#include <string>
#include <vector>

#include "mock3d/core/image.h"
#include "mock3d/modeling/svg_path.h"

namespace mock3d::modeling {

struct LineDrawingOptions {
  /// A pixel is ink when its luminance (Rec. 709 weights on the encoded values, in [0, 1];
  /// pixels with alpha < 0.5 are paper) is below this.
  double ink_threshold = 0.5;
  /// Ink gaps up to this many pixels wide are closed before regions are found (a morphological
  /// closing of the ink with a disc of diameter close_gaps + 1), so a hand-drawn outline that does
  /// not quite meet still encloses.
  int close_gaps = 2;
  /// Regions with fewer pixels than this are specks, not shapes, and are ignored.
  int min_area = 16;
  /// Smoothing of the traced outline (Gaussian along the contour, sigma in pixels), so that the
  /// pixel staircase of a raster edge does not show in the normals.
  double smoothing = 1.5;
};

/// One closed region of paper enclosed by ink.
struct DrawingRegion {
  /// The region's outer outline, closed, in canvas pixel coordinates (SVG orientation), lying at
  /// the middle of the ink line that encloses it (so neighbouring regions share their line and
  /// no gap is left between them), smoothed, with tangents; counter-clockwise as seen on screen
  /// (the region on the left of the direction of travel).
  Polyline outline;
  int depth = 0;         ///< 0 for a region on the outer paper, 1 for one inside a depth-0 region, ...
  int parent = -1;       ///< index of the region it lies inside, -1 at depth 0
  double area = 0;       ///< pixels of paper in it
};

struct LineDrawing {
  int width = 0, height = 0;
  std::vector<DrawingRegion> regions;  ///< parents before their children
  double ink_width = 0;                ///< median width of the ink lines, in pixels
};

/// Finds the closed regions of a line drawing with OpenCV. The paper connected to the image
/// border is the outside, not a region. `source` names the image in errors: an empty image,
/// or no ink at all, or no closed region ("draw closed outlines; gaps wider than close_gaps
/// pixels leave a region open").
LineDrawing trace_line_drawing(const Image& drawing, const LineDrawingOptions& options, const std::string& source);

}  // namespace mock3d::modeling
