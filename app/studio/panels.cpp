// The panels (docs/studio.md, "Panels"): every key of the scene format (docs/scene-format.md),
// with the format's ranges (scene_ranges.h) as the sliders' limits, the pass inspector and the
// pass plan.
//
// Conventions of this file:
// - A panel edits a copy of the document's scene and hands it to edited() as soon as a widget
//   changes it, so the render follows every step of a slider; a held slider or a dragged value
//   is one undo step (merged under the widget's id until it is released).
// - Sliders over a range spanning several decades are logarithmic; Ctrl+click types a value, which
//   the scene reader still checks (an out-of-range value is refused in the status line).
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "mock3d/core/scene_ranges.h"
#include "mock3d/render/plan.h"
#include "studio/studio_app.h"

namespace fs = std::filesystem;
namespace R = mock3d::scene_range;

namespace mock3d::studio {
namespace {

bool slider(const char* label, double& v, R::Range r, const char* format = "%.4g") {
  const ImGuiSliderFlags flags = (r.wide() ? ImGuiSliderFlags_Logarithmic : 0) | ImGuiSliderFlags_NoRoundToFormat;
  double lo = r.lo, hi = r.hi;
  if (r.wide() && lo <= 0) lo = 0.0;  // Dear ImGui's logarithmic sliders handle a 0 end themselves
  return ImGui::SliderScalar(label, ImGuiDataType_Double, &v, &lo, &hi, format, flags);
}

bool slider_int(const char* label, int& v, R::Range r) {
  const int lo = int(r.lo), hi = int(r.hi);
  return ImGui::SliderScalar(label, ImGuiDataType_S32, &v, &lo, &hi, "%d", r.wide() ? ImGuiSliderFlags_Logarithmic : 0);
}

bool combo(const char* label, int& v, const char* items) { return ImGui::Combo(label, &v, items); }

template <class E>
bool enum_combo(const char* label, E& e, const char* items) {
  int v = int(e);
  if (!combo(label, v, items)) return false;
  e = E(v);
  return true;
}

std::string file_label(const std::string& path) { return path.empty() ? "(none)" : fs::path(path).filename().string(); }

void help(const char* text) {
  ImGui::SameLine();
  ImGui::TextDisabled("(?)");
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

}  // namespace

bool StudioApp::header(const char* label, bool open_by_default) {
  const bool open = ImGui::CollapsingHeader(label, open_by_default ? ImGuiTreeNodeFlags_DefaultOpen : 0);
  trace_item(std::string("header:") + label);
  return open;
}

void StudioApp::edited(const Scene& s, bool changed, const std::string& what, const std::string& key) {
  if (changed) apply(s, what, key);
  if (ImGui::IsItemDeactivated()) doc_->end_merge();
}

// ---------------------------------------------------------------------------------------------

void StudioApp::draw_scene_panel() {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float top = ImGui::GetFrameHeight(), bottom = ImGui::GetFrameHeight() + 6;
  const float w = std::min(360.0f, vp->Size.x * 0.3f);
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x, vp->Pos.y + top));
  ImGui::SetNextWindowSize(ImVec2(w, vp->Size.y - top - bottom));
  ImGui::Begin("Scene", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                     ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus);
  ImGui::PushItemWidth(-150);
  Scene s = doc_->scene();

