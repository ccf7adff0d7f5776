#pragma once
// Sketching shape maps (SPEC §6, seed §4.3.2 and §4.3.5): closed outlines whose normals point
// outward (boundary-gradient interpolation, as in Lumo), interior strokes that pin or fold the
// normals, and diffusion curves (Orzan et al. 2008) with a value on each side, all solved into
// a shape map (+ displacement, colour and gloss maps) by Laplace's equation on the pixel grid.
// The file format is docs/sketch-format.md ("mock3d-sketch/1", sketch_file.h reads and writes it).
//
// Conventions (docs/conventions.md):
//  - Curves live in the canvas's pixel coordinates with SVG's orientation: x right, y DOWN,
//    (0, 0) the canvas's top-left corner, pixel (u, v) covering [u, u + 1] x [v, v + 1].
//  - "Left" of a curve is the left side as seen on screen when walking along it.
//  - Values are in the maps' own terms: normals (n0, n1) in scene space (x right, y UP), so the
//    top of a circle gets n1 = +1 (G = 1 in the shape map); displacement Z in [-1, 1] (stored as
//    (Z + 1) / 2); thickness and gloss in [0, 1]; colours sRGB-encoded RGBA in [0, 1].
//
// Discretisation (docs/sketch-format.md, "How a sketch is solved"): unknowns at pixel centres;
// a curve crossing the edge between two pixel centres at fraction t cuts that edge and ties each
// pixel to its own side's value at its true distance (weight 1/t, the symmetric second-order
// treatment of Gibou et al. 2002), so a curve lands to sub-pixel accuracy, values on the two
// sides of a curve never leak into each other, and close or crossing curves need no special
// case: each pixel sees the nearest crossing on each of its four edges.
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <glm/vec2.hpp>

#include "mock3d/core/image.h"
#include "mock3d/modeling/svg_path.h"

namespace mock3d::modeling {

enum class CurveType {
  Silhouette,  ///< a closed outline: normals point outward on it, interpolated inside
  Crease,      ///< an interior stroke: a ridge or valley, explicit normals on each side, or a fold
  Diffusion,   ///< a diffusion curve: values on each side for one target map
};

enum class DiffusionTarget { Displacement, Thickness, Colour, Gloss, Normal };

/// How a silhouette's normals are interpolated between its constraints.
enum class Interpolation {
  Harmonic,    ///< Laplace's equation: a circle gives exactly a hemisphere (the default)
  Biharmonic,  ///< the least squared Laplacian: smooth through interior curves, steeper sides
};

/// A silhouette's thickness T in [0, 1] (the shape map's blue channel).
enum class ThicknessProfile {
  Inflate,   ///< round: T ~ sqrt(d (2R - d)) from the distance d to the outline (a circle: a hemisphere)
  Constant,  ///< T = value everywhere inside
  Height,    ///< the height integrated from the silhouette's own normals (Poisson), rim at 0
};

enum class CreaseKind {
  Ridge,    ///< the two sides fold away from each other by `angle` (a hill along the stroke)
  Valley,   ///< the two sides fold toward each other by `angle`
  Normals,  ///< explicit normals on each side (`left`, `right`)
  Fold,     ///< an occluding fold: the `front` side turns away like an outline, the other passes behind
};

enum class Side { Left, Right };

/// A curve's value: 1 number (displacement Z, thickness, gloss), 2 (normal n0, n1) or 4 (colour
/// RGBA, sRGB-encoded); unused entries are 0.
using CurveValue = std::array<double, 4>;

/// Number of channels a diffusion target has (1, 2 for normals, 4 for colour).
int target_channels(DiffusionTarget target);

struct SketchCurve {
  CurveType type = CurveType::Silhouette;
  std::string name;          ///< optional; names it in messages and lets creases pick their silhouette
  std::string path_data;     ///< SVG path data as written (canvas pixels, y down)
  Path path;                 ///< the parsed path data

  // Silhouettes.
  double rim_tilt_degrees = 0;  ///< how far the rim normal tilts toward the viewer: 0 in the image plane
  double order = 0;             ///< depth order: higher is in front (the file's default is the curve's index)
  ThicknessProfile thickness = ThicknessProfile::Inflate;
  double thickness_value = 1.0;  ///< Constant: T; Inflate and Height: T at the thickest point (relative, below)
  Interpolation interpolation = Interpolation::Harmonic;
  double lift = 0.2;  ///< displacement step (in Z) it stands above the silhouette it lies on

  // Creases (and normal and thickness diffusion curves): the silhouette they belong to, by name;
  // empty: the front-most silhouette that contains most of the curve.
  std::string silhouette;
  CreaseKind crease = CreaseKind::Ridge;
  double angle_degrees = 60;  ///< ridge / valley: the angle between the two sides' normals
  Side front = Side::Left;    ///< fold: the side that stays in front

