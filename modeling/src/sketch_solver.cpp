// Solving a sketch (sketch.h): curves -> constraints on the pixel grid -> diffusion solves ->
// the shape map and the target maps. docs/sketch-format.md, "How a sketch is solved", says
// what each curve does; this file is that description in code.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include <opencv2/imgproc.hpp>

#include "diffusion.h"
#include "mock3d/core/error.h"
#include "mock3d/modeling/poisson.h"
#include "mock3d/modeling/sketch.h"
#include "sketch_raster.h"
#include "variable_blur.h"

namespace mock3d::modeling {

int target_channels(DiffusionTarget t) {
  return t == DiffusionTarget::Colour ? 4 : t == DiffusionTarget::Normal ? 2 : 1;
}

namespace {

/// The reports of the task this thread runs (solves of one call run side by side; their reports
/// are gathered in task order, so they come out in the same order whatever the timing).
thread_local std::vector<SolveReport>* task_reports = nullptr;

using detail::DiffusionBuilder;
using detail::DiffusionProblem;
using detail::DiffusionSolution;
using detail::EdgeCrossing;
using detail::PixelBox;
using Clock = std::chrono::steady_clock;

constexpr double kPi = 3.14159265358979323846;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

/// Pixel vector (y down) to scene vector (y up).
glm::dvec2 to_scene(glm::dvec2 v) { return {v.x, -v.y}; }

/// The left perpendicular of a curve's tangent, as seen on screen, in scene coordinates.
glm::dvec2 left_normal_scene(glm::dvec2 tangent_px) { return {tangent_px.y, tangent_px.x}; }

/// A curve's geometry on the canvas: flattened (and for silhouettes closed) polylines, their
/// crossings with the grid and the box they touch.
struct CurveGeometry {
  std::vector<Polyline> polylines;
  std::vector<EdgeCrossing> crossings;
  PixelBox box;
};

std::string geometry_key(const SketchCurve& c, const Sketch& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height) + ":" + std::to_string(s.flatten_tolerance) + ":" +
         (c.type == CurveType::Silhouette ? "closed:" : "open:") + c.path_data;
}

std::shared_ptr<const CurveGeometry> make_geometry(const SketchCurve& c, const Sketch& s) {
  auto g = std::make_shared<CurveGeometry>();
  g->polylines = flatten_path(c.path, s.flatten_tolerance);
  if (c.type == CurveType::Silhouette) g->polylines = detail::closed_outline(g->polylines);
  g->crossings = detail::edge_crossings(g->polylines, s.width, s.height);
  g->box = detail::outline_box(g->polylines, s.width, s.height, 2);
  return g;
}

/// A silhouette on the canvas: which pixel centres it encloses, its anti-aliased coverage.
/// What a silhouette's outline covers: a function of the outline alone, cached by it.
struct RegionGeometry {
  PixelBox box;                       ///< the outline's box grown by 2 pixels, clipped
  std::vector<std::uint8_t> inside;   ///< box-sized: pixel centre enclosed
  std::vector<float> coverage;        ///< box-sized
  std::vector<float> distance;        ///< box-sized: from each centre to the outline, pixels
  std::size_t pixels = 0;
  double radius = 0;                  ///< largest distance from an inside centre to the outline, pixels
};

struct SilhouetteRegion {
  int curve = -1;
  std::shared_ptr<const RegionGeometry> g;
  int parent = -1;                    ///< index (in the sorted list) of the silhouette it lies on
  double level = 0;                   ///< displacement Z of its plateau (lifts summed)
  std::vector<int> members;           ///< creases and normal / thickness curves assigned to it
};

/// One solve: a problem and (after solving) its solution, kept between calls; and what the solve
/// made of it (its planes after any blur), under a fingerprint of the curves and settings it was
/// made from, so an unchanged one costs nothing at all, not even building its problem.
struct Unit {
  std::uint64_t key = 0;
  DiffusionSolution solution;
  bool solved = false;
  std::size_t input_key = 0;
  std::vector<std::vector<float>> result;
  bool has_result = false;
};

/// Everything about a curve that its constraints depend on, as text.
std::string fingerprint(const SketchCurve& c) {
  std::ostringstream k;
  k.precision(17);
  k << int(c.type) << '|' << c.path_data << '|' << c.rim_tilt_degrees << '|' << c.order << '|' << int(c.thickness) << '|'
    << c.thickness_value << '|' << int(c.interpolation) << '|' << c.lift << '|' << c.silhouette << '|' << int(c.crease)
    << '|' << c.angle_degrees << '|' << int(c.front) << '|' << int(c.target) << '|' << c.blur << '|' << c.name;
  for (double v : c.left) k << '|' << v;
  for (double v : c.right) k << '|' << v;
  return k.str();
}

/// Values on the box grid, row-major (the solution without padding).
std::vector<float> unpad(const DiffusionProblem& p, const detail::Vec& x) {
  std::vector<float> out(std::size_t(p.w) * std::size_t(p.h));
  for (int v = 0; v < p.h; ++v)
    for (int u = 0; u < p.w; ++u)
      out[std::size_t(v) * std::size_t(p.w) + std::size_t(u)] =
          float(x[std::size_t(v + 1) * std::size_t(p.stride) + std::size_t(u + 1)]);
  return out;
}

std::string curve_label(const Sketch& s, int i) {
  const SketchCurve& c = s.curves[std::size_t(i)];
  return c.name.empty() ? "curves[" + std::to_string(i) + "]" : "'" + c.name + "'";
}

}  // namespace

