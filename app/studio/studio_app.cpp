// The studio's frame loop, files and shortcuts (docs/studio.md).
//
// Conventions of this file:
// - One frame: poll files and drops, build the UI (every edit goes to the Document at once), then
//   render the scene if anything asked for it, upload it, and draw the UI over it. What a frame's
//   edits change is on screen in that same frame.
// - The composite renderer keeps the uploaded images between frames: a change of parameters or
//   lights is Renderer::set_parameters (only the passes whose inputs changed re-run); a change of
//   what the scene's files are (assets_key) reloads them and calls set_scene.
// - Dragging a handle renders a preview at a fraction of the size; the full render follows the
//   release. A failed load or render keeps the last good image on screen and says why in the
//   status line.
// - With --trace every event a script can wait for is one line on stdout (docs/studio.md, "Trace").
#include "studio/studio_app.h"

#include <epoxy/gl.h>

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_stdlib.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "../cli/commands.h"
#include "mock3d/core/colour.h"
#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"
#include "mock3d/modeling/sketch_file.h"

namespace fs = std::filesystem;

namespace mock3d::studio {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

std::string lower_ext(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

const std::vector<std::string> kImageExtensions{".png", ".jpg", ".jpeg", ".tif", ".tiff", ".exr", ".psd", ".tga", ".bmp", ".hdr", ".webp"};
const std::vector<std::string> kMeshExtensions{".obj", ".ply", ".stl", ".gltf", ".glb", ".fbx", ".dae", ".off", ".3ds"};

bool is_one_of(const std::string& path, const std::vector<std::string>& exts) {
  return std::find(exts.begin(), exts.end(), lower_ext(path)) != exts.end();
}

/// "mock3d-scene/1", "mock3d-sketch/1" or "" from a JSON file's "format" key (cheap: a text search
/// in the first few kilobytes is enough for files our writers wrote; the real parse follows).
std::string json_format(const std::string& path) {
  const std::string text = read_text_file(path);
  for (const char* f : {kSceneFormat, "mock3d-sketch/1"})
    if (text.find(std::string("\"") + f + "\"") != std::string::npos) return f;
  return "";
}

std::deque<std::string>* g_drops = nullptr;  // for GLFW's drop callback (one window per process)

void on_drop(GLFWwindow*, int count, const char** paths) {
  if (!g_drops) return;
  for (int i = 0; i < count; ++i) g_drops->push_back(paths[i]);
}

// Dear ImGui 1.86 reads keys as a state (io.KeysDown) once per frame, so a key pressed and
// released between two frames (a quick tap, a script's xdotool key, Ctrl+S typed fast) would
// never be seen down. So while any key has been pressed since the last frame, releases wait for
// the next one: Ctrl pressed one frame, then S pressed and Ctrl released (xdotool releases the
// modifier first) before the next must still be Ctrl+S in that frame.
struct KeyEvent {
  int key, scancode, action, mods;
};
std::vector<KeyEvent> g_deferred_releases;
std::vector<int> g_pressed_this_frame;

void on_key(GLFWwindow* window, int key, int scancode, int action, int mods) {
  if (action == GLFW_PRESS) g_pressed_this_frame.push_back(key);
  if (action == GLFW_RELEASE && !g_pressed_this_frame.empty()) {
    g_deferred_releases.push_back({key, scancode, action, mods});
    return;
  }
  ImGui_ImplGlfw_KeyCallback(window, key, scancode, action, mods);
}

// The same for the pointer: the backend samples the cursor once per frame, so after a slow frame a
// press and the motion that followed it would arrive together and the press would land where the
// pointer ended up (a grab of a light's handle turning into a pan). The frame that sees a press
// sees the pointer where the press happened; the motion after it comes with the next frame.
double g_cursor_x = 0, g_cursor_y = 0, g_press_x = 0, g_press_y = 0;
bool g_press_pending = false;

void on_cursor(GLFWwindow*, double x, double y) {
  g_cursor_x = x;
  g_cursor_y = y;
}

void on_mouse_button(GLFWwindow* window, int button, int action, int mods) {
  if (action == GLFW_PRESS && !g_press_pending) {
    g_press_pending = true;
    g_press_x = g_cursor_x;
    g_press_y = g_cursor_y;
  }
  ImGui_ImplGlfw_MouseButtonCallback(window, button, action, mods);
}

/// After ImGui_ImplGlfw_NewFrame: the pointer of this frame's first press. True when there was one.
bool place_pointer_at_press() {
  if (!g_press_pending) return false;
  g_press_pending = false;
  ImGui::GetIO().MousePos = ImVec2(float(g_press_x), float(g_press_y));
  return true;
}

void replay_deferred_keys(GLFWwindow* window) {
  g_pressed_this_frame.clear();
  const std::vector<KeyEvent> releases = std::move(g_deferred_releases);
  g_deferred_releases.clear();
  for (const KeyEvent& e : releases) ImGui_ImplGlfw_KeyCallback(window, e.key, e.scancode, e.action, e.mods);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Start and end

StudioApp::StudioApp(const StudioOptions& options) : options_(options), doc_(std::make_unique<Document>()) {
  if (!options.inspect.empty()) inspect_ = parse_inspect(options.inspect, "--inspect");
  window_ = render::create_window_context(options.width, options.height, "mock3d studio");
  GLFWwindow* win = static_cast<GLFWwindow*>(window_->native_window());
  glfwSetWindowSizeLimits(win, 640, 480, GLFW_DONT_CARE, GLFW_DONT_CARE);
  glfwSwapInterval(0);  // the frame loop paces itself (it waits for events when idle)
  g_drops = &drops_;
  glfwSetDropCallback(win, on_drop);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is fixed; nothing is written into the working folder
  const char* font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  std::error_code ec;
  if (fs::exists(font, ec)) io.Fonts->AddFontFromFileTTF(font, 15.0f);
  ImGui::StyleColorsDark();
  ImGuiStyle& st = ImGui::GetStyle();
  st.WindowRounding = 0;
  st.FrameRounding = 3;
  st.ScrollbarRounding = 3;
  ImGui_ImplGlfw_InitForOpenGL(win, true);
  glfwSetKeyCallback(win, on_key);  // in front of Dear ImGui's (which they call)
  glfwSetMouseButtonCallback(win, on_mouse_button);
  glfwSetCursorPosCallback(win, on_cursor);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  renderer_ = std::make_unique<render::Renderer>(*window_);
  trace("device " + window_->description());

  if (!options.input.empty()) {
    open(options.input);
  } else if (auto pending = Document::pending_autosave("")) {
    recovery_ = *pending;
    trace("recovery-offer " + *pending);
  }
}

StudioApp::~StudioApp() {
  window_->make_current();
  if (texture_.id) glDeleteTextures(1, &texture_.id);
  renderer_.reset();
  preview_renderer_.reset();
  inspector_.reset();
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  g_drops = nullptr;
}

int StudioApp::run() {
  GLFWwindow* win = static_cast<GLFWwindow*>(window_->native_window());
  while (!quit_) {
    const bool busy = need_render_ || need_frame_ || drag_light_ >= 0 || drag_point_ >= 0 || !ready_ || !drops_.empty() ||
                      ImGui::IsAnyItemActive();
    replay_deferred_keys(win);
    if (busy || !g_deferred_releases.empty()) glfwPollEvents();
    else glfwWaitEventsTimeout(0.1);  // idle: wake for input, and ten times a second to watch the files
    if (glfwWindowShouldClose(win)) {
      glfwSetWindowShouldClose(win, GLFW_FALSE);
      request_quit();
    }
    frame();
  }
  trace("quit");
  return 0;
}

bool StudioApp::unsaved() const {
  if (doc_->dirty()) return true;
  for (const auto& [shape, sk] : sketches_)
    if (sk.dirty) return true;
  return false;
}

void StudioApp::request_quit() {
  if (unsaved()) {
    confirm_quit_ = true;
    trace("confirm-quit");
    return;
  }
  try {
    doc_->discard_autosave();
  } catch (const Error&) {
  }
  quit_ = true;
}

// ---------------------------------------------------------------------------------------------
// One frame

void StudioApp::frame() {
  need_frame_ = false;
  const auto frame_start = Clock::now();
  if (drag_light_ >= 0 || drag_point_ >= 0) {  // the time a frame takes while a handle moves
    char line[48];
    std::snprintf(line, sizeof line, "frame %.1f", std::chrono::duration<double, std::milli>(frame_start - last_frame_).count());
    trace(line);
  }
  last_frame_ = frame_start;
  poll_files();
  handle_drops();

  ImGui_ImplOpenGL3_NewFrame();
  ImGui_ImplGlfw_NewFrame();
  if (place_pointer_at_press()) need_frame_ = true;  // the motion since waits for the next frame
  ImGui::NewFrame();
  handle_shortcuts();
  draw_menu();
  draw_scene_panel();
  draw_inspect_panel();
  draw_viewport();
  draw_status();
  draw_popups();
  ImGui::Render();

  render_if_needed();

  GLFWwindow* win = static_cast<GLFWwindow*>(window_->native_window());
  int fb_w = 0, fb_h = 0;
  glfwGetFramebufferSize(win, &fb_w, &fb_h);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, fb_w, fb_h);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0.11f, 0.11f, 0.12f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

  // Ready: the full render is on screen, placed for its size (the viewport lays the image out
  // before the frame renders, so a new size needs one more frame).
  const bool placed = scene_w_ == laid_out_w_ && scene_h_ == laid_out_h_;
  if (!placed) need_frame_ = true;
  if (full_on_screen_ && !need_render_ && placed) {
    if (!ready_) {
      ready_ = true;
      frames_after_ready_ = 0;
      if (!last_layout_.empty()) trace(last_layout_);
      trace_lights();
      trace("ready");
    } else {
      ++frames_after_ready_;
    }
    if (!options_.screenshot.empty() && frames_after_ready_ >= options_.frames) {
      screenshot(options_.screenshot);
      options_.screenshot.clear();
      quit_ = true;
    }
  }
  window_->swap_buffers();
  if (ready_ && placed && full_on_screen_ && options_.screenshot.empty()) warm_preview();
}

void StudioApp::trace(const std::string& line) const {
  if (!options_.trace) return;
  std::fputs(line.c_str(), stdout);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

void StudioApp::trace_item(const std::string& label) {
  if (!options_.trace) return;
  std::string name = label;
  std::replace(name.begin(), name.end(), ' ', '-');  // one word: "header:Ambient-occlusion"
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  char line[256];
  std::snprintf(line, sizeof line, "item %s %d %d %d %d", name.c_str(), int(a.x), int(a.y), int(b.x - a.x), int(b.y - a.y));
  std::string& last = traced_items_[name];
  if (last != line) {
    last = line;
    trace(line);
  }
}

void StudioApp::set_status(const std::string& text, bool error) {
  status_ = text;
  status_error_ = error;
  trace(std::string(error ? "error " : "status ") + text);
}

// ---------------------------------------------------------------------------------------------
// Editing

void StudioApp::apply(const Scene& s, const std::string& what, const std::string& merge_key) {
  const std::size_t depth = doc_->undo_depth();
  try {
    if (scene_w_ > 0) check_billboards(s, scene_w_, scene_h_);  // a card pushed out of the cube: refused, as on load
    doc_->edit(s, what, merge_key);
  } catch (const Error& e) {
    set_status(e.what(), true);
  }
  if (doc_->undo_depth() > depth) {  // a new undo step (not a merged one)
    history_.push_back(Step{});
    future_.clear();
  }
  hidden_.resize(doc_->scene().layers.size(), false);
  need_render_ = true;
}

void StudioApp::undo() {
  drag_light_ = -1;
  if (!history_.empty() && history_.back().sketch) {
    Step st = history_.back();
    history_.pop_back();
    restore_sketch(st.key, st.before);
    set_status("undid " + st.what);
    trace("undo " + st.what);
    future_.push_back(std::move(st));
    return;
  }
  if (!doc_->can_undo()) return set_status("nothing to undo");
  try {
    const std::string what = doc_->undo();
    if (!history_.empty()) history_.pop_back();
    future_.push_back(Step{});
    set_status("undid " + what);
    trace("undo " + what);
  } catch (const Error& e) {
    set_status(e.what(), true);
  }
  hidden_.resize(doc_->scene().layers.size(), false);
  selected_ = std::min(selected_, int(doc_->scene().layers.size()) - 1);
  need_render_ = true;
  rewatch();
  trace_lights();
}

void StudioApp::redo() {
  if (!future_.empty() && future_.back().sketch) {
    Step st = future_.back();
    future_.pop_back();
    restore_sketch(st.key, st.after);
    set_status("redid " + st.what);
    trace("redo " + st.what);
    history_.push_back(std::move(st));
    return;
  }
  if (!doc_->can_redo() || future_.empty()) return set_status("nothing to redo");
  try {
    const std::string what = doc_->redo();
    future_.pop_back();
    history_.push_back(Step{});
    set_status("redid " + what);
    trace("redo " + what);
  } catch (const Error& e) {
    set_status(e.what(), true);
  }
  hidden_.resize(doc_->scene().layers.size(), false);
  selected_ = std::min(selected_, int(doc_->scene().layers.size()) - 1);
  need_render_ = true;
  rewatch();
  trace_lights();
}

// ---------------------------------------------------------------------------------------------
// Rendering

Scene StudioApp::visible_scene() const {
  Scene s = doc_->scene();
  std::vector<Layer> kept;
  for (std::size_t i = 0; i < s.layers.size(); ++i)
    if (i >= hidden_.size() || !hidden_[i]) kept.push_back(s.layers[i]);
  // Every layer hidden: the background alone, through the first layer at opacity 0 (the scene's
  // size and the renderer's compositing stay as they are).
  if (kept.empty() && !s.layers.empty()) {
    kept.push_back(s.layers.front());
    kept.back().alpha = 0.0;
  }
  s.layers = std::move(kept);
  return s;
}

std::string StudioApp::assets_key(const Scene& s) const {
  // Everything load_scene_assets reads, and what Renderer::set_scene prepares them with: a change
  // of any of these reloads the images.
  std::ostringstream k;
  k.precision(17);
  auto colour = [&](const ColourSource& c) {
    if (c.is_image()) k << "i:" << s.resolve(c.path) << ';';
    else k << "c:" << c.constant.r << ',' << c.constant.g << ',' << c.constant.b << ',' << c.constant.a << ';';
  };
  k << "gen " << reload_generation_ << ';' << (s.size ? (*s.size)[0] : 0) << 'x' << (s.size ? (*s.size)[1] : 0) << ";b"
    << int(s.blend) << ';';  // the renderer premultiplies the images in the blend space when they are set
  colour(s.background);
  colour(s.environment);
  for (const Layer& l : s.layers) {
    k << "|s:" << s.resolve(l.shape) << ';' << l.shape_options.quality << ',' << l.shape_options.n2_min << ','
      << l.shape_options.flip_x << l.shape_options.flip_y << int(l.shape_options.blue) << ";d:"
      << (l.displacement.empty() ? "" : s.resolve(l.displacement)) << int(l.displacement_mode) << ";r" << l.resample
      << ";g:" << (l.reflection.gloss_image.empty() ? "" : s.resolve(l.reflection.gloss_image)) << ";a" << l.controls.axes;
    for (const ColourSource& c : l.controls.images) colour(c);
  }
  return k.str();
}

bool StudioApp::load_assets(const Scene& s, const std::string& key) {
  try {
    SceneAssets a = load_scene_assets(s);
    for (std::size_t i = 0; i < s.layers.size(); ++i) {  // sketch maps solved since the files were written
      auto it = overrides_.find(fs::absolute(s.resolve(s.layers[i].shape)).lexically_normal().string());
      if (it == overrides_.end()) continue;
      LayerAssets& la = a.layers[i];
      la.shape_encoded = it->second;
      const Image displacement_keep = la.shape.displacement;
      const DisplacementMode mode = la.shape.displacement_mode;
      la.shape = decode_shape_map(it->second, s.layers[i].shape_options, s.layers[i].shape);
      if (!displacement_keep.empty() && displacement_keep.width == la.shape.width && displacement_keep.height == la.shape.height) {
        la.shape.displacement = displacement_keep;
        la.shape.displacement_mode = mode;
      }
    }
    renderer_->set_scene(s, a);
    preview_key_.clear();
    if (a.width != assets_.width || a.height != assets_.height) preview_factor_ = 0;
    assets_ = std::move(a);
    assets_key_ = key;
    have_assets_ = true;
    inspector_key_.clear();
    scene_w_ = assets_.width;
    scene_h_ = assets_.height;
    render_error_.clear();
    return true;
  } catch (const Error& e) {
    render_error_ = e.what();
    set_status(std::string(e.what()) + (have_assets_ ? "  (showing the last good image)" : ""), true);
    assets_key_ = key;  // do not retry every frame; the next change of files or keys retries
    return false;
  }
}

void StudioApp::render_if_needed() {
  if (!need_render_) return;
  need_render_ = false;
  const Scene s = visible_scene();
  if (s.layers.empty()) {
    have_assets_ = false;
    assets_key_.clear();
    scene_w_ = scene_h_ = 0;
    full_on_screen_ = true;
    return;
  }
  const std::string key = assets_key(s);
  window_->make_current();
  const auto t0 = Clock::now();
  if (key != assets_key_ || !have_assets_) {
    if (key == assets_key_ && !have_assets_) {  // this key already failed to load
      full_on_screen_ = true;
      return;
    }
    if (!load_assets(s, key)) {
      full_on_screen_ = true;
      return;
    }
  } else {
    try {
      renderer_->set_parameters(s);
    } catch (const Error&) {
      if (!load_assets(s, key)) return;
    }
  }
  const bool preview = preview_ && options_.preview != 1;
  render::RenderOptions o;
  render::Renderer* r = renderer_.get();
  if (preview) {
    // Automatic: about a quarter of a megapixel at most to start with, coarser after a drag whose
    // renders were slow (end_preview).
    try {
      o = prepare_preview(s);
    } catch (const Error& e) {
      preview_key_.clear();
      set_status(e.what(), true);
      full_on_screen_ = true;
      return;
    }
    r = preview_renderer_.get();
  }
  Image shown;
  try {
    if (inspect_ == Inspect::Composite || preview) {
      shown = r->render(o);
    } else {
      shown = inspect_image(s);
    }
  } catch (const Error& e) {
    set_status(e.what(), true);
    full_on_screen_ = true;
    return;
  }
  last_render_ms_ = ms_since(t0);
  last_render_preview_ = preview;
  if (preview) drag_preview_ms_.push_back(last_render_ms_);
  show_image(shown, preview);
  full_on_screen_ = !preview;
  char line[96];
  std::snprintf(line, sizeof line, "render %s %.1f", preview ? "preview" : "full", last_render_ms_);
  trace(line);
}

render::RenderOptions StudioApp::prepare_preview(const Scene& s) {
  const double pixels = double(scene_w_) * scene_h_;
  preview_factor_ = std::max(preview_factor_, std::max(2, int(std::ceil(std::sqrt(pixels / 131072.0)))));
  const int f = options_.preview > 0 ? options_.preview : preview_factor_;
  render::RenderOptions o;
  o.width = std::max(1, scene_w_ / f);
  o.height = std::max(1, scene_h_ / f);
  if (!preview_renderer_) preview_renderer_ = std::make_unique<render::Renderer>(*window_);
  if (preview_key_ != assets_key_) {
    preview_key_.clear();
    preview_renderer_->set_scene(s, assets_);
    preview_key_ = assets_key_;
  } else {
    preview_renderer_->set_parameters(s);
  }
  return o;
}

void StudioApp::warm_preview() {
  // Once the full render is on screen and nothing else waits: the preview renderer's uploads and
  // light-independent passes, so that the first drag is as quick as the next ones.
  if (options_.preview == 1 || !have_assets_ || preview_key_ == assets_key_ || need_render_ || preview_) return;
  try {
    const Scene s = visible_scene();
    window_->make_current();
    const auto t0 = Clock::now();
    preview_renderer_warm_ms_ = 0;
    const render::RenderOptions o = prepare_preview(s);  // creates preview_renderer_: before the call below
    preview_renderer_->render(o);
    preview_renderer_warm_ms_ = ms_since(t0);
    char line[64];
    std::snprintf(line, sizeof line, "preview-warm %dx%d %.1f", o.width, o.height, preview_renderer_warm_ms_);
    trace(line);
  } catch (const Error& e) {
    trace(std::string("preview-warm failed: ") + e.what());  // the next drag shows the error
  }
}

void StudioApp::end_preview() {
  preview_ = false;
  if (options_.preview == 0 && !drag_preview_ms_.empty()) {
    std::vector<double> t = drag_preview_ms_;
    std::nth_element(t.begin(), t.begin() + std::ptrdiff_t(t.size() / 2), t.end());
    const int next = preview_factor_ + 1;
    if (t[t.size() / 2] > 60.0 && std::min(scene_w_, scene_h_) / next >= 96) preview_factor_ = next;
  }
  drag_preview_ms_.clear();
}

void StudioApp::show_image(const Image& image, bool preview) {
  // RGBA8 as the PNG writer quantises: round(v * 255) of the clamped sRGB-encoded value.
  std::vector<unsigned char> bytes(image.pixel_count() * 4);
  const int ch = image.channels;
  for (std::size_t p = 0; p < image.pixel_count(); ++p)
    for (int c = 0; c < 4; ++c) {
      const float v = c < ch ? image.pixels[p * std::size_t(ch) + std::size_t(c)] : 1.0f;
      const float x = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
      bytes[p * 4 + std::size_t(c)] = static_cast<unsigned char>(std::lround(x * 255.0f));
    }
  if (!texture_.id) glGenTextures(1, &texture_.id);
  glBindTexture(GL_TEXTURE_2D, texture_.id);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  texture_.width = image.width;
  texture_.height = image.height;
  texture_.nearest = !preview;
  glBindTexture(GL_TEXTURE_2D, 0);
}

void StudioApp::screenshot(const std::string& path) {
  GLFWwindow* win = static_cast<GLFWwindow*>(window_->native_window());
  int w = 0, h = 0;
  glfwGetFramebufferSize(win, &w, &h);
  std::vector<unsigned char> px(std::size_t(w) * std::size_t(h) * 4);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, px.data());
  Image img(w, h, 3, 0.0f, Encoding::SRGB);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      for (int c = 0; c < 3; ++c)
        img.at(u, v, c) = px[(std::size_t(h - 1 - v) * std::size_t(w) + std::size_t(u)) * 4 + std::size_t(c)] / 255.0f;
  try {
    write_image(path, img);
    trace("screenshot " + path);
  } catch (const Error& e) {
    std::fprintf(stderr, "mock3d: error: %s\n", e.what());
    set_status(e.what(), true);
  }
}

// ---------------------------------------------------------------------------------------------
// Files

void StudioApp::open(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return set_status(path + ": no such file", true);
  try {
    const std::string ext = lower_ext(path);
    if (ext == ".json") {
      const std::string format = json_format(path);
      if (format == "mock3d-sketch/1") return open_sketch(path);
      if (unsaved())  // another scene would replace this one: never drop unsaved work
        return set_status(path + ": not opened: this document has unsaved changes (save with Ctrl+S or undo them first)", true);
      return open_scene(path);  // a scene, or the scene reader's error naming what is wrong
    }
    if (ext == ".svg") return open_sketch(path);
    if (is_one_of(path, kMeshExtensions)) {
      bake_mesh_path_ = path;
      show_bake_ = true;
      return;
    }
    if (is_one_of(path, kImageExtensions)) return add_image_layer(path);
    set_status(path + ": not a scene, sketch, image or mesh this studio opens (.json, .svg, .png, .exr, .obj, ...)", true);
  } catch (const Error& e) {
    set_status(e.what(), true);
  }
}

void StudioApp::new_document() {
  doc_ = std::make_unique<Document>();
  history_.clear();
  future_.clear();
  hidden_.clear();
  sketches_.clear();
  overrides_.clear();
  selected_ = -1;
  have_assets_ = false;
  assets_key_.clear();
  fit_pending_ = true;
  need_render_ = true;
  rewatch();
}

void StudioApp::open_scene(const std::string& path) {
  std::unique_ptr<Document> d;
  try {
    d = std::make_unique<Document>(path);
  } catch (const Error& e) {
    set_status(e.what(), true);  // the document stays as it was; the studio keeps running
    return;
  }
  doc_ = std::move(d);
  history_.clear();
  future_.clear();
  hidden_.assign(doc_->scene().layers.size(), false);
  sketches_.clear();
  overrides_.clear();
  selected_ = doc_->scene().layers.empty() ? -1 : 0;
  have_assets_ = false;
  assets_key_.clear();
  fit_pending_ = true;
  need_render_ = true;
  ready_ = false;
  full_on_screen_ = false;
  rewatch();
  set_status("opened " + path);
  if (auto pending = Document::pending_autosave(path)) {
    recovery_ = *pending;
    trace("recovery-offer " + *pending);
  }
}

std::string StudioApp::document_relative(const std::string& path) const {
  // Relative to the document's folder when it has one (the scene file then moves with its
  // images); absolute for an untitled document.
  const fs::path abs = fs::absolute(path).lexically_normal();
  if (doc_->path().empty()) return abs.string();
  const fs::path base = fs::absolute(doc_->scene().base_dir.empty() ? "." : doc_->scene().base_dir).lexically_normal();
  const fs::path rel = abs.lexically_relative(base);
  return rel.empty() ? abs.string() : rel.string();
}

void StudioApp::add_image_layer(const std::string& path) {
  const ImageHeader h = probe_image(path);  // an unreadable file is refused before it is a layer
  if (h.channels < 3) fail(path, "a shape map needs 3 or 4 channels (R, G normal, B thickness, A coverage); it has " +
                                      std::to_string(h.channels));
  Scene s = doc_->scene();
  Layer l;
  l.name = fs::path(path).stem().string();
  l.shape = document_relative(path);
  l.controls.axes = 1;
  l.controls.images = {ColourSource{"", {0.08, 0.08, 0.12, 1.0}}, ColourSource{"", {0.95, 0.93, 0.88, 1.0}}};
  if (!s.layers.empty()) l.resample = true;  // maps of another size are stretched over the scene
  s.layers.push_back(l);
  apply(s, "add layer " + l.name);
  selected_ = int(doc_->scene().layers.size()) - 1;
  fit_pending_ = doc_->scene().layers.size() == 1;
  rewatch();
  set_status("added " + path + " as a layer");
}

void StudioApp::add_scene_layers(const std::string& scene_path) {
  // A scene made by bake, capture or sketch: into an empty document as it is (its lights and
  // background too), else its layers join the document's, paths rewritten to the document's folder.
  const Scene other = load_scene(scene_path);
  if (doc_->scene().layers.empty() && doc_->path().empty() && !doc_->dirty()) {
    open_scene(scene_path);
    return;
  }
  Scene s = doc_->scene();
  for (Layer l : other.layers) {
    auto fix = [&](std::string& p) {
      if (!p.empty()) p = document_relative(other.resolve(p));
    };
    fix(l.shape);
    fix(l.displacement);
    fix(l.reflection.gloss_image);
    for (ColourSource& c : l.controls.images) fix(c.path);
    l.resample = true;
    s.layers.push_back(l);
  }
  apply(s, "add layers of " + fs::path(scene_path).filename().string());
  selected_ = int(doc_->scene().layers.size()) - 1;
  rewatch();
}

void StudioApp::bake_mesh(const std::string& path) {
  app::BakeArgs a;
  a.meshes = {path};
  const fs::path p(path);
  a.output = (p.parent_path() / (p.stem().string() + "-shape.png")).string();
  a.size = std::to_string(bake_size_);
  a.supersample = bake_supersample_;
  a.margin = bake_margin_;
  a.crease = bake_crease_;
  a.up = bake_up_ == 0 ? "y" : "z";
  a.thickness = bake_thickness_ == 0 ? "first" : "farthest";
  a.rotate = bake_rotate_;
  a.print_files = false;
  const auto t0 = Clock::now();
  const std::string scene = app::bake_meshes(a, *window_);
  window_->make_current();
  add_scene_layers(scene);
  char line[64];
  std::snprintf(line, sizeof line, " (%.0f ms)", ms_since(t0));
  set_status("baked " + path + " into " + a.output + line);
  trace("baked " + scene);
}

void StudioApp::run_capture() {
  app::CaptureArgs a;
  a.photos = capture_photos_;
  if (a.photos.empty()) fail("capture", "choose the photo(s) first");
  const fs::path p(a.photos[0]);
  a.output = capture_output_.empty() ? (p.parent_path() / (p.stem().string() + "-shape.png")).string() : capture_output_;
  a.thickness = "inflate";
  std::vector<std::string> files;
  if (capture_mode_ == 0) {
    if (capture_spheres_.size() > 1) fail("capture", "red/green capture takes one sphere photo");
    if (!capture_spheres_.empty()) a.sphere = capture_spheres_[0];
    files = app::run_red_green(a);
  } else {
    a.spheres = capture_spheres_;
    files = app::run_lights(a);
  }
  std::string scene;
  for (const std::string& f : files)
    if (f.size() > 11 && f.compare(f.size() - 11, 11, "-scene.json") == 0) scene = f;
  if (scene.empty()) fail("capture", "the capture wrote no scene");
  add_scene_layers(scene);
  set_status("captured " + a.photos[0] + " into " + a.output);
  trace("captured " + scene);
}

bool StudioApp::save(const std::string& path) {
  if (path.empty() && doc_->path().empty()) {
    open_dialog(DialogPurpose::SaveAs, "Save scene as", FileDialog::Mode::Save, {".json"}, "untitled-scene.json");
    return false;
  }
  if (path.empty() && !unsaved()) {
    set_status("nothing to save: " + doc_->path() + " is up to date");
    return true;
  }
  try {
    for (auto& [shape, sk] : sketches_)
      if (sk.dirty) {
        modeling::save_sketch(sk.sketch, sk.sketch_path);
        sk.dirty = false;
        trace("saved " + sk.sketch_path);
      }
    if (doc_->dirty() || !path.empty()) doc_->save(path);
  } catch (const Error& e) {
    set_status(e.what(), true);
    return false;
  }
  set_status("saved " + doc_->path());
  trace("saved " + doc_->path());
  rewatch();
  return true;
}

void StudioApp::export_render(const std::string& path) {
  const Scene s = visible_scene();
  if (s.layers.empty() || !have_assets_) fail(path, "nothing to export: the scene has no visible layer");
  const std::string ext = lower_ext(path);
  if (ext != ".png" && ext != ".exr" && ext != ".tif" && ext != ".tiff")
    fail(path, "export writes .png, .exr or .tif (the extension picks the format)");
  window_->make_current();
  renderer_->set_parameters(s);
  Image img = renderer_->render();
  if (ext == ".exr") convert_encoding(img, Encoding::Linear);  // OpenEXR holds linear light
  write_image(path, img);
  need_render_ = true;  // the on-screen image may be a preview or a pass view
  set_status("exported " + path);
  trace("exported " + path);
}

void StudioApp::rewatch() {
  // Every file the scene reads, so a save from a paint program reloads it.
  const Scene& s = doc_->scene();
  std::vector<std::string> files;
  auto add = [&](const std::string& p) {
    if (!p.empty()) files.push_back(s.resolve(p));
  };
  if (s.background.is_image()) add(s.background.path);
  if (s.environment.is_image()) add(s.environment.path);
  for (const Layer& l : s.layers) {
    add(l.shape);
    add(l.displacement);
    add(l.reflection.gloss_image);
    for (const ColourSource& c : l.controls.images)
      if (c.is_image()) add(c.path);
  }
  watcher_.watch(files);
}

void StudioApp::poll_files() {
  const std::vector<std::string> changed = watcher_.poll();
  if (changed.empty()) return;
  ++reload_generation_;
  need_render_ = true;
  const Scene s = visible_scene();
  if (s.layers.empty()) return;
  window_->make_current();
  if (load_assets(s, assets_key(s))) {
    for (const std::string& f : changed) trace("reloaded " + f);
    set_status("reloaded " + changed[0] + (changed.size() > 1 ? " and " + std::to_string(changed.size() - 1) + " more" : ""));
  }
}

void StudioApp::open_dialog(DialogPurpose purpose, const std::string& title, FileDialog::Mode mode,
                            const std::vector<std::string>& extensions, const std::string& start) {
  dialog_purpose_ = purpose;
  dialog_.open(title, mode, extensions, start);
  trace("dialog " + title);
}

void StudioApp::handle_drops() {
  while (!drops_.empty()) {
    const std::string path = drops_.front();
    drops_.pop_front();
    trace("dropped " + path);
    open(path);
  }
}

// ---------------------------------------------------------------------------------------------
// Menus, shortcuts, status, dialogs

void StudioApp::handle_shortcuts() {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput || ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId)) return;
  const bool ctrl = io.KeyCtrl, shift = io.KeyShift;
  auto pressed = [](int key) { return ImGui::IsKeyPressed(key, false); };
  if (ctrl && pressed(GLFW_KEY_Z)) shift ? redo() : undo();
  else if (ctrl && pressed(GLFW_KEY_Y)) redo();
  else if (ctrl && pressed(GLFW_KEY_S)) {
    if (shift) {
      open_dialog(DialogPurpose::SaveAs, "Save scene as", FileDialog::Mode::Save, {".json"}, doc_->path().empty() ? "untitled-scene.json" : doc_->path());
    } else {
      save();
    }
  } else if (ctrl && pressed(GLFW_KEY_O)) {
    open_dialog(DialogPurpose::Open, "Open", FileDialog::Mode::Open, {}, doc_->path());
  } else if (ctrl && pressed(GLFW_KEY_E)) {
    open_dialog(DialogPurpose::Export, "Export render", FileDialog::Mode::Save, {".png", ".exr", ".tif"}, "render.png");
  } else if (ctrl && pressed(GLFW_KEY_Q)) {
    request_quit();
  } else if (!ctrl && pressed(GLFW_KEY_H)) {
    show_handles_ = !show_handles_;
    trace(std::string("handles ") + (show_handles_ ? "on" : "off"));
  } else if (!ctrl && pressed(GLFW_KEY_F)) {
    fit_view();
  } else if (!ctrl && pressed(GLFW_KEY_1)) {
    zoom_ = 1.0f;
    pan_x_ = pan_y_ = 0;
  }
}