  if (header("Scene", true)) {
    ImGui::PushID("scene");
    bool fixed = s.size.has_value();
    if (ImGui::Checkbox("fixed size", &fixed)) {
      if (fixed) s.size = std::array<int, 2>{std::max(scene_w_, 1), std::max(scene_h_, 1)};
      else s.size.reset();
      apply(s, "size");
    }
    help("Off: the first layer's shape map sets the size. On: the render has this size and maps are stretched over it.");
    if (s.size) {
      int sz[2] = {(*s.size)[0], (*s.size)[1]};
      const int lo = int(R::size.lo), hi = int(R::size.hi);
      if (ImGui::DragScalarN("size", ImGuiDataType_S32, sz, 2, 1.0f, &lo, &hi)) {
        s.size = std::array<int, 2>{std::clamp(sz[0], lo, hi), std::clamp(sz[1], lo, hi)};
        edited(s, true, "size", "size");
      } else {
        edited(s, false, "", "");
      }
    }
    colour_source_editor("background", s, s.background, -2, -1);
    colour_source_editor("environment", s, s.environment, -3, -1);
    help("The environment is what reflections show; the background is what is behind every layer (and what refraction bends).");
    edited(s, enum_combo("blend", s.blend, "encoded (as painted)\0linear light\0"), "blend", "");
    edited(s, slider_int("optics iterations", s.optics_iterations, R::optics_iterations), "optics iterations", "oi");
    help("With reflective cards: how many times the composite runs on its own last picture, so that mirrors show the "
         "other cards (1: the environment only).");
    ImGui::PopID();
  }
  if (header("Lights", true)) draw_lights_panel(s);
  if (header("Layers", true)) draw_layers_panel(s);
  if (selected_ >= 0 && selected_ < int(s.layers.size())) draw_layer_panel(s, selected_);
  ImGui::PopItemWidth();
  ImGui::End();
}

void StudioApp::colour_source_editor(const char* label, Scene& s, ColourSource& c, int layer, int control) {
  ImGui::PushID(label);
  int kind = c.is_image() ? 1 : 0;
  ImGui::TextUnformatted(label);
  ImGui::SameLine(110);
  if (ImGui::RadioButton("colour", &kind, 0) && c.is_image()) {
    c.path.clear();
    apply(s, std::string(label) + " colour");
    rewatch();
  }
  ImGui::SameLine();
  if (ImGui::RadioButton("image", &kind, 1) && !c.is_image()) {
    dialog_layer_ = layer;
    dialog_control_ = control;
    open_dialog(DialogPurpose::ColourImage, std::string("Choose the ") + label + " image", FileDialog::Mode::Open,
                 {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".exr", ".psd"}, doc_->path());
  }
  if (c.is_image()) {
    ImGui::TextDisabled("  %s", file_label(c.path).c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", s.resolve(c.path).c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("...")) {
      dialog_layer_ = layer;
      dialog_control_ = control;
      open_dialog(DialogPurpose::ColourImage, std::string("Choose the ") + label + " image", FileDialog::Mode::Open,
                   {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".exr", ".psd"}, s.resolve(c.path));
    }
  } else {
    float rgba[4] = {float(c.constant.r), float(c.constant.g), float(c.constant.b), float(c.constant.a)};
    if (ImGui::ColorEdit4("##colour", rgba, ImGuiColorEditFlags_AlphaBar | ImGuiColorEditFlags_AlphaPreviewHalf)) {
      c.constant = {rgba[0], rgba[1], rgba[2], rgba[3]};
      edited(s, true, std::string(label) + " colour", std::string("colour ") + label + std::to_string(layer) + std::to_string(control));
    } else {
      edited(s, false, "", "");
    }
  }
  ImGui::PopID();
}

