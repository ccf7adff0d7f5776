// SVG documents (svg_document.h): the canvas from viewBox or width/height with units, transform
// lists composed down the tree, skipped and hidden elements, fill/stroke resolution, labels and
// data attributes, shapes as exact paths, and errors that name the file, the line and the attribute.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <string>

#include "mock3d/core/error.h"
#include "mock3d/modeling/sketch_file.h"
#include "mock3d/modeling/svg_document.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

using glm::dvec2;
using modeling::Affine2;
using modeling::parse_svg_document;
using modeling::SvgDocument;
using modeling::SvgElement;

constexpr double kPi = 3.14159265358979323846;

/// An SVG file around `body` with a 100 x 80 viewBox at the origin.
std::string svg(const std::string& body, const std::string& root_attributes = "viewBox=\"0 0 100 80\"") {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" "
         "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" " +
         root_attributes + ">\n" + body + "\n</svg>\n";
}

SvgDocument parse(const std::string& text) {
  return parse_svg_document(text, "d.svg");
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const SvgElement& by_id(const SvgDocument& doc, const std::string& id) {
  for (const SvgElement& e : doc.elements)
    if (e.id == id) return e;
  ADD_FAILURE() << "no element " << id;
  static const SvgElement none;
  return none;
}

/// 3 x 3 row-major homogeneous matrices, multiplied independently of Affine2.
using M3 = std::array<double, 9>;
M3 mul(const M3& x, const M3& y) {
  M3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[3 * i + j] += x[3 * i + k] * y[3 * k + j];
  return r;
}
M3 translate(double x, double y) {
  return {1, 0, x, 0, 1, y, 0, 0, 1};
}
M3 scale(double x, double y) {
  return {x, 0, 0, 0, y, 0, 0, 0, 1};
}
M3 rotate(double deg) {
  const double r = deg * kPi / 180;
  return {std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r), 0, 0, 0, 1};
}

void expect_affine(const Affine2& got, const M3& want, double tol, const std::string& what) {
  EXPECT_NEAR(got.a, want[0], tol) << what;
  EXPECT_NEAR(got.c, want[1], tol) << what;
  EXPECT_NEAR(got.e, want[2], tol) << what;
  EXPECT_NEAR(got.b, want[3], tol) << what;
  EXPECT_NEAR(got.d, want[4], tol) << what;
  EXPECT_NEAR(got.f, want[5], tol) << what;
}

/// Perimeter of an ellipse by the midpoint rule on 200000 steps (error far below 1e-6 here).
double ellipse_perimeter(double a, double b) {
  const int n = 200000;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * kPi * (i + 0.5) / n;
    sum += std::hypot(a * std::sin(t), b * std::cos(t));
  }
  return sum * 2 * kPi / n;
}

double flattened_length(const SvgElement& e, double tol) {
  return modeling::polyline_length(modeling::flatten_path(e.path, tol, e.to_canvas));
}

// ---------------------------------------------------------------------------------------------
// Canvas

TEST(SvgDocument, ViewBoxGivesTheCanvasAndTranslatesItsCorner) {
  const SvgDocument doc = parse(svg("", "viewBox=\"-10, 5 200.4,99.6\" width=\"10cm\" height=\"100%\""));
  EXPECT_EQ(doc.width, 200);
  EXPECT_EQ(doc.height, 100);
  EXPECT_EQ(doc.view_transform.apply({-10, 5}), dvec2(0, 0));
  const dvec2 corner = doc.view_transform.apply({190.4, 104.6});
  EXPECT_NEAR(corner.x, 200.4, 1e-12);
  EXPECT_NEAR(corner.y, 99.6, 1e-12);
}

