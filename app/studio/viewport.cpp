// The viewport (docs/studio.md, "Viewport"): the render with zoom and pan, and the lights as
// handles.
//
// Conventions of this file:
// - Window pixels: x right, y down, (0, 0) the window's top left; pixel (i, j) covers
//   [i, i + 1] x [j, j + 1], as Dear ImGui and X draw it. The image's top left sits on a whole
//   pixel, so at 100 % every image pixel is one window pixel (a 1:1 copy of the render).
// - Scene space as docs/conventions.md: x right, y up, S = max(W, H) pixels per scene unit.
// - A point light's handle is drawn at its (x, y); dragging puts the light at the centre of the
//   pixel under the cursor (a grab within a pixel of the handle snaps to it), so a drag to
//   window pixel (i, j) gives x = (i + 1/2 - X) / (zoom S), y = (H - (j + 1/2 - Y) / zoom) / S.
//   Shift+drag or the wheel over the handle changes its height z instead.
// - A directional light's handle lies on a disc around the image centre whose radius R is 45 %
//   of the image's shorter side on screen: distance r from the centre is cos(elevation)
//   (centre: straight from the front, rim: grazing), the angle its azimuth (y up).
#include <epoxy/gl.h>

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "studio/studio_app.h"

namespace mock3d::studio {
namespace {

constexpr float kHandleRadius = 9.0f;
constexpr float kPi = 3.14159265358979f;

ImU32 light_colour(int i, bool hot) {
  static const ImU32 base[4] = {IM_COL32(255, 214, 90, 255), IM_COL32(120, 200, 255, 255), IM_COL32(255, 130, 200, 255),
                                IM_COL32(150, 255, 150, 255)};
  if (!hot) return base[i & 3];
  return IM_COL32(255, 255, 255, 255);
}

}  // namespace

void StudioApp::fit_view() {
  fit_pending_ = true;
}

void StudioApp::layout_image(float vx, float vy, float vw, float vh) {
  view_x_ = vx, view_y_ = vy, view_w_ = vw, view_h_ = vh;
  laid_out_w_ = scene_w_;
  laid_out_h_ = scene_h_;
  if (scene_w_ <= 0 || scene_h_ <= 0) return;
  if (fit_pending_) {
    // 100 % when the image fits (pixels are exact), else the largest zoom that shows all of it.
    const float fit = std::min((vw - 16) / float(scene_w_), (vh - 16) / float(scene_h_));
    zoom_ = fit >= 1.0f ? 1.0f : std::max(fit, 0.01f);
    pan_x_ = pan_y_ = 0;
    fit_pending_ = false;
  }
  const float w = scene_w_ * zoom_, h = scene_h_ * zoom_;
  image_x_ = std::floor(vx + 0.5f * (vw - w) + pan_x_);
  image_y_ = std::floor(vy + 0.5f * (vh - h) + pan_y_);
  char line[160];
  std::snprintf(line, sizeof line, "layout image %d %d %d %d zoom %.4g", int(image_x_), int(image_y_), int(std::lround(w)),
                int(std::lround(h)), double(zoom_));
  if (line != last_layout_) {
    last_layout_ = line;
    if (ready_) trace(line);
  }
}

void StudioApp::scene_to_window(double x, double y, float& wx, float& wy) const {
  const double S = std::max(scene_w_, scene_h_);
  const double z = zoom_;
  wx = float(double(image_x_) + x * S * z);
  wy = float(double(image_y_) + (scene_h_ - y * S) * z);
}

void StudioApp::window_to_scene(float wx, float wy, double& x, double& y) const {
  const double S = std::max(scene_w_, scene_h_);
  const double z = zoom_;
  x = (double(wx) - double(image_x_)) / z / S;
  y = (scene_h_ - (double(wy) - double(image_y_)) / z) / S;
}

void StudioApp::light_handle(int i, float& wx, float& wy) const {
  const Light& l = doc_->scene().lights[std::size_t(i)];
  if (l.type == LightType::Point) return scene_to_window(l.position.x, l.position.y, wx, wy);
  const double len = std::sqrt(l.direction.x * l.direction.x + l.direction.y * l.direction.y + l.direction.z * l.direction.z);
  const float R = 0.45f * std::min(scene_w_, scene_h_) * zoom_;
  const float cx = image_x_ + 0.5f * scene_w_ * zoom_, cy = image_y_ + 0.5f * scene_h_ * zoom_;
  wx = cx + float(double(R) * l.direction.x / len);
  wy = cy - float(double(R) * l.direction.y / len);
}

void StudioApp::drag_light_to(int i, float wx, float wy) {
  Scene s = doc_->scene();
  Light& l = s.lights[std::size_t(i)];
  if (l.type == LightType::Point) {
    if (dragging_height_) {
      // One image side on screen raises the light by one scene unit.
      const double S = std::max(scene_w_, scene_h_);
      l.position.z -= (double(wy) - double(last_my_)) / (S * double(zoom_));
      last_my_ = wy;
    } else {
      window_to_scene(wx, wy, l.position.x, l.position.y);
    }
  } else {
    const float R = 0.45f * std::min(scene_w_, scene_h_) * zoom_;
    const float cx = image_x_ + 0.5f * scene_w_ * zoom_, cy = image_y_ + 0.5f * scene_h_ * zoom_;
    double ox = (wx - cx) / R, oy = -(wy - cy) / R;
    const double r = std::sqrt(ox * ox + oy * oy);
    if (r > 1.0) ox /= r, oy /= r;
    const double z = std::sqrt(std::max(0.0, 1.0 - ox * ox - oy * oy));
    l.direction = {ox, oy, z};
    if (r < 1e-9) l.direction = {0.0, 0.0, 1.0};
  }
  apply(s, "move light " + std::to_string(i), "drag light " + std::to_string(i));
  trace_lights();
}

void StudioApp::trace_lights() const {
  if (!options_.trace) return;
  const Scene& s = doc_->scene();
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    const Light& l = s.lights[i];
    float hx = 0, hy = 0;
    if (scene_w_ > 0) light_handle(int(i), hx, hy);
    const glm::dvec3 v = l.type == LightType::Point ? l.position : l.direction;
    char line[200];
    // The handle as the window pixel to press on (its centre lies at + 1/2).
    std::snprintf(line, sizeof line, "light %zu %s %.17g %.17g %.17g handle %d %d", i,
                  l.type == LightType::Point ? "point" : "directional", v.x, v.y, v.z, int(std::floor(hx)), int(std::floor(hy)));
    trace(line);
  }
}