void StudioApp::draw_lights_panel(Scene& s) {
  ImGui::PushID("lights");
  int remove = -1;
  for (std::size_t i = 0; i < s.lights.size(); ++i) {
    ImGui::PushID(int(i));
    Light& l = s.lights[i];
    ImGui::Text("light %zu", i);
    ImGui::SameLine(110);
    int type = l.type == LightType::Point ? 0 : 1;
    ImGui::SetNextItemWidth(120);
    if (ImGui::Combo("##type", &type, "point\0directional\0")) {
      l.type = type == 0 ? LightType::Point : LightType::Directional;
      edited(s, true, "light " + std::to_string(i) + " type", "");
      trace_lights();
    }
    if (s.lights.size() > 1) {
      ImGui::SameLine();
      if (ImGui::SmallButton("remove")) remove = int(i);
    }
    const double lo = R::light_coordinate.lo, hi = R::light_coordinate.hi;
    if (l.type == LightType::Point) {
      double p[3] = {l.position.x, l.position.y, l.position.z};
      if (ImGui::DragScalarN("position", ImGuiDataType_Double, p, 3, 0.002f, &lo, &hi, "%.3f")) {
        l.position = {p[0], p[1], p[2]};
        edited(s, true, "move light " + std::to_string(i), "light pos " + std::to_string(i));
        trace_lights();
      } else {
        edited(s, false, "", "");
      }
      help("Scene units: x right, y up across the image (the longer side is 1), z toward you. Drag the handle in the "
           "viewport; Shift+drag or the wheel over it sets z.");
      edited(s, slider("falloff distance", l.falloff_distance, R::falloff_distance), "light falloff", "falloff " + std::to_string(i));
      help("0: no falloff (the seed's lights). > 0: inverse-square falloff beyond this distance (scene units).");
    } else {
      double d[3] = {l.direction.x, l.direction.y, l.direction.z};
      if (ImGui::DragScalarN("direction", ImGuiDataType_Double, d, 3, 0.005f, &lo, &hi, "%.3f")) {
        if (d[0] != 0 || d[1] != 0 || d[2] != 0) {
          l.direction = {d[0], d[1], d[2]};
          edited(s, true, "turn light " + std::to_string(i), "light dir " + std::to_string(i));
          trace_lights();
        }
      } else {
        edited(s, false, "", "");
      }
      help("From the scene toward the light (any length). In the viewport: the handle's angle is the azimuth, its "
           "distance from the centre cos(elevation).");
    }
    ImGui::PopID();
  }
  if (remove >= 0) {
    s.lights.erase(s.lights.begin() + remove);
    apply(s, "remove light " + std::to_string(remove));
    trace_lights();
  }
  const bool add = s.lights.size() < std::size_t(R::max_lights) && ImGui::Button("Add light");
  if (s.lights.size() < std::size_t(R::max_lights)) trace_item("add-light");
  if (add) {
    Light l;
    l.position = {0.15 + 0.2 * double(s.lights.size()), 0.85, 0.9};
    s.lights.push_back(l);
    apply(s, "add light");
    trace_lights();
  }
  ImGui::PopID();
}

void StudioApp::draw_layers_panel(Scene& s) {
  ImGui::PushID("layers");
  hidden_.resize(s.layers.size(), false);
  int move_from = -1, move_to = -1, remove = -1;
  ImGui::TextDisabled("the top layer first (in front of those below it)");
  for (int i = int(s.layers.size()) - 1; i >= 0; --i) {  // the top layer first, as in paint programs
    ImGui::PushID(i);
    bool visible = !hidden_[std::size_t(i)];
    if (ImGui::Checkbox("##visible", &visible)) {
      hidden_[std::size_t(i)] = !visible;
      need_render_ = true;
      trace("layer " + std::to_string(i) + (visible ? " shown" : " hidden"));
    }
    trace_item("layer-visible:" + std::to_string(i));
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("show / hide (the file keeps every layer)");
    ImGui::SameLine();
    const Layer& l = s.layers[std::size_t(i)];
    const std::string name = (l.name.empty() ? file_label(l.shape) : l.name) + (sketch_of(i) ? "  [sketch]" : "");
    if (ImGui::Selectable(name.c_str(), selected_ == i, 0, ImVec2(ImGui::GetContentRegionAvail().x - 90, 0))) selected_ = i;
    trace_item("layer:" + std::to_string(i));
    ImGui::SameLine();
    if (ImGui::ArrowButton("##up", ImGuiDir_Up) && i + 1 < int(s.layers.size())) move_from = i, move_to = i + 1;
    ImGui::SameLine();
    if (ImGui::ArrowButton("##down", ImGuiDir_Down) && i > 0) move_from = i, move_to = i - 1;
    ImGui::SameLine();
    if (ImGui::SmallButton("x")) remove = i;
    trace_item("layer-remove:" + std::to_string(i));
    ImGui::PopID();
  }
  if (move_from >= 0) {
    std::swap(s.layers[std::size_t(move_from)], s.layers[std::size_t(move_to)]);
    std::vector<bool>::swap(hidden_[std::size_t(move_from)], hidden_[std::size_t(move_to)]);
    apply(s, "reorder layers");
    selected_ = move_to;
  }
  if (remove >= 0) {
    const std::string what = "remove layer " + (s.layers[std::size_t(remove)].name.empty() ? std::to_string(remove) : s.layers[std::size_t(remove)].name);
    s.layers.erase(s.layers.begin() + remove);
    hidden_.erase(hidden_.begin() + remove);
    apply(s, what);
    selected_ = std::min(selected_, int(doc_->scene().layers.size()) - 1);
    rewatch();
  }
  if (ImGui::Button("+ image")) {
    open_dialog(DialogPurpose::AddImage, "Add a shape map as a layer", FileDialog::Mode::Open, {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".exr", ".psd"},
                 doc_->path());
  }
  ImGui::SameLine();
  if (ImGui::Button("+ mesh")) {
    open_dialog(DialogPurpose::Bake, "Bake a mesh", FileDialog::Mode::Open, {".obj", ".ply", ".stl", ".gltf", ".glb", ".fbx", ".dae", ".off"}, doc_->path());
  }
  ImGui::SameLine();
  if (ImGui::Button("+ sketch")) {
    open_dialog(DialogPurpose::Open, "Open a sketch (.json, .svg)", FileDialog::Mode::Open, {".json", ".svg"}, doc_->path());
  }
  ImGui::SameLine();
  if (ImGui::Button("+ photo")) show_capture_ = true;
  ImGui::PopID();
}

