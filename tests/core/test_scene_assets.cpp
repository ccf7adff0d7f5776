// Loading a scene's images (scene_assets.h): maps of one layer must agree in size unless the layer
// says `resample`, errors name the scene key and the file, NaN pixels of an EXR shape map are a
// documented finite result (outside the domain, counted), constants expand to the shape's size.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/core_test_util.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/examples.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

using test::expect_error;

Image colour(int w, int h, float r, float g, float b) {
  Image im(w, h, 3, 0.0f, Encoding::SRGB);
  for (std::size_t p = 0; p < im.pixel_count(); ++p) {
    im.pixels[p * 3] = r;
    im.pixels[p * 3 + 1] = g;
    im.pixels[p * 3 + 2] = b;
  }
  return im;
}

// dir/shape.png (32 x 24 sphere), dir/dark.png and dir/light.png of the given size, a scene file.
std::string write_scene(const std::string& dir, int control_w, int control_h, const std::string& layer_extra = "") {
  write_image(dir + "/shape.png", data::rasterise_shape(data::sphere(0.3), 32, 24, {0.5, 0.375}, 2));
  write_image(dir + "/dark.png", colour(control_w, control_h, 0.1f, 0.1f, 0.2f));
  write_image(dir + "/light.png", colour(control_w, control_h, 0.9f, 0.8f, 0.7f));
  const std::string path = dir + "/scene.json";
  write_text_file(
      path,
      R"({"format": "mock3d-scene/1", "layers": [{"shape": "shape.png", "dark": "dark.png", "light": "light.png")" +
          layer_extra + "}]}");
  return path;
}

TEST(SceneAssets, MatchingSizesLoadAsRgbaOfTheShapesSize) {
  const std::string dir = test::temp_dir();
  const SceneAssets a = load_scene_assets(load_scene(write_scene(dir, 32, 24)));
  ASSERT_EQ(a.layers.size(), 1u);
  EXPECT_EQ(a.width, 32);
  EXPECT_EQ(a.height, 24);
  ASSERT_EQ(a.layers[0].controls.size(), 2u);
  for (const Image& c : a.layers[0].controls) {
    EXPECT_EQ(c.channels, 4);
    EXPECT_EQ(c.width, 32);
    EXPECT_EQ(c.encoding, Encoding::SRGB);
    EXPECT_EQ(c.at(5, 5, 3), 1.0f) << "opaque where the file had no alpha";
  }
  EXPECT_EQ(a.background.width, 1) << "a constant background stays one pixel";
}

TEST(SceneAssets, MismatchedControlSizeNamesKeyAndFile) {
  const std::string dir = test::temp_dir();
  const std::string scene = write_scene(dir, 16, 12);
  expect_error([&] { load_scene_assets(load_scene(scene)); },
               {scene + ": layers[0].dark: ", "dark.png", "16x12", "32x24", "\"resample\": true"});
}

TEST(SceneAssets, MismatchedControlsOfAControlsArrayNameTheElement) {
  const std::string dir = test::temp_dir();
  write_scene(dir, 32, 24);
  write_image(dir + "/small.png", colour(8, 8, 0.5f, 0.5f, 0.5f));
  const std::string path = dir + "/k3.json";
  write_text_file(path, R"({"format": "mock3d-scene/1", "layers": [{"shape": "shape.png",
      "controls": {"images": ["dark.png", "small.png", "light.png"]}}]})");
  expect_error([&] { load_scene_assets(load_scene(path)); },
               {path + ": layers[0].controls.images[1]: ", "small.png", "8x8"});
}

TEST(SceneAssets, ResampleAcceptsOtherSizes) {
  const std::string dir = test::temp_dir();
  const SceneAssets a = load_scene_assets(load_scene(write_scene(dir, 16, 12, R"(, "resample": true)")));
  for (const Image& c : a.layers[0].controls) {
    EXPECT_EQ(c.width, 32);
    EXPECT_EQ(c.height, 24);
  }
  // A constant image resamples to the same constant.
  EXPECT_NEAR(a.layers[0].controls[1].at(31, 23, 0), 0.9f, 1.0 / 255);  // 8-bit file
  EXPECT_NEAR(a.layers[0].controls[0].at(0, 0, 2), 0.2f, 1.0 / 255);
}

TEST(SceneAssets, MismatchedDisplacementNamesKeyAndFile) {
  const std::string dir = test::temp_dir();
  write_image(dir + "/z.png", Image(10, 10, 1, 0.5f));
  const std::string scene = write_scene(dir, 32, 24, R"(, "displacement": "z.png")");
  expect_error([&] { load_scene_assets(load_scene(scene)); },
               {scene + ": layers[0].displacement: ", "z.png", "10x10", "resample"});
  const std::string ok = write_scene(dir, 32, 24, R"(, "displacement": "z.png", "resample": true)");
  const SceneAssets a = load_scene_assets(load_scene(ok));
  EXPECT_EQ(a.layers[0].shape.displacement.width, 32);
  EXPECT_EQ(a.layers[0].shape.displacement_mode, DisplacementMode::Relative);
}

