// `mock3d make-mesh` and `mock3d bake` end to end: the files written, their formats, the scene
// that `mock3d render` renders as a lit version of the mesh, the options' conventions, and errors.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "mock3d/core/image_io.h"
#include "mock3d/core/mesh.h"
#include "mock3d/core/mesh_bake.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/shape_map.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/meshes.h"
#include "mock3d/render/renderer.h"
#include "support/gl_fixture.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace mock3d {
namespace {


Image read_data(const std::string& path) {
  ReadOptions o;
  o.role = ImageRole::Data;
  return read_image(path, o);
}

std::string bytes_of(const std::string& path) { return read_text_file(path); }

// A bake writes its maps, its scene and its render all or nothing: a run that fails (a scene or
// render in a missing folder, a render format nothing writes, a JPEG data map, the scene over the
// shape map) leaves an earlier bake's files as they were and no temporary behind, and names the
// output in one line.
TEST(BakeCli, AFailedBakeLeavesTheFilesOfAnEarlierOneAsTheyWere) {
  const std::string dir = test::temp_dir();
  ASSERT_EQ(test::run_cli("make-mesh sphere -o '" + dir + "/sphere.obj'").status, 0);
  fs::create_directories(dir + "/b");
  const std::string bake = "bake '" + dir + "/sphere.obj' -o '" + dir + "/b/shape.png' ";
  ASSERT_EQ(test::run_cli(bake + "--size 48").status, 0);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir + "/b")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names.size(), 3u);  // shape, its displacement, the scene
  std::vector<std::string> before;
  for (const std::string& n : names) before.push_back(bytes_of(dir + "/b/" + n));
  const std::pair<std::string, std::string> failing[] = {
      {"--size 40 --scene '" + dir + "/nodir/s.json'", "nodir"},
      {"--size 40 --render '" + dir + "/nodir/r.png'", "nodir"},
      {"--size 40 --render '" + dir + "/b/r.xyz'", "r.xyz"},
      {"--size 40 --displacement '" + dir + "/b/d.jpg'", "d.jpg"},
      {"--size 40 --scene '" + dir + "/b/shape.png'", "shape.png"},
  };
  // Out-of-range options, refused by their own names before any mesh is read.
  for (const char* option : {"--margin nan", "--crease nan", "--supersample 0", "--thickness-scale -1"}) {
    const auto r = test::run_cli(bake + option);
    EXPECT_NE(r.status, 0);
    EXPECT_EQ(r.err.find(std::string(option).substr(0, std::string(option).find(' ')) + ":"), std::string("mock3d: error: ").size())
        << r.err;
  }
  for (const auto& [args, named] : failing) {
    SCOPED_TRACE(args);
    const auto r = test::run_cli(bake + args);
    EXPECT_NE(r.status, 0);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(named), std::string::npos) << r.err;
    std::vector<std::string> now;
    for (const auto& e : fs::directory_iterator(dir + "/b")) now.push_back(e.path().filename().string());
    std::sort(now.begin(), now.end());
    EXPECT_EQ(now, names) << "a file was added or left behind";
    for (std::size_t k = 0; k < names.size(); ++k) EXPECT_EQ(bytes_of(dir + "/b/" + names[k]), before[k]) << names[k] << " changed";
  }
}

