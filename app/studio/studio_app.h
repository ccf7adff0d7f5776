#pragma once
// The studio's window (internal to app/): one StudioApp holds the document, the renderers and the
// view; every frame draws the viewport and the panels with Dear ImGui, each a function of that
// state that records its edits in the Document (docs/studio.md). The pieces live in files of
// their own: studio_app.cpp (frame loop, files, shortcuts), viewport.cpp (image, zoom, pan, light
// handles), panels.cpp (every scene key), inspect.cpp (pass views), sketch_tool.cpp (curves).
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mock3d/core/image.h"
#include "mock3d/core/scene.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/modeling/sketch.h"
#include "mock3d/render/context.h"
#include "mock3d/render/renderer.h"
#include "studio/document.h"
#include "studio/file_dialog.h"
#include "studio/inspect.h"
#include "studio/studio.h"
#include "studio/watch.h"

namespace mock3d::studio {

/// A sketch layer made in the studio: its curves and solver stay with it, so the curves can be
/// dragged in the viewport and re-solved as they move; its maps are written beside the sketch.
struct SketchLayer {
  modeling::Sketch sketch;
  std::shared_ptr<modeling::SketchSolver> solver;
  std::string sketch_path;  ///< where the edited curves are saved ("" until saved)
  std::string shape_path;   ///< the shape map the document's layer names (absolute)
  modeling::Sketch committed;  ///< the sketch as its maps last were written (undo steps run between these)
  bool dirty = false;          ///< its curves changed since the sketch file was saved (Save writes it)
};

/// One entry of the view stack the viewport draws: a GL texture of an RGBA8 image.
struct ViewTexture {
  unsigned id = 0;
  int width = 0, height = 0;
  bool nearest = true;
};

class StudioApp {
 public:
  explicit StudioApp(const StudioOptions& options);
  ~StudioApp();
  StudioApp(const StudioApp&) = delete;
  StudioApp& operator=(const StudioApp&) = delete;
  int run();

 private:
  // --- frame (studio_app.cpp) ---
  void frame();
  void draw_menu();
  void draw_status();
  void draw_popups();
  void handle_shortcuts();
  void handle_drops();
  void poll_files();
  void request_quit();

  // --- rendering (studio_app.cpp) ---
  Scene visible_scene() const;  ///< the document's scene without its hidden layers
  std::string assets_key(const Scene& s) const;
  void render_if_needed();
  bool load_assets(const Scene& s, const std::string& key);
  void show_image(const Image& image, bool preview);
  /// The selected pass view of the layers up to the selected one (inspect.cpp's pictures).
  Image inspect_image(const Scene& visible);
  void screenshot(const std::string& path);

  // --- viewport (viewport.cpp) ---
  void draw_viewport();
  void layout_image(float vx, float vy, float vw, float vh);
  void fit_view();
  /// Window pixel of a scene point (x, y) / the scene point under window pixel (wx, wy).
  void scene_to_window(double x, double y, float& wx, float& wy) const;
  void window_to_scene(float wx, float wy, double& x, double& y) const;
  /// Where light i's handle is drawn (window pixels).
  void light_handle(int i, float& wx, float& wy) const;
  /// Moves light i's handle to (wx, wy): a point light's x and y (or, with dragging_height_, its
  /// z by the vertical motion since the last call), a directional light's azimuth and elevation.
  void drag_light_to(int i, float wx, float wy);
  void trace_lights() const;

  // --- panels (panels.cpp) ---
  void draw_scene_panel();
  void draw_lights_panel(Scene& s);
  void draw_layers_panel(Scene& s);
  void draw_layer_panel(Scene& s, int i);
  void draw_inspect_panel();
  bool header(const char* label, bool open_by_default = false);  ///< a collapsing header, traced
  /// A colour source (a constant colour or an image file); `layer` and `control` say which one
  /// for the file dialog: layer -2 the background, -3 the environment, else layer's control image.
  void colour_source_editor(const char* label, Scene& s, ColourSource& c, int layer, int control);
  void draw_plan_panel();
  /// Finishes a widget's edit: applies `s` when the widget changed it; a held slider or a dragged
  /// value merges into one undo step under `key` until the widget is released.
  void edited(const Scene& s, bool changed, const std::string& what, const std::string& key);

  // --- editing ---
  void apply(const Scene& s, const std::string& what, const std::string& merge_key = "");
  void undo();
  void redo();
  void set_status(const std::string& text, bool error = false);
  void trace(const std::string& line) const;
  /// With --trace: "item NAME X Y W H", the last widget's rectangle (window pixels), printed when
  /// it changes, so scripts can click the panels' widgets (docs/studio.md, "Trace").
  void trace_item(const std::string& name);
  std::map<std::string, std::string> traced_items_;
  std::chrono::steady_clock::time_point last_frame_{};

  // --- files (studio_app.cpp) ---
  void open(const std::string& path);  ///< by its kind: scene, sketch, mesh or image
  void open_scene(const std::string& path);
  void new_document();
  void add_image_layer(const std::string& path);
  void add_scene_layers(const std::string& scene_path);
  void bake_mesh(const std::string& path);
  void run_capture();
  bool save(const std::string& path = "");
  bool unsaved() const;  ///< the document or a sketch has changes not saved
  void export_render(const std::string& path);
  void rewatch();
  std::string document_relative(const std::string& path) const;

