// Sketching in the studio (docs/studio.md, "Sketches"): a sketch's curves drawn over its layer in
// the viewport, their points dragged and new curves drawn, re-solved as they move by the sketch
// module's incremental solver (modeling/sketch.h) — the same solve `mock3d sketch` runs.
//
// Conventions of this file:
// - Curve points are in the sketch's canvas pixels (x right, y down, SVG's units); the canvas
//   spans the layer, so canvas (cx, cy) is window (X + cx zoom W / Wc, Y + cy zoom H / Hc).
// - While a point moves, the solved maps replace the layer's files in memory (overrides_, by
//   absolute path) and the preview renders from them; on release the maps and the sketch are
//   written (all or nothing, as `mock3d sketch` writes them), so saving the scene needs nothing more.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "../cli/commands.h"
#include "mock3d/core/error.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/modeling/sketch_file.h"
#include "mock3d/modeling/sketch_scene.h"
#include "studio/studio_app.h"

namespace fs = std::filesystem;

namespace mock3d::studio {
namespace {

std::string absolute(const std::string& p) { return fs::absolute(p).lexically_normal().string(); }

std::string lower_ext_of(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

constexpr double kZero = 0, kOne = 1, kMinusOne = -1, kNinety = 90, kOneEighty = 180, kSixtyFour = 64;

/// Every editable point of a path: subpath starts, segment ends and Bézier control points.
struct PointRef {
  int subpath, segment;  ///< segment -1: the subpath's start
  int which;             ///< 0 end (or start), 1 c1, 2 c2
};

std::vector<PointRef> points_of(const modeling::Path& p) {
  std::vector<PointRef> out;
  for (int s = 0; s < int(p.subpaths.size()); ++s) {
    out.push_back({s, -1, 0});
    const auto& segs = p.subpaths[std::size_t(s)].segments;
    for (int k = 0; k < int(segs.size()); ++k) {
      const auto kind = segs[std::size_t(k)].kind;
      if (kind == modeling::PathSegment::Kind::Quadratic || kind == modeling::PathSegment::Kind::Cubic) out.push_back({s, k, 1});
      if (kind == modeling::PathSegment::Kind::Cubic) out.push_back({s, k, 2});
      out.push_back({s, k, 0});
    }
  }
  return out;
}

glm::dvec2& point_at(modeling::Path& p, const PointRef& r) {
  modeling::Subpath& sp = p.subpaths[std::size_t(r.subpath)];
  if (r.segment < 0) return sp.start;
  modeling::PathSegment& seg = sp.segments[std::size_t(r.segment)];
  return r.which == 1 ? seg.c1 : r.which == 2 ? seg.c2 : seg.end;
}

const char* curve_type_name(modeling::CurveType t) {
  switch (t) {
    case modeling::CurveType::Silhouette: return "silhouette";
    case modeling::CurveType::Crease: return "crease";
    case modeling::CurveType::Diffusion: return "diffusion";
  }
  return "?";
}

ImU32 curve_colour(modeling::CurveType t, bool selected) {
  const int a = selected ? 255 : 170;
  switch (t) {
    case modeling::CurveType::Silhouette: return IM_COL32(80, 220, 255, a);
    case modeling::CurveType::Crease: return IM_COL32(255, 170, 60, a);
    case modeling::CurveType::Diffusion: return IM_COL32(200, 120, 255, a);
  }
  return IM_COL32(255, 255, 255, a);
}

}  // namespace

SketchLayer* StudioApp::sketch_of(int layer) {
  const Scene& s = doc_->scene();
  if (layer < 0 || layer >= int(s.layers.size())) return nullptr;
  auto it = sketches_.find(absolute(s.resolve(s.layers[std::size_t(layer)].shape)));
  return it == sketches_.end() ? nullptr : &it->second;
}

void StudioApp::open_sketch(const std::string& path) {
  SketchLayer sl;
  sl.sketch = modeling::read_sketch_input(path);
  sl.committed = sl.sketch;
  sl.solver = std::make_shared<modeling::SketchSolver>();
  const fs::path p = fs::absolute(path).lexically_normal();
  // Beside the sketch, never over it (a raster line drawing is an image too).
  sl.shape_path = (p.parent_path() / (p.stem().string() + "-shape.png")).string();
  sl.sketch_path = lower_ext_of(path) == ".json" ? p.string() : (p.parent_path() / (p.stem().string() + "-sketch.json")).string();
  const modeling::SketchMaps& maps = sl.solver->solve(sl.sketch);
  const double ms = maps.total_ms;
  app::write_sketch(sl.sketch, maps, sl.shape_path, "", "", "");
  const std::string scene = modeling::sketch_outputs(sl.shape_path, maps).scene;
  const std::string key = sl.shape_path;
  add_scene_layers(scene);  // may open the sketch's scene as the document, which starts with no sketches
  const std::size_t curves = sl.sketch.curves.size();
  sketches_[key] = std::move(sl);
  char line[96];
  std::snprintf(line, sizeof line, " (%zu curves, solved in %.0f ms)", curves, ms);
  set_status("sketched " + path + line);
  trace("sketched " + scene);
}

void StudioApp::solve_sketch_layer(int layer, bool commit, const std::string& what) {
  SketchLayer* sl = sketch_of(layer);
  if (!sl) return;
  for (modeling::SketchCurve& c : sl->sketch.curves) c.path_data = modeling::to_svg_path_data(c.path);
  // While a point moves, each solve starts from the last (fast, within the solver's tolerance);
  // the committed maps are solved cold, so that they are the ones `mock3d sketch` writes.
  if (commit) sl->solver->reset();
  const modeling::SketchMaps& maps = sl->solver->solve(sl->sketch);
  const modeling::SketchOutputs out = modeling::sketch_outputs(sl->shape_path, maps);
  if (commit) {
    app::write_sketch(sl->sketch, maps, sl->shape_path, "", "", "");  // the sketch file itself waits for Save
    for (const std::string& f : {out.shape, out.displacement, out.colour, out.dark, out.gloss}) overrides_.erase(f);
    if (modeling::sketch_to_json(sl->committed) != modeling::sketch_to_json(sl->sketch)) {
      record_sketch_step(sl->shape_path, sl->committed, sl->sketch, what);
      sl->committed = sl->sketch;
      sl->dirty = true;
    }
  } else {
    overrides_[out.shape] = maps.shape;
    if (!out.displacement.empty()) overrides_[out.displacement] = maps.displacement;
    if (!out.colour.empty()) {
      overrides_[out.colour] = maps.colour;
      overrides_[out.dark] = modeling::shadow_colours(maps.colour);
    }
    if (!out.gloss.empty()) overrides_[out.gloss] = maps.gloss;
  }
  ++reload_generation_;
  need_render_ = true;
  char line[64];
  std::snprintf(line, sizeof line, "sketch-solve %.1f", maps.total_ms);
  trace(line);
}

void StudioApp::draw_sketch_overlay() {
  SketchLayer* sl = sketch_of(selected_);
  if (!sl || scene_w_ <= 0) return;
  modeling::Sketch& sk = sl->sketch;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float sx = scene_w_ * zoom_ / float(sk.width), sy = scene_h_ * zoom_ / float(sk.height);
  auto to_window = [&](glm::dvec2 c) { return ImVec2(image_x_ + float(c.x) * sx, image_y_ + float(c.y) * sy); };
  const ImVec2 m = ImGui::GetIO().MousePos;
  const glm::dvec2 mc((m.x + 0.5f - image_x_) / sx, (m.y + 0.5f - image_y_) / sy);

  int hover_curve = -1, hover_point = -1;
  float best = 7.0f;
  for (int c = 0; c < int(sk.curves.size()); ++c) {
    const modeling::SketchCurve& curve = sk.curves[std::size_t(c)];
    const bool sel = c == sketch_curve_;
    for (const modeling::Polyline& pl : modeling::flatten_path(curve.path, 0.5)) {
      std::vector<ImVec2> pts;
      for (const glm::dvec2& q : pl.points) pts.push_back(to_window(q));
      dl->AddPolyline(pts.data(), int(pts.size()), IM_COL32(0, 0, 0, 140), pl.closed ? ImDrawFlags_Closed : 0, sel ? 4.0f : 3.0f);
      dl->AddPolyline(pts.data(), int(pts.size()), curve_colour(curve.type, sel), pl.closed ? ImDrawFlags_Closed : 0, sel ? 2.0f : 1.5f);
    }
    const std::vector<PointRef> refs = points_of(curve.path);
    for (int k = 0; k < int(refs.size()); ++k) {
      modeling::Path& path = sk.curves[std::size_t(c)].path;
      const ImVec2 w = to_window(point_at(path, refs[std::size_t(k)]));
      const float d = std::hypot(m.x - w.x, m.y - w.y);
      if (d < best) best = d, hover_curve = c, hover_point = k;
    }
  }
  // Points of the selected curve (and of the one under the cursor).
  for (int c = 0; c < int(sk.curves.size()); ++c) {
    if (c != sketch_curve_ && c != hover_curve) continue;
    modeling::Path& path = sk.curves[std::size_t(c)].path;
    const std::vector<PointRef> refs = points_of(path);
    for (int k = 0; k < int(refs.size()); ++k) {
      const ImVec2 w = to_window(point_at(path, refs[std::size_t(k)]));
      const bool hot = c == hover_curve && k == hover_point;
      if (refs[std::size_t(k)].which == 0) {
        dl->AddRectFilled(ImVec2(w.x - 4, w.y - 4), ImVec2(w.x + 4, w.y + 4), hot ? IM_COL32(255, 255, 255, 255) : IM_COL32(30, 30, 30, 230));
        dl->AddRect(ImVec2(w.x - 4, w.y - 4), ImVec2(w.x + 4, w.y + 4), curve_colour(sk.curves[std::size_t(c)].type, true));
      } else {
        dl->AddCircleFilled(w, 3.5f, hot ? IM_COL32(255, 255, 255, 255) : curve_colour(sk.curves[std::size_t(c)].type, true));
      }
    }
  }

  const bool over_viewport = m.x >= view_x_ && m.y >= view_y_ && m.x < view_x_ + view_w_ && m.y < view_y_ + view_h_ &&
                             !ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId);
  // Drawing a new curve: clicks add points, Enter or a double click ends it, Esc drops it.
  if (drawing_curve_) {
    std::vector<ImVec2> pts;
    for (const glm::dvec2& q : new_curve_points_) pts.push_back(to_window(q));
    if (!pts.empty()) {
      pts.push_back(m);
      dl->AddPolyline(pts.data(), int(pts.size()), IM_COL32(255, 255, 255, 220), 0, 1.5f);
    }
    if (over_viewport && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) new_curve_points_.push_back(mc);
    const bool finish = ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter), false) ||
                        (over_viewport && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left));
    if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) {
      drawing_curve_ = false;
      new_curve_points_.clear();
    } else if (finish) {
      // A double click added its point twice.
      if (new_curve_points_.size() >= 2 && new_curve_points_.back() == new_curve_points_[new_curve_points_.size() - 2])
        new_curve_points_.pop_back();
      const bool closed = new_curve_type_ == modeling::CurveType::Silhouette;
      if (new_curve_points_.size() >= (closed ? 3u : 2u)) {
        modeling::SketchCurve c;
        c.type = new_curve_type_;
        c.name = std::string(curve_type_name(c.type)) + " " + std::to_string(sk.curves.size());
        modeling::Subpath sp;
        sp.start = new_curve_points_[0];
        for (std::size_t k = 1; k < new_curve_points_.size(); ++k) {
          modeling::PathSegment seg;
          seg.end = new_curve_points_[k];
          sp.segments.push_back(seg);
        }
        sp.closed = closed;
        c.path.subpaths = {sp};
        c.path_data = modeling::to_svg_path_data(c.path);
        c.order = double(sk.curves.size());
        if (c.type == modeling::CurveType::Diffusion) {
          c.target = modeling::DiffusionTarget::Displacement;
          c.left = {0.3, 0, 0, 0};
          c.right = {0.0, 0, 0, 0};
        }
        sk.curves.push_back(c);
        try {
          modeling::validate_sketch(sk);
          sketch_curve_ = int(sk.curves.size()) - 1;
          solve_sketch_layer(selected_, true, "draw " + c.name);
          set_status("drew " + c.name);
        } catch (const Error& e) {
          sk = sl->committed;
          set_status(e.what(), true);
        }
      }
      drawing_curve_ = false;
      new_curve_points_.clear();
    }
    return;
  }
  // Dragging a point.
  if (drag_point_ < 0 && over_viewport && hover_point >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && hover_light_ < 0) {
    drag_curve_ = hover_curve;
    drag_point_ = hover_point;
    sketch_curve_ = hover_curve;
    preview_ = true;
  }
  if (drag_point_ >= 0) {
    modeling::Path& path = sk.curves[std::size_t(drag_curve_)].path;
    const std::vector<PointRef> refs = points_of(path);
    if (drag_point_ < int(refs.size())) {
      const PointRef r = refs[std::size_t(drag_point_)];
      glm::dvec2& q = point_at(path, r);
      const glm::dvec2 clamped(std::clamp(mc.x, 0.0, double(sk.width)), std::clamp(mc.y, 0.0, double(sk.height)));
      if (q != clamped) {
        const glm::dvec2 delta = clamped - q;
        q = clamped;
        // An end point carries its neighbouring control points along (the curve keeps its shape).
        if (r.which == 0) {
          modeling::Subpath& sp = path.subpaths[std::size_t(r.subpath)];
          if (r.segment >= 0) {
            modeling::PathSegment& seg = sp.segments[std::size_t(r.segment)];
            if (seg.kind == modeling::PathSegment::Kind::Cubic) seg.c2 += delta;
            if (std::size_t(r.segment + 1) < sp.segments.size() &&
                sp.segments[std::size_t(r.segment + 1)].kind == modeling::PathSegment::Kind::Cubic)
              sp.segments[std::size_t(r.segment + 1)].c1 += delta;
          } else if (!sp.segments.empty() && sp.segments[0].kind == modeling::PathSegment::Kind::Cubic) {
            sp.segments[0].c1 += delta;
          }
        }
        try {
          solve_sketch_layer(selected_, false);
        } catch (const Error& e) {
          set_status(e.what(), true);
        }
      }
    }
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      drag_point_ = drag_curve_ = -1;
      end_preview();
      try {
        solve_sketch_layer(selected_, true, "move a point of " + sk.curves[std::size_t(sketch_curve_)].name);
        set_status("moved a point of " + sk.curves[std::size_t(sketch_curve_)].name);
      } catch (const Error& e) {
        sk = sl->committed;
        set_status(e.what(), true);
      }
    }
  }
}