TEST(BakeCli, BakesAGeneratedMeshIntoFilesThatRenderAsTheLitMesh) {
  const std::string dir = test::temp_dir();
  ASSERT_EQ(test::run_cli("make-mesh sphere -o '" + dir + "/sphere.obj'").status, 0);
  const auto r = test::run_cli("bake '" + dir + "/sphere.obj' -o '" + dir + "/sphere.png' --size 64 --supersample 2 --render '" +
                               dir + "/render.png'");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"sphere.png", "sphere-displacement.png", "sphere-scene.json", "render.png"})
    EXPECT_NE(r.out.find(dir + "/" + f), std::string::npos) << f << " not reported: " << r.out;

  const ImageHeader shape = probe_image(dir + "/sphere.png"), disp = probe_image(dir + "/sphere-displacement.png");
  EXPECT_EQ(shape.channels, 4);
  EXPECT_EQ(shape.bits, 16);
  EXPECT_EQ(disp.channels, 1);
  EXPECT_EQ(disp.bits, 16);
  EXPECT_EQ(shape.width, 64);

  const Scene scene = load_scene(dir + "/sphere-scene.json");
  ASSERT_EQ(scene.layers.size(), 1u);
  EXPECT_EQ(scene.layers[0].shape, "sphere.png");
  EXPECT_EQ(scene.layers[0].displacement, "sphere-displacement.png");
  EXPECT_EQ(scene.layers[0].displacement_mode, DisplacementMode::Absolute);

  // The decoded file is a hemisphere: the pixel at the centre faces the viewer, the front depth
  // there is the sphere's nearest point, the rim has fractional alpha.
  const ShapeMap m = decode_shape_map(read_data(dir + "/sphere.png"));
  EXPECT_GT(m.normal.at(32, 32, 2), 0.99f);
  EXPECT_GT(m.normal.at(32, 10, 1), 0.5f);  // upper part faces up (Y+)
  EXPECT_GT(m.normal.at(54, 32, 0), 0.5f);  // right part faces right
  EXPECT_NEAR(read_data(dir + "/sphere-displacement.png").at(32, 32), 0.95, 0.01);  // margin 0.05
  int fractional = 0;
  for (int v = 0; v < 64; ++v)
    for (int u = 0; u < 64; ++u) fractional += m.coverage.at(u, v) > 0 && m.coverage.at(u, v) < 1;
  EXPECT_GT(fractional, 50);

  // Rendered with the scene's light from the upper left: that side is lighter than the lower
  // right, and the corners show the background.
  const auto again = test::run_cli("render '" + dir + "/sphere-scene.json' -o '" + dir + "/again.png'");
  ASSERT_EQ(again.status, 0) << again.err;
  const Image img = read_image(dir + "/again.png");
  auto luma = [&](int u, int v) { return img.at(u, v, 0) + img.at(u, v, 1) + img.at(u, v, 2); };
  EXPECT_GT(luma(20, 20), luma(44, 44) + 0.5f);
  EXPECT_NEAR(img.at(1, 1, 0), 0.80, 0.01);
  EXPECT_EQ(read_image(dir + "/render.png").pixels, img.pixels);  // --render is the same render
}

// A coarse mesh (an icosphere of 320 triangles) bakes into a scene whose shading follows the
// sphere's smooth Lambert term, not its facets: the heights are flat over each triangle, so the
// scene leaves the shadow's film (whose cosine is the heights' slope) off. Truth: n.l of the
// sphere at each pixel, from the fit (centre and radius of the sphere in the image).
TEST(BakeCli, ACoarseMeshsShadingFollowsTheSmoothSurfaceNotItsFacets) {
  const std::string dir = test::temp_dir();
  write_text_file(dir + "/ball.obj", mesh_to_obj(data::icosphere(1.0, 2)));
  const auto r = test::run_cli("bake '" + dir + "/ball.obj' -o '" + dir + "/ball.png' --size 128 --margin 0.1");
  ASSERT_EQ(r.status, 0) << r.err;
  Scene scene = load_scene(dir + "/ball-scene.json");
  EXPECT_EQ(scene.layers[0].shadow.film, 0.0);
  const glm::dvec3 l = glm::normalize(scene.lights[0].direction);
  auto error_of = [&](const Scene& s) {
    render::Renderer renderer(test::gl_context());
    renderer.set_scene(s, load_scene_assets(s));
    const Image c = renderer.render({0, 0, std::nullopt, render::View::Shading});
    double sum = 0.0;
    int n = 0;
    for (int v = 0; v < 128; ++v)
      for (int u = 0; u < 128; ++u) {
        // The fit: radius 0.4 (the frame's 1 minus the margins of 0.1) about the centre.
        const double x = ((u + 0.5) / 128 - 0.5) / 0.4, y = (0.5 - (v + 0.5) / 128) / 0.4, rho2 = x * x + y * y;
        if (rho2 > 0.8 * 0.8) continue;
        const glm::dvec3 nrm(x, y, std::sqrt(1.0 - rho2));
        sum += std::abs(double(c.at(u, v, 0)) - std::max(0.0, glm::dot(nrm, l)));
        ++n;
      }
    return sum / n;
  };
  const double smooth = error_of(scene);
  scene.layers[0].shadow.film = 0.004;  // the default of painted layers
  const double with_film = error_of(scene);
  std::printf("mean |c - n.l| on the coarse sphere: %.4f without film, %.4f with film 0.004\n", smooth, with_film);
  EXPECT_LT(smooth, 0.008);  // measured 0.0035
  EXPECT_GT(with_film, 3 * smooth);  // measured 0.0345
}

