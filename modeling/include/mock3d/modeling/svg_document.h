#pragma once
// Reading the drawable elements of an SVG file (Inkscape, Illustrator, Krita's vector layers,
// hand-written): their geometry in canvas pixels, with every transform applied, and the
// attributes the sketch reader uses to decide what each element is (docs/sketch-format.md,
// "SVG drawings").
#include <string>
#include <vector>

#include "mock3d/modeling/svg_path.h"

namespace mock3d::modeling {

/// One drawable element: <path>, <circle>, <ellipse>, <rect> (rx/ry rounded corners included),
/// <line>, <polygon> or <polyline>. Elements inside <defs>, <clipPath>, <mask>, <symbol>,
/// <pattern>, <marker>, and elements or groups with display="none" (attribute or style) are
/// skipped; <use>, nested <svg> viewports, <text>, <image> and CSS <style> sheets are not read.
/// Elements that draw nothing (an empty d, a zero radius or size, fewer than 2 points) are left out.
struct SvgElement {
  std::string element;  ///< "path", "circle", ...
  std::string id;       ///< its id attribute ("" when none)
  std::string label;    ///< inkscape:label ("" when none)
  /// The labels, ids and class lists of its ancestor groups (<g>, Inkscape layers), nearest
  /// first: "what layer is it in", for the type rule of the sketch reader. The three lists run in
  /// parallel, one entry per group ("" where a group has none); the root <svg> is not counted.
  std::vector<std::string> ancestor_labels, ancestor_ids, ancestor_classes;
  std::string classes;      ///< its class attribute as written
  /// data-mock3d-* attributes, nearest definition wins (the element's own, then its groups'),
  /// as (name without the "data-mock3d-" prefix, value) pairs: e.g. {"type", "crease"}.
  std::vector<std::pair<std::string, std::string>> data;
  std::string fill;         ///< resolved fill ("none" when not filled); SVG's default is "black"
  std::string stroke;       ///< resolved stroke ("none" when none)
  /// The geometry in the document's user units with no transform (as written), and the
  /// element's full transform to canvas pixels (its own, its ancestors', then the viewBox map).
  Path path;
  Affine2 to_canvas;
  /// Line number of the element in the file (for messages), 0 if unknown.
  int line = 0;
};

struct SvgDocument {
  /// The canvas in pixels: the viewBox's width and height (user units are pixels), else the
  /// width and height attributes converted to pixels at 96 per inch (px, pt, pc, mm, cm, in;
  /// a percentage or a missing size is an Error). Rounded to the nearest integer, at least 1.
  int width = 0, height = 0;
  /// viewBox -> canvas: translate by -(min-x, min-y) and, when width/height are also given,
  /// nothing else (the canvas is the viewBox, 1 user unit = 1 pixel: width="10cm" is then ignored).
  Affine2 view_transform;
  std::vector<SvgElement> elements;  ///< in document order (painting order: later in front)
};

/// Reads `path`. Errors (mock3d::Error) name the file and, where there is one, the line:
/// "drawing.svg: line 12: path: d: unknown command 'K' at character 7". A file that is not XML,
/// whose root is not <svg>, or that has no size is an Error; so is a file over 64 MiB.
SvgDocument read_svg_document(const std::string& path);

/// The same from SVG text already in memory; `source` names it in errors.
SvgDocument parse_svg_document(const std::string& text, const std::string& source);

}  // namespace mock3d::modeling