TEST(SvgDocument, WidthAndHeightWithUnits) {
  const std::pair<const char*, int> cases[] = {{"100", 100},   {"100px", 100}, {"72pt", 96}, {"6pc", 96},
                                               {"25.4mm", 96}, {"2.54cm", 96}, {"1in", 96},  {"10.4", 10},
                                               {"10.6", 11},   {" 3e1 ", 30},  {"0.2", 1}};
  for (const auto& [value, px] : cases) {
    const SvgDocument doc = parse(svg("", "width=\"" + std::string(value) + "\" height=\"2in\""));
    EXPECT_EQ(doc.width, px) << value;
    EXPECT_EQ(doc.height, 192) << value;
    EXPECT_EQ(doc.view_transform.apply({3, 4}), dvec2(3, 4)) << "no viewBox: user units are pixels";
  }
  EXPECT_EQ(error_of(svg("", "width=\"100%\" height=\"10\"")),
            "d.svg: line 1: svg: width: \"100%\" is a percentage; only absolute lengths are supported (px, pt, pc, "
            "mm, cm, in)");
  EXPECT_EQ(error_of(svg("", "width=\"10\"")),
            "d.svg: line 1: svg: height: missing: the <svg> needs a viewBox, or a width and a height, to give the "
            "canvas size");
  EXPECT_EQ(error_of(svg("", "width=\"10em\" height=\"10\"")),
            "d.svg: line 1: svg: width: \"10em\": unknown unit \"em\" (use px, pt, pc, mm, cm or in)");
  EXPECT_NE(error_of(svg("", "viewBox=\"0 0 -5 10\"")).find("viewBox: the canvas size must be positive"),
            std::string::npos);
  EXPECT_NE(error_of(svg("", "viewBox=\"0 0 10\"")).find("is not 4 numbers"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Transforms

TEST(SvgDocument, TransformListMatchesTheMatrixComposedByHand) {
  const SvgDocument doc =
      parse(svg("<path id=\"p\" d=\"M0 0\" transform=\" rotate(30, 5, 7) scale(2 3)skewX(20),skewY(-10) translate(4) "
                "matrix(1,2,3,4,5,6) scale(-0.5) rotate(-45)\"/>",
                "viewBox=\"1 2 10 10\""));
  const double tx = std::tan(20 * kPi / 180), ty = std::tan(-10 * kPi / 180);
  M3 want = translate(-1, -2);  // the viewBox corner
  for (const M3& m :
       {mul(mul(translate(5, 7), rotate(30)), translate(-5, -7)), scale(2, 3), M3{1, tx, 0, 0, 1, 0, 0, 0, 1},
        M3{1, 0, 0, ty, 1, 0, 0, 0, 1}, translate(4, 0), M3{1, 3, 5, 2, 4, 6, 0, 0, 1}, scale(-0.5, -0.5), rotate(-45)})
    want = mul(want, m);
  expect_affine(by_id(doc, "p").to_canvas, want, 1e-12, "transform list");
}

TEST(SvgDocument, NestedGroupsComposeTheirTransforms) {
  const SvgDocument doc =
      parse(svg("<g transform=\"translate(10,20)\">\n"
                "  <g transform=\"scale(2)\">\n"
                "    <circle id=\"c\" cx=\"3\" cy=\"0\" r=\"1\" transform=\"rotate(90)\"/>\n"
                "  </g>\n"
                "  <rect id=\"r\" width=\"1\" height=\"1\"/>\n"
                "</g>",
                "viewBox=\"-5 0 100 100\""));
  const SvgElement& c = by_id(doc, "c");
  // (3, 0) -> rotate(90) (0, 3) -> scale(2) (0, 6) -> translate (10, 26) -> viewBox (15, 26).
  const dvec2 p = c.to_canvas.apply({3, 0});
  EXPECT_NEAR(p.x, 15, 1e-12);
  EXPECT_NEAR(p.y, 26, 1e-12);
  EXPECT_EQ(c.line, 4);
  const dvec2 q = by_id(doc, "r").to_canvas.apply({1, 1});
  EXPECT_NEAR(q.x, 16, 1e-12);
  EXPECT_NEAR(q.y, 21, 1e-12);
  // The circle's geometry stays in user units; flattened through to_canvas it is a circle of radius 2.
  const auto lines = modeling::flatten_path(c.path, 0.001, c.to_canvas);
  ASSERT_EQ(lines.size(), 1u);
  for (const dvec2 v : lines[0].points) ASSERT_NEAR(glm::length(v - dvec2(15, 26)), 2.0, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// What is read, what is skipped

TEST(SvgDocument, SkipsDefinitionsAndHiddenElements) {
  const SvgDocument doc = parse(svg(R"(
    <defs><path id="in-defs" d="M0 0 L1 1"/></defs>
    <clipPath><rect id="in-clip" width="1" height="1"/></clipPath>
    <mask><rect id="in-mask" width="1" height="1"/></mask>
    <symbol><rect id="in-symbol" width="1" height="1"/></symbol>
    <pattern><rect id="in-pattern" width="1" height="1"/></pattern>
    <marker><rect id="in-marker" width="1" height="1"/></marker>
    <metadata><rect id="in-metadata" width="1" height="1"/></metadata>
    <g display="none"><rect id="hidden-group" width="1" height="1"/></g>
    <g style="opacity:1; display : none"><g><rect id="hidden-style-group" width="1" height="1"/></g></g>
    <rect id="hidden" display="none" width="1" height="1"/>
    <rect id="hidden-style" style="display:none" width="1" height="1"/>
    <use href="#in-defs"/>
    <text id="text">hello</text>
    <circle id="zero" r="0"/>
    <path id="empty" d=""/>
    <polyline id="one-point" points="1 1"/>
    <g display="inline"><a><rect id="shown" width="1" height="1"/></a></g>
    <line id="line" x1="1" y1="2" x2="3" y2="4"/>)"));
  ASSERT_EQ(doc.elements.size(), 2u);
  EXPECT_EQ(doc.elements[0].id, "shown");
  EXPECT_EQ(doc.elements[0].element, "rect");
  EXPECT_EQ(doc.elements[1].id, "line");
}

TEST(SvgDocument, NamespacePrefixesAreAccepted) {
  const SvgDocument doc = parse_svg_document(
      "<svg:svg xmlns:svg=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 10 10\"><svg:g><svg:circle r=\"1\"/></svg:g>"
      "</svg:svg>",
      "p.svg");
  ASSERT_EQ(doc.elements.size(), 1u);
  EXPECT_EQ(doc.elements[0].element, "circle");
}

TEST(SvgDocument, FillAndStrokeFromStyleAttributesAndAncestors) {
  const SvgDocument doc = parse(svg(R"(
    <path id="default" d="M0 0 L1 0"/>
    <g fill="red" stroke="#00f" style="stroke-width:2">
      <path id="inherits" d="M0 0 L1 0"/>
      <path id="attribute" fill="blue" d="M0 0 L1 0"/>
      <path id="style-wins" fill="blue" style="stroke:none;fill: green !important" d="M0 0 L1 0"/>
      <g style="fill:yellow"><path id="nested" d="M0 0 L1 0" fill="inherit"/></g>
      <path id="none" fill="none" d="M0 0 L1 0"/>
    </g>)"));
  EXPECT_EQ(by_id(doc, "default").fill, "black");
  EXPECT_EQ(by_id(doc, "default").stroke, "none");
  EXPECT_EQ(by_id(doc, "inherits").fill, "red");
  EXPECT_EQ(by_id(doc, "inherits").stroke, "#00f");
  EXPECT_EQ(by_id(doc, "attribute").fill, "blue");
  EXPECT_EQ(by_id(doc, "style-wins").fill, "green");
  EXPECT_EQ(by_id(doc, "style-wins").stroke, "none");
  EXPECT_EQ(by_id(doc, "nested").fill, "yellow");
  EXPECT_EQ(by_id(doc, "none").fill, "none");
}

TEST(SvgDocument, LabelsIdsClassesAndDataAttributes) {
  const SvgDocument doc = parse(svg(R"(
    <g inkscape:groupmode="layer" inkscape:label="Creases" id="layer1" class="a b"
       data-mock3d-type="crease" data-mock3d-depth="2">
      <g id="inner" data-mock3d-depth="3">
        <path id="p1" inkscape:label="my curve" class="c" data-mock3d-width="4" data-other="x" d="M0 0 L1 1"/>
      </g>
    </g>)"));
  const SvgElement& e = by_id(doc, "p1");
  EXPECT_EQ(e.label, "my curve");
  EXPECT_EQ(e.classes, "c");
  EXPECT_EQ(e.ancestor_labels, (std::vector<std::string>{"", "Creases"}));
  EXPECT_EQ(e.ancestor_ids, (std::vector<std::string>{"inner", "layer1"}));
  EXPECT_EQ(e.ancestor_classes, (std::vector<std::string>{"", "a b"}));
  using KV = std::pair<std::string, std::string>;
  EXPECT_EQ(e.data, (std::vector<KV>{{"width", "4"}, {"depth", "3"}, {"type", "crease"}}));
  EXPECT_EQ(e.line, 6);
}

// ---------------------------------------------------------------------------------------------
// Shapes

TEST(SvgDocument, RoundedRectangleHasTheRightPerimeter) {
  const SvgDocument doc = parse(svg(R"(
    <rect id="round" x="10" y="5" width="40" height="30" rx="5"/>
    <rect id="ry-only" x="10" y="5" width="40" height="30" ry="5"/>
    <rect id="clamped" width="40" height="30" rx="30" ry="5"/>
    <rect id="pill" width="40" height="10" rx="50"/>
    <rect id="square" x="1" y="2" width="40" height="30"/>)"));
  const double tol = 1e-4, slack = 2 * kPi * tol / 3 + 1e-9;  // chords fall short of arcs by at most this
  const double round = 2 * (40 + 30) - 8 * 5 + 2 * kPi * 5;
  EXPECT_NEAR(flattened_length(by_id(doc, "round"), tol), round - slack / 2, slack / 2);
  EXPECT_NEAR(flattened_length(by_id(doc, "ry-only"), tol), round - slack / 2, slack / 2) << "rx = ry when only ry";
  // rx clamps to half the width (20): no top/bottom edges, sides 30 - 10, corners a 20 x 5 ellipse.
  EXPECT_NEAR(flattened_length(by_id(doc, "clamped"), tol), 2 * 20 + ellipse_perimeter(20, 5), 2 * slack);
  // rx = ry = 50 clamp independently to 20 and 5.
  EXPECT_NEAR(flattened_length(by_id(doc, "pill"), tol), ellipse_perimeter(20, 5), 2 * slack);
  EXPECT_NEAR(flattened_length(by_id(doc, "square"), tol), 140, 1e-12);
  // The rounded rectangle's points stay inside its box and touch its edges.
  const auto lines = modeling::flatten_path(by_id(doc, "round").path, tol);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_TRUE(lines[0].closed);
  for (const dvec2 p : lines[0].points) {
    EXPECT_GE(p.x, 10 - 1e-12);
    EXPECT_LE(p.x, 50 + 1e-12);
    EXPECT_GE(p.y, 5 - 1e-12);
    EXPECT_LE(p.y, 35 + 1e-12);
  }
}

TEST(SvgDocument, CirclesEllipsesLinesAndPolygons) {
  const SvgDocument doc = parse(svg(R"(
    <circle id="circle" cx="50" cy="40" r="12"/>
    <ellipse id="ellipse" cx="20" cy="20" rx="10" ry="4"/>
    <ellipse id="auto" cx="20" cy="20" rx="3"/>
    <line id="line" x1="1" y1="2" x2="4" y2="6"/>
    <polygon id="polygon" points="0,0 30,0 30 40"/>
    <polyline id="polyline" points="0,0,30,0 30,40"/>)"));
  const double tol = 1e-4, slack = 2 * kPi * tol / 3 + 1e-9;
  const SvgElement& circle = by_id(doc, "circle");
  ASSERT_EQ(circle.path.subpaths.size(), 1u);
  EXPECT_EQ(circle.path.subpaths[0].segments.size(), 2u);
  EXPECT_NEAR(flattened_length(circle, tol), 2 * kPi * 12, slack);
  const SvgElement& ellipse = by_id(doc, "ellipse");
  EXPECT_EQ(ellipse.path.subpaths[0].segments.size(), 4u);
  EXPECT_NEAR(flattened_length(ellipse, tol), ellipse_perimeter(10, 4), slack + 1e-6);
  EXPECT_NEAR(flattened_length(by_id(doc, "auto"), tol), 2 * kPi * 3, slack);
  EXPECT_NEAR(flattened_length(by_id(doc, "line"), tol), 5, 1e-12);
  EXPECT_TRUE(by_id(doc, "polygon").path.subpaths[0].closed);
  EXPECT_NEAR(flattened_length(by_id(doc, "polygon"), tol), 120, 1e-12);
  EXPECT_FALSE(by_id(doc, "polyline").path.subpaths[0].closed);
  EXPECT_NEAR(flattened_length(by_id(doc, "polyline"), tol), 70, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Errors

TEST(SvgDocument, AttributeErrorsNameTheLineElementAndAttribute) {
  EXPECT_EQ(error_of(svg("<g>\n<circle r=\"abc\"/>\n</g>")), "d.svg: line 3: circle: r: \"abc\" is not a number");
  EXPECT_EQ(error_of(svg("\n<circle r=\"-2\"/>")), "d.svg: line 3: circle: r: \"-2\" is negative");
  EXPECT_EQ(error_of(svg("<rect width=\"10\" height=\"1e999\"/>")),
            "d.svg: line 2: rect: height: \"1e999\" is out of range");
  EXPECT_EQ(error_of(svg("<path d=\"M0 0 L1 1 K2\"/>")), "d.svg: line 2: path: d: unknown command 'K' at character 11");
  EXPECT_EQ(error_of(svg("\n\n<g transform=\"rotate(1 2)\"><path d=\"M0 0\"/></g>")),
            "d.svg: line 4: g: transform: rotate takes 1 or 3 numbers (angle, or angle cx cy), not 2 at character 1 of "
            "\"rotate(1 2)\"");
  EXPECT_EQ(error_of(svg("<path transform=\"translate(1) spin(3)\" d=\"M0 0\"/>")),
            "d.svg: line 2: path: transform: unknown transform \"spin\" at character 14 of \"translate(1) spin(3)\"");
  EXPECT_EQ(error_of(svg("<path transform=\"scale(1 x)\" d=\"M0 0\"/>")),
            "d.svg: line 2: path: transform: expected a number or ')', found 'x' at character 9 of \"scale(1 x)\"");
  EXPECT_EQ(error_of(svg("<polygon points=\"1 2 3\"/>")),
            "d.svg: line 2: polygon: points: odd number of coordinates (3); points are x,y pairs");
  EXPECT_EQ(error_of(svg("<polygon points=\"1 2 3 y\"/>")),
            "d.svg: line 2: polygon: points: \"1 2 3 y\": expected a number at character 7");
  EXPECT_EQ(error_of(svg("<circle r=\"50%\"/>")),
            "d.svg: line 2: circle: r: \"50%\" is a percentage; only absolute lengths are supported (px, pt, pc, mm, "
            "cm, in)");
}

TEST(SvgDocument, FilesThatAreNotSvg) {
  const std::string broken = error_of("<svg viewBox=\"0 0 1 1\">\n<g>\n<path d=\"M0 0\">\n</svg>");
  EXPECT_EQ(broken.rfind("d.svg: line 4: not valid XML: ", 0), 0u) << broken;
  const std::string text = error_of("just some text\nand more");
  EXPECT_EQ(text, "d.svg: not an SVG file: no XML element in it");
  EXPECT_EQ(error_of(std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16)), "d.svg: not an SVG file: no XML element in it");
  EXPECT_EQ(error_of(""), "d.svg: not an SVG file: no XML element in it");
  EXPECT_EQ(error_of("<svg viewBox=\"0 0 1 1\">\n<path d=\"M0 0\"/>\n<g x=1/>\n</svg>"),
            "d.svg: line 3: not valid XML: error parsing element attribute")
      << "the line of the bad attribute";
  EXPECT_EQ(error_of("<?xml version=\"1.0\"?>\n<html><body/></html>"),
            "d.svg: line 2: html: not an SVG file: the root element is <html>, not <svg>");
  EXPECT_EQ(error_of("\x1f\x8b\x08"),
            "d.svg: is a compressed SVG (.svgz, gzip); decompress it first (gunzip -S .svgz)");
  for (const std::string& message : {broken, text}) EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(SvgDocument, ReadsFilesAndRefusesMissingAndHugeOnes) {
  namespace fs = std::filesystem;
  const std::string dir = test::temp_dir();
  const std::string good = dir + "/good.svg";
  {
    std::ofstream out(good, std::ios::binary);
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\r\n<!-- Inkscape -->\r\n"
        << svg("<g>\r\n\r\n<circle id=\"c\" r=\"3\"/></g>", "width=\"20mm\" height=\"10mm\"");
  }
  const SvgDocument doc = modeling::read_svg_document(good);
  EXPECT_EQ(doc.width, 76);  // 20 mm = 75.59 px
  EXPECT_EQ(doc.height, 38);
  ASSERT_EQ(doc.elements.size(), 1u);
  EXPECT_EQ(doc.elements[0].line, 6);

  const std::string missing = dir + "/missing.svg";
  EXPECT_THROW(
      {
        try {
          modeling::read_svg_document(missing);
        } catch (const Error& e) {
          EXPECT_EQ(std::string(e.what()), missing + ": no such file");
          throw;
        }
      },
      Error);

  const std::string huge = dir + "/huge.svg";
  { std::ofstream out(huge, std::ios::binary); }
  fs::resize_file(huge, (std::uintmax_t(64) << 20) + 1);  // sparse: no disk used
  try {
    modeling::read_svg_document(huge);
    ADD_FAILURE() << "a file over 64 MiB was read";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), huge +
                                         ": 67108865 bytes exceeds the limit of 64 MiB for SVG files; refused "
                                         "before reading");
  }
  fs::remove(huge);
}

}  // namespace
}  // namespace mock3d

namespace mock3d {
namespace {

TEST(SvgDocument, IdsThatAreNotUtf8BecomeUtf8AndTheSketchIsWritten) {
  // Found by the SVG fuzzer: an id in Latin-1 made the sketch file's writer throw.
  const std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"20\" height=\"20\"><path id=\"caf\xe9\" d=\"M 2 2 L 18 2 L 10 18 Z\"/></svg>";
  const modeling::SvgDocument doc = modeling::parse_svg_document(svg, "latin.svg");
  ASSERT_EQ(doc.elements.size(), 1u);
  EXPECT_EQ(doc.elements[0].id, "caf\xc3\xa9");
  const modeling::Sketch sketch = modeling::sketch_from_svg(doc, "latin.svg");
  EXPECT_NE(modeling::sketch_to_json(sketch).find("caf\xc3\xa9"), std::string::npos);
}

}  // namespace
}  // namespace mock3d