TEST(BakeCli, RotateUpAxisAndSeveralMeshesFollowTheDocumentedConventions) {
  const std::string dir = test::temp_dir();
  // A Z-up file: a quad facing -Y (the front in Blender) tilted so its normal also leans to +Z.
  write_text_file(dir + "/ramp.obj", "v -1 0 -1\nv 1 0 -1\nv 1 1 1\nv -1 1 1\nf 1 2 3\nf 1 3 4\n");
  // Normal of the file's quad: (0, -2, 1)/sqrt 5 (facing -y and +z). With --up z it becomes
  // (0, 1, 2)/sqrt 5 in scene space: facing up, G = 0.5 (1 + 1/sqrt 5).
  auto green_at_centre = [&](const std::string& args) {
    const auto r = test::run_cli("bake '" + dir + "/ramp.obj' -o '" + dir + "/ramp.png' --size 16 --supersample 1 " + args);
    EXPECT_EQ(r.status, 0) << r.err;
    const Image m = read_data(dir + "/ramp.png");
    return std::pair<float, float>{m.at(8, 8, 0), m.at(8, 8, 1)};
  };
  const auto [r_up, g_up] = green_at_centre("--up z");
  EXPECT_NEAR(g_up, 0.5 * (1 + 1 / std::sqrt(5.0)), 1e-4);
  EXPECT_NEAR(r_up, 0.5, 1e-4);
  // The same quad read Y-up faces down (n_y = -2/sqrt 5); --rotate x:-90 stands it up again.
  EXPECT_NEAR(green_at_centre("").second, 0.5 * (1 - 2 / std::sqrt(5.0)), 1e-4);
  EXPECT_NEAR(green_at_centre("--rotate x:-90").second, 0.5 * (1 + 1 / std::sqrt(5.0)), 1e-4);
  // Rotations apply in order: x:-90 then y:30 turns the upward normal (0, 1, 2)/sqrt 5 into
  // (1, 1, sqrt 3)/sqrt 5: now also facing right.
  const auto [r_turned, g_turned] = green_at_centre("--rotate x:-90,y:30");
  EXPECT_NEAR(r_turned, 0.5 * (1 + 1 / std::sqrt(5.0)), 1e-4);
  EXPECT_NEAR(g_turned, 0.5 * (1 + 1 / std::sqrt(5.0)), 1e-4);

  // Two meshes: one layer each, fitted together, back to front.
  write_text_file(dir + "/box.obj", mesh_to_obj(data::example_mesh("box")));
  write_text_file(dir + "/front.obj", "v -0.2 -0.2 2\nv 0.2 -0.2 2\nv 0 0.2 2\nf 1 2 3\n");
  // Written as float EXR this time (-o .exr), data maps without quantisation.
  const auto r = test::run_cli("bake '" + dir + "/front.obj' '" + dir + "/box.obj' -o '" + dir + "/two.exr' --size 32");
  ASSERT_EQ(r.status, 0) << r.err;
  const Scene scene = load_scene(dir + "/two-scene.json");
  ASSERT_EQ(scene.layers.size(), 2u);
  EXPECT_EQ(scene.layers[0].shape, "two-2.exr");  // the box is behind the triangle at z = 2
  EXPECT_EQ(scene.layers[1].shape, "two-1.exr");
  EXPECT_EQ(scene.layers[1].displacement, "two-1-displacement.exr");
  EXPECT_TRUE(probe_image(dir + "/two-1.exr").is_float);
  EXPECT_EQ(probe_image(dir + "/two-1.exr").bits, 32);
  const Image tri = read_data(dir + "/two-1-displacement.exr"), box = read_data(dir + "/two-2-displacement.exr");
  EXPECT_GT(tri.at(16, 16), box.at(16, 16));  // one fit: the triangle stays in front
  EXPECT_EQ(load_scene_assets(scene).layers.size(), 2u);  // loadable as the renderer loads it
}