struct SketchSolver::Impl {
  SketchOptions options;
  std::map<std::string, std::shared_ptr<const CurveGeometry>> geometry_cache;
  std::map<std::string, std::shared_ptr<const RegionGeometry>> region_cache;  ///< by outline: fill, coverage, distance
  std::map<std::string, Unit> units;
  std::set<std::string> used_units;
  SketchMaps maps;
  std::mutex lock;  ///< guards units, used_units and maps while the solves of one call run side by side
  int inner_threads = 1;  ///< threads each solve may use (the cores when only one solve runs)

  // Per call.
  const Sketch* sketch = nullptr;
  std::vector<std::shared_ptr<const CurveGeometry>> geometry;
  std::vector<SilhouetteRegion> silhouettes;  ///< back to front
  double largest_radius = 0;

  void prepare_geometry();
  void prepare_silhouettes();
  void assign_members();
  /// The result unit `name` made from inputs with fingerprint `input_key`, reported as reused;
  /// null when it has none or its inputs changed.
  const std::vector<std::vector<float>>* reuse(const std::string& name, const std::string& what, std::size_t input_key);
  void keep(const std::string& name, std::size_t input_key, const std::vector<std::vector<float>>& result);
  /// The fingerprint of a region's inputs: the sketch's canvas and tolerances, the silhouette's
  /// curve (or, for the canvas, every curve) and its members, and `extra`.
  std::size_t region_key(int region, const std::string& extra) const;
  /// Solves the problem under `name` unless it is unchanged; returns its solution.
  const DiffusionSolution& solve_unit(const std::string& name, const std::string& what, const DiffusionProblem& p,
                                      double tolerance = 0);
  /// The builder of a silhouette's (or, index -1, the canvas's) region.
  DiffusionBuilder region_builder(int region, int channels) const;
  void add_rim(DiffusionBuilder& b, int region, const std::function<void(const EdgeCrossing&, glm::dvec2 outward, bool a_inside)>& f) const;
  std::vector<float> solve_normals(int region, std::vector<float>& nx, std::vector<float>& ny);
  std::vector<float> solve_thickness(int region, const std::vector<float>& nx, const std::vector<float>& ny);
  /// A canvas-wide target map (displacement, colour, gloss): k planes, or empty when no curve.
  std::vector<std::vector<float>> solve_target(DiffusionTarget target);
  /// The blur width map of a set of curves over a region (empty when none blurs).
  std::vector<float> blur_widths(const std::vector<int>& curves, int region, const std::string& name);
  void run(const Sketch& s);
};

void SketchSolver::Impl::prepare_geometry() {
  const Sketch& s = *sketch;
  geometry.assign(s.curves.size(), nullptr);
  std::map<std::string, std::shared_ptr<const CurveGeometry>> next;
  for (std::size_t i = 0; i < s.curves.size(); ++i) {
    const std::string key = geometry_key(s.curves[i], s);
    auto it = next.find(key);
    if (it == next.end()) {
      auto old = geometry_cache.find(key);
      it = next.emplace(key, old != geometry_cache.end() ? old->second : make_geometry(s.curves[i], s)).first;
    }
    geometry[i] = it->second;
  }
  geometry_cache = std::move(next);
}

void SketchSolver::Impl::prepare_silhouettes() {
  const Sketch& s = *sketch;
  silhouettes.clear();
  std::vector<int> order;
  for (std::size_t i = 0; i < s.curves.size(); ++i)
    if (s.curves[i].type == CurveType::Silhouette) order.push_back(int(i));
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return s.curves[std::size_t(a)].order < s.curves[std::size_t(b)].order; });
  largest_radius = 0;
  std::map<std::string, std::shared_ptr<const RegionGeometry>> next;
  for (int i : order) {
    // The fill, the coverage and the distance to the outline depend on the outline alone.
    const std::string key = geometry_key(s.curves[std::size_t(i)], s);
    auto cached = region_cache.find(key);
    SilhouetteRegion r;
    if (cached != region_cache.end()) {
      r.g = cached->second;
    } else {
      const CurveGeometry& cg = *geometry[std::size_t(i)];
      auto g = std::make_shared<RegionGeometry>();
      g->box = cg.box;
      g->inside = detail::fill_centres(cg.polylines, g->box);
      g->coverage = detail::fill_coverage(cg.polylines, g->box);
      for (std::uint8_t in : g->inside) g->pixels += in;
      if (g->pixels > 0) {
        g->distance = detail::distance_to_curve(cg.polylines, g->box);
        for (std::size_t j = 0; j < g->inside.size(); ++j)
          if (g->inside[j]) g->radius = std::max(g->radius, double(g->distance[j]));
        g->radius = std::max(g->radius, 0.5);
      }
      r.g = g;
    }
    next[key] = r.g;
    r.curve = i;
    if (r.g->pixels == 0 && std::none_of(r.g->coverage.begin(), r.g->coverage.end(), [](float c) { return c > 0; })) continue;
    largest_radius = std::max(largest_radius, r.g->radius);
    silhouettes.push_back(std::move(r));
  }
  region_cache = std::move(next);
  // Each silhouette lies on the front-most one behind it that it overlaps; its plateau is that
  // one's plus its own lift.
  for (std::size_t k = 0; k < silhouettes.size(); ++k) {
    SilhouetteRegion& r = silhouettes[k];
    for (std::size_t j = k; j-- > 0;) {
      const SilhouetteRegion& q = silhouettes[j];
      bool overlap = false;
      for (int v = std::max(r.g->box.v0, q.g->box.v0); v < std::min(r.g->box.v1, q.g->box.v1) && !overlap; ++v)
        for (int u = std::max(r.g->box.u0, q.g->box.u0); u < std::min(r.g->box.u1, q.g->box.u1) && !overlap; ++u)
          overlap = r.g->inside[std::size_t(v - r.g->box.v0) * std::size_t(r.g->box.width()) + std::size_t(u - r.g->box.u0)] &&
                    q.g->inside[std::size_t(v - q.g->box.v0) * std::size_t(q.g->box.width()) + std::size_t(u - q.g->box.u0)];
      if (overlap) {
        r.parent = int(j);
        break;
      }
    }
    r.level = r.parent < 0 ? 0.0 : silhouettes[std::size_t(r.parent)].level + s.curves[std::size_t(r.curve)].lift;
  }
}