void StudioApp::draw_menu() {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("New")) {
      if (doc_->dirty()) set_status("save or undo the changes first (the document has unsaved changes)", true);
      else new_document();
    }
    if (ImGui::MenuItem("Open...", "Ctrl+O")) {
      open_dialog(DialogPurpose::Open, "Open", FileDialog::Mode::Open, {}, doc_->path());
    }
    if (ImGui::MenuItem("Save", "Ctrl+S")) save();
    if (ImGui::MenuItem("Save as...", "Ctrl+Shift+S")) {
      open_dialog(DialogPurpose::SaveAs, "Save scene as", FileDialog::Mode::Save, {".json"}, doc_->path().empty() ? "untitled-scene.json" : doc_->path());
    }
    if (ImGui::MenuItem("Export render...", "Ctrl+E")) {
      open_dialog(DialogPurpose::Export, "Export render", FileDialog::Mode::Save, {".png", ".exr", ".tif"}, "render.png");
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) request_quit();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, doc_->can_undo())) undo();
    if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z", false, doc_->can_redo())) redo();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Import")) {
    if (ImGui::MenuItem("Image as layer...")) {
      open_dialog(DialogPurpose::AddImage, "Add a shape map as a layer", FileDialog::Mode::Open, kImageExtensions, doc_->path());
    }
    if (ImGui::MenuItem("Bake a mesh...")) {
      open_dialog(DialogPurpose::Bake, "Bake a mesh", FileDialog::Mode::Open, kMeshExtensions, doc_->path());
    }
    if (ImGui::MenuItem("Sketch...")) {
      open_dialog(DialogPurpose::Open, "Open a sketch (.json, .svg)", FileDialog::Mode::Open, {".json", ".svg"}, doc_->path());
    }
    if (ImGui::MenuItem("Capture photos...")) show_capture_ = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Fit", "F")) fit_view();
    if (ImGui::MenuItem("100 %", "1")) {
      zoom_ = 1.0f;
      pan_x_ = pan_y_ = 0;
    }
    if (ImGui::MenuItem("Light handles", "H", show_handles_)) show_handles_ = !show_handles_;
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

void StudioApp::draw_status() {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const float h = ImGui::GetFrameHeight() + 6;
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x, vp->Pos.y + vp->Size.y - h));
  ImGui::SetNextWindowSize(ImVec2(vp->Size.x, h));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 3));
  ImGui::Begin("##status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                                        ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoFocusOnAppearing);
  if (status_error_) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", status_.c_str());
  else ImGui::TextUnformatted(status_.c_str());
  char right[160];
  std::snprintf(right, sizeof right, "%s%s  |  %dx%d  |  %.0f %%  |  %s %.0f ms", doc_->path().empty() ? "untitled" : doc_->path().c_str(),
                doc_->dirty() ? " *" : "", scene_w_, scene_h_, double(zoom_) * 100.0, last_render_preview_ ? "preview" : "render",
                last_render_ms_);
  const float w = ImGui::CalcTextSize(right).x;
  ImGui::SameLine(std::max(ImGui::GetCursorPosX() + 20, ImGui::GetWindowWidth() - w - 10));
  ImGui::TextDisabled("%s", right);
  ImGui::End();
  ImGui::PopStyleVar();
}