TEST(BakeCli, SeveralMeshesAndAFloorMakeABillboardScene) {
  const std::string dir = test::temp_dir();
  write_text_file(dir + "/box.obj", mesh_to_obj(data::example_mesh("box")));
  write_text_file(dir + "/front.obj", "v -0.2 -0.2 2\nv 0.2 -0.2 2\nv 0 0.2 2\nf 1 2 3\n");
  const std::string both = "'" + dir + "/front.obj' '" + dir + "/box.obj' --size 64 --supersample 1";
  const auto plain = test::run_cli("bake " + both + " -o '" + dir + "/a.png' --render '" + dir + "/a-lit.png'");
  ASSERT_EQ(plain.status, 0) << plain.err;
  const auto floored = test::run_cli("bake " + both + " --floor -o '" + dir + "/b.png' --render '" + dir + "/b-lit.png'");
  ASSERT_EQ(floored.status, 0) << floored.err;
  const Scene scene = load_scene(dir + "/b-scene.json");
  ASSERT_EQ(scene.layers.size(), 3u);
  ASSERT_TRUE(scene.has_billboards());
  // The floor first (the back), tilted back from the viewer, receiving shadows; the meshes as
  // cards facing the viewer at depth 0, their absolute displacement giving their depth.
  const Layer& floor = scene.layers[0];
  EXPECT_EQ(floor.name, "floor");
  ASSERT_TRUE(floor.billboard);
  EXPECT_GT(floor.billboard->normal.y, 0.3);
  EXPECT_TRUE(floor.shadow.enabled);
  for (std::size_t i = 1; i < 3; ++i) {
    ASSERT_TRUE(scene.layers[i].billboard);
    EXPECT_EQ(scene.layers[i].billboard->normal, glm::dvec3(0, 0, 1));
    EXPECT_EQ(scene.layers[i].billboard->centre.z, 0.0);
    EXPECT_EQ(scene.layers[i].displacement_mode, DisplacementMode::Absolute);
  }
  ASSERT_TRUE(scene.size);
  EXPECT_EQ((*scene.size)[0], 64);
  // The floor lies under the meshes' lowest foot: its plane's depth there is the foot's depth.
  // In front of it the triangle (at the centre, the nearest thing) looks as it does without the floor.
  const Image a = read_image(dir + "/a-lit.png"), b = read_image(dir + "/b-lit.png");
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.at(32, 30, c), b.at(32, 30, c), 1.5 / 255) << "channel " << c;
  // Low in the image, left of the box, the floor shows where the background was.
  EXPECT_GT(std::fabs(a.at(2, 62, 0) - b.at(2, 62, 0)) + std::fabs(a.at(2, 62, 2) - b.at(2, 62, 2)), 0.05);
}

TEST(BakeCli, BadInputExitsWithOneLineNamingTheCause) {
  const std::string dir = test::temp_dir();
  write_text_file(dir + "/empty.obj", "");
  write_text_file(dir + "/t.obj", mesh_to_obj(data::example_mesh("torus")));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"bake '" + dir + "/empty.obj' -o '" + dir + "/x.png'", dir + "/empty.obj: empty"},
      {"bake '" + dir + "/t.obj' -o '" + dir + "/x.png' --rotate q:10", "--rotate"},
      {"bake '" + dir + "/t.obj' -o '" + dir + "/x.jpg'", "JPEG"},
      {"make-mesh kettle -o '" + dir + "/x.obj'", "kettle"}};
  for (const auto& [args, why] : cases) {
    const auto r = test::run_cli(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("mock3d: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir + "/x.png"));
}

// The bake's memory estimate, term by term, and the refusal before any mesh is read: a mesh file
// of 1 TiB (sparse, so it costs no disk) cannot fit any machine, whatever its memory.
TEST(BakeCli, ABakeTooLargeForTheMachineIsRefusedBeforeTheMeshIsRead) {
  BakeOptions o;
  o.width = 1000;
  o.height = 500;
  EXPECT_EQ(estimate_bake_bytes(o, 0), 500000ull * 160ull + (64ull << 20));
  EXPECT_EQ(estimate_bake_bytes(o, 1000) - estimate_bake_bytes(o, 0), 12000ull);
  o.supersample = 16;  // more passes, the same memory
  EXPECT_EQ(estimate_bake_bytes(o, 0), 500000ull * 160ull + (64ull << 20));

  const std::string dir = test::temp_dir();
  const std::string huge = dir + "/huge.obj";
  { std::ofstream(huge) << "v 0 0 0\n"; }
  fs::resize_file(huge, 1ull << 40);
  const auto r = test::run_cli("bake '" + huge + "' -o '" + dir + "/huge.png' --size 256");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.rfind("mock3d: error: --size: 256x256 needs about 13194", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("GB are available"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/huge.png"));
}

}  // namespace
}  // namespace mock3d
