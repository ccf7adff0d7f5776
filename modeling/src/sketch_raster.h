#pragma once
// Rasterising sketch curves onto the pixel grid (internal header): where each polyline crosses
// the edges between neighbouring pixel centres, and which pixel centres a closed outline
// encloses.
//
// Grid edges. The horizontal edge (u, v) joins the centres of pixels (u, v) and (u + 1, v): it
// lies on the line y = v + 0.5 between x = u + 0.5 and x = u + 1.5. The vertical edge (u, v) joins
// (u, v) and (u, v + 1): on x = u + 0.5 between y = v + 0.5 and v + 1.5. A crossing's t in [0, 1) is
// its distance from the first pixel's centre (a: west or north) in pixels; the second pixel (b)
// is 1 - t away. Coordinates are canvas pixels, y down (sketch.h).
//
// Robustness (Jeschke et al. 2009 list what goes wrong): every crossing of a polyline with a
// grid line is found exactly, once — a vertex that lies on a grid line counts for the segment
// that starts there when the two segments go on across it, using half-open spans — so curves
// that are close, touch or cross are rasterised independently and the solver decides per edge.
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>

#include "mock3d/modeling/svg_path.h"

namespace mock3d::modeling::detail {

struct EdgeCrossing {
  int u = 0, v = 0;        ///< the edge's first pixel a
  bool vertical = false;   ///< false: horizontal edge (a = (u, v), b = (u + 1, v)); true: b = (u, v + 1)
  bool a_left = false;     ///< pixel a lies on the curve's left (as seen on screen, walking along it)
  double t = 0;            ///< from a's centre to the crossing, in pixels, [0, 1)
  glm::dvec2 point{0.0};   ///< the crossing, canvas pixels
  glm::dvec2 tangent{0.0}; ///< unit tangent of the curve there (pixels, y down), interpolated along the segment
  double arc = 0;          ///< arc length from the start of its polyline, pixels
  int polyline = 0;        ///< which polyline of the curve
};

/// Every crossing of `polylines` with the edges of a W x H grid (edges with both pixels on the
/// canvas). Closed polylines include their closing segment.
std::vector<EdgeCrossing> edge_crossings(const std::vector<Polyline>& polylines, int width, int height);

/// The polylines with every open one closed by a straight segment back to its start (how SVG
/// fills an open path): what a silhouette's outline is.
std::vector<Polyline> closed_outline(const std::vector<Polyline>& polylines);

/// A box of the canvas, half-open: u0 <= u < u1, v0 <= v < v1.
struct PixelBox {
  int u0 = 0, v0 = 0, u1 = 0, v1 = 0;
  int width() const { return u1 - u0; }
  int height() const { return v1 - v0; }
  bool empty() const { return u1 <= u0 || v1 <= v0; }
  bool contains(int u, int v) const { return u >= u0 && u < u1 && v >= v0 && v < v1; }
};

/// The canvas pixels a closed outline's bounding box touches, grown by `margin`, clipped.
PixelBox outline_box(const std::vector<Polyline>& closed, int width, int height, int margin);

/// Nonzero-winding fill of closed polylines over `box`: inside[(v - v0) * w + (u - u0)] = 1 where
/// the centre of pixel (u, v) is enclosed or lies exactly on the outline. Crossings off the canvas
/// count (a shape partly off the canvas is filled up to the canvas edge).
std::vector<std::uint8_t> fill_centres(const std::vector<Polyline>& closed, const PixelBox& box);

/// Distance (pixels) from each pixel centre of `box` to the nearest point of the polylines (their
/// segments, closing ones included): exact within a pixel of the curve, carried inward by a
/// vector distance transform (nearest points propagated over 8 neighbours, two passes), so it
/// moves continuously with the curve: what a profile from the distance to an outline needs.
std::vector<float> distance_to_curve(const std::vector<Polyline>& polylines, const PixelBox& box);

/// Anti-aliased coverage over `box` in [0, 1]: the exact covered length of `subrows` horizontal
/// lines per pixel row (nonzero winding), averaged.
std::vector<float> fill_coverage(const std::vector<Polyline>& closed, const PixelBox& box, int subrows = 8);

}  // namespace mock3d::modeling::detail