void SketchSolver::Impl::assign_members() {
  const Sketch& s = *sketch;
  auto inside = [&](const SilhouetteRegion& r, int u, int v) {
    return r.g->box.contains(u, v) && r.g->inside[std::size_t(v - r.g->box.v0) * std::size_t(r.g->box.width()) + std::size_t(u - r.g->box.u0)];
  };
  for (std::size_t i = 0; i < s.curves.size(); ++i) {
    const SketchCurve& c = s.curves[i];
    const bool member = c.type == CurveType::Crease ||
                        (c.type == CurveType::Diffusion &&
                         (c.target == DiffusionTarget::Normal || c.target == DiffusionTarget::Thickness));
    if (!member || silhouettes.empty()) continue;
    int chosen = -1;
    if (!c.silhouette.empty()) {
      for (std::size_t k = 0; k < silhouettes.size(); ++k)
        if (s.curves[std::size_t(silhouettes[k].curve)].name == c.silhouette) chosen = int(k);
    } else {
      // The front-most silhouette containing most of the curve's vertices.
      std::vector<int> votes(silhouettes.size(), 0);
      for (const Polyline& pl : geometry[i]->polylines)
        for (const glm::dvec2& p : pl.points) {
          const int u = int(std::floor(p.x)), v = int(std::floor(p.y));
          for (std::size_t k = silhouettes.size(); k-- > 0;)
            if (inside(silhouettes[k], u, v)) {
              ++votes[k];
              break;
            }
        }
      int best = 0;
      for (std::size_t k = 0; k < votes.size(); ++k)
        if (votes[k] > best) {
          best = votes[k];
          chosen = int(k);
        }
    }
    if (chosen >= 0) silhouettes[std::size_t(chosen)].members.push_back(int(i));
    else maps.notes.push_back(curve_label(s, int(i)) + " lies outside every silhouette: it has no effect");
  }
}

const DiffusionSolution& SketchSolver::Impl::solve_unit(const std::string& name, const std::string& what,
                                                        const DiffusionProblem& p, double tolerance) {
  std::unique_lock<std::mutex> guard(lock);
  Unit& u = units[name];  // std::map: other threads' insertions leave this reference valid
  used_units.insert(name);
  guard.unlock();
  SolveReport rep;
  rep.what = what;
  rep.pixels = int(p.unknowns);
  rep.channels = p.channels;
  const auto t0 = Clock::now();
  if (u.solved && u.key == p.key) {
    rep.reused = true;
  } else {
    const bool warm = options.warm_start && u.solved && int(u.solution.x.size()) == p.channels;
    u.solution = detail::solve_diffusion(p, warm ? &u.solution : nullptr, tolerance > 0 ? tolerance : options.tolerance,
                                         options.max_iterations, inner_threads);
    u.key = p.key;
    u.solved = true;
    rep.warm = warm;
  }
  rep.iterations = rep.reused ? 0 : u.solution.iterations;
  rep.relative_residual = u.solution.relative_residual;
  rep.converged = u.solution.converged;
  rep.ms = ms_since(t0);
  guard.lock();
  (task_reports ? *task_reports : maps.solves).push_back(rep);
  return u.solution;
}

const std::vector<std::vector<float>>* SketchSolver::Impl::reuse(const std::string& name, const std::string& what,
                                                                 std::size_t input_key) {
  std::lock_guard<std::mutex> guard(lock);
  auto it = units.find(name);
  if (it == units.end() || !it->second.has_result || it->second.input_key != input_key) return nullptr;
  used_units.insert(name);
  SolveReport rep;
  rep.what = what;
  rep.reused = true;
  rep.relative_residual = it->second.solution.relative_residual;
  rep.converged = it->second.solution.converged;
  rep.channels = int(it->second.solution.x.size());
  (task_reports ? *task_reports : maps.solves).push_back(rep);
  return &it->second.result;
}

void SketchSolver::Impl::keep(const std::string& name, std::size_t input_key, const std::vector<std::vector<float>>& result) {
  std::unique_lock<std::mutex> guard(lock);
  Unit& u = units[name];
  guard.unlock();
  u.input_key = input_key;
  u.result = result;
  u.has_result = true;
}

std::size_t SketchSolver::Impl::region_key(int region, const std::string& extra) const {
  const Sketch& s = *sketch;
  std::ostringstream k;
  k.precision(17);
  k << s.width << 'x' << s.height << '|' << s.flatten_tolerance << '|' << s.default_thickness << '|' << options.tolerance
    << '|' << options.max_iterations << '|' << extra << '|';
  if (region < 0) {
    for (const SketchCurve& c : s.curves) k << fingerprint(c) << '#';
  } else {
    const SilhouetteRegion& r = silhouettes[std::size_t(region)];
    k << fingerprint(s.curves[std::size_t(r.curve)]) << '#';
    for (int i : r.members) k << fingerprint(s.curves[std::size_t(i)]) << '#';
  }
  return std::hash<std::string>{}(k.str());
}

