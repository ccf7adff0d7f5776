// Raster line drawings to regions (line_drawing.h), on drawings made here: anti-aliased rings and
// bars whose ink middle is known exactly. Outlines must lie on the middle of the ink, be smooth
// (tangents perpendicular to a circle's radius, straight along a tilted square's sides), run
// counter-clockwise on screen, nest, and meet along shared lines; specks, grey and transparent
// strokes are not ink; open outlines and blank paper are errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <glm/geometric.hpp>
#include <string>

#include "mock3d/core/error.h"
#include "mock3d/modeling/line_drawing.h"

namespace mock3d {
namespace {

using glm::dvec2;
using modeling::LineDrawing;
using modeling::LineDrawingOptions;
using modeling::Polyline;
using modeling::trace_line_drawing;

constexpr double kPi = 3.14159265358979323846;

// A signed distance (pixels, canvas coordinates: pixel (u, v) covers [u, u + 1] x [v, v + 1]),
// negative in the ink, 1-Lipschitz.
using Shape = std::function<double(dvec2)>;

Shape ring(dvec2 centre, double radius, double width) {
  return [=](dvec2 p) { return std::abs(glm::length(p - centre) - radius) - 0.5 * width; };
}
// A straight bar of ink from a to b, `width` wide, with square ends.
Shape bar(dvec2 a, dvec2 b, double width) {
  return [=](dvec2 p) {
    const dvec2 t = glm::normalize(b - a), n(-t.y, t.x), mid = 0.5 * (a + b);
    const double along = std::abs(glm::dot(p - mid, t)) - 0.5 * glm::length(b - a);
    return std::max(along, std::abs(glm::dot(p - mid, n)) - 0.5 * width);
  };
}
Shape join(Shape a, Shape b) {
  return [=](dvec2 p) { return std::min(a(p), b(p)); };
}
Shape cut(Shape a, Shape gap) {  // a without gap
  return [=](dvec2 p) { return std::max(a(p), -gap(p)); };
}
// An axis-aligned box [x0, x1] x [y0, y1] (for cutting exact pixel gaps).
Shape box(double x0, double y0, double x1, double y1) {
  return [=](dvec2 p) { return std::max({x0 - p.x, p.x - x1, y0 - p.y, p.y - y1}); };
}

// Ink coverage of pixel (u, v) by a shape: 16 x 16 samples near the edge (so the drawn edge is
// within 1/32 px of the shape's), exact far from it.
double coverage(const Shape& shape, int u, int v) {
  const double d = shape(dvec2(u + 0.5, v + 0.5));
  if (d > 0.75) return 0;
  if (d < -0.75) return 1;
  int inside = 0;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) inside += shape(dvec2(u + (i + 0.5) / 16, v + (j + 0.5) / 16)) < 0;
  return inside / 256.0;
}

// White paper, `ink` grey (0 = black) where the shape is, blended by coverage; 1 channel.
Image draw(int w, int h, const Shape& shape, double ink = 0.0) {
  Image image(w, h, 1, 1.0f);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) image.at(u, v) = float(1.0 - coverage(shape, u, v) * (1.0 - ink));
  return image;
}

// Shoelace sum over y-down coordinates: negative for counter-clockwise on screen.
double signed_area(const Polyline& line) {
  double sum = 0;
  for (std::size_t i = 0; i < line.points.size(); ++i) {
    const dvec2 a = line.points[i], b = line.points[(i + 1) % line.points.size()];
    sum += a.x * b.y - b.x * a.y;
  }
  return 0.5 * sum;
}

struct CircleFit {
  double max_error = 0, mean_radius = 0, max_tangent_degrees = 0;
};
// How far an outline is from the circle (centre, radius): points, mean radius, and the angle
// between each tangent and the circle's tangent.
CircleFit fit_circle(const Polyline& line, dvec2 centre, double radius) {
  CircleFit fit;
  for (std::size_t i = 0; i < line.points.size(); ++i) {
    const double r = glm::length(line.points[i] - centre);
    fit.max_error = std::max(fit.max_error, std::abs(r - radius));
    fit.mean_radius += r / double(line.points.size());
    const dvec2 radial = glm::normalize(line.points[i] - centre);
    const double along = std::abs(glm::dot(line.tangents[i][0], radial));
    fit.max_tangent_degrees = std::max(fit.max_tangent_degrees, std::asin(std::min(1.0, along)) * 180 / kPi);
  }
  return fit;
}

