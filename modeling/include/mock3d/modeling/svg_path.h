#pragma once
// SVG path data (the `d` attribute of an SVG <path>, SVG 1.1 §8.3 / SVG 2 §9.3) and its
// flattening into polylines: the geometry every sketch curve is made of (docs/sketch-format.md).
//
// Coordinates are SVG's own: x to the right, y DOWN, in user units. In a sketch they are the
// canvas's pixel coordinates: (0, 0) is the canvas's top-left corner and pixel (u, v) covers
// [u, u + 1] x [v, v + 1], so the centre of pixel (u, v) is (u + 0.5, v + 0.5)
// (docs/conventions.md).
#include <array>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

namespace mock3d::modeling {

/// A 2D affine map p -> (a x + c y + e, b x + d y + f), SVG's matrix(a b c d e f).
struct Affine2 {
  double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;
  glm::dvec2 apply(glm::dvec2 p) const { return {a * p.x + c * p.y + e, b * p.x + d * p.y + f}; }
  glm::dvec2 apply_vector(glm::dvec2 v) const { return {a * v.x + c * v.y, b * v.x + d * v.y}; }
  /// this o other: first `other`, then this.
  Affine2 operator*(const Affine2& o) const {
    return {a * o.a + c * o.b, b * o.a + d * o.b, a * o.c + c * o.d, b * o.c + d * o.d,
            a * o.e + c * o.f + e, b * o.e + d * o.f + f};
  }
};

/// One drawing command of a subpath in absolute coordinates, starting where the previous ended.
/// Quadratic Béziers keep their one control point (in c1); smooth (S, T) and relative commands
/// are resolved into absolute control points; H and V become lines.
struct PathSegment {
  enum class Kind { Line, Quadratic, Cubic, Arc };
  Kind kind = Kind::Line;
  glm::dvec2 c1{0.0}, c2{0.0};  ///< control points (Quadratic: c1; Cubic: c1, c2)
  glm::dvec2 end{0.0};          ///< end point
  // Arc (endpoint parameterisation, as written; SVG 1.1 Appendix F.6 rules apply: radii scaled
  // up when too small, zero radii make a line, an arc to its own start point draws nothing).
  double rx = 0, ry = 0, rotation_degrees = 0;
  bool large_arc = false, sweep = false;
};

struct Subpath {
  glm::dvec2 start{0.0};
  std::vector<PathSegment> segments;
  bool closed = false;  ///< ended by Z / z (a straight segment back to `start` if it is elsewhere)
};

/// A parsed path: one subpath per M / m (and one after each Z that is followed by drawing).
struct Path {
  std::vector<Subpath> subpaths;
};

/// Parses SVG path data: the full command set M L H V C S Q T A Z, absolute (upper case) and
/// relative (lower case), implicit repeated commands (after M they are L), numbers in every form
/// SVG allows ("1e-3", ".5.5" = 0.5 0.5, "-1-2", arc flags written without separators "a1 1 0 014 4").
/// Errors (mock3d::Error) are one line, "<where>: <what> at character <i>" with i counted from 1:
/// an unknown command letter, a number that is missing or malformed, a non-finite number
/// (1e999), data that does not start with M / m, an arc flag that is not 0 or 1.
/// Empty data (or only whitespace) gives an empty Path (not an error).
Path parse_svg_path(const std::string& data, const std::string& where);

/// Writes a path back as SVG path data with absolute commands (M L Q C A Z), numbers printed
/// with enough digits that parse_svg_path gives the same points back to 1e-9.
std::string to_svg_path_data(const Path& path);

/// A flattened subpath: straight segments between `points`, closed when `closed` (the last point
/// joins the first; the first point is not repeated). Segment i runs from points[i] to
/// points[(i + 1) % n] and carries the unit tangents of the *exact* curve at its two ends,
/// tangents[i][0] at points[i] and tangents[i][1] at the other end (the direction of travel),
/// so a corner of the path is a jump between two segments' tangents while a smooth curve's
/// tangents turn continuously. Zero-length segments are dropped; where the exact derivative
/// vanishes (a cusp, a control point on an end point) the tangent is the chord's direction.
struct Polyline {
  std::vector<glm::dvec2> points;
  std::vector<std::array<glm::dvec2, 2>> tangents;  ///< one pair per segment
  bool closed = false;
  std::size_t segments() const { return tangents.size(); }
};

/// Flattens every subpath after mapping it through `transform`: the polyline's vertices lie on
/// the transformed exact curve and no point of a straight segment is farther than `tolerance`
/// (in the transformed units: pixels) from it. Arcs are flattened as the exact ellipse, not as
/// Bézier approximations. A subpath that draws nothing (a lone M, or every segment of zero
/// length) gives no polyline.
std::vector<Polyline> flatten_path(const Path& path, double tolerance = 0.05, const Affine2& transform = {});

/// Total length of the polylines (closing segments included).
double polyline_length(const std::vector<Polyline>& polylines);

}  // namespace mock3d::modeling