DiffusionBuilder SketchSolver::Impl::region_builder(int region, int channels) const {
  if (region < 0) {
    PixelBox box{0, 0, sketch->width, sketch->height};
    return DiffusionBuilder(box, std::vector<std::uint8_t>(std::size_t(box.width()) * std::size_t(box.height()), 1), channels);
  }
  const SilhouetteRegion& r = silhouettes[std::size_t(region)];
  return DiffusionBuilder(r.g->box, r.g->inside, channels);
}

void SketchSolver::Impl::add_rim(
    DiffusionBuilder& b, int region,
    const std::function<void(const EdgeCrossing&, glm::dvec2 outward, bool a_inside)>& f) const {
  if (region < 0) return;
  const SilhouetteRegion& r = silhouettes[std::size_t(region)];
  for (const EdgeCrossing& c : geometry[std::size_t(r.curve)]->crossings) {
    const int ub = c.vertical ? c.u : c.u + 1, vb = c.vertical ? c.v + 1 : c.v;
    const bool ain = b.in_domain(c.u, c.v), bin = b.in_domain(ub, vb);
    if (ain == bin) continue;  // both inside (an outline inside the filled area) or both outside
    // The outline's normal, pointing from the inside pixel to the outside one.
    glm::dvec2 n(c.tangent.y, -c.tangent.x);
    const glm::dvec2 a_to_b = c.vertical ? glm::dvec2(0, 1) : glm::dvec2(1, 0);
    if ((n.x * a_to_b.x + n.y * a_to_b.y) * (ain ? 1.0 : -1.0) < 0) n = -n;
    f(c, to_scene(n), ain);
  }
}