// The polyline contract: closed, one tangent pair per segment, unit tangents shared by
// neighbouring segments, segments ~1 px, counter-clockwise on screen with the outward normal
// (-t.y, t.x) pointing away from `inside`.
void expect_well_formed(const Polyline& line, dvec2 inside) {
  ASSERT_TRUE(line.closed);
  ASSERT_GE(line.points.size(), 8u);
  ASSERT_EQ(line.tangents.size(), line.points.size());
  EXPECT_LT(signed_area(line), 0) << "not counter-clockwise on screen";
  const std::size_t n = line.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double len = glm::length(line.points[(i + 1) % n] - line.points[i]);
    ASSERT_GT(len, 0.5) << "segment " << i;
    ASSERT_LT(len, 1.5) << "segment " << i;
    ASSERT_NEAR(glm::length(line.tangents[i][0]), 1.0, 1e-9) << "segment " << i;
    ASSERT_EQ(line.tangents[i][1], line.tangents[(i + 1) % n][0]) << "segment " << i;
    const dvec2 t = line.tangents[i][0];
    ASSERT_GT(glm::dot(line.points[(i + 1) % n] - line.points[i], t), 0) << "tangent backwards at " << i;
  }
  // Outward normals point away from an inside point on average (a convex-ish outline).
  double outward = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const dvec2 t = line.tangents[i][0];
    outward += glm::dot(dvec2(-t.y, t.x), glm::normalize(line.points[i] - inside));
  }
  EXPECT_GT(outward / double(n), 0.5);
}

TEST(LineDrawing, RingOutlineLiesOnTheMiddleOfTheInk) {
  const dvec2 c(256.3, 255.6);  // off the pixel lattice's symmetry
  for (const double width : {2.0, 4.0, 8.0}) {
    SCOPED_TRACE("ink width " + std::to_string(width));
    const LineDrawing d = trace_line_drawing(draw(512, 512, ring(c, 100, width)), {}, "ring.png");
    EXPECT_EQ(d.width, 512);
    EXPECT_EQ(d.height, 512);
    ASSERT_EQ(d.regions.size(), 1u);
    EXPECT_EQ(d.regions[0].depth, 0);
    EXPECT_EQ(d.regions[0].parent, -1);
    const double inner = 100 - width / 2;
    EXPECT_NEAR(d.regions[0].area, kPi * inner * inner, 2 * kPi * inner);  // within a pixel of the edge
    expect_well_formed(d.regions[0].outline, c);
    const CircleFit fit = fit_circle(d.regions[0].outline, c, 100);
    EXPECT_LT(fit.max_error, 0.35);
    EXPECT_NEAR(fit.mean_radius, 100, 0.15);
    EXPECT_LT(fit.max_tangent_degrees, 2.0);
    EXPECT_NEAR(d.ink_width, width, 0.5);
  }
}

TEST(LineDrawing, HardEdgedRingIsTracedToo) {
  // No anti-aliasing (a bitmap export): ink where a pixel is more than half covered. The ink's
  // edges are then pixel staircases, up to half a pixel off the circle where the steps are long
  // (near the axes); a larger smoothing keeps the tangents close to the circle's.
  for (const dvec2 c : {dvec2(200.5, 200.5), dvec2(200.3, 199.6)}) {
    Image image = draw(400, 400, ring(c, 80, 4));
    for (float& s : image.pixels) s = s < 0.5f ? 0.0f : 1.0f;
    LineDrawingOptions options;
    options.smoothing = 3;
    const LineDrawing d = trace_line_drawing(image, options, "hard.png");
    ASSERT_EQ(d.regions.size(), 1u);
    expect_well_formed(d.regions[0].outline, c);
    const CircleFit fit = fit_circle(d.regions[0].outline, c, 80);
    EXPECT_LT(fit.max_error, 0.45);
    EXPECT_NEAR(fit.mean_radius, 80, 0.1);
    EXPECT_LT(fit.max_tangent_degrees, 5.0);
    EXPECT_NEAR(d.ink_width, 4, 0.5);  // diagonal cross-sections of a bitmap ring are 3.5 or 4.2 px
  }
}

