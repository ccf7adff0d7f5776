// Units are scene units: the same scene rendered at 256^2 and 1024^2 is the same picture.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "mock3d/core/scene_assets.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/data/examples.h"
#include "mock3d/render/renderer.h"
#include "support/gl_fixture.h"
#include "support/test_support.h"

namespace mock3d {
namespace {


struct Pair {
  Image small, big_down;
};

Pair render_pair(const Scene& scene) {
  const SceneAssets assets = load_scene_assets(scene);
  render::Renderer r(test::gl_context());
  r.set_scene(scene, assets);
  return {r.render({256, 256, std::nullopt, render::View::Composite}),
          test::downsample(r.render({1024, 1024, std::nullopt, render::View::Composite}), 4)};
}

// Shading alone: constant control colours and background, so only geometry and light in scene
// units can differ. Away from the silhouette (pixels whose 3x3 neighbourhood is all inside or all
// outside at 256^2), the box-filtered 1024^2 render matches the 256^2 one within 2/255 (the rest is
// the averaging of a curved c_D over 16 sub-pixels, largest just inside the rim); silhouette pixels sample coverage at other
// rates and differ more, but by at most 0.35.
TEST(Units, SameSceneAt256And1024IsTheSamePicture) {
  const std::string dir = test::temp_dir();
  data::write_examples(dir);
  Scene scene = load_scene(dir + "/sphere/scene.json");
  scene.background = {"", {0.9, 0.85, 0.8, 1.0}};
  scene.layers[0].controls.images = {ColourSource{"", {0.1, 0.1, 0.3, 1}}, ColourSource{"", {1.0, 0.9, 0.6, 1}}};
  const Pair p = render_pair(scene);
  render::Renderer r(test::gl_context());
  r.set_scene(scene, load_scene_assets(scene));
  const Image cov = r.render({256, 256, std::nullopt, render::View::Coverage});
  int compared = 0;
  for (int v = 1; v < 255; ++v)
    for (int u = 1; u < 255; ++u) {
      const float c = cov.at(u, v);
      bool uniform = c == 0.0f || c == 1.0f;
      for (int j = -1; j <= 1 && uniform; ++j)
        for (int i = -1; i <= 1; ++i) uniform = uniform && cov.at(u + i, v + j) == c;
      if (!uniform) continue;
      ++compared;
      for (int ch = 0; ch < 4; ++ch)
        ASSERT_NEAR(p.small.at(u, v, ch), p.big_down.at(u, v, ch), 2.0 / 255) << "pixel (" << u << ", " << v << ")";
    }
  EXPECT_GT(compared, 60000);
  std::string where;
  EXPECT_LT(test::max_abs_diff(p.small, p.big_down, &where), 0.35) << where;
}

// With the painted textures too: texture filtering (trilinear at 256^2 against bilinear then a
// 4x4 box) adds up to a few levels on fine brush strokes and grid lines, nothing more.
TEST(Units, TexturedExampleAgreesAcrossSizesWithinFilteringError) {
  const std::string dir = test::temp_dir();
  data::write_examples(dir);
  const Pair p = render_pair(load_scene(dir + "/sphere/scene.json"));
  EXPECT_LT(test::mean_abs_diff(p.small, p.big_down), 2.0 / 255);
  EXPECT_LT(test::percentile_abs_diff(p.small, p.big_down, 0.99), 5.0 / 255);
}

}  // namespace
}  // namespace mock3d