TEST(SceneAssets, MissingImagesNameKeyAndFile) {
  const std::string dir = test::temp_dir();
  const std::string scene = write_scene(dir, 32, 24);
  std::filesystem::remove(dir + "/light.png");
  expect_error([&] { load_scene_assets(load_scene(scene)); },
               {scene + ": layers[0].light: ", "light.png", "no such file"});
  std::filesystem::remove(dir + "/shape.png");
  expect_error([&] { load_scene_assets(load_scene(scene)); },
               {scene + ": layers[0].shape: ", "shape.png", "no such file"});
}

TEST(SceneAssets, ConstantsExpandToTheShapesSize) {
  const std::string dir = test::temp_dir();
  write_scene(dir, 32, 24);
  const std::string path = dir + "/c.json";
  write_text_file(path, R"({"format": "mock3d-scene/1", "size": [64, 48], "background": "#336699",
      "layers": [{"shape": "shape.png", "dark": [0, 0, 0, 0.5]}]})");
  const SceneAssets a = load_scene_assets(load_scene(path));
  EXPECT_EQ(a.width, 64) << "scene.size decides the output size";
  const Image& dark = a.layers[0].controls[0];
  EXPECT_EQ(dark.width, 32);
  EXPECT_EQ(dark.at(31, 23, 3), 0.5f);
  EXPECT_NEAR(a.background.pixels[2], 0x99 / 255.0, 1e-6);
}

// An EXR shape map (float) with NaN and Inf pixels, written through OpenImageIO directly:
// write_image itself never writes non-finite samples.
void write_exr_with_nan(const std::string& path, const Image& im) {
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(im.width, im.height, im.channels, OIIO::TypeDesc::FLOAT);
  ASSERT_TRUE(out->open(path, spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, im.pixels.data()));
  ASSERT_TRUE(out->close());
}

TEST(SceneAssets, NanPixelsInAnExrShapeMapAreOutsideTheDomainAndCounted) {
  const std::string dir = test::temp_dir();
  Image shape = data::rasterise_shape(data::sphere(0.3), 32, 24, {0.5, 0.375}, 1);
  shape.at(16, 12, 0) = std::nanf("");  // inside the sphere
  shape.at(17, 12, 3) = std::nanf("");
  shape.at(3, 20, 1) = INFINITY;  // outside it
  write_exr_with_nan(dir + "/shape.exr", shape);
  const std::string path = dir + "/scene.json";
  write_text_file(path, R"({"format": "mock3d-scene/1", "layers": [{"shape": "shape.exr"}]})");
  const SceneAssets a = load_scene_assets(load_scene(path));
  const LayerAssets& l = a.layers[0];
  EXPECT_EQ(l.shape.nonfinite_pixels, 3u);
  EXPECT_EQ(l.shape.first_nonfinite_u, 16);
  EXPECT_EQ(l.shape.first_nonfinite_v, 12);
  EXPECT_FALSE(l.shape.inside(16, 12));
  EXPECT_FALSE(l.shape.inside(17, 12));
  EXPECT_TRUE(l.shape.inside(15, 12));
  EXPECT_TRUE(all_finite(l.shape.normal));
  EXPECT_TRUE(all_finite(l.shape_encoded)) << "the copy the GPU decodes must be finite too";
  // The GPU copy decodes to the same domain as the CPU decode.
  const ShapeMap again = decode_shape_map(l.shape_encoded);
  std::string where;
  EXPECT_EQ(test::max_abs_diff(again.coverage, l.shape.coverage, &where), 0.0) << where;
}

TEST(SceneAssets, NonFiniteColourSamplesBecomeZero) {
  const std::string dir = test::temp_dir();
  write_scene(dir, 32, 24);
  Image bg(4, 4, 4, 0.5f);
  bg.at(1, 1, 0) = std::nanf("");
  write_exr_with_nan(dir + "/bg.exr", bg);
  const std::string path = dir + "/bg.json";
  write_text_file(path, R"({"format": "mock3d-scene/1", "background": "bg.exr", "layers": [{"shape": "shape.png"}]})");
  const SceneAssets a = load_scene_assets(load_scene(path));
  EXPECT_TRUE(all_finite(a.background));
  EXPECT_EQ(a.background.at(1, 1, 0), 0.0f);
  EXPECT_EQ(a.background.encoding, Encoding::Linear) << "a float colour file is linear light";
}

}  // namespace
}  // namespace mock3d
