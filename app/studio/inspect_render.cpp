// The pass inspector's renders (docs/studio.md, "Inspect"): the selected layer's intermediates
// from a second renderer that holds the layers up to the selected one (the renderer's views are
// of its last layer), so the composite's caches are not disturbed by looking at a pass.
#include "mock3d/core/error.h"
#include "mock3d/modeling/diagnostics.h"
#include "studio/studio_app.h"

namespace mock3d::studio {

Image StudioApp::inspect_image(const Scene& visible) {
  // The selected document layer's index among the visible ones (else the top visible layer).
  int k = int(visible.layers.size()) - 1;
  if (selected_ >= 0 && selected_ < int(hidden_.size()) && !hidden_[std::size_t(selected_)]) {
    k = 0;
    for (int i = 0; i < selected_; ++i) k += hidden_[std::size_t(i)] ? 0 : 1;
  }
  Scene sub = visible;
  sub.layers.resize(std::size_t(k) + 1);
  const Layer& layer = sub.layers.back();
  const std::string key = assets_key(sub) + "#" + std::to_string(k);

  if (inspect_ == Inspect::Curl || inspect_ == Inspect::Residual) {
    if (inspect_cache_.key != key) {
      inspect_cache_.views = diagnostic_views(assets_.layers[std::size_t(k)].shape);
      inspect_cache_.key = key;
    }
    return inspect_ == Inspect::Curl ? inspect_cache_.views.curl : inspect_cache_.views.residual;
  }
  if (!inspector_) inspector_ = std::make_unique<render::Renderer>(*window_);
  if (inspector_key_ != key) {
    SceneAssets a;
    a.layers.assign(assets_.layers.begin(), assets_.layers.begin() + k + 1);
    a.background = assets_.background;
    a.environment = assets_.environment;
    a.width = assets_.width;
    a.height = assets_.height;
    inspector_->set_scene(sub, a);
    inspector_key_ = key;
  } else {
    inspector_->set_parameters(sub);
  }
  auto view = [&](render::View v) {
    render::RenderOptions o;
    o.view = v;
    return inspector_->render(o);
  };
  const Image coverage = view(render::View::Coverage);
  switch (inspect_) {
    case Inspect::Shading: return grey_view(view(render::View::Shading), 0, coverage);
    case Inspect::Diffuse: return diffuse_view(view(render::View::Normal), coverage, sub.lights.at(0));
    case Inspect::AmbientOcclusion:
      if (!layer.ao.enabled) fail("inspect", "ambient occlusion is off for this layer: turn it on under Ambient occlusion to see c_A");
      return ao_view(view(render::View::AmbientOcclusion), coverage, layer);
    case Inspect::Shadow:
      if (!layer.shadow.enabled) fail("inspect", "shadows are off for this layer: turn them on under Shadows to see c_S");
      return grey_view(view(render::View::Shadow), 0, coverage);
    case Inspect::Normal: return normal_view(view(render::View::Normal), coverage);
    case Inspect::Height: {
      if (!layer.shadow.enabled) fail("inspect", "heights are computed for shadows: turn them on under Shadows to see the height");
      const Image h4 = view(render::View::Height);
      Image h(h4.width, h4.height, 1);
      for (std::size_t p = 0; p < h.pixel_count(); ++p) h.pixels[p] = h4.pixels[p * 4];
      return modeling::height_preview(h, coverage);
    }
    case Inspect::Coverage: return grey_view(coverage, 0, Image());
    default: break;
  }
  return inspector_->render();
}

}  // namespace mock3d::studio
