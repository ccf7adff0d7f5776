#include "staged_outputs.h"

#include <filesystem>

#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/render/renderer.h"

namespace fs = std::filesystem;

namespace mock3d::app {

void check_folder_target(const std::string& dir) {
  std::error_code ec;
  for (fs::path p = fs::path(dir); !p.empty(); p = p.parent_path()) {
    if (fs::exists(p, ec)) {
      if (!fs::is_directory(p, ec)) fail(dir, p.string() + " is a file, not a folder");
      return;
    }
    if (p == p.parent_path()) return;
  }
}

std::string StagedOutputs::stage(const std::string& target) {
  const std::string tmp = files_.stage(target);
  staged_[fs::absolute(target).lexically_normal().string()] = tmp;
  return tmp;
}

namespace {

// Writes through `write` to the temporary file `tmp` of `target`; an error names the target (the
// file the user asked for), not the temporary.
template <typename F>
void written_as(const std::string& target, const std::string& tmp, F&& write) {
  try {
    write();
  } catch (const Error& e) {
    std::string m = e.what();
    for (std::size_t at = m.find(tmp); at != std::string::npos; at = m.find(tmp, at + target.size())) m.replace(at, tmp.size(), target);
    throw Error(m);
  }
}

}  // namespace

void StagedOutputs::data_map(const std::string& target, const Image& image) {
  std::string ext = fs::path(target).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  WriteOptions w;
  w.format = ext == ".exr" ? SampleFormat::Float : SampleFormat::U16;
  const std::string tmp = stage(target);
  written_as(target, tmp, [&] { write_image(tmp, image, w); });
}

void StagedOutputs::render(const Scene& scene, const std::string& target) {
  // The scene's maps point at the staged files until commit renames them.
  Scene s = scene;
  auto swap = [&](std::string& path) {
    if (path.empty()) return;
    const auto it = staged_.find(fs::absolute(s.resolve(path)).lexically_normal().string());
    if (it != staged_.end()) path = fs::absolute(it->second).string();
  };
  for (Layer& l : s.layers) {
    swap(l.shape);
    swap(l.displacement);
    swap(l.reflection.gloss_image);
    for (ColourSource& c : l.controls.images) swap(c.path);
  }
  const SceneAssets assets = load_scene_assets(s);
  auto context = render::create_headless_context();
  render::Renderer renderer(*context);
  renderer.set_scene(s, assets);
  const std::string tmp = stage(target);
  written_as(target, tmp, [&] { write_image(tmp, renderer.render()); });
}

std::vector<std::string> StagedOutputs::commit() {
  files_.commit();
  return files_.targets();
}

}  // namespace mock3d::app
