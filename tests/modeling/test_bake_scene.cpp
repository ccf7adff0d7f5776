// The bake's scene policy (modeling/bake_scene.h): layer order, paths, and a scene the scene file
// round-trips.
#include <gtest/gtest.h>

#include <filesystem>

#include "mock3d/core/scene_file.h"
#include "mock3d/modeling/bake_scene.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace mock3d::test {
namespace {

TEST(BakedScene, LayersGoBackToFrontWithTiesInOrder) {
  const std::string dir = temp_dir();
  std::vector<modeling::BakedLayer> in = {{"a/teapot.obj", dir + "/t.png", dir + "/t-d.png", 0.7},
                                          {"b/floor.ply", dir + "/f.png", dir + "/f-d.png", 0.1},
                                          {"cup.obj", dir + "/c.png", dir + "/c-d.png", 0.7},
                                          {"spoon.stl", dir + "/s.png", dir + "/s-d.png", 0.4}};
  const Scene s = modeling::baked_scene(in, dir + "/scene.json");
  ASSERT_EQ(s.layers.size(), 4u);
  EXPECT_EQ(s.layers[0].name, "floor");
  EXPECT_EQ(s.layers[1].name, "spoon");
  EXPECT_EQ(s.layers[2].name, "teapot");  // tied with the cup at 0.7: the order given
  EXPECT_EQ(s.layers[3].name, "cup");
}

TEST(BakedScene, MapPathsAreRelativeToTheSceneAndResolveToTheFiles) {
  const std::string dir = temp_dir();
  fs::create_directories(dir + "/maps");
  fs::create_directories(dir + "/scenes");
  const Scene s = modeling::baked_scene({{"m.obj", dir + "/maps/m.png", dir + "/maps/m-d.png", 0.5}}, dir + "/scenes/scene.json");
  EXPECT_EQ(s.layers[0].shape, "../maps/m.png");
  EXPECT_EQ(s.layers[0].displacement, "../maps/m-d.png");
  // Saved and read back, the paths name the same files.
  save_scene(s, dir + "/scenes/scene.json");
  const Scene back = load_scene(dir + "/scenes/scene.json");
  EXPECT_EQ(fs::weakly_canonical(back.resolve(back.layers[0].shape)), fs::weakly_canonical(dir + "/maps/m.png"));
  EXPECT_EQ(back.layers[0].displacement_mode, DisplacementMode::Absolute);
  EXPECT_TRUE(back.layers[0].shadow.enabled);
  EXPECT_EQ(back.layers[0].shadow.normal_scale, 0.0);
  EXPECT_EQ(back.layers[0].shadow.displacement_scale, 0.5);
  EXPECT_TRUE(back.layers[0].ao.enabled);
  ASSERT_EQ(back.lights.size(), 1u);
  EXPECT_EQ(back.lights[0].type, LightType::Directional);
}

}  // namespace
}  // namespace mock3d::test
