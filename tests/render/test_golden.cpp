// One golden image: the bundled demo at 320x240. A property cannot say "this looks right", so
// the reviewed render is kept in tests/golden/. Tolerance: 3/255 per sample (llvmpipe compiles
// shaders for the host CPU, so renders differ by a level or two between machines), and at most
// 0.1% of samples beyond it (silhouette pixels). On failure the render and an amplified diff image
// are written next to the test's temp folder. MOCK3D_UPDATE_GOLDEN=1 rewrites the golden file.
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "mock3d/core/image_io.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/data/examples.h"
#include "mock3d/render/renderer.h"
#include "support/gl_fixture.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

TEST(Golden, DemoMatchesTheReviewedRender) {
  const std::string dir = test::temp_dir();
  data::write_examples(dir);
  const Scene scene = load_scene(data::demo_scene_path(dir));
  render::Renderer r(test::gl_context());
  r.set_scene(scene, load_scene_assets(scene));
  const Image out = r.render({320, 240, std::nullopt, render::View::Composite});
  const std::string golden_path = std::string(MOCK3D_SOURCE_DIR) + "/tests/golden/demo_320x240.png";
  if (std::getenv("MOCK3D_UPDATE_GOLDEN")) {
    write_image(golden_path, out);
    GTEST_SKIP() << "golden image rewritten: " << golden_path;
  }
  Image golden = read_image(golden_path, {ImageRole::Colour, {}});
  ASSERT_EQ(golden.width, out.width);
  ASSERT_EQ(golden.height, out.height);
  ASSERT_EQ(golden.channels, out.channels);
  Image diff(out.width, out.height, 4, 1.0f, Encoding::SRGB);
  std::size_t beyond = 0;
  double worst = 0;
  for (std::size_t i = 0; i < out.pixels.size(); ++i) {
    // The golden file is 8-bit: compare against the render quantised the same way.
    const double q = std::round(std::clamp(double(out.pixels[i]), 0.0, 1.0) * 255.0) / 255.0;
    const double d = std::fabs(q - double(golden.pixels[i]));
    worst = std::max(worst, d);
    if (d > 3.0 / 255 + 1e-6) ++beyond;
    if (i % 4 != 3) diff.pixels[i] = float(std::min(1.0, d * 20.0));
  }
  const double share = double(beyond) / double(out.pixels.size());
  if (share > 0.001) {
    write_image(dir + "/demo_render.png", out);
    write_image(dir + "/demo_diff_x20.png", diff);
  }
  EXPECT_LE(share, 0.001) << beyond << " samples differ by more than 3/255 (worst " << worst * 255
                          << "/255); render and diff written to " << dir;
}

}  // namespace
}  // namespace mock3d