std::vector<float> SketchSolver::Impl::solve_normals(int region, std::vector<float>& nx, std::vector<float>& ny) {
  const Sketch& s = *sketch;
  const std::string tag = region < 0 ? std::string("canvas") : "silhouette " + curve_label(s, silhouettes[std::size_t(region)].curve);
  const std::size_t input = region_key(region, "normals");
  if (const auto* r = reuse("normal:" + tag, "normals of " + tag, input)) {
    nx = (*r)[0];
    ny = (*r)[1];
    return (*r)[2];
  }
  DiffusionBuilder b = region_builder(region, 2);
  const SketchCurve* sil = region >= 0 ? &s.curves[std::size_t(silhouettes[std::size_t(region)].curve)] : nullptr;
  const double rim_scale = sil ? std::cos(sil->rim_tilt_degrees * kPi / 180.0) : 1.0;
  const PixelBox box = b.box();
  // Where the shape's anti-aliased fringe (centres outside) gets its normal: the outline's.
  std::vector<float> fringe_x(std::size_t(box.width()) * std::size_t(box.height()), 0.0f), fringe_y(fringe_x.size(), 0.0f),
      fringe_n(fringe_x.size(), 0.0f);
  add_rim(b, region, [&](const EdgeCrossing& c, glm::dvec2 n, bool a_inside) {
    const double value[2] = {rim_scale * n.x, rim_scale * n.y};
    b.cut(c, a_inside ? value : nullptr, a_inside ? nullptr : value);
    const int uo = a_inside ? (c.vertical ? c.u : c.u + 1) : c.u, vo = a_inside ? (c.vertical ? c.v + 1 : c.v) : c.v;
    if (box.contains(uo, vo)) {
      const std::size_t k = std::size_t(vo - box.v0) * std::size_t(box.width()) + std::size_t(uo - box.u0);
      fringe_x[k] += float(value[0]);
      fringe_y[k] += float(value[1]);
      fringe_n[k] += 1.0f;
    }
  });
  std::vector<int> members;
  if (region >= 0) {
    members = silhouettes[std::size_t(region)].members;
  } else {
    for (std::size_t i = 0; i < s.curves.size(); ++i) members.push_back(int(i));
  }
  bool any = region >= 0;
  std::vector<int> blurred;
  for (int i : members) {
    const SketchCurve& c = s.curves[std::size_t(i)];
    const bool normal_curve = c.type == CurveType::Diffusion && c.target == DiffusionTarget::Normal;
    if (c.type != CurveType::Crease && !normal_curve) continue;
    any = true;
    if (normal_curve && c.blur > 0) blurred.push_back(i);
    for (const EdgeCrossing& x : geometry[std::size_t(i)]->crossings) {
      const int ub = x.vertical ? x.u : x.u + 1, vb = x.vertical ? x.v + 1 : x.v;
      if (!b.in_domain(x.u, x.v) || !b.in_domain(ub, vb)) continue;
      const glm::dvec2 pl = left_normal_scene(x.tangent);
      const double* a_side = x.a_left ? c.left.data() : c.right.data();
      const double* b_side = x.a_left ? c.right.data() : c.left.data();
      if (normal_curve || c.crease == CreaseKind::Normals) {
        b.cut(x, a_side, b_side);
      } else if (c.crease == CreaseKind::Ridge || c.crease == CreaseKind::Valley) {
        // Ridge: the left side's normal leans left by half the angle, the right side's right.
        const double k = 2.0 * std::sin(0.5 * c.angle_degrees * kPi / 180.0) * (c.crease == CreaseKind::Ridge ? 1.0 : -1.0);
        const double sign = x.a_left ? -1.0 : 1.0;  // u_b - u_a = n(b's side) - n(a's side)
        const double jump[2] = {sign * k * pl.x, sign * k * pl.y};
        b.jump(x, jump);
      } else {  // Fold: the front side's normal turns away across the stroke, like an outline
        const bool a_front = x.a_left == (c.front == Side::Left);
        const glm::dvec2 away = (c.front == Side::Left ? -1.0 : 1.0) * pl;  // from the front side toward the back
        const double value[2] = {rim_scale * away.x, rim_scale * away.y};
        b.cut(x, a_front ? value : nullptr, a_front ? nullptr : value);
      }
    }
  }
  const std::size_t n = std::size_t(box.width()) * std::size_t(box.height());
  nx.assign(n, 0.0f);
  ny.assign(n, 0.0f);
  if (any) {
    const bool bi = sil && sil->interpolation == Interpolation::Biharmonic;
    const DiffusionProblem p = b.build(bi);
    const DiffusionSolution& x = solve_unit("normal:" + tag, "normals of " + tag, p);
    nx = unpad(p, x.x[0]);
    ny = unpad(p, x.x[1]);
    if (!blurred.empty()) {
      const std::vector<float> widths = blur_widths(blurred, region, "normal-blur:" + tag);
      std::vector<float> mask(n);
      for (std::size_t k = 0; k < n; ++k) mask[k] = p.domain[std::size_t(k / std::size_t(p.w) + 1) * std::size_t(p.stride) + k % std::size_t(p.w) + 1];
      std::vector<std::vector<float>> planes{nx, ny};
      detail::variable_blur(planes, p.w, p.h, mask, widths);
      nx = planes[0];
      ny = planes[1];
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (fringe_n[k] > 0) {
      nx[k] = fringe_x[k] / fringe_n[k];
      ny[k] = fringe_y[k] / fringe_n[k];
    }
    // Normals stay unit: |n_xy| <= 1 (the bi-harmonic fit may overshoot, a sum of jumps may too).
    const double l = std::sqrt(double(nx[k]) * double(nx[k]) + double(ny[k]) * double(ny[k]));
    if (l > 1.0) {
      nx[k] = float(double(nx[k]) / l);
      ny[k] = float(double(ny[k]) / l);
    }
  }
  if (any) keep("normal:" + tag, input, {nx, ny, fringe_n});
  return fringe_n;
}

std::vector<float> SketchSolver::Impl::solve_thickness(int region, const std::vector<float>& nx, const std::vector<float>& ny) {
  const Sketch& s = *sketch;
  DiffusionBuilder b = region_builder(region, 1);
  const PixelBox box = b.box();
  const int w = box.width(), h = box.height();
  const std::size_t n = std::size_t(w) * std::size_t(h);
  std::vector<float> profile(n, float(s.default_thickness));
  if (region >= 0) {
    const SilhouetteRegion& r = silhouettes[std::size_t(region)];
    const SketchCurve& c = s.curves[std::size_t(r.curve)];
    if (c.thickness == ThicknessProfile::Constant) {
      std::fill(profile.begin(), profile.end(), float(c.thickness_value));
    } else if (c.thickness == ThicknessProfile::Inflate) {
      const double R = r.g->radius, H = std::max(largest_radius, 1e-9);
      for (std::size_t k = 0; k < n; ++k) {
        // A sliver that encloses no pixel centre (only coverage) has no distances: its profile is 0.
        if (!r.g->inside[k]) {
          profile[k] = 0.0f;
          continue;
        }
        const double d = std::min(double(r.g->distance[k]), R);
        profile[k] = float(c.thickness_value * std::sqrt(d * (2 * R - d)) / H);
      }
    } else {  // Height: the silhouette's own normals integrated, lowest point 0
      Image field(w, h, 2), cov(w, h, 1);
      for (std::size_t k = 0; k < n; ++k) {
        if (!r.g->inside[k]) continue;
        const double mx = double(nx[k]), my = double(ny[k]), nz = std::sqrt(std::max(1.0 - mx * mx - my * my, 0.05 * 0.05));
        field.pixels[2 * k] = float(-mx / nz);
        field.pixels[2 * k + 1] = float(-my / nz);
        cov.pixels[k] = 1.0f;
      }
      // Scene units of the box (1 / max(w, h)) -> pixels of the canvas.
      const Integration F = integrate_multigrid(field, cov, {1e-6, 100, true, 2, 2});
      float lo = INFINITY;
      for (std::size_t k = 0; k < n; ++k)
        if (r.g->inside[k]) lo = std::min(lo, F.height.pixels[k]);
      const double to_px = double(std::max(w, h)), H = std::max(largest_radius, 1e-9);
      for (std::size_t k = 0; k < n; ++k)
        profile[k] = r.g->inside[k] ? float(c.thickness_value * double(F.height.pixels[k] - lo) * to_px / H) : 0.0f;
    }
  }
  for (float& t : profile) t = std::clamp(t, 0.0f, 1.0f);
  // Thickness curves pin T; the difference to the profile is diffused, 0 on the outline.
  std::vector<int> curves;
  if (region >= 0) {
    for (int i : silhouettes[std::size_t(region)].members)
      if (s.curves[std::size_t(i)].type == CurveType::Diffusion && s.curves[std::size_t(i)].target == DiffusionTarget::Thickness)
        curves.push_back(i);
  } else {
    for (std::size_t i = 0; i < s.curves.size(); ++i)
      if (s.curves[i].type == CurveType::Diffusion && s.curves[i].target == DiffusionTarget::Thickness) curves.push_back(int(i));
  }
  if (curves.empty()) return profile;
  const std::string tag = region < 0 ? std::string("canvas") : "silhouette " + curve_label(s, silhouettes[std::size_t(region)].curve);
  std::ostringstream extra;
  extra.precision(17);
  extra << "thickness|" << largest_radius;
  if (region >= 0 && s.curves[std::size_t(silhouettes[std::size_t(region)].curve)].thickness == ThicknessProfile::Height)
    extra << '|' << region_key(region, "normals");
  const std::size_t input = region_key(region, extra.str());
  if (const auto* r = reuse("thickness:" + tag, "thickness of " + tag, input)) return (*r)[0];
  auto profile_at = [&](int u, int v) { return double(profile[std::size_t(v - box.v0) * std::size_t(w) + std::size_t(u - box.u0)]); };
  add_rim(b, region, [&](const EdgeCrossing& c, glm::dvec2, bool a_inside) {
    const double zero = 0.0;
    b.cut(c, a_inside ? &zero : nullptr, a_inside ? nullptr : &zero);
  });
  std::vector<int> blurred;
  for (int i : curves) {
    const SketchCurve& c = s.curves[std::size_t(i)];
    if (c.blur > 0) blurred.push_back(i);
    for (const EdgeCrossing& x : geometry[std::size_t(i)]->crossings) {
      const int ub = x.vertical ? x.u : x.u + 1, vb = x.vertical ? x.v + 1 : x.v;
      if (!b.in_domain(x.u, x.v) || !b.in_domain(ub, vb)) continue;
      const double va = (x.a_left ? c.left[0] : c.right[0]) - profile_at(x.u, x.v);
      const double vbv = (x.a_left ? c.right[0] : c.left[0]) - profile_at(ub, vb);
      b.cut(x, &va, &vbv);
    }
  }
  const DiffusionProblem p = b.build(false);
  const DiffusionSolution& x = solve_unit("thickness:" + tag, "thickness of " + tag, p);
  std::vector<float> d = unpad(p, x.x[0]);
  if (!blurred.empty()) {
    std::vector<float> mask(n);
    for (std::size_t k = 0; k < n; ++k) mask[k] = p.domain[std::size_t(k / std::size_t(w) + 1) * std::size_t(p.stride) + k % std::size_t(w) + 1];
    std::vector<std::vector<float>> planes{d};
    detail::variable_blur(planes, w, h, mask, blur_widths(blurred, region, "thickness-blur:" + tag));
    d = planes[0];
  }
  for (std::size_t k = 0; k < n; ++k) profile[k] = std::clamp(profile[k] + d[k], 0.0f, 1.0f);
  keep("thickness:" + tag, input, {profile});
  return profile;
}

std::vector<float> SketchSolver::Impl::blur_widths(const std::vector<int>& curves, int region, const std::string& name) {
  const Sketch& s = *sketch;
  double lo = HUGE_VAL, hi = 0;
  for (int i : curves) {
    lo = std::min(lo, s.curves[std::size_t(i)].blur);
    hi = std::max(hi, s.curves[std::size_t(i)].blur);
  }
  DiffusionBuilder b = region_builder(region, 1);
  const std::size_t n = std::size_t(b.box().width()) * std::size_t(b.box().height());
  if (hi - lo <= 1e-9 * hi) return std::vector<float>(n, float(hi));
  // Widths differ from curve to curve: diffuse them, as Orzan et al. do.
  for (int i : curves) {
    const double wv = s.curves[std::size_t(i)].blur;
    for (const EdgeCrossing& x : geometry[std::size_t(i)]->crossings) b.cut(x, &wv, &wv);
  }
  b.set_fallback(&hi);
  const DiffusionProblem p = b.build(false);
  // Widths are a smooth field seen only through the blur: a loose solve is enough.
  const DiffusionSolution& x = solve_unit(name, "blur widths (" + name.substr(0, name.find(':')) + ")", p, 1e-2);
  return unpad(p, x.x[0]);
}

std::vector<std::vector<float>> SketchSolver::Impl::solve_target(DiffusionTarget target) {
  const Sketch& s = *sketch;
  std::vector<int> curves;
  for (std::size_t i = 0; i < s.curves.size(); ++i)
    if (s.curves[i].type == CurveType::Diffusion && s.curves[i].target == target) curves.push_back(int(i));
  if (curves.empty()) return {};
  const char* names[] = {"displacement", "thickness", "colour", "gloss", "normal"};
  const std::string name = names[int(target)];
  std::ostringstream inputs;
  inputs.precision(17);
  inputs << s.width << 'x' << s.height << '|' << s.flatten_tolerance << '|' << options.tolerance << '|'
         << options.max_iterations << '|' << name;
  for (int i : curves) inputs << '#' << fingerprint(s.curves[std::size_t(i)]);
  const std::size_t input = std::hash<std::string>{}(inputs.str());
  if (const auto* r = reuse(name, name, input)) return *r;
  const int k = target_channels(target);
  DiffusionBuilder b = region_builder(-1, k);
  double fallback[4] = {0, 0, 0, 0};
  std::vector<int> blurred;
  for (int i : curves) {
    const SketchCurve& c = s.curves[std::size_t(i)];
    if (c.blur > 0) blurred.push_back(i);
    for (int ch = 0; ch < k; ++ch) fallback[ch] += 0.5 * (c.left[std::size_t(ch)] + c.right[std::size_t(ch)]) / double(curves.size());
    for (const EdgeCrossing& x : geometry[std::size_t(i)]->crossings)
      b.cut(x, x.a_left ? c.left.data() : c.right.data(), x.a_left ? c.right.data() : c.left.data());
  }
  b.set_fallback(fallback);
  const DiffusionProblem p = b.build(false);
  const DiffusionSolution& x = solve_unit(name, name, p);
  std::vector<std::vector<float>> planes;
  for (int ch = 0; ch < k; ++ch) planes.push_back(unpad(p, x.x[std::size_t(ch)]));
  if (!blurred.empty()) {
    const std::vector<float> mask(std::size_t(p.w) * std::size_t(p.h), 1.0f);
    detail::variable_blur(planes, p.w, p.h, mask, blur_widths(blurred, -1, name + "-blur:canvas"));
  }
  keep(name, input, planes);
  return planes;
}

void SketchSolver::Impl::run(const Sketch& s) {
  const auto t0 = Clock::now();
  auto t_phase = t0;
  std::vector<std::pair<std::string, double>> phases;
  auto phase = [&](const char* name) {
    phases.emplace_back(name, ms_since(t_phase));
    t_phase = Clock::now();
  };
  validate_sketch(s);
  sketch = &s;
  used_units.clear();
  maps = SketchMaps{};
  maps.width = s.width;
  maps.height = s.height;
  phase("check");
  prepare_geometry();
  prepare_silhouettes();
  assign_members();
  phase("geometry");
  const int W = s.width, H = s.height;
  const std::size_t N = std::size_t(W) * std::size_t(H);

  // Composite the regions back to front, premultiplied: sums of coverage-weighted values.
  std::vector<float> acc_x(N, 0.0f), acc_y(N, 0.0f), acc_t(N, 0.0f), acc_a(N, 0.0f), acc_z(N, 0.0f);
  auto blend = [&](std::size_t i, float a, float x, float y, float t, float z) {
    const float keep = 1.0f - a;
    acc_x[i] = a * x + keep * acc_x[i];
    acc_y[i] = a * y + keep * acc_y[i];
    acc_t[i] = a * t + keep * acc_t[i];
    acc_z[i] = a * z + keep * acc_z[i];
    acc_a[i] = a + keep * acc_a[i];
  };
  // The solves: each silhouette's normals and thickness (or the canvas's), and each target map,
  // side by side on the threads; their results are composited afterwards, in a fixed order.
  struct RegionResult {
    std::vector<float> nx, ny, fringe, t;
  };
  const int regions = silhouettes.empty() ? 1 : int(silhouettes.size());
  std::vector<RegionResult> region_results(static_cast<std::size_t>(regions));
  const DiffusionTarget targets[3] = {DiffusionTarget::Displacement, DiffusionTarget::Colour, DiffusionTarget::Gloss};
  std::vector<std::vector<float>> target_results[3];
  const int tasks = regions + 3;
  std::vector<std::vector<SolveReport>> reports(static_cast<std::size_t>(tasks));
  const int threads = options.threads > 0 ? options.threads : int(std::max(1u, std::thread::hardware_concurrency()));
  // Work worth a thread: a task that would solve (its unit is not reusable) is counted by size.
  inner_threads = 1;
  if (tasks > 0) {
    int heavy = 0;
    for (int k = 0; k < regions; ++k) heavy += silhouettes.empty() || silhouettes[std::size_t(k)].g->pixels > 4096;
    for (const DiffusionTarget t : targets)
      for (const SketchCurve& c : s.curves) {
        if (c.type == CurveType::Diffusion && c.target == t) {
          ++heavy;
          break;
        }
      }
    inner_threads = heavy <= 1 ? threads : 1;
  }
  detail::run_parallel(tasks, inner_threads > 1 ? 1 : threads, [&](int task) {
    task_reports = &reports[std::size_t(task)];
    if (task < regions) {
      const int region = silhouettes.empty() ? -1 : task;
      RegionResult& rr = region_results[std::size_t(task)];
      rr.fringe = solve_normals(region, rr.nx, rr.ny);
      rr.t = solve_thickness(region, rr.nx, rr.ny);
    } else {
      target_results[task - regions] = solve_target(targets[task - regions]);
    }
    task_reports = nullptr;
  });
  for (auto& r : reports) maps.solves.insert(maps.solves.end(), r.begin(), r.end());
  phase("solves");
  if (silhouettes.empty()) {
    const RegionResult& rr = region_results[0];
    for (std::size_t i = 0; i < N; ++i) blend(i, 1.0f, rr.nx[i], rr.ny[i], rr.t[i], 0.0f);
  }
  for (std::size_t k = 0; k < silhouettes.size(); ++k) {
    const SilhouetteRegion& r = silhouettes[k];
    const std::vector<float>&nx = region_results[k].nx, &ny = region_results[k].ny, &fringe = region_results[k].fringe,
                        &t = region_results[k].t;
    const int w = r.g->box.width();
    for (int v = r.g->box.v0; v < r.g->box.v1; ++v)
      for (int u = r.g->box.u0; u < r.g->box.u1; ++u) {
        const std::size_t j = std::size_t(v - r.g->box.v0) * std::size_t(w) + std::size_t(u - r.g->box.u0);
        float a = r.g->coverage[j];
        if (!(a > 0)) continue;
        float x = nx[j], y = ny[j], th = t[j];
        if (!r.g->inside[j]) {
          // The anti-aliased fringe (centre outside): the outline's normal where an outline crossing
          // lies on one of its edges (solve_normals put it there), else its neighbours' mean; the
          // thickness of its inside neighbours.
          float sx = 0, sy = 0, st = 0, cn = 0, ct = 0;
          for (int dv = -1; dv <= 1; ++dv)
            for (int du = -1; du <= 1; ++du) {
              const int uu = u + du, vv = v + dv;
              if ((du == 0 && dv == 0) || !r.g->box.contains(uu, vv)) continue;
              const std::size_t q = std::size_t(vv - r.g->box.v0) * std::size_t(w) + std::size_t(uu - r.g->box.u0);
              if (r.g->inside[q]) {
                st += t[q];
                ct += 1;
              }
              if (r.g->inside[q] || fringe[q] > 0) {
                sx += nx[q];
                sy += ny[q];
                cn += 1;
              }
            }
          if (!(fringe[j] > 0)) {
            if (cn == 0) continue;
            x = sx / cn;
            y = sy / cn;
          }
          th = ct > 0 ? st / ct : 0.0f;
        }
        blend(std::size_t(v) * std::size_t(W) + std::size_t(u), a, x, y, th, float(r.level));
      }
  }

  phase("composite");
  maps.shape = Image(W, H, 4);
  maps.normal = Image(W, H, 3);
  maps.thickness = Image(W, H, 1);
  maps.coverage = Image(W, H, 1);
  for (std::size_t i = 0; i < N; ++i) {
    const float a = acc_a[i];
    double mx = 0, my = 0, t = 0;
    if (a > 0) {
      mx = double(acc_x[i] / a);
      my = double(acc_y[i] / a);
      t = double(acc_t[i] / a);
    }
    const double l = std::sqrt(mx * mx + my * my);
    if (l > 1.0) {
      mx /= l;
      my /= l;
    }
    const double mz = std::sqrt(std::max(0.0, 1.0 - mx * mx - my * my));
    maps.normal.pixels[3 * i] = float(mx);
    maps.normal.pixels[3 * i + 1] = float(my);
    maps.normal.pixels[3 * i + 2] = float(a > 0 ? mz : 1.0);
    maps.thickness.pixels[i] = float(t);
    maps.coverage.pixels[i] = std::clamp(a, 0.0f, 1.0f);
    maps.shape.pixels[4 * i] = float(0.5 * (mx + 1.0));
    maps.shape.pixels[4 * i + 1] = float(0.5 * (my + 1.0));
    maps.shape.pixels[4 * i + 2] = float(std::clamp(t, 0.0, 1.0));
    maps.shape.pixels[4 * i + 3] = maps.coverage.pixels[i];
  }

  // Target maps over the canvas.
  const auto& disp = target_results[0];
  bool lifted = false;
  for (const SilhouetteRegion& r : silhouettes) lifted = lifted || r.level != 0.0;
  if (!disp.empty() || lifted) {
    maps.displacement = Image(W, H, 1);
    for (std::size_t i = 0; i < N; ++i) {
      const double z = (disp.empty() ? 0.0 : double(disp[0][i])) + (acc_a[i] > 0 ? double(acc_z[i]) : 0.0);
      maps.displacement.pixels[i] = float(0.5 * (std::clamp(z, -1.0, 1.0) + 1.0));
    }
  }
  const auto& colour = target_results[1];
  if (!colour.empty()) {
    maps.colour = Image(W, H, 4, 0.0f, Encoding::SRGB);
    for (std::size_t i = 0; i < N; ++i)
      for (int c = 0; c < 4; ++c) maps.colour.pixels[4 * i + std::size_t(c)] = std::clamp(colour[std::size_t(c)][i], 0.0f, 1.0f);
  }
  const auto& gloss = target_results[2];
  if (!gloss.empty()) {
    maps.gloss = Image(W, H, 1);
    for (std::size_t i = 0; i < N; ++i) maps.gloss.pixels[i] = std::clamp(gloss[0][i], 0.0f, 1.0f);
  }
  // Drop the solutions of solves this sketch no longer has.
  // (A blur-width solve belongs to its map's unit: "colour-blur:canvas" to "colour", "normal-blur:x" to "normal:x".)
  auto parent_of = [](const std::string& n) {
    const auto b = n.find("-blur:");
    if (b == std::string::npos) return n;
    const std::string rest = n.substr(b + 6);
    return rest == "canvas" && n.compare(0, b, "normal") != 0 && n.compare(0, b, "thickness") != 0 ? n.substr(0, b)
                                                                                                     : n.substr(0, b) + ":" + rest;
  };
  for (auto it = units.begin(); it != units.end();)
    it = used_units.count(it->first) || used_units.count(parent_of(it->first)) ? std::next(it) : units.erase(it);
  maps.thickness_unit = largest_radius / double(std::max(W, H));
  phase("maps");
  maps.phases = std::move(phases);
  maps.total_ms = ms_since(t0);
}

SketchSolver::SketchSolver(const SketchOptions& options) : impl_(std::make_unique<Impl>()) { impl_->options = options; }
SketchSolver::~SketchSolver() = default;

const SketchMaps& SketchSolver::solve(const Sketch& sketch) {
  impl_->run(sketch);
  return impl_->maps;
}

void SketchSolver::reset() {
  impl_->units.clear();
  impl_->geometry_cache.clear();
  impl_->region_cache.clear();
}

SketchMaps solve_sketch(const Sketch& sketch, const SketchOptions& options) {
  SketchSolver solver(options);
  return solver.solve(sketch);
}

}  // namespace mock3d::modeling