  // Diffusion curves (and crease Normals: left and right are (n0, n1)).
  DiffusionTarget target = DiffusionTarget::Displacement;
  CurveValue left{}, right{};
  double blur = 0;  ///< pixels: the 10-90 % rise of a step spans this width (0: sharp)
};

/// A sketch file's "solver" block.
struct SketchSolverSettings {
  double tolerance = 1e-4;   ///< relative residual every solve reaches
  int max_iterations = 200;  ///< per solve
};

struct Sketch {
  int width = 0, height = 0;  ///< the canvas in pixels (1 to 16384 per side)
  std::vector<SketchCurve> curves;
  double flatten_tolerance = 0.01;  ///< pixels: how closely the polylines follow the curves
  double default_thickness = 0.5;   ///< T where no silhouette or thickness curve decides (no silhouettes)
  SketchSolverSettings solver;      ///< the file's "solver" block (SketchOptions of a run start from it)
  /// Keys for the scene `mock3d sketch` writes beside the maps (sketch_scene.h): scene-level keys
  /// and keys of its one layer, each a JSON object as text ("" for none).
  std::string scene_keys, layer_keys;
  std::string source;               ///< the file it came from, for messages ("" if built in memory)
};

/// Checks a sketch built in code the way the file reader checks a file (sizes, values, names):
/// an Error naming `curves[i].<key>` otherwise.
void validate_sketch(const Sketch& sketch);

struct SketchOptions {
  double tolerance = 1e-4;   ///< relative residual ||b - A x|| / ||b|| every solve reaches
  int max_iterations = 200;  ///< conjugate-gradient iterations (one multigrid V-cycle each)
  bool warm_start = true;    ///< SketchSolver: start a changed solve from its last solution
  int threads = 0;           ///< solves run side by side on this many threads (0: the cores)
};

/// One linear solve of a sketch (a silhouette's normals, a target map, ...).
struct SolveReport {
  std::string what;           ///< "normals of silhouette 'head'", "displacement", ...
  int pixels = 0;             ///< unknowns
  int channels = 0;
  int iterations = 0;         ///< the largest over its channels
  double relative_residual = 0;  ///< the largest over its channels
  bool converged = true;
  bool reused = false;        ///< unchanged since the last solve: nothing was computed
  bool warm = false;          ///< started from the last solution
  double ms = 0;
};

struct SketchMaps {
  int width = 0, height = 0;
  /// The shape map, encoded: 4 channels, Data: R, G = 0.5 (n + 1), B = thickness, A = coverage
  /// (anti-aliased silhouettes; 1 everywhere when the sketch has none).
  Image shape;
  /// 1 channel, Data, (Z + 1) / 2; empty unless a displacement curve exists or silhouettes overlap.
  Image displacement;
  Image colour;  ///< 4 channels, SRGB, straight alpha; empty unless a colour curve exists
  Image gloss;   ///< 1 channel, Data; empty unless a gloss curve exists
  /// The decoded parts, for tools and tests: unit normals (3 channels, scene space), thickness
  /// and coverage (1 channel each).
  Image normal, thickness, coverage;
  std::vector<SolveReport> solves;
  double total_ms = 0;
  /// Where the time of the call went: ("check", ms), ("geometry", ms), ("solves", ms),
  /// ("composite", ms), ("maps", ms) in that order.
  std::vector<std::pair<std::string, double>> phases;
  /// Scene units of T = 1: the inflated height of the widest silhouette (its largest distance to
  /// the outline), so that a scene's shadow.thickness_scale = thickness_unit makes a circle's
  /// thickness a true hemisphere's. 0 without silhouettes.
  double thickness_unit = 0;
  /// Curves that had no effect, said why ("curves[3] lies outside every silhouette").
  std::vector<std::string> notes;
};

/// Solves a sketch once, cold.
SketchMaps solve_sketch(const Sketch& sketch, const SketchOptions& options = {});

/// A sketch solved again and again as it is edited (the studio): each call re-rasterises only
/// the curves whose path changed, re-solves only the solves whose constraints changed (a moved
/// silhouette re-solves its own normals and thickness, a moved displacement curve the
/// displacement), starting them from their last solution, and reuses the rest.
class SketchSolver {
 public:
  explicit SketchSolver(const SketchOptions& options = {});
  ~SketchSolver();
  SketchSolver(const SketchSolver&) = delete;
  SketchSolver& operator=(const SketchSolver&) = delete;

  /// Solves `sketch`; the result stays valid until the next call.
  const SketchMaps& solve(const Sketch& sketch);
  /// Forgets every cached solution (the next solve is cold).
  void reset();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mock3d::modeling