void StudioApp::draw_popups() {
  if (auto chosen = dialog_.draw()) {
    const std::string path = *chosen;
    try {
      switch (dialog_purpose_) {
        case DialogPurpose::Open: open(path); break;
        case DialogPurpose::AddImage: add_image_layer(path); break;
        case DialogPurpose::SaveAs: save(path); break;
        case DialogPurpose::Bake:
          bake_mesh_path_ = path;
          show_bake_ = true;
          break;
        case DialogPurpose::Export: export_render(path); break;
        case DialogPurpose::ColourImage: {
          Scene s = doc_->scene();
          ColourSource* c = nullptr;
          if (dialog_layer_ == -2) c = &s.background;
          else if (dialog_layer_ == -3) c = &s.environment;
          else if (dialog_layer_ >= 0 && dialog_layer_ < int(s.layers.size())) {
            Layer& l = s.layers[std::size_t(dialog_layer_)];
            if (dialog_control_ == -1) l.shape = document_relative(path);
            else if (dialog_control_ == -2) l.displacement = document_relative(path);
            else if (dialog_control_ == -3) l.reflection.gloss_image = document_relative(path);
            else if (dialog_control_ >= 0 && dialog_control_ < int(l.controls.images.size()))
              c = &l.controls.images[std::size_t(dialog_control_)];
          }
          if (c) c->path = document_relative(path);
          apply(s, "choose " + fs::path(path).filename().string());
          rewatch();
          break;
        }
        case DialogPurpose::CapturePhoto: capture_photos_.push_back(path); show_capture_ = true; break;
        case DialogPurpose::CaptureSphere: capture_spheres_.push_back(path); show_capture_ = true; break;
        case DialogPurpose::None: break;
      }
    } catch (const Error& e) {
      set_status(e.what(), true);
    }
    if (dialog_purpose_ != DialogPurpose::CapturePhoto && dialog_purpose_ != DialogPurpose::CaptureSphere)
      dialog_purpose_ = DialogPurpose::None;
  } else if (!dialog_.is_open() && dialog_.cancelled() &&
             (dialog_purpose_ == DialogPurpose::CapturePhoto || dialog_purpose_ == DialogPurpose::CaptureSphere)) {
    show_capture_ = true;
    dialog_purpose_ = DialogPurpose::None;
  }

  const ImGuiViewport* vp = ImGui::GetMainViewport();
  const ImVec2 centre(vp->Pos.x + vp->Size.x * 0.5f, vp->Pos.y + vp->Size.y * 0.5f);
  const int enter = GLFW_KEY_ENTER, escape = GLFW_KEY_ESCAPE;

  if (recovery_ && !ImGui::IsPopupOpen("Recover unsaved changes?")) ImGui::OpenPopup("Recover unsaved changes?");
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Recover unsaved changes?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("The last session ended without saving %s.", doc_->path().empty() ? "an untitled scene" : doc_->path().c_str());
    ImGui::Text("Its changes were kept in %s.", recovery_ ? recovery_->c_str() : "");
    ImGui::Spacing();
    const bool yes = ImGui::Button("Recover (Enter)", ImVec2(160, 0)) || ImGui::IsKeyPressed(enter, false);
    ImGui::SameLine();
    const bool no = ImGui::Button("Discard (Esc)", ImVec2(160, 0)) || ImGui::IsKeyPressed(escape, false);
    if (yes && recovery_) {
      try {
        doc_->recover(*recovery_);
        hidden_.assign(doc_->scene().layers.size(), false);
        selected_ = doc_->scene().layers.empty() ? -1 : 0;
        need_render_ = true;
        rewatch();
        set_status("recovered the unsaved changes (undo goes back to the file)");
        trace("recovered");
        trace_lights();
      } catch (const Error& e) {
        set_status(e.what(), true);
      }
    }
    if (no && recovery_) {
      std::error_code ec;
      fs::remove(*recovery_, ec);
      set_status("discarded the autosave");
      trace("recovery-discarded");
    }
    if (yes || no) {
      recovery_.reset();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }

  if (confirm_quit_ && !ImGui::IsPopupOpen("Unsaved changes")) ImGui::OpenPopup("Unsaved changes");
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("Save the changes to %s before closing?", doc_->path().empty() ? "the untitled scene" : doc_->path().c_str());
    ImGui::Spacing();
    const bool do_save = ImGui::Button("Save", ImVec2(110, 0));
    ImGui::SameLine();
    const bool discard = ImGui::Button("Don't save", ImVec2(110, 0));
    ImGui::SameLine();
    const bool cancel = ImGui::Button("Cancel", ImVec2(110, 0)) || ImGui::IsKeyPressed(escape, false);
    if (do_save) {
      if (save() && !unsaved()) quit_ = true;
    }
    if (discard) {
      try {
        doc_->discard_autosave();
      } catch (const Error&) {
      }
      quit_ = true;
    }
    if (do_save || discard || cancel) {
      confirm_quit_ = false;
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }

  if (show_bake_) {
    ImGui::OpenPopup("Bake a mesh");
    show_bake_ = false;
  }
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Bake a mesh", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s", bake_mesh_path_.c_str());
    ImGui::TextDisabled("Maps and scene are written beside it (<name>-shape.png, ...), as `mock3d bake` writes them.");
    ImGui::SliderInt("size (px)", &bake_size_, 64, 4096);
    ImGui::SliderInt("supersample", &bake_supersample_, 1, 16);
    ImGui::SliderFloat("margin", &bake_margin_, 0.0f, 0.4f, "%.3f");
    ImGui::SliderFloat("crease (deg)", &bake_crease_, 0.0f, 180.0f, "%.0f");
    ImGui::Combo("up axis", &bake_up_, "y\0z\0");
    ImGui::Combo("thickness", &bake_thickness_, "first surface behind\0farthest surface\0");
    ImGui::InputText("rotate (e.g. y:30,x:-20)", &bake_rotate_);
    ImGui::Spacing();
    if (ImGui::Button("Bake", ImVec2(110, 0)) || ImGui::IsKeyPressed(enter, false)) {
      try {
        bake_mesh(bake_mesh_path_);
      } catch (const Error& e) {
        set_status(e.what(), true);
      }
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(110, 0)) || ImGui::IsKeyPressed(escape, false)) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }

  if (show_capture_) {
    ImGui::OpenPopup("Capture photos");
    show_capture_ = false;
  }
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Capture photos", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::RadioButton("one photo, red and green lights", &capture_mode_, 0);
    ImGui::SameLine();
    ImGui::RadioButton("three or more photos, one white light each", &capture_mode_, 1);
    ImGui::TextDisabled(capture_mode_ == 0 ? "A photo of the matte sphere under the same lights calibrates them (docs/capture.md)."
                                           : "One sphere photo per photo, in their order, gives each light's direction.");
    auto list = [&](const char* what, std::vector<std::string>& v, DialogPurpose purpose) {
      ImGui::Text("%s:", what);
      for (std::size_t i = 0; i < v.size(); ++i) {
        ImGui::BulletText("%s", v[i].c_str());
      }
      ImGui::PushID(what);
      if (ImGui::Button("Add...")) {
        ImGui::CloseCurrentPopup();
        open_dialog(purpose, what, FileDialog::Mode::Open, kImageExtensions, v.empty() ? doc_->path() : v.back());
      }
      ImGui::SameLine();
      if (ImGui::Button("Clear")) v.clear();
      ImGui::PopID();
    };
    list("Photos", capture_photos_, DialogPurpose::CapturePhoto);
    list("Sphere photos", capture_spheres_, DialogPurpose::CaptureSphere);
    ImGui::Spacing();
    if (ImGui::Button("Capture", ImVec2(110, 0))) {
      try {
        run_capture();
      } catch (const Error& e) {
        set_status(e.what(), true);
      }
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(110, 0)) || ImGui::IsKeyPressed(escape, false)) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
}

