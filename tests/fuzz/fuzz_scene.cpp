// Fuzz harness: the scene file (scene_file.h) and its assets (scene_assets.h), as `mock3d render`
// reads them. The scene's images are the small files of tests/fuzz/assets, which the scene names
// by relative path; paths leading out of that folder are refused first (check_paths_within_scene_folder,
// `render --restrict-paths`), so that an input cannot make the harness read the machine's files.
// Property: a scene the reader accepts, written back by scene_to_json, reads again to the same text.
#include "fuzz_support.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/core/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mock3d;
  static const std::string assets = std::string(MOCK3D_FUZZ_ASSETS);
  fuzz::refusals_only([&] {
    const Scene scene = parse_scene(fuzz::text_of(data, size), "fuzz.json", assets);
    const std::string written = scene_to_json(scene);
    std::string again;
    try {
      again = scene_to_json(parse_scene(written, "written.json", assets));
    } catch (const Error& e) {
      fuzz::finding(std::string("an accepted scene written back does not read again: ") + e.what());
    }
    if (again != written) {
      std::size_t i = 0;
      while (i < written.size() && i < again.size() && written[i] == again[i]) ++i;
      const std::size_t from = i < 40 ? 0 : i - 40;
      fuzz::finding("an accepted scene written back reads as another scene: at character " + std::to_string(i) + ", \"" +
                    written.substr(from, 80) + "\" reads back as \"" + again.substr(from, 80) + "\"");
    }
    check_paths_within_scene_folder(scene);
    const SceneAssets a = load_scene_assets(scene);
    if (a.layers.size() != scene.layers.size()) fuzz::finding("assets for another number of layers than the scene has");
  });
  return 0;
}