void StudioApp::draw_layer_panel(Scene& s, int i) {
  Layer& l = s.layers[std::size_t(i)];
  const std::string n = std::to_string(i);
  ImGui::PushID("layer");
  ImGui::PushID(i);
  ImGui::Separator();
  ImGui::Text("Layer %d", i);
  {
    std::string name = l.name;
    if (ImGui::InputText("name", &name)) {
      l.name = name;
      edited(s, true, "rename layer " + n, "name " + n);
    } else {
      edited(s, false, "", "");
    }
  }
  if (sketch_of(i)) draw_sketch_panel(i);

  if (header("Shape map", true)) {
    ImGui::TextDisabled("%s", file_label(l.shape).c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", s.resolve(l.shape).c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("...##shape")) {
      dialog_layer_ = i;
      dialog_control_ = -1;
      open_dialog(DialogPurpose::ColourImage, "Choose the shape map", FileDialog::Mode::Open, {".png", ".tif", ".tiff", ".exr", ".psd"}, s.resolve(l.shape));
    }
    edited(s, slider("quality", l.shape_options.quality, R::quality), "quality", "quality " + n);
    help("s: scales the painted (n0, n1); below 1 flattens the whole shape.");
    edited(s, slider("n2 min", l.shape_options.n2_min, R::n2_min), "n2 min", "n2min " + n);
    help("The floor of n_z: bounds the slopes (default 0.05).");
    edited(s, ImGui::Checkbox("flip x", &l.shape_options.flip_x), "flip x", "");
    help("The map was painted with the red light on the left.");
    ImGui::SameLine();
    edited(s, ImGui::Checkbox("flip y", &l.shape_options.flip_y), "flip y", "");
    help("A Y- (DirectX) map: green faces image-down.");
    edited(s, enum_combo("blue channel", l.shape_options.blue, "thickness\0normal z\0normal z (encoded)\0"), "blue channel", "");
    ImGui::TextDisabled("displacement: %s", file_label(l.displacement).c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("...##disp")) {
      dialog_layer_ = i;
      dialog_control_ = -2;
      open_dialog(DialogPurpose::ColourImage, "Choose the displacement map", FileDialog::Mode::Open, {".png", ".tif", ".tiff", ".exr"},
                   l.displacement.empty() ? doc_->path() : s.resolve(l.displacement));
    }
    if (!l.displacement.empty()) {
      ImGui::SameLine();
      if (ImGui::SmallButton("clear##disp")) {
        l.displacement.clear();
        apply(s, "clear displacement");
        rewatch();
      }
      int mode = l.displacement_mode == DisplacementMode::Absolute ? 1 : 0;
      if (combo("displacement mode", mode, "relative (painted jumps)\0absolute (a height)\0")) {
        l.displacement_mode = mode == 1 ? DisplacementMode::Absolute : DisplacementMode::Relative;
        apply(s, "displacement mode");
      }
    }
    edited(s, ImGui::Checkbox("resample", &l.resample), "resample", "");
    help("Stretch maps of another size over the scene instead of refusing them.");
    edited(s, slider("alpha", l.alpha, R::alpha), "alpha", "alpha " + n);
  }

  if (header("Card (billboard)")) {
    bool card = l.billboard.has_value();
    const double S = std::max(scene_w_, scene_h_);
    const double ex = S > 0 ? scene_w_ / S : 1.0, ey = S > 0 ? scene_h_ / S : 1.0;
    if (ImGui::Checkbox("a card in the cube", &card)) {
      if (card) l.billboard = Billboard{}.resolved(ex, ey);
      else l.billboard.reset();
      apply(s, card ? "make a card" : "make a simple layer");
    }
    help("A card: the layer's maps stretched over a rectangle standing in the unit cube at a depth, tilted by its "
         "normal. Without it the layer is a simple layer (a backdrop at depth 0 in a scene with cards).");
    if (l.billboard) {
      Billboard b = l.billboard->resolved(ex, ey);
      bool changed = false;
      const R::Range unit{0.0, 1.0};
      changed |= slider("centre x", b.centre.x, R::billboard_centre);
      changed |= slider("centre y", b.centre.y, R::billboard_centre);
      changed |= slider("depth z", b.centre.z, unit);
      help("0 is the back of the cube, 1 the nearest.");
      changed |= slider("width", b.size.x, R::billboard_size);
      changed |= slider("height", b.size.y, R::billboard_size);
      help("The card's projected size in the image, scene units (the longer side of the image is 1).");
      double nx = b.normal.x, ny = b.normal.y;
      const R::Range tilt{-0.99, 0.99};
      bool tilted = slider("normal x", nx, tilt);
      tilted |= slider("normal y", ny, tilt);
      help("The card's tilt: the x and y of its unit normal (its z follows, at least 0.05).");
      if (tilted) {
        const double nz = std::sqrt(std::max(Billboard::kMinNormalZ * Billboard::kMinNormalZ, 1.0 - nx * nx - ny * ny));
        const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
        b.normal = {nx / len, ny / len, nz / len};
        changed = true;
      }
      if (changed) {
        l.billboard = b;
        apply(s, "move the card", "card " + n);
      }
    }
  }

  if (header("Colours", true)) {
    Controls& c = l.controls;
    if (c.axes == 1 && c.images.size() == 2) {
      colour_source_editor("dark", s, c.images[0], i, 0);
      colour_source_editor("light", s, c.images[1], i, 1);
    } else {
      for (std::size_t k = 0; k < c.images.size(); ++k)
        colour_source_editor(("control " + std::to_string(k)).c_str(), s, c.images[k], i, int(k));
    }
    int K = c.per_axis();
    int axes = c.axes;
    const int max_axes = std::min(int(R::control_axes.hi), int(s.lights.size()));
    bool shape_changed = false;
    if (ImGui::SliderInt("shading axes", &axes, 1, std::max(1, max_axes))) shape_changed = true;
    help("m: each axis is driven by one light (axis k by light k). One axis with several lights uses their saturated sum.");
    if (ImGui::SliderInt("images per axis", &K, 2, 8)) shape_changed = true;
    help("K control images per axis, blended by the shading parameter (K = 2: dark and light).");
    if (shape_changed) {
      int total = 1;
      for (int a = 0; a < axes; ++a) total *= K;
      std::vector<ColourSource> images(static_cast<std::size_t>(total));
      for (int k = 0; k < total; ++k) {
        // keep what there is; new images are greys from dark to light
        if (std::size_t(k) < c.images.size()) images[std::size_t(k)] = c.images[std::size_t(k)];
        else {
          const double t = total > 1 ? double(k) / (total - 1) : 0.0;
          images[std::size_t(k)] = ColourSource{"", {0.08 + 0.87 * t, 0.08 + 0.85 * t, 0.12 + 0.76 * t, 1.0}};
        }
      }
      c.axes = axes;
      c.images = images;
      apply(s, "control images");
    }
    if (ImGui::TreeNode("Remap")) {
      edited(s, slider("center", l.remap.center, R::remap_center), "remap center", "rc " + n);
      edited(s, slider("width", l.remap.width, R::remap_width), "remap width", "rw " + n);
      help("1 with center 0 is the identity; 0 is a hard step at 0.5 + center (cartoon shading).");
      edited(s, slider_int("bands", l.remap.bands, R::remap_bands), "remap bands", "rb " + n);
      help("0: continuous; 2 or more quantises into that many bands.");
      ImGui::TreePop();
    }
  }

  if (header("Ambient occlusion")) {
    AmbientOcclusion& a = l.ao;
    edited(s, ImGui::Checkbox("enabled##ao", &a.enabled), a.enabled ? "ambient occlusion on" : "ambient occlusion off", "");
    trace_item("ao-enabled");
    edited(s, slider_int("radius M", a.radius, R::ao_radius), "AO radius", "aor " + n);
    help("The window is (2M + 1)^2 samples.");
    edited(s, slider("spacing", a.spacing, R::ao_spacing, "%.5f"), "AO spacing", "aos " + n);
    help("Scene units between samples (1/256 is about 2 pixels of a 512 image).");
    edited(s, slider("gain##ao", a.gain, R::ao_gain), "AO gain", "aog " + n);
    edited(s, ImGui::Checkbox("gaussian weights", &a.gaussian), "AO weights", "");
  }

  if (header("Shadows")) {
    Shadow& sh = l.shadow;
    edited(s, ImGui::Checkbox("enabled##sh", &sh.enabled), sh.enabled ? "shadows on" : "shadows off", "");
    trace_item("shadow-enabled");
    edited(s, enum_combo("method", sh.method, "lines (fast)\0rays (exact)\0"), "shadow method", "");
    edited(s, slider("step", sh.step, R::shadow_step, "%.5f"), "shadow step", "ss " + n);
    edited(s, slider_int("max steps", sh.max_steps, R::shadow_max_steps), "shadow max steps", "sm " + n);
    edited(s, slider("normal scale s0", sh.normal_scale, R::normal_scale), "normal scale", "s0 " + n);
    edited(s, slider("displacement s1", sh.displacement_scale, R::displacement_scale), "displacement scale", "s1 " + n);
    edited(s, slider("thickness s2", sh.thickness_scale, R::thickness_scale), "thickness scale", "s2 " + n);
    edited(s, slider("film tf", sh.film, R::film, "%.4f"), "film", "tf " + n);
    help("Thin film along the normal (scene units); > 0 makes c_S carry the cosine (c_D is then left out).");
    edited(s, slider("gain##sh", sh.gain, R::shadow_gain), "shadow gain", "sg " + n);
    edited(s, slider("quantum", sh.quantum, R::quantum), "quantum", "sq " + n);
    edited(s, enum_combo("back side", sh.back, "parallel\0mirror\0"), "back side", "");
    if (sh.back == BackSide::Mirror) edited(s, slider("mirror k", sh.back_mirror, R::back_mirror), "back mirror", "bm " + n);
  }

  if (header("Combine")) {
    Combination& c = l.combine;
    edited(s, enum_combo("mode", c.mode, "product\0weighted mean\0geometric mean\0"), "combine mode", "");
    if (c.mode != Combine::Product) {
      edited(s, slider("w diffuse", c.weight_diffuse, R::weight), "weights", "wd " + n);
      edited(s, slider("w AO", c.weight_ao, R::weight), "weights", "wa " + n);
      edited(s, slider("w shadow", c.weight_shadow, R::weight), "weights", "ws " + n);
    }
  }

  if (header("Reflection")) {
    Reflection& x = l.reflection;
    edited(s, ImGui::Checkbox("enabled##refl", &x.enabled), x.enabled ? "reflection on" : "reflection off", "");
    edited(s, slider("offset k", x.offset, R::reflection_offset), "reflection offset", "ro " + n);
    edited(s, slider("light follow", x.light_follow, R::light_follow), "light follow", "rl " + n);
    if (x.gloss_image.empty()) edited(s, slider("gloss", x.gloss, R::gloss), "gloss", "rg " + n);
    ImGui::TextDisabled("gloss image: %s", file_label(x.gloss_image).c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("...##gloss")) {
      dialog_layer_ = i;
      dialog_control_ = -3;
      open_dialog(DialogPurpose::ColourImage, "Choose the roughness image", FileDialog::Mode::Open, {".png", ".tif", ".tiff", ".exr"}, doc_->path());
    }
    if (!x.gloss_image.empty()) {
      ImGui::SameLine();
      if (ImGui::SmallButton("clear##gloss")) {
        x.gloss_image.clear();
        apply(s, "clear gloss image");
        rewatch();
      }
    }
    edited(s, enum_combo("wrap##refl", x.wrap, "clamp\0mirror\0repeat\0"), "reflection wrap", "");
  }

  if (header("Refraction")) {
    Refraction& x = l.refraction;
    edited(s, ImGui::Checkbox("enabled##refr", &x.enabled), x.enabled ? "refraction on" : "refraction off", "");
    edited(s, slider("ior", x.ior, R::ior), "ior", "ri " + n);
    edited(s, slider("depth", x.depth, R::refraction_depth), "refraction depth", "rd " + n);
    edited(s, slider("translucency", x.translucency, R::translucency), "translucency", "rt " + n);
    edited(s, enum_combo("wrap##refr", x.wrap, "clamp\0mirror\0repeat\0"), "refraction wrap", "");
  }

  if (header("Fresnel")) {
    Fresnel& f = l.fresnel;
    bool constant = f.constant >= 0;
    if (ImGui::Checkbox("constant", &constant)) {
      f.constant = constant ? 1.0 : -1.0;
      apply(s, "fresnel constant");
    }
    help("A constant f (1 = a perfect mirror) instead of the curves.");
    if (f.constant >= 0) {
      edited(s, slider("f", f.constant, R::fresnel_constant), "fresnel", "fc " + n);
    } else {
      edited(s, slider("sensitivity", f.sensitivity, R::fresnel_sensitivity), "fresnel sensitivity", "fs " + n);
      auto curve = [&](const char* name, std::vector<std::array<double, 2>>& pts) {
        ImGui::PushID(name);
        ImGui::Text("%s", name);
        // A plot of the curve, then its points.
        float ys[64];
        for (int k = 0; k < 64; ++k) {
          const double t = k / 63.0;
          double y = pts.front()[1];
          for (std::size_t p = 1; p < pts.size(); ++p)
            if (t <= pts[p][0] || p + 1 == pts.size()) {
              const double t0 = pts[p - 1][0], t1 = pts[p][0];
              const double u = t1 > t0 ? std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) : 1.0;
              y = pts[p - 1][1] + u * (pts[p][1] - pts[p - 1][1]);
              break;
            }
          ys[k] = float(y);
        }
        ImGui::PlotLines("##plot", ys, 64, 0, nullptr, 0.0f, 1.0f, ImVec2(0, 40));
        int drop = -1;
        for (std::size_t p = 0; p < pts.size(); ++p) {
          ImGui::PushID(int(p));
          const double lo = 0.0, hi = 1.0;
          double v[2] = {pts[p][0], pts[p][1]};
          if (ImGui::DragScalarN("##pt", ImGuiDataType_Double, v, 2, 0.005f, &lo, &hi, "%.3f")) {
            pts[p] = {std::clamp(v[0], 0.0, 1.0), std::clamp(v[1], 0.0, 1.0)};
            std::sort(pts.begin(), pts.end());
            edited(s, true, std::string("fresnel ") + name, std::string("fr ") + name + n);
          } else {
            edited(s, false, "", "");
          }
          if (pts.size() > 2) {
            ImGui::SameLine();
            if (ImGui::SmallButton("x")) drop = int(p);
          }
          ImGui::PopID();
        }
        if (drop >= 0) {
          pts.erase(pts.begin() + drop);
          apply(s, std::string("fresnel ") + name);
        }
        if (pts.size() < 8 && ImGui::SmallButton("add point")) {
          pts.push_back({0.5, 0.5});
          std::sort(pts.begin(), pts.end());
          apply(s, std::string("fresnel ") + name);
        }
        ImGui::PopID();
      };
      curve("f(t, -1)", f.minus);
      curve("f(t, +1)", f.plus);
    }
  }
  ImGui::PopID();
  ImGui::PopID();
}