void StudioApp::draw_viewport() {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float top = ImGui::GetFrameHeight();  // the menu bar
  const float bottom = ImGui::GetFrameHeight() + 6;
  const float left = std::min(360.0f, vp->Size.x * 0.3f), right = std::min(320.0f, vp->Size.x * 0.25f);
  const float vx = vp->Pos.x + left, vy = vp->Pos.y + top;
  const float vw = std::max(64.0f, vp->Size.x - left - right), vh = std::max(64.0f, vp->Size.y - top - bottom);
  layout_image(vx, vy, vw, vh);

  ImGui::SetNextWindowPos(ImVec2(vx, vy));
  ImGui::SetNextWindowSize(ImVec2(vw, vh));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::PushStyleColor(ImGuiCol_WindowBg, IM_COL32(38, 38, 42, 255));
  ImGui::Begin("##viewport", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                                          ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoScrollWithMouse);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  ImGui::SetCursorScreenPos(ImVec2(vx, vy));
  ImGui::InvisibleButton("##canvas", ImVec2(vw, vh),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight | ImGuiButtonFlags_MouseButtonMiddle);
  const bool hovered = ImGui::IsItemHovered();
  const bool active = ImGui::IsItemActive();
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 m = io.MousePos;

  if (scene_w_ <= 0 || !texture_.id) {
    const char* hint = doc_->scene().layers.empty()
                           ? "Drop a scene, a shape map, a mesh or a sketch here, or use File > Open (Ctrl+O)"
                           : "Nothing to show: every layer is hidden, or the scene's images could not be read (see the status line)";
    const ImVec2 ts = ImGui::CalcTextSize(hint);
    dl->AddText(ImVec2(vx + 0.5f * (vw - ts.x), vy + 0.5f * (vh - ts.y)), IM_COL32(170, 170, 175, 255), hint);
    ImGui::End();
    ImGui::PopStyleColor();
    ImGui::PopStyleVar();
    return;
  }

  const float iw = scene_w_ * zoom_, ih = scene_h_ * zoom_;
  const ImVec2 p0(image_x_, image_y_), p1(image_x_ + iw, image_y_ + ih);
  dl->PushClipRect(ImVec2(vx, vy), ImVec2(vx + vw, vy + vh), true);
  {  // a checkerboard behind, for transparent parts
    const float cell = 12.0f;
    const float x0 = std::max(p0.x, vx), y0 = std::max(p0.y, vy), x1 = std::min(p1.x, vx + vw), y1 = std::min(p1.y, vy + vh);
    dl->AddRectFilled(ImVec2(x0, y0), ImVec2(x1, y1), IM_COL32(200, 200, 200, 255));
    for (float y = p0.y + std::floor((y0 - p0.y) / cell) * cell; y < y1; y += cell)
      for (float x = p0.x + std::floor((x0 - p0.x) / cell) * cell; x < x1; x += cell)
        if ((int((x - p0.x) / cell) + int((y - p0.y) / cell)) & 1)
          dl->AddRectFilled(ImVec2(std::max(x, x0), std::max(y, y0)), ImVec2(std::min(x + cell, x1), std::min(y + cell, y1)),
                            IM_COL32(150, 150, 150, 255));
  }
  // Nearest at 100 % and above (pixels exact), linear when zoomed out or for a preview.
  const bool nearest = texture_.nearest && zoom_ >= 1.0f;
  dl->AddCallback(
      [](const ImDrawList*, const ImDrawCmd* cmd) {
        const unsigned id = unsigned(reinterpret_cast<std::uintptr_t>(cmd->UserCallbackData) >> 1);
        const bool near = reinterpret_cast<std::uintptr_t>(cmd->UserCallbackData) & 1;
        glBindTexture(GL_TEXTURE_2D, id);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, near ? GL_NEAREST : GL_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, near ? GL_NEAREST : GL_LINEAR);
      },
      reinterpret_cast<void*>((std::uintptr_t(texture_.id) << 1) | (nearest ? 1u : 0u)));
  dl->AddImage(reinterpret_cast<ImTextureID>(std::uintptr_t(texture_.id)), p0, p1);
  dl->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
  if (show_handles_ && sketch_of(selected_)) draw_sketch_overlay();  // H hides curves and lights alike

  // Light handles.
  const Scene& sc = doc_->scene();
  hover_light_ = -1;
  if (show_handles_) {
    float best = kHandleRadius + 3;
    for (std::size_t i = 0; i < sc.lights.size(); ++i) {
      float hx, hy;
      light_handle(int(i), hx, hy);
      const float d = std::hypot(m.x - hx, m.y - hy);
      if (d < best) best = d, hover_light_ = int(i);
    }
    if (drag_light_ >= 0) hover_light_ = drag_light_;
    for (std::size_t i = 0; i < sc.lights.size(); ++i) {
      const Light& l = sc.lights[i];
      float hx, hy;
      light_handle(int(i), hx, hy);
      const bool hot = int(i) == hover_light_;
      const ImU32 col = light_colour(int(i), hot);
      if (l.type == LightType::Directional) {
        const float R = 0.45f * std::min(scene_w_, scene_h_) * zoom_;
        const ImVec2 c(image_x_ + 0.5f * iw, image_y_ + 0.5f * ih);
        dl->AddCircle(c, R, IM_COL32(255, 255, 255, hot ? 120 : 50), 96, 1.0f);
        dl->AddLine(c, ImVec2(hx, hy), IM_COL32(0, 0, 0, 160), 3.0f);
        dl->AddLine(c, ImVec2(hx, hy), col, 1.5f);
        const ImVec2 q[4] = {{hx, hy - kHandleRadius}, {hx + kHandleRadius, hy}, {hx, hy + kHandleRadius}, {hx - kHandleRadius, hy}};
        dl->AddConvexPolyFilled(q, 4, col);
        dl->AddPolyline(q, 4, IM_COL32(0, 0, 0, 220), ImDrawFlags_Closed, 1.5f);
      } else {
        dl->AddCircleFilled(ImVec2(hx, hy), kHandleRadius, col, 24);
        dl->AddCircle(ImVec2(hx, hy), kHandleRadius, IM_COL32(0, 0, 0, 220), 24, 1.5f);
        for (int k = 0; k < 8; ++k) {  // rays: a sun
          const float a = k * kPi / 4;
          dl->AddLine(ImVec2(hx + std::cos(a) * (kHandleRadius + 2), hy + std::sin(a) * (kHandleRadius + 2)),
                      ImVec2(hx + std::cos(a) * (kHandleRadius + 6), hy + std::sin(a) * (kHandleRadius + 6)), col, 1.5f);
        }
      }
      char n[24];
      std::snprintf(n, sizeof n, "%zu", i);
      const ImVec2 ts = ImGui::CalcTextSize(n);
      dl->AddText(ImVec2(hx - 0.5f * ts.x, hy - 0.5f * ts.y), IM_COL32(20, 20, 20, 255), n);
      if (hot) {
        char tip[160];
        if (l.type == LightType::Point)
          std::snprintf(tip, sizeof tip, "light %zu  (%.3f, %.3f, z %.3f)", i, l.position.x, l.position.y, l.position.z);
        else
          std::snprintf(tip, sizeof tip, "light %zu  azimuth %.0f, elevation %.0f deg", i,
                        std::atan2(l.direction.y, l.direction.x) * 180 / double(kPi),
                        std::asin(std::clamp(l.direction.z / std::sqrt(l.direction.x * l.direction.x + l.direction.y * l.direction.y +
                                                                        l.direction.z * l.direction.z),
                                             -1.0, 1.0)) * 180 / double(kPi));
        dl->AddText(ImVec2(hx + kHandleRadius + 10, hy - kHandleRadius - 14), IM_COL32(0, 0, 0, 200), tip);
        dl->AddText(ImVec2(hx + kHandleRadius + 9, hy - kHandleRadius - 15), IM_COL32(255, 255, 255, 255), tip);
      }
    }
  }
  dl->PopClipRect();

  // Input.
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && hover_light_ >= 0 && show_handles_) {
    drag_light_ = hover_light_;
    float hx, hy;
    light_handle(drag_light_, hx, hy);
    grab_dx_ = m.x + 0.5f - hx;
    grab_dy_ = m.y + 0.5f - hy;
    if (std::hypot(grab_dx_, grab_dy_) <= 1.0f) grab_dx_ = grab_dy_ = 0;  // snap: the handle comes to the cursor
    dragging_height_ = io.KeyShift && sc.lights[std::size_t(drag_light_)].type == LightType::Point;
    last_my_ = m.y + 0.5f;
    preview_ = true;
  }
  if (drag_light_ >= 0) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      if (io.MouseDelta.x != 0 || io.MouseDelta.y != 0) drag_light_to(drag_light_, m.x + 0.5f - grab_dx_, m.y + 0.5f - grab_dy_);
    } else {  // released: the last position, then the full render
      drag_light_to(drag_light_, m.x + 0.5f - grab_dx_, m.y + 0.5f - grab_dy_);
      doc_->end_merge();
      drag_light_ = -1;
      end_preview();
      need_render_ = true;
      trace_lights();
    }
  }
  // Pan: middle drag, or left drag on the image away from the handles.
  if (active && drag_light_ < 0 && drag_point_ < 0 &&
      (ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 0.0f) || ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f))) {
    pan_x_ += io.MouseDelta.x;
    pan_y_ += io.MouseDelta.y;
  }
  // Wheel: over a point light's handle its height, elsewhere the zoom about the cursor.
  if (hovered && io.MouseWheel != 0 && drag_light_ < 0) {
    if (hover_light_ >= 0 && sc.lights[std::size_t(hover_light_)].type == LightType::Point) {
      Scene s = sc;
      s.lights[std::size_t(hover_light_)].position.z += 0.05 * double(io.MouseWheel);
      apply(s, "raise light " + std::to_string(hover_light_), "wheel light " + std::to_string(hover_light_));
      trace_lights();
    } else {
      const float old = zoom_;
      float z = zoom_ * std::pow(1.25f, io.MouseWheel);
      if (std::fabs(z - 1.0f) < 0.06f) z = 1.0f;  // 100 % is a stop
      zoom_ = std::clamp(z, 0.05f, 32.0f);
      // Keep the point under the cursor where it is.
      const float cx = vx + 0.5f * vw, cy = vy + 0.5f * vh;
      const float ix = (m.x - image_x_) / old, iy = (m.y - image_y_) / old;
      const float nw = scene_w_ * zoom_, nh = scene_h_ * zoom_;
      pan_x_ = m.x - ix * zoom_ - (cx - 0.5f * nw);
      pan_y_ = m.y - iy * zoom_ - (cy - 0.5f * nh);
    }
  }
  if (hovered && ImGui::IsMouseReleased(ImGuiMouseButton_Right) && !ImGui::IsMouseDragging(ImGuiMouseButton_Right))
    ImGui::OpenPopup("##viewport-menu");
  if (ImGui::BeginPopup("##viewport-menu")) {
    const ImVec2 at = ImGui::GetMousePosOnOpeningCurrentPopup();
    Scene s = doc_->scene();
    const bool room = s.lights.size() < 4;
    if (ImGui::MenuItem("Add a point light here", nullptr, false, room)) {
      Light l;
      window_to_scene(at.x + 0.5f, at.y + 0.5f, l.position.x, l.position.y);
      l.position.z = 0.9;
      s.lights.push_back(l);
      apply(s, "add light");
      trace_lights();
    }
    if (ImGui::MenuItem("Add a directional light", nullptr, false, room)) {
      Light l;
      l.type = LightType::Directional;
      s.lights.push_back(l);
      apply(s, "add light");
      trace_lights();
    }
    if (hover_light_ >= 0 && ImGui::MenuItem("Remove this light", nullptr, false, s.lights.size() > 1)) {
      s.lights.erase(s.lights.begin() + hover_light_);
      apply(s, "remove light");
      trace_lights();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Fit", "F")) fit_view();
    if (ImGui::MenuItem("100 %", "1")) zoom_ = 1.0f, pan_x_ = pan_y_ = 0;
    ImGui::EndPopup();
  }
  ImGui::End();
  ImGui::PopStyleColor();
  ImGui::PopStyleVar();
}

}  // namespace mock3d::studio