TEST(LineDrawing, TiltedSquareHasStraightSidesWithoutStaircase) {
  // A square ring turned by 20 degrees: along each side (away from the corners) the outline
  // stays on the ink's middle line and its tangent stays parallel to the side.
  const dvec2 c(160.2, 159.7);
  const double a = 20 * kPi / 180, half = 90;
  const dvec2 e1(std::cos(a), std::sin(a)), e2(-std::sin(a), std::cos(a));
  const dvec2 k[4] = {c + half * (e1 + e2), c + half * (-e1 + e2), c + half * (-e1 - e2), c + half * (e1 - e2)};
  Shape square = bar(k[0], k[1], 4);
  for (int i = 1; i < 4; ++i) square = join(square, bar(k[i], k[(i + 1) % 4], 4));
  const LineDrawing d = trace_line_drawing(draw(320, 320, square), {}, "square.png");
  ASSERT_EQ(d.regions.size(), 1u);
  expect_well_formed(d.regions[0].outline, c);
  // The ink's middle is the square of half side `half`; its square corners are filled ink, so
  // the middle there is the Voronoi split between inside and outside paper (not tested).
  double worst_offset = 0, worst_degrees = 0;
  int tested = 0;
  const Polyline& line = d.regions[0].outline;
  for (std::size_t i = 0; i < line.points.size(); ++i) {
    const dvec2 q = line.points[i] - c;
    const double x = glm::dot(q, e1), y = glm::dot(q, e2);
    const bool on_x_side = std::abs(y) < half - 12 && std::abs(std::abs(x) - half) < 3;
    const bool on_y_side = std::abs(x) < half - 12 && std::abs(std::abs(y) - half) < 3;
    if (!on_x_side && !on_y_side) continue;
    ++tested;
    worst_offset = std::max(worst_offset, std::abs((on_x_side ? std::abs(x) : std::abs(y)) - half));
    const dvec2 side = on_x_side ? e2 : e1;
    const double cross = std::abs(line.tangents[i][0].x * side.y - line.tangents[i][0].y * side.x);
    worst_degrees = std::max(worst_degrees, std::asin(std::min(1.0, cross)) * 180 / kPi);
  }
  EXPECT_GT(tested, 4 * 140);
  EXPECT_LT(worst_offset, 0.25);
  EXPECT_LT(worst_degrees, 1.5);
}

TEST(LineDrawing, NestedRingsAreChildrenOfTheRegionAroundThem) {
  const dvec2 c(200.4, 199.8);
  const Shape rings = join(join(ring(c, 150, 4), ring(c, 90, 4)), ring(c, 40, 3));
  const LineDrawing d = trace_line_drawing(draw(400, 400, rings), {}, "nested.png");
  ASSERT_EQ(d.regions.size(), 3u);
  const double radius[3] = {150, 90, 40};
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE("region " + std::to_string(k));
    EXPECT_EQ(d.regions[std::size_t(k)].depth, k);  // parents before children
    EXPECT_EQ(d.regions[std::size_t(k)].parent, k - 1);
    expect_well_formed(d.regions[std::size_t(k)].outline, c);
    // The outline is the outer boundary only (the hole left by the child is ignored).
    const CircleFit fit = fit_circle(d.regions[std::size_t(k)].outline, c, radius[k]);
    EXPECT_LT(fit.max_error, 0.35);
  }
  // Areas are the paper between the rings.
  EXPECT_NEAR(d.regions[0].area, kPi * (148.0 * 148.0 - 92.0 * 92.0), 2 * kPi * 240);
  EXPECT_NEAR(d.regions[2].area, kPi * 38.5 * 38.5, 2 * kPi * 38.5);
}