  // --- sketches (sketch_tool.cpp) ---
  void open_sketch(const std::string& path);
  /// Re-solves the layer's sketch; `commit` writes its maps and the sketch file and records the
  /// change since the last commit as one undo step named `what`.
  void solve_sketch_layer(int layer, bool commit, const std::string& what = "edit sketch");
  void draw_sketch_overlay();
  void draw_sketch_panel(int layer);
  SketchLayer* sketch_of(int layer);

  StudioOptions options_;
  std::unique_ptr<render::WindowContext> window_;
  std::unique_ptr<render::Renderer> renderer_;   ///< the composite
  std::unique_ptr<render::Renderer> inspector_;  ///< the pass views (the layers up to the selected one)
  /// The coarser render while a handle moves: a renderer of its own, so that neither size's
  /// light-independent passes are recomputed when a drag starts or ends.
  std::unique_ptr<render::Renderer> preview_renderer_;
  std::string preview_key_;            ///< the assets key preview_renderer_ was given
  int preview_factor_ = 0;             ///< automatic preview: 1/f of the size (0: not chosen yet)
  std::vector<double> drag_preview_ms_;  ///< the preview renders of the drag in progress
  /// At the end of a drag: a slower automatic preview than 60 ms a render gets coarser for the next.
  void end_preview();
  /// The preview's size, with preview_renderer_ given the scene (uploads when the assets changed).
  render::RenderOptions prepare_preview(const Scene& s);
  /// Prepares the preview renderer while the studio is idle after a load (warm, not shown).
  void warm_preview();
  double preview_renderer_warm_ms_ = 0;
  ViewTexture texture_;

  std::unique_ptr<Document> doc_;
  std::string assets_key_, inspector_key_;
  bool have_assets_ = false;
  int reload_generation_ = 0;
  SceneAssets assets_;               ///< of visible_scene(), as last loaded
  std::vector<bool> hidden_;         ///< per document layer: left out of the render
  std::map<std::string, SketchLayer> sketches_;  ///< by the layer's shape path (absolute)
  std::map<std::string, Image> overrides_;       ///< shape maps solved but not yet written, by absolute path
  int selected_ = -1;

  // View.
  float zoom_ = 1.0f;
  float pan_x_ = 0, pan_y_ = 0;
  bool fit_pending_ = true;
  float view_x_ = 0, view_y_ = 0, view_w_ = 0, view_h_ = 0;      ///< the viewport on screen
  float image_x_ = 0, image_y_ = 0;                              ///< the image's top left on screen
  int scene_w_ = 0, scene_h_ = 0;                                ///< full render size in pixels
  int laid_out_w_ = -1, laid_out_h_ = -1;                        ///< the size the viewport last placed
  bool need_frame_ = false;                                      ///< draw another frame at once
  Inspect inspect_ = Inspect::Composite;
  bool show_handles_ = true;
  std::string last_layout_;
  InspectCache inspect_cache_;

  // Interaction.
  int drag_light_ = -1;
  float grab_dx_ = 0, grab_dy_ = 0, last_my_ = 0;
  bool dragging_height_ = false;
  int hover_light_ = -1;
  int drag_curve_ = -1, drag_point_ = -1;
  int sketch_curve_ = -1;  ///< the selected curve of the selected sketch layer
  bool drawing_curve_ = false;
  modeling::CurveType new_curve_type_ = modeling::CurveType::Silhouette;
  std::vector<glm::dvec2> new_curve_points_;  ///< canvas pixels

  // One history for the scene's edits and the sketches' (a sketch's curves are not in the scene):
  // each step is either the Document's next undo step or a sketch's before and after.
  struct Step {
    bool sketch = false;
    std::string key;  ///< the sketch layer's shape path
    modeling::Sketch before, after;
    std::string what;
  };
  std::vector<Step> history_, future_;
  void record_sketch_step(const std::string& key, const modeling::Sketch& before, const modeling::Sketch& after,
                          const std::string& what);
  void restore_sketch(const std::string& key, const modeling::Sketch& sketch);
  bool preview_ = false;  ///< a handle is being dragged: render coarse
  bool need_render_ = true, full_on_screen_ = false, ready_ = false;
  double last_render_ms_ = 0;
  bool last_render_preview_ = false;
  std::string render_error_;
  int frames_after_ready_ = 0;

  std::string status_;
  bool status_error_ = false;
  FileWatcher watcher_;
  std::deque<std::string> drops_;
  bool confirm_quit_ = false, quit_ = false;
  std::optional<std::string> recovery_;  ///< an autosave to offer
  FileDialog dialog_;
  enum class DialogPurpose { None, Open, AddImage, SaveAs, Bake, Export, ColourImage, CapturePhoto, CaptureSphere } dialog_purpose_ =
      DialogPurpose::None;
  int dialog_layer_ = -1, dialog_control_ = -1;
  void open_dialog(DialogPurpose purpose, const std::string& title, FileDialog::Mode mode,
                   const std::vector<std::string>& extensions, const std::string& start);

  // Bake and capture dialogs.
  bool show_bake_ = false, show_capture_ = false;
  std::string bake_mesh_path_;
  int bake_size_ = 512, bake_supersample_ = 2;
  float bake_margin_ = 0.05f, bake_crease_ = 60.0f;
  int bake_up_ = 0, bake_thickness_ = 0;
  std::string bake_rotate_;
  int capture_mode_ = 0;  ///< 0 red/green, 1 several lights
  std::vector<std::string> capture_photos_, capture_spheres_;
  std::string capture_output_;
};

}  // namespace mock3d::studio