// ---------------------------------------------------------------------------------------------

void StudioApp::draw_inspect_panel() {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float top = ImGui::GetFrameHeight(), bottom = ImGui::GetFrameHeight() + 6;
  const float w = std::min(320.0f, vp->Size.x * 0.25f);
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x - w, vp->Pos.y + top));
  ImGui::SetNextWindowSize(ImVec2(w, vp->Size.y - top - bottom));
  ImGui::Begin("Inspect", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                       ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus);
  if (header("View", true)) {
    for (int k = 0; k < kInspectCount; ++k) {
      const Inspect v = Inspect(k);
      if (ImGui::RadioButton(inspect_name(v), inspect_ == v)) {
        inspect_ = v;
        need_render_ = true;
        trace(std::string("inspect ") + inspect_name(v));
      }
      trace_item(std::string("inspect:") + std::to_string(k));
      if (k % 2 == 0 && k + 1 < kInspectCount) ImGui::SameLine(150);
    }
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextDisabled("%s", inspect_legend(inspect_));
    if (inspect_ != Inspect::Composite)
      ImGui::TextDisabled("Of the selected layer (%d), with the layers behind it.", selected_);
    if ((inspect_ == Inspect::Curl || inspect_ == Inspect::Residual) && !inspect_cache_.key.empty())
      ImGui::TextDisabled("Non-integrable share of the field: %.2f %%", 100.0 * inspect_cache_.views.non_integrable_share);
    ImGui::PopTextWrapPos();
  }
  if (header("Pass plan", true)) draw_plan_panel();
  ImGui::End();
}