TEST(LineDrawing, RegionsSharingALineMeetAlongItsMiddle) {
  // A circle split by a vertical diameter: two depth-0 halves whose outlines both run along the
  // middle of the shared line, x = c.x.
  const dvec2 c(256.4, 256.2);
  const Shape split = join(ring(c, 100, 4), bar(c - dvec2(0, 100), c + dvec2(0, 100), 4));
  const LineDrawing d = trace_line_drawing(draw(512, 512, split), {}, "split.png");
  ASSERT_EQ(d.regions.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    SCOPED_TRACE("region " + std::to_string(k));
    EXPECT_EQ(d.regions[k].depth, 0);
    EXPECT_EQ(d.regions[k].parent, -1);
    const Polyline& line = d.regions[k].outline;
    const double side = line.points[0].x < c.x ? -1 : 1;  // a point on the arc tells the half
    expect_well_formed(line, c + dvec2(side * 50, 0));
    int near_line = 0;
    double worst = 0;
    for (const dvec2& p : line.points) {
      if (std::abs(p.x - c.x) > 3 || std::abs(p.y - c.y) > 80) continue;
      ++near_line;
      worst = std::max(worst, std::abs(p.x - c.x));
    }
    EXPECT_GT(near_line, 150);
    EXPECT_LT(worst, 0.5);
    // Away from the shared line the outline follows the circle's ink middle.
    double worst_arc = 0;
    for (const dvec2& p : line.points)
      if (std::abs(p.x - c.x) > 10) worst_arc = std::max(worst_arc, std::abs(glm::length(p - c) - 100));
    EXPECT_LT(worst_arc, 0.35);
  }
  EXPECT_NEAR(d.ink_width, 4, 0.5);
}

TEST(LineDrawing, SmallGapsAreClosedAndWiderOnesLeaveTheRegionOpen) {
  const dvec2 c(128.3, 128.0);
  // A gap exactly g pixel rows high (rows 128 .. 128 + g - 1) through the ring's right side.
  const auto gapped = [&](int g) { return draw(256, 256, cut(ring(c, 80, 4), box(200, 128, 256, 128.0 + g))); };
  LineDrawingOptions options;
  for (const int g : {1, 2}) {
    options.close_gaps = 2;
    const LineDrawing d = trace_line_drawing(gapped(g), options, "gap.png");
    ASSERT_EQ(d.regions.size(), 1u) << "gap " << g;
    EXPECT_LT(fit_circle(d.regions[0].outline, c, 80).max_error, 0.6) << "gap " << g;
  }
  options.close_gaps = 0;
  try {
    trace_line_drawing(gapped(1), options, "gap.png");
    ADD_FAILURE() << "a 1 px gap with close_gaps = 0 is open";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "gap.png: no closed region: draw closed outlines; gaps wider than 0 pixels leave a region open");
  }
  options.close_gaps = 2;
  EXPECT_THROW(trace_line_drawing(gapped(3), options, "gap.png"), Error);
  options.close_gaps = 3;
  EXPECT_EQ(trace_line_drawing(gapped(3), options, "gap.png").regions.size(), 1u);
}

TEST(LineDrawing, SpecksBelowMinAreaAreIgnored) {
  // Tiny closed rings: one enclosing ~12 pixels (a speck), one ~50 (a region).
  const Shape drawing = join(join(ring({100.3, 100.1}, 60, 3), ring({200.5, 40.5}, 3, 2)), ring({200.5, 200.5}, 5, 2));
  const Image image = draw(256, 256, drawing);
  const LineDrawing d = trace_line_drawing(image, {}, "specks.png");
  ASSERT_EQ(d.regions.size(), 2u);
  for (const auto& r : d.regions) {
    EXPECT_GE(r.area, 16);
    EXPECT_EQ(r.depth, 0);
  }
  LineDrawingOptions options;
  options.min_area = 100;
  const LineDrawing big = trace_line_drawing(image, options, "specks.png");
  ASSERT_EQ(big.regions.size(), 1u);
  EXPECT_LT(fit_circle(big.regions[0].outline, {100.3, 100.1}, 60).max_error, 0.35);
}