// ---------------------------------------------------------------------------------------------

int run_studio(const StudioOptions& options) {
  if (options.width < 640 || options.height < 480)
    fail("--size", std::to_string(options.width) + "x" + std::to_string(options.height) + " is below the smallest window, 640x480");
  if (options.frames < 0) fail("--frames", "must be >= 0");
  if (options.preview < 0 || options.preview > 16) fail("--preview", "must be 0 (automatic) to 16");
  if (!options.inspect.empty()) parse_inspect(options.inspect, "--inspect");
  if (!options.screenshot.empty()) {
    const fs::path out(options.screenshot);
    const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) fail("--screenshot", options.screenshot + ": the folder " + dir.string() + " does not exist");
    const std::string ext = lower_ext(options.screenshot);
    if (ext != ".png") fail("--screenshot", options.screenshot + ": screenshots are PNG files (.png)");
  }
  // Without a display GLFW cannot start: one line, GLFW's own words in it, and nothing else.
  static std::string glfw_error;
  glfwSetErrorCallback([](int, const char* d) { glfw_error = d ? d : "unknown"; });
  if (!glfwInit())
    fail("studio", "no display (" + glfw_error + "): run it under `xvfb-run -a mock3d studio ...`, or render without a window with `mock3d render`");
  StudioApp app(options);
  return app.run();
}

}  // namespace mock3d::studio