void StudioApp::draw_plan_panel() {
  if (!have_assets_) {
    ImGui::TextDisabled("No scene rendered yet.");
    return;
  }
  // The renderer whose picture is on screen: a pass view's (the layers up to the selected one) or the composite's.
  const bool pass_view = inspect_ != Inspect::Composite && !last_render_preview_ && inspector_ && !inspector_key_.empty();
  const render::Renderer& shown = pass_view ? *inspector_ : *renderer_;
  const render::Plan& plan = shown.plan();
  const render::RenderStats& st = shown.stats();
  if (pass_view) ImGui::TextDisabled("of the pass view: layers 0 to %d", selected_);
  ImGui::TextDisabled("%s", window_->description().c_str());
  ImGui::Text("last %s: %.1f ms", last_render_preview_ ? "preview" : "render", last_render_ms_);
  if (ImGui::BeginTable("plan", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupColumn("pass", ImGuiTableColumnFlags_WidthStretch, 3.0f);
    ImGui::TableSetupColumn("ms", ImGuiTableColumnFlags_WidthStretch, 1.0f);
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthStretch, 1.0f);
    ImGui::TableHeadersRow();
    std::vector<std::string> timed;  // the stats sum a pass over its layers: shown once, on its first row
    for (const render::PlannedPass& p : plan.passes) {
      const render::PassTiming* t = nullptr;
      const bool first = std::find(timed.begin(), timed.end(), p.name) == timed.end();
      int layers_with_it = 0;
      for (const render::PlannedPass& q : plan.passes) layers_with_it += q.name == p.name;
      if (first) {
        for (const render::PassTiming& x : st.passes)
          if (x.name == p.name) t = &x;
        timed.push_back(p.name);
      }
      ImGui::TableNextRow();
      ImGui::TableSetColumnIndex(0);
      if (p.layer >= 0) ImGui::Text("%d %s", p.layer, p.name.c_str());
      else ImGui::TextUnformatted(p.name.c_str());
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s%s", p.reason.c_str(), p.light_dependent ? "\n(re-runs when a light moves)" : "");
      ImGui::TableSetColumnIndex(1);
      if (t && t->runs > 0) ImGui::Text(layers_with_it > 1 ? "%.1f all" : "%.1f", t->gpu_ms);
      else if (first) ImGui::TextDisabled("-");
      else ImGui::TextDisabled("(above)");  // the time of all layers' runs is on the first row
      ImGui::TableSetColumnIndex(2);
      if (t && t->cached > 0) ImGui::TextDisabled("cached");
      else if (p.light_dependent) ImGui::TextDisabled("light");
    }
    ImGui::EndTable();
  }
  if (!plan.skipped.empty() && ImGui::TreeNode("Left out")) {
    ImGui::PushTextWrapPos(0.0f);
    for (const std::string& sk : plan.skipped) ImGui::BulletText("%s", sk.c_str());
    ImGui::PopTextWrapPos();
    ImGui::TreePop();
  }
}

}  // namespace mock3d::studio