TEST(LineDrawing, GreyAndTransparentStrokesAreNotInk) {
  const dvec2 c(128.2, 128.6);
  const Shape outline = ring(c, 80, 4);
  const Shape divider = bar(c - dvec2(0, 80), c + dvec2(0, 80), 4);
  // A light grey diameter (Y = 0.6 > 0.5) does not split the circle; a dark one (0.3) does.
  const auto with_divider = [&](double grey) {
    Image image = draw(256, 256, outline);
    const Image line = draw(256, 256, divider, grey);
    for (std::size_t i = 0; i < image.pixels.size(); ++i) image.pixels[i] = std::min(image.pixels[i], line.pixels[i]);
    return image;
  };
  EXPECT_EQ(trace_line_drawing(with_divider(0.6), {}, "grey.png").regions.size(), 1u);
  EXPECT_EQ(trace_line_drawing(with_divider(0.3), {}, "grey.png").regions.size(), 2u);
  // A grey-only drawing has no ink, unless the threshold is raised above its grey.
  const Image grey = draw(256, 256, outline, 0.6);
  EXPECT_THROW(trace_line_drawing(grey, {}, "grey.png"), Error);
  LineDrawingOptions options;
  options.ink_threshold = 0.65;
  EXPECT_EQ(trace_line_drawing(grey, options, "grey.png").regions.size(), 1u);

  // Colour: a blue ring is dark (Y = 0.0722), a green one light (Y = 0.7152).
  const Image cover = draw(256, 256, outline);
  for (const int channel : {1, 2}) {
    Image rgb(256, 256, 3, 1.0f, Encoding::SRGB);
    for (int v = 0; v < 256; ++v)
      for (int u = 0; u < 256; ++u)
        for (int k = 0; k < 3; ++k)
          if (k != channel) rgb.at(u, v, k) = cover.at(u, v);
    if (channel == 2) {
      EXPECT_EQ(trace_line_drawing(rgb, {}, "blue.png").regions.size(), 1u);
    } else {
      EXPECT_THROW(trace_line_drawing(rgb, {}, "green.png"), Error);
    }
  }

  // Alpha < 0.5 is paper: a black divider at alpha 0.3 (grey + alpha, and RGBA) splits nothing.
  const Image bar_cover = draw(256, 256, divider);
  Image ga(256, 256, 2, 1.0f), rgba(256, 256, 4, 1.0f);
  for (int v = 0; v < 256; ++v)
    for (int u = 0; u < 256; ++u) {
      const bool on_bar = bar_cover.at(u, v) < 0.5f && cover.at(u, v) > 0.5f;
      ga.at(u, v, 0) = on_bar ? 0.0f : cover.at(u, v);
      ga.at(u, v, 1) = on_bar ? 0.3f : 1.0f;
      for (int k = 0; k < 3; ++k) rgba.at(u, v, k) = ga.at(u, v, 0);
      rgba.at(u, v, 3) = ga.at(u, v, 1);
    }
  EXPECT_EQ(trace_line_drawing(ga, {}, "ga.png").regions.size(), 1u);
  EXPECT_EQ(trace_line_drawing(rgba, {}, "rgba.png").regions.size(), 1u);
  for (int v = 0; v < 256; ++v)  // the same divider, opaque
    for (int u = 0; u < 256; ++u) ga.at(u, v, 1) = 1.0f;
  EXPECT_EQ(trace_line_drawing(ga, {}, "ga.png").regions.size(), 2u);
}

TEST(LineDrawing, BlankOrEmptyDrawingsAreErrors) {
  const auto message = [](const Image& image) {
    try {
      trace_line_drawing(image, {}, "drawing.png");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(Image(64, 48, 3, 1.0f)),
            "drawing.png: no ink below the threshold 0.5: is this a line drawing (dark lines on light paper)? try "
            "--ink-threshold");
  EXPECT_EQ(message(Image()).rfind("drawing.png: ", 0), 0u) << message(Image());
  // Ink that encloses nothing: a straight stroke.
  EXPECT_EQ(message(draw(64, 64, bar({10, 32}, {54, 32}, 3))),
            "drawing.png: no closed region: draw closed outlines; gaps wider than 2 pixels leave a region open");
}

}  // namespace
}  // namespace mock3d