void StudioApp::draw_sketch_panel(int layer) {
  SketchLayer* sl = sketch_of(layer);
  if (!sl) return;
  modeling::Sketch& sk = sl->sketch;
  if (!header("Sketch", true)) return;
  ImGui::PushID("sketch");
  ImGui::TextDisabled("%s (%dx%d canvas)", fs::path(sl->sketch_path).filename().string().c_str(), sk.width, sk.height);
  ImGui::TextDisabled("Drag a point to reshape; the maps re-solve as it moves.");
  for (int c = 0; c < int(sk.curves.size()); ++c) {
    const modeling::SketchCurve& curve = sk.curves[std::size_t(c)];
    const std::string label = (curve.name.empty() ? std::string(curve_type_name(curve.type)) + " " + std::to_string(c) : curve.name) +
                              "  (" + curve_type_name(curve.type) + ")";
    if (ImGui::Selectable((label + "##" + std::to_string(c)).c_str(), sketch_curve_ == c)) sketch_curve_ = c;
  }
  const char* types = "silhouette\0crease\0diffusion (displacement)\0";
  int t = int(new_curve_type_);
  ImGui::SetNextItemWidth(170);
  if (ImGui::Combo("##newtype", &t, types)) new_curve_type_ = modeling::CurveType(t);
  ImGui::SameLine();
  if (ImGui::Button(drawing_curve_ ? "drawing... (Enter ends)" : "Draw curve")) {
    drawing_curve_ = !drawing_curve_;
    new_curve_points_.clear();
  }
  if (sketch_curve_ >= 0 && sketch_curve_ < int(sk.curves.size())) {
    modeling::SketchCurve& c = sk.curves[std::size_t(sketch_curve_)];
    bool changed = false;
    if (c.type == modeling::CurveType::Silhouette) {
      changed |= ImGui::SliderScalar("rim tilt (deg)", ImGuiDataType_Double, &c.rim_tilt_degrees, &kZero, &kNinety, "%.0f");
      int th = int(c.thickness);
      if (ImGui::Combo("thickness", &th, "inflate\0constant\0height\0")) c.thickness = modeling::ThicknessProfile(th), changed = true;
      changed |= ImGui::SliderScalar("thickness value", ImGuiDataType_Double, &c.thickness_value, &kZero, &kOne, "%.2f");
      changed |= ImGui::SliderScalar("lift", ImGuiDataType_Double, &c.lift, &kZero, &kOne, "%.2f");
    } else if (c.type == modeling::CurveType::Crease) {
      int k = int(c.crease);
      if (ImGui::Combo("kind", &k, "ridge\0valley\0normals\0fold\0")) c.crease = modeling::CreaseKind(k), changed = true;
      changed |= ImGui::SliderScalar("angle (deg)", ImGuiDataType_Double, &c.angle_degrees, &kZero, &kOneEighty, "%.0f");
    } else {
      changed |= ImGui::SliderScalar("left", ImGuiDataType_Double, &c.left[0], &kMinusOne, &kOne, "%.2f");
      changed |= ImGui::SliderScalar("right", ImGuiDataType_Double, &c.right[0], &kMinusOne, &kOne, "%.2f");
      changed |= ImGui::SliderScalar("blur (px)", ImGuiDataType_Double, &c.blur, &kZero, &kSixtyFour, "%.1f");
    }
    const bool released = ImGui::IsItemDeactivatedAfterEdit();
    if (changed) {
      try {
        modeling::validate_sketch(sk);
        solve_sketch_layer(layer, false);
      } catch (const Error& e) {
        set_status(e.what(), true);
      }
    }
    if (released || (changed && !ImGui::IsAnyItemActive())) solve_sketch_layer(layer, true, "edit " + c.name);
    if (ImGui::Button("Delete curve") && sk.curves.size() > 1) {
      sk.curves.erase(sk.curves.begin() + sketch_curve_);
      sketch_curve_ = -1;
      try {
        modeling::validate_sketch(sk);
        solve_sketch_layer(layer, true, "delete a curve");
      } catch (const Error& e) {
        set_status(e.what(), true);
      }
    }
  }
  ImGui::PopID();
}

void StudioApp::record_sketch_step(const std::string& key, const modeling::Sketch& before, const modeling::Sketch& after,
                                   const std::string& what) {
  Step st;
  st.sketch = true;
  st.key = key;
  st.before = before;
  st.after = after;
  st.what = what;
  history_.push_back(std::move(st));
  future_.clear();
}

void StudioApp::restore_sketch(const std::string& key, const modeling::Sketch& sketch) {
  auto it = sketches_.find(key);
  if (it == sketches_.end()) return set_status("that sketch is no longer open", true);
  it->second.sketch = sketch;
  it->second.committed = sketch;
  sketch_curve_ = -1;
  it->second.solver->reset();  // cold, as `mock3d sketch` solves it: undo gives back the same maps
  const modeling::SketchMaps& maps = it->second.solver->solve(sketch);
  app::write_sketch(sketch, maps, it->second.shape_path, "", "", "");
  it->second.dirty = true;
  ++reload_generation_;
  need_render_ = true;
}

}  // namespace mock3d::studio
