// SVG path data (svg_path.h): every command absolute and relative, the number grammar, smooth
// reflection, Z then drawing, error positions, writing and reading back, and flattening that
// stays within its tolerance of the exact curves (arcs, Béziers, transformed) with exact tangents.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <string>
#include <vector>

#include "mock3d/core/error.h"
#include "mock3d/modeling/svg_path.h"

namespace mock3d {
namespace {

using glm::dvec2;
using modeling::Affine2;
using modeling::flatten_path;
using modeling::parse_svg_path;
using modeling::Path;
using modeling::PathSegment;
using modeling::Polyline;

constexpr double kPi = 3.14159265358979323846;

Path parse(const std::string& d) {
  return parse_svg_path(d, "test");
}

void expect_point(dvec2 got, dvec2 want, double tol, const std::string& what) {
  EXPECT_NEAR(got.x, want.x, tol) << what;
  EXPECT_NEAR(got.y, want.y, tol) << what;
}

/// Same subpaths, flags, kinds and numbers within `tol`.
void expect_same_path(const Path& a, const Path& b, double tol) {
  ASSERT_EQ(a.subpaths.size(), b.subpaths.size());
  for (std::size_t i = 0; i < a.subpaths.size(); ++i) {
    const auto& sa = a.subpaths[i];
    const auto& sb = b.subpaths[i];
    const std::string at = "subpath " + std::to_string(i);
    expect_point(sa.start, sb.start, tol, at + " start");
    EXPECT_EQ(sa.closed, sb.closed) << at;
    ASSERT_EQ(sa.segments.size(), sb.segments.size()) << at;
    for (std::size_t k = 0; k < sa.segments.size(); ++k) {
      const PathSegment& x = sa.segments[k];
      const PathSegment& y = sb.segments[k];
      const std::string s = at + " segment " + std::to_string(k);
      ASSERT_EQ(int(x.kind), int(y.kind)) << s;
      expect_point(x.end, y.end, tol, s + " end");
      if (x.kind == PathSegment::Kind::Quadratic || x.kind == PathSegment::Kind::Cubic)
        expect_point(x.c1, y.c1, tol, s + " c1");
      if (x.kind == PathSegment::Kind::Cubic) expect_point(x.c2, y.c2, tol, s + " c2");
      if (x.kind == PathSegment::Kind::Arc) {
        EXPECT_NEAR(x.rx, y.rx, tol) << s;
        EXPECT_NEAR(x.ry, y.ry, tol) << s;
        EXPECT_NEAR(x.rotation_degrees, y.rotation_degrees, tol) << s;
        EXPECT_EQ(x.large_arc, y.large_arc) << s;
        EXPECT_EQ(x.sweep, y.sweep) << s;
      }
    }
  }
}

/// The error message of parsing `d`, "" when it parses.
std::string parse_error(const std::string& d) {
  try {
    parse_svg_path(d, "drawing.svg: path: d");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

double distance_to_segment(dvec2 p, dvec2 a, dvec2 b) {
  const dvec2 ab = b - a;
  const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
  return glm::length(p - (a + t * ab));
}

dvec2 segment_end(const Polyline& l, std::size_t i) {
  return l.points[(i + 1) % l.points.size()];
}

double distance_to_polyline(dvec2 p, const Polyline& l) {
  double best = INFINITY;
  for (std::size_t i = 0; i < l.segments(); ++i)
    best = std::min(best, distance_to_segment(p, l.points[i], segment_end(l, i)));
  return best;
}

/// A circle through (cx + r, cy) as two arcs, closed.
std::string circle_data(dvec2 c, double r) {
  auto n = [](double v) { return std::to_string(v); };
  return "M" + n(c.x + r) + " " + n(c.y) + " A" + n(r) + " " + n(r) + " 0 0 1 " + n(c.x - r) + " " + n(c.y) + " A" +
         n(r) + " " + n(r) + " 0 0 1 " + n(c.x + r) + " " + n(c.y) + " Z";
}

// ---------------------------------------------------------------------------------------------
// Parsing

TEST(SvgPath, EveryCommandAbsoluteAndRelativeGivesTheSameSegments) {
  const Path abs = parse(
      "M10 20 L30 20 H40 V30 C40 40 50 40 50 30 S60 20 60 30 Q70 40 80 30 T100 30 A10 5 30 0 1 110 40 Z "
      "M200 200 L210 210 Z");
  const Path rel = parse(
      "m10 20 l20 0 h10 v10 c0 10 10 10 10 0 s10 -10 10 0 q10 10 20 0 t20 0 a10 5 30 0 1 10 10 z "
      "m190 180 l10 10 z");
  expect_same_path(abs, rel, 1e-12);
  ASSERT_EQ(abs.subpaths.size(), 2u);
  const auto& s = abs.subpaths[0].segments;
  ASSERT_EQ(s.size(), 8u);
  EXPECT_EQ(s[1].kind, PathSegment::Kind::Line);  // H
  expect_point(s[1].end, {40, 20}, 0, "H");
  expect_point(s[2].end, {40, 30}, 0, "V");
  expect_point(s[4].c1, {50, 20}, 0, "S reflects the previous c2 (50, 40) about (50, 30)");
  expect_point(s[6].c1, {90, 20}, 0, "T reflects the previous control (70, 40) about (80, 30)");
  EXPECT_EQ(s[7].kind, PathSegment::Kind::Arc);
  EXPECT_EQ(s[7].rx, 10);
  EXPECT_EQ(s[7].ry, 5);
  EXPECT_EQ(s[7].rotation_degrees, 30);
  EXPECT_FALSE(s[7].large_arc);
  EXPECT_TRUE(s[7].sweep);
  EXPECT_TRUE(abs.subpaths[0].closed);
  // The first m is absolute; the m after z is relative to the closed subpath's start (10, 20).
  expect_point(rel.subpaths[1].start, {200, 200}, 0, "m after z");
}

TEST(SvgPath, ImplicitRepetition) {
  const Path m = parse("M0 0 10 0 10 10");
  ASSERT_EQ(m.subpaths.size(), 1u);
  ASSERT_EQ(m.subpaths[0].segments.size(), 2u);
  EXPECT_EQ(m.subpaths[0].segments[0].kind, PathSegment::Kind::Line);
  expect_point(m.subpaths[0].segments[1].end, {10, 10}, 0, "M's extra pairs are L");

  const Path rel = parse("m1 1 2 2 3 3");
  ASSERT_EQ(rel.subpaths[0].segments.size(), 2u);
  expect_point(rel.subpaths[0].segments[0].end, {3, 3}, 0, "m's extra pairs are l");
  expect_point(rel.subpaths[0].segments[1].end, {6, 6}, 0, "m's extra pairs are l");

  const Path h = parse("M0 0 H1 2 3");
  ASSERT_EQ(h.subpaths[0].segments.size(), 3u);
  expect_point(h.subpaths[0].segments[2].end, {3, 0}, 0, "H repeated");

  const Path c = parse("m0 0 c1 0 1 1 1 1 1 0 1 1 1 1");
  ASSERT_EQ(c.subpaths[0].segments.size(), 2u);
  expect_point(c.subpaths[0].segments[1].c1, {2, 1}, 0, "second c relative to (1, 1)");
  expect_point(c.subpaths[0].segments[1].end, {2, 2}, 0, "second c relative to (1, 1)");

  const Path a = parse("M0 0 A1 1 0 0 1 2 0 1 1 0 0 1 4 0");
  ASSERT_EQ(a.subpaths[0].segments.size(), 2u);
  expect_point(a.subpaths[0].segments[1].end, {4, 0}, 0, "A repeated");
}

TEST(SvgPath, NumberGrammar) {
  const Path p = parse("M.5.5L-1-2l1e-3 1E+2L+3.,-.5 L1e-400 0");
  const auto& s = p.subpaths[0].segments;
  expect_point(p.subpaths[0].start, {0.5, 0.5}, 0, "\".5.5\" is two numbers");
  expect_point(s[0].end, {-1, -2}, 0, "\"-1-2\" is two numbers");
  expect_point(s[1].end, {-1 + 1e-3, -2 + 100}, 1e-15, "exponents");
  expect_point(s[2].end, {3, -0.5}, 0, "\"+3.\" and \"-.5\"");
  EXPECT_EQ(s[3].end.x, 0.0) << "underflow reads as 0";

  // Arc flags need no separator: "0 014 4" is rotation 0, large-arc 0, sweep 1, then (4, 4).
  const Path compact = parse("M0 0a1 1 0 014 4");
  const Path spaced = parse("M0,0 a1,1,0,0,1,4,4");
  expect_same_path(compact, spaced, 0);
  const PathSegment& arc = compact.subpaths[0].segments[0];
  EXPECT_FALSE(arc.large_arc);
  EXPECT_TRUE(arc.sweep);
  expect_point(arc.end, {4, 4}, 0, "compact arc end");
  const PathSegment both = parse("M0 0A2 2 0 114 4").subpaths[0].segments[0];
  EXPECT_TRUE(both.large_arc);
  EXPECT_TRUE(both.sweep);
}

TEST(SvgPath, SmoothCurvesReflectOnlyAfterTheirOwnFamily) {
  auto c1 = [](const std::string& d, std::size_t i) { return parse(d).subpaths.back().segments[i].c1; };
  expect_point(c1("M0 0 C1 2 3 4 5 5 S7 8 9 9", 1), {7, 6}, 0, "S after C");
  expect_point(c1("M0 0 C1 2 3 4 5 5 S7 8 9 9 S0 0 1 1", 2), {11, 10}, 0, "S after S");
  expect_point(c1("M0 0 Q10 10 20 0 S30 10 40 0", 1), {20, 0}, 0, "S after Q: the current point");
  expect_point(c1("M0 0 L10 0 S30 10 40 0", 1), {10, 0}, 0, "S after L: the current point");
  expect_point(c1("M0 0 Q5 5 10 0 T20 0", 1), {15, -5}, 0, "T after Q");
  expect_point(c1("M0 0 Q5 5 10 0 T20 0 T30 0", 2), {25, 5}, 0, "T after T");
  expect_point(c1("M0 0 C0 10 10 10 10 0 T20 0", 1), {10, 0}, 0, "T after C: the current point");
  expect_point(c1("M0 0 L10 0 T20 0", 1), {10, 0}, 0, "T after L: the current point");
  expect_point(c1("M3 4 S7 8 9 9", 0), {3, 4}, 0, "S first: the current point");
  expect_point(c1("M0 0 Q5 5 10 0 M20 0 T30 0", 0), {20, 0}, 0, "T after M: the current point");
}

TEST(SvgPath, DrawingAfterCloseStartsANewSubpathAtTheStart) {
  const Path p = parse("M10 10 L20 10 L20 20 Z L30 30");
  ASSERT_EQ(p.subpaths.size(), 2u);
  EXPECT_TRUE(p.subpaths[0].closed);
  EXPECT_FALSE(p.subpaths[1].closed);
  expect_point(p.subpaths[1].start, {10, 10}, 0, "new subpath at the old start");
  ASSERT_EQ(p.subpaths[1].segments.size(), 1u);
  expect_point(p.subpaths[1].segments[0].end, {30, 30}, 0, "L after Z");

  const Path rel = parse("M10 10 L20 10 z l5 5");
  ASSERT_EQ(rel.subpaths.size(), 2u);
  expect_point(rel.subpaths[1].segments[0].end, {15, 15}, 0, "l after z is relative to the start");

  const Path m = parse("M10 10 L20 20 Z m1 1 l1 0");
  ASSERT_EQ(m.subpaths.size(), 2u);
  expect_point(m.subpaths[1].start, {11, 11}, 0, "m after Z");
}

TEST(SvgPath, EmptyDataGivesAnEmptyPath) {
  EXPECT_TRUE(parse("").subpaths.empty());
  EXPECT_TRUE(parse(" \t\r\n ").subpaths.empty());
}

TEST(SvgPath, ErrorsNameTheCharacter) {
  const std::string w = "drawing.svg: path: d: ";
  EXPECT_EQ(parse_error("M0 0 K1 1"), w + "unknown command 'K' at character 6");
  EXPECT_EQ(parse_error("L0 0"), w + "path data must start with M or m, found 'L' at character 1");
  EXPECT_EQ(parse_error("  10 10"), w + "path data must start with M or m, found '1' at character 3");
  EXPECT_EQ(parse_error("M0 0 L1"), w + "expected a number, found the end of the data at character 8");
  EXPECT_EQ(parse_error("M0 0 L1 x"), w + "expected a number, found 'x' at character 9");
  EXPECT_EQ(parse_error("M0 0 L- 1"), w + "malformed number \"-\" at character 7");
  EXPECT_EQ(parse_error("M0 0 L1 ."), w + "malformed number \".\" at character 9");
  EXPECT_EQ(parse_error("M0 0 L1e999 0"), w + "number 1e999 is out of range (not finite) at character 7");
  EXPECT_EQ(parse_error("M0 0 A1 1 0 2 1 4 4"), w + "arc flag must be 0 or 1, found '2' at character 13");
  EXPECT_EQ(parse_error("M0 0 A1 1 0 0"),
            w + "expected an arc flag (0 or 1), found the end of the data at character 14");
  EXPECT_EQ(parse_error("M0 0 Z 1 2"), w + "expected a number or a command letter, found '1' at character 8");
  EXPECT_EQ(parse_error("M0 0 L1,,2"), w + "expected a number, found ',' at character 9");
  EXPECT_EQ(parse_error("M0 0 L1 2e"), w + "unknown command 'e' at character 10");
  EXPECT_EQ(parse_error("m1e308 0 1e308 0"),
            w + "coordinate out of range (relative coordinates add up to a non-finite value) at character 10");
  EXPECT_EQ(parse_error("M0 0 L1 2 \x01"),
            w + "expected a number or a command letter, found byte 0x01 at character 11");
  EXPECT_EQ(parse_error("M0 0 L1 2 Z"), "") << "a valid path";
}

TEST(SvgPath, WritingAndReadingBackGivesTheSameSegments) {
  const Path p = parse(
      "M0.1 -0.3333333333333333 l1e-20 -1e20 h3.14159 v2.718281828459045 c1 2 3 4 5 6 s7 8 9 10 q1 1 2 0 t5 5 "
      "a7 3 -33.3 1 0 10 10 z l3 3 M5 5 M-6.02e23 1.6e-19 A1 2 3 0 1 4 5");
  const std::string d = modeling::to_svg_path_data(p);
  EXPECT_EQ(d.find_first_of("mlhvcsqtaHVST"), std::string::npos) << d;
  expect_same_path(parse(d), p, 0.0);  // shortest round-trip numbers: exact
  EXPECT_EQ(modeling::to_svg_path_data(Path{}), "");
}

// ---------------------------------------------------------------------------------------------
// Flattening

TEST(SvgFlatten, CircleFromTwoArcsStaysOnTheCircle) {
  for (const double r : {0.5, 7.3, 10.0, 100.0}) {
    const dvec2 c{20, 15};
    const double tol = 0.01;
    const auto lines = flatten_path(parse(circle_data(c, r)), tol);
    ASSERT_EQ(lines.size(), 1u);
    const Polyline& l = lines[0];
    EXPECT_TRUE(l.closed);
    ASSERT_EQ(l.points.size(), l.segments());
    for (std::size_t i = 0; i < l.segments(); ++i) {
      const dvec2 p = l.points[i], q = segment_end(l, i);
      ASSERT_NEAR(glm::length(p - c), r, 1e-9) << "r " << r << " vertex " << i;
      const double mid = glm::length(0.5 * (p + q) - c);
      ASSERT_LE(r - mid, tol) << "r " << r << " segment " << i;
      for (int e = 0; e < 2; ++e) {
        const dvec2 t = l.tangents[i][e], at = e == 0 ? p : q;
        ASSERT_NEAR(glm::length(t), 1.0, 1e-12);
        ASSERT_NEAR(glm::dot(t, glm::normalize(at - c)), 0.0, 1e-9) << "tangent perpendicular to the radius";
        // Sweep 1 turns clockwise on the y-down canvas: the tangent is the radius turned by +90°.
        const dvec2 radius = glm::normalize(at - c);
        ASSERT_NEAR(glm::dot(t, dvec2(-radius.y, radius.x)), 1.0, 1e-9);
      }
    }
    // Chords of sagitta s <= tol fall short of the arc by 2 pi s / 3 in all (to leading order).
    const double length = modeling::polyline_length(lines);
    EXPECT_LE(length, 2 * kPi * r);
    EXPECT_GE(length, 2 * kPi * r - 2 * kPi * tol / 3 * 1.001) << "r " << r;
    if (r == 10.0) {
      EXPECT_NEAR(length, 2 * kPi * r, 0.01);
    }
  }
}

TEST(SvgFlatten, ArcRadiiTooSmallAreScaledUp) {
  // Radius 1 cannot reach from (0, 0) to (10, 0): scaled to 5, a half circle about (5, 0).
  const auto lines = flatten_path(parse("M0 0 A1 1 0 0 1 10 0"), 0.01);
  ASSERT_EQ(lines.size(), 1u);
  double min_y = 0;
  for (const dvec2 p : lines[0].points) {
    ASSERT_NEAR(glm::length(p - dvec2(5, 0)), 5.0, 1e-9);
    ASSERT_LE(p.y, 1e-12) << "sweep 1 from left to right goes over the top (y < 0)";
    min_y = std::min(min_y, p.y);
  }
  EXPECT_NEAR(min_y, -5.0, 0.01);
  // An ellipse 2 x 1 scales by 2.5 to 5 x 2.5.
  const auto e = flatten_path(parse("M0 0 A2 1 0 0 0 10 0"), 0.01);
  double max_y = 0;
  for (const dvec2 p : e[0].points) {
    const dvec2 u = (p - dvec2(5, 0)) / dvec2(5, 2.5);
    ASSERT_NEAR(glm::length(u), 1.0, 1e-9);
    max_y = std::max(max_y, p.y);
  }
  EXPECT_NEAR(max_y, 2.5, 0.01);
}

TEST(SvgFlatten, RotatedEllipticalArcFollowsItsEllipse) {
  // An arc of the ellipse about (50, 40) with radii 10 x 5 rotated by 30°, from angle 0.3 to 2.0
  // (less than half a turn, increasing: large-arc 0, sweep 1). Negative radii read as positive.
  const dvec2 c{50, 40};
  const double phi = 30 * kPi / 180, rx = 10, ry = 5;
  auto on_ellipse = [&](double t) {
    const dvec2 q{rx * std::cos(t), ry * std::sin(t)};
    return c + dvec2(std::cos(phi) * q.x - std::sin(phi) * q.y, std::sin(phi) * q.x + std::cos(phi) * q.y);
  };
  const dvec2 a = on_ellipse(0.3), b = on_ellipse(2.0);
  auto n = [](double v) {
    std::ostringstream out;
    out << std::setprecision(17) << v;
    return out.str();
  };
  for (const std::string radii : {"10 5", "-10 -5"}) {
    const std::string d = "M" + n(a.x) + " " + n(a.y) + " A" + radii + " 30 0 1 " + n(b.x) + " " + n(b.y);
    const auto lines = flatten_path(parse(d), 0.001);
    ASSERT_EQ(lines.size(), 1u) << d;
    ASSERT_GT(lines[0].points.size(), 10u) << d;
    for (const dvec2 p : lines[0].points) {
      const dvec2 u = p - c;
      const dvec2 local{std::cos(phi) * u.x + std::sin(phi) * u.y, -std::sin(phi) * u.x + std::cos(phi) * u.y};
      ASSERT_NEAR(glm::length(local / dvec2(rx, ry)), 1.0, 1e-9) << d;
    }
    EXPECT_LE(distance_to_polyline(on_ellipse(1.15), lines[0]), 0.001) << d << ": the arc's middle";
  }
}

TEST(SvgFlatten, ZeroRadiusArcIsALineAndAnArcToItsStartIsNothing) {
  const auto line = flatten_path(parse("M0 0 A0 5 0 0 1 10 0"));
  ASSERT_EQ(line.size(), 1u);
  ASSERT_EQ(line[0].points.size(), 2u);
  expect_point(line[0].points[1], {10, 0}, 0, "zero radius: a line");
  expect_point(line[0].tangents[0][0], {1, 0}, 1e-15, "the line's direction");
  EXPECT_TRUE(flatten_path(parse("M3 4 A5 5 0 0 1 3 4")).empty());
  const auto after = flatten_path(parse("M3 4 A5 5 0 0 1 3 4 L6 4"));
  ASSERT_EQ(after.size(), 1u);
  EXPECT_EQ(after[0].segments(), 1u);
}

TEST(SvgFlatten, ArcFlagsChooseOneOfFourArcs) {
  // From (0, 0) to (10, 0) with radius 10: centres (5, ±5√3); small arcs bulge 10 - 5√3, large
  // arcs 10 + 5√3. Sweep 1 is clockwise on the y-down canvas.
  const double k = 5 * std::sqrt(3.0);
  struct Case {
    int large, sweep;
    dvec2 centre, apex;
  };
  const Case cases[] = {
      {0, 1, {5, k}, {5, k - 10}},
      {0, 0, {5, -k}, {5, 10 - k}},
      {1, 1, {5, -k}, {5, -k - 10}},
      {1, 0, {5, k}, {5, k + 10}},
  };
  for (const Case& c : cases) {
    const std::string d = "M0 0 A10 10 0 " + std::to_string(c.large) + " " + std::to_string(c.sweep) + " 10 0";
    const auto lines = flatten_path(parse(d), 0.001);
    ASSERT_EQ(lines.size(), 1u) << d;
    for (const dvec2 p : lines[0].points) ASSERT_NEAR(glm::length(p - c.centre), 10.0, 1e-9) << d;
    EXPECT_LE(distance_to_polyline(c.apex, lines[0]), 0.001) << d;
    const dvec2 mirrored{c.apex.x, -c.apex.y};  // the apex of the arc with the other sweep
    EXPECT_GT(distance_to_polyline(mirrored, lines[0]), 1.0) << d;
  }
}

/// max over fine samples of the exact curve of the distance to the polyline, and max over points
/// of the polyline of the distance to the samples (minus their spacing).
void expect_within_tolerance(const std::vector<dvec2>& samples, const Polyline& l, double tol,
                             const std::string& what) {
  double spacing = 0;
  for (std::size_t i = 1; i < samples.size(); ++i)
    spacing = std::max(spacing, glm::length(samples[i] - samples[i - 1]));
  double curve_to_line = 0;
  for (const dvec2 s : samples) curve_to_line = std::max(curve_to_line, distance_to_polyline(s, l));
  EXPECT_LE(curve_to_line, tol + 1e-12) << what;
  double line_to_curve = 0;
  for (std::size_t i = 0; i < l.segments(); ++i)
    for (int j = 0; j <= 16; ++j) {
      const dvec2 p = l.points[i] + (segment_end(l, i) - l.points[i]) * (j / 16.0);
      double best = INFINITY;
      for (const dvec2 s : samples) best = std::min(best, glm::length(p - s));
      line_to_curve = std::max(line_to_curve, best);
    }
  EXPECT_LE(line_to_curve, tol + spacing) << what;
}

dvec2 cubic_at(const std::array<dvec2, 4>& p, double t) {
  const double s = 1 - t;
  return s * s * s * p[0] + 3 * s * s * t * p[1] + 3 * s * t * t * p[2] + t * t * t * p[3];
}

TEST(SvgFlatten, CubicsStayWithinTheTolerance) {
  const std::array<dvec2, 4> curves[] = {
      {{{0, 0}, {30, 60}, {70, -40}, {100, 20}}},   // S-curve
      {{{0, 0}, {100, 100}, {-50, 100}, {50, 0}}},  // loop
      {{{0, 0}, {40, 40}, {0, 40}, {40, 0}}},       // cusp-like
      {{{5, 5}, {5, 5}, {5, 5}, {60, 7}}},          // controls on the start point
  };
  for (const auto& c : curves)
    for (const double tol : {0.5, 0.05, 0.001}) {
      auto n = [](dvec2 p) { return std::to_string(p.x) + " " + std::to_string(p.y) + " "; };
      const std::string d = "M" + n(c[0]) + "C" + n(c[1]) + n(c[2]) + n(c[3]);
      const auto lines = flatten_path(parse(d), tol);
      ASSERT_EQ(lines.size(), 1u) << d;
      std::vector<dvec2> samples;
      for (int i = 0; i <= 4000; ++i) samples.push_back(cubic_at(c, i / 4000.0));
      expect_within_tolerance(samples, lines[0], tol, d + " tol " + std::to_string(tol));
      expect_point(lines[0].points.front(), c[0], 0, "exact start");
      expect_point(lines[0].points.back(), c[3], 0, "exact end");
      // Vertices lie on the curve: each is within the sample spacing of a sample.
      double spacing = 0;
      for (std::size_t i = 1; i < samples.size(); ++i)
        spacing = std::max(spacing, glm::length(samples[i] - samples[i - 1]));
      for (const dvec2 p : lines[0].points) {
        double best = INFINITY;
        for (const dvec2 s : samples) best = std::min(best, glm::length(p - s));
        ASSERT_LE(best, spacing) << d;
      }
    }
  // A quadratic is flattened as the same exact curve (its degree elevation).
  const auto q = flatten_path(parse("M0 0 Q50 100 100 0"), 0.01);
  std::vector<dvec2> samples;
  for (int i = 0; i <= 4000; ++i) {
    const double t = i / 4000.0;
    samples.push_back((1 - t) * (1 - t) * dvec2(0, 0) + 2 * t * (1 - t) * dvec2(50, 100) + t * t * dvec2(100, 0));
  }
  expect_within_tolerance(samples, q[0], 0.01, "quadratic");
}

TEST(SvgFlatten, TangentsAreTheExactDerivativeDirections) {
  const auto lines = flatten_path(parse("M0 0 C10 0 20 10 20 20"), 0.01);
  const Polyline& l = lines[0];
  ASSERT_GT(l.segments(), 2u);
  expect_point(l.tangents.front()[0], {1, 0}, 1e-15, "start: toward c1");
  expect_point(l.tangents.back()[1], {0, 1}, 1e-15, "end: from c2");
  for (std::size_t i = 0; i + 1 < l.segments(); ++i)
    expect_point(l.tangents[i][1], l.tangents[i + 1][0], 0, "a smooth curve's tangents are continuous");
  // A corner between two lines is a jump.
  const auto corner = flatten_path(parse("M0 0 L10 0 L10 10"))[0];
  expect_point(corner.tangents[0][1], {1, 0}, 0, "first line");
  expect_point(corner.tangents[1][0], {0, 1}, 0, "second line");
  // A control point on the start point: the derivative vanishes there, the chord gives the direction.
  const auto cusp = flatten_path(parse("M0 0 C0 0 10 10 10 0"), 0.01)[0];
  const dvec2 chord = glm::normalize(cusp.points[1] - cusp.points[0]);
  expect_point(cusp.tangents[0][0], chord, 1e-15, "vanishing derivative: the chord");
}

TEST(SvgFlatten, TransformMapsPointsAndTangents) {
  // rotate(25) scale(2, 0.5) skewX(30) translate(3, -4), composed by hand.
  const double a = 25 * kPi / 180, s = std::tan(30 * kPi / 180);
  const Affine2 rot{std::cos(a), std::sin(a), -std::sin(a), std::cos(a), 0, 0};
  const Affine2 transform = rot * Affine2{2, 0, 0, 0.5, 0, 0} * Affine2{1, 0, s, 1, 0, 0} * Affine2{1, 0, 0, 1, 3, -4};
  const double det = transform.a * transform.d - transform.b * transform.c;
  const Affine2 inverse_linear{transform.d / det, -transform.b / det, -transform.c / det, transform.a / det, 0, 0};
  const dvec2 c{20, 15};
  const double r = 10, tol = 0.01;
  const auto lines = flatten_path(parse(circle_data(c, r)), tol, transform);
  ASSERT_EQ(lines.size(), 1u);
  const Polyline& l = lines[0];
  for (std::size_t i = 0; i < l.segments(); ++i) {
    const dvec2 u = inverse_linear.apply_vector(l.points[i] - dvec2(transform.e, transform.f));
    ASSERT_NEAR(glm::length(u - c), r, 1e-9) << "vertex " << i << " on the mapped circle";
    const dvec2 radius = glm::normalize(u - c);
    const dvec2 want = glm::normalize(transform.apply_vector(dvec2(-radius.y, radius.x)));
    expect_point(l.tangents[i][0], want, 1e-9, "tangent " + std::to_string(i) + " is the mapped derivative");
  }
  std::vector<dvec2> samples;
  for (int i = 0; i <= 20000; ++i) {
    const double t = 2 * kPi * i / 20000;
    samples.push_back(transform.apply(c + r * dvec2(std::cos(t), std::sin(t))));
  }
  expect_within_tolerance(samples, l, tol, "transformed circle");
  // A line's tangent is its mapped direction.
  const auto line = flatten_path(parse("M0 0 L1 0"), 0.05, transform)[0];
  expect_point(line.tangents[0][0], glm::normalize(dvec2(transform.a, transform.b)), 1e-15, "mapped line");
}

TEST(SvgFlatten, ClosedPolylinesDoNotRepeatTheirStartAndZeroLengthSegmentsAreDropped) {
  const auto back = flatten_path(parse("M0 0 L10 0 L10 10 L0 0 Z"))[0];
  EXPECT_TRUE(back.closed);
  EXPECT_EQ(back.points.size(), 3u);
  EXPECT_EQ(back.segments(), 3u);

  const auto closing = flatten_path(parse("M0 0 L10 0 L10 10 Z"))[0];
  ASSERT_EQ(closing.points.size(), 3u);
  ASSERT_EQ(closing.segments(), 3u);
  const dvec2 d = glm::normalize(dvec2(-1, -1));
  expect_point(closing.tangents[2][0], d, 1e-15, "the closing segment's own tangent");
  expect_point(closing.tangents[2][1], d, 1e-15, "the closing segment's own tangent");
  EXPECT_NEAR(modeling::polyline_length({closing}), 20 + 10 * std::sqrt(2.0), 1e-12);

  const auto open = flatten_path(parse("M0 0 L0 0 L10 0 L10 0 L10 5 L10 5"))[0];
  EXPECT_FALSE(open.closed);
  EXPECT_EQ(open.points.size(), 3u);
  EXPECT_EQ(open.segments(), 2u);
  EXPECT_NEAR(modeling::polyline_length({open}), 15, 1e-12);

  EXPECT_TRUE(flatten_path(parse("M5 5")).empty());
  EXPECT_TRUE(flatten_path(parse("M1 1 Z")).empty());
  EXPECT_TRUE(flatten_path(parse("M1 1 L1 1 C1 1 1 1 1 1 Z")).empty());
  EXPECT_EQ(flatten_path(parse("M0 0 L1 0 M5 5 M2 2 L3 3")).size(), 2u) << "one polyline per subpath that draws";
}

TEST(SvgFlatten, RejectsANonPositiveTolerance) {
  EXPECT_THROW(flatten_path(parse("M0 0 L1 1"), 0.0), Error);
  EXPECT_THROW(flatten_path(parse("M0 0 L1 1"), -1.0), Error);
  EXPECT_THROW(flatten_path(parse("M0 0 L1 1"), NAN), Error);
}

TEST(SvgFlatten, APathFarLargerThanAnyCanvasIsRefusedInsteadOfFlattenedForMinutes) {
  // Found by the SVG fuzzer: control points of 5e13 pixels took seconds per curve to flatten.
  const Path huge = parse_svg_path("M 0 0 C 5e13 0 5e13 5e13 0 5e13 C -5e13 5e13 -5e13 0 0 0", "d");
  std::string m;
  try {
    flatten_path(huge, 0.05);
  } catch (const Error& e) {
    m = e.what();
  }
  EXPECT_EQ(m, "path: more than 262144 segments at a tolerance of 0.05 pixels: a curve far larger than any canvas (scale the drawing down)");
  // A circle as large as the largest canvas, at a hundredth of a pixel, is far inside the budget.
  const Path circle = parse_svg_path("M 0 8192 A 8192 8192 0 1 0 16384 8192 A 8192 8192 0 1 0 0 8192 Z", "d");
  const std::vector<Polyline> lines = flatten_path(circle, 0.01);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_GT(lines[0].segments(), 1000u);
  EXPECT_LT(lines[0].segments(), 262144u / 8);
}

}  // namespace
}  // namespace mock3d
