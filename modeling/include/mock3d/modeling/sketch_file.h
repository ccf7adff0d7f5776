#pragma once
// Sketch files ("format": "mock3d-sketch/1", docs/sketch-format.md) and the other inputs of
// `mock3d sketch`: SVG drawings and raster line drawings, each turned into the same Sketch.
//
// Every key is optional with a documented default except "format" and "curves" (and each
// curve's "type" and "path"); unknown keys and bad values are Errors naming the file and the
// key path ("leaf.json: curves[2].path: unknown command 'K' at character 7",
// "leaf.json: curves[0].rim_tilte: unknown key (did you mean \"rim_tilt\"?)").
#include <string>

#include "mock3d/modeling/line_drawing.h"
#include "mock3d/modeling/sketch.h"
#include "mock3d/modeling/svg_document.h"

namespace mock3d::modeling {

inline constexpr const char* kSketchFormat = "mock3d-sketch/1";

/// Largest canvas: 16384 pixels a side and 2^26 pixels in all (8192 x 8192), checked before
/// anything is allocated.
inline constexpr int kMaxSketchSide = 16384;
inline constexpr long long kMaxSketchPixels = 1ll << 26;

/// Reads and validates a sketch file.
Sketch load_sketch(const std::string& path);

/// Parses sketch JSON; `source` names it in errors.
Sketch parse_sketch(const std::string& json_text, const std::string& source);

/// Serialises a sketch with every key written (paths as their path data).
std::string sketch_to_json(const Sketch& sketch);

/// Writes sketch_to_json(sketch) to `path` through a temporary file and a rename.
void save_sketch(const Sketch& sketch, const std::string& path);

/// An SVG drawing as a sketch: the canvas from its viewBox (else width and height), each
/// drawable element a curve (transforms applied) whose type follows the attribute rule of
/// docs/sketch-format.md ("SVG drawings"): data-mock3d-type, a class mock3d-<type>, a label or id
/// (of the element or a group around it, an Inkscape layer) starting with the type's name, else
/// silhouette for a closed filled shape and crease for the rest; data-mock3d-<key> attributes set
/// the curve's other keys.
Sketch sketch_from_svg(const SvgDocument& svg, const std::string& source);

/// A traced line drawing as a sketch: each region a silhouette, nested regions in front of the
/// region they lie in.
Sketch sketch_from_line_drawing(const LineDrawing& drawing, const std::string& source);

/// The sketch on a canvas `factor` times as large (rounded to whole pixels, at least 1): every
/// path scaled about the canvas's top-left corner, blur widths scaled with it. For a coarse
/// preview while a curve is dragged, or the same drawing at another resolution.
Sketch scaled_sketch(const Sketch& sketch, double factor);

struct SketchInputOptions {
  LineDrawingOptions drawing;  ///< for raster line drawings
};

/// Any input of `mock3d sketch` by its extension: .json (a sketch file), .svg (a drawing), else a
/// raster image read through OpenImageIO (a line drawing; its size checked before its pixels are
/// read).
Sketch read_sketch_input(const std::string& path, const SketchInputOptions& options = {});

}  // namespace mock3d::modeling
