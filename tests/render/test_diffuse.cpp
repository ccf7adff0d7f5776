// The diffuse pass against the analytic n . l of a sphere, and the Y+ convention.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "mock3d/core/glsl_math.h"
#include "mock3d/core/shape_map.h"
#include "mock3d/data/examples.h"
#include "mock3d/render/renderer.h"
#include "render/render_test_util.h"
#include "support/gl_fixture.h"

namespace mock3d {
namespace {

// A hemisphere of radius 0.4 centred in a 128x128 map; its exact normal at scene (x, y).
glm::dvec3 exact_normal(double x, double y) {
  const double dx = (x - 0.5) / 0.4, dy = (y - 0.5) / 0.4;
  return {dx, dy, std::sqrt(std::max(0.0, 1 - dx * dx - dy * dy))};
}

TEST(Diffuse, SphereMatchesNDotLPerPixel) {
  const Image shape = data::rasterise_shape(data::sphere(0.4), 128, 128, {0.5, 0.5}, 1);
  Light light;
  light.type = LightType::Point;
  light.position = {0.9, 0.8, 0.7};
  const Scene scene = test::one_layer_scene(light);
  render::Renderer r(test::gl_context());
  r.set_scene(scene, test::assets_for(scene, shape));
  const Image c = r.render({0, 0, std::nullopt, render::View::Shading});
  int checked = 0;
  for (int v = 0; v < 128; ++v)
    for (int u = 0; u < 128; ++u) {
      const double x = (u + 0.5) / 128, y = (128 - (v + 0.5)) / 128;
      const double rho = std::hypot(x - 0.5, y - 0.5);
      if (rho > 0.39) continue;  // off the silhouette, where coverage mixes in the outside
      const glm::dvec3 n = exact_normal(x, y);
      const glm::dvec3 d = glm::normalize(light.position - glm::dvec3(x, y, 0));
      const double expected = std::clamp(glm::dot(n, d), 0.0, 1.0);
      // Tolerance: the encoded map is float (no quantisation) sampled at pixel centres, so only
      // float arithmetic on the GPU separates the two: 1e-4.
      ASSERT_NEAR(c.at(u, v, 0), expected, 1e-4) << "pixel (" << u << ", " << v << ")";
      ++checked;
    }
  EXPECT_GT(checked, 7500);  // pi 0.39^2 128^2 = 7836 interior pixels
  // Off the shape the shading view is 0: the shading is computed only where the layer covers.
  for (int v = 0; v < 128; ++v)
    for (int u = 0; u < 128; ++u)
      if (std::hypot((u + 0.5) / 128 - 0.5, (v + 0.5) / 128 - 0.5) > 0.42) {
        for (int k = 0; k < 4; ++k) ASSERT_EQ(c.at(u, v, k), 0.0f) << "pixel (" << u << ", " << v << ")";
      }
}

TEST(Diffuse, HemisphereLitFromAboveIsBrightOnTopAndFlipYFlipsIt) {
  const Image shape = data::rasterise_shape(data::sphere(0.4), 64, 64, {0.5, 0.5}, 1);
  Light light;
  light.type = LightType::Directional;
  light.direction = {0, 1, 0.3};  // from image-up
  Scene scene = test::one_layer_scene(light);
  render::Renderer r(test::gl_context());
  r.set_scene(scene, test::assets_for(scene, shape));
  Image c = r.render({0, 0, std::nullopt, render::View::Shading});
  const float top = c.at(32, 14, 0), bottom = c.at(32, 49, 0);  // row 0 is the top; rows 14 and 49 mirror about the centre
  EXPECT_GT(top, 0.8f);
  EXPECT_LT(bottom, 0.2f);

  scene.layers[0].shape_options.flip_y = true;  // the same file read as a Y- (DirectX) map
  r.set_scene(scene, test::assets_for(scene, shape));
  c = r.render({0, 0, std::nullopt, render::View::Shading});
  EXPECT_NEAR(c.at(32, 14, 0), bottom, 1e-5);
  EXPECT_NEAR(c.at(32, 49, 0), top, 1e-5);
}

TEST(Diffuse, GpuMatchesTheSharedCpuFormula) {
  // The same GLSL (mock3d/core/glsl/shading.glsl) compiled as C++ in double.
  const Image shape = data::rasterise_shape(data::torus(0.25, 0.12), 96, 64, {0.5, 0.33}, 2);
  Light light;
  light.position = {0.1, 0.6, 0.4};
  light.falloff_distance = 0.3;
  const Scene scene = test::one_layer_scene(light);
  const SceneAssets assets = test::assets_for(scene, shape);
  render::Renderer r(test::gl_context());
  r.set_scene(scene, assets);
  const Image c = r.render({0, 0, std::nullopt, render::View::Shading});
  const ShapeMap& s = assets.layers[0].shape;
  for (int v = 0; v < s.height; ++v)
    for (int u = 0; u < s.width; ++u) {
      if (!s.inside(u, v)) continue;
      const glsl::vec3 n(s.normal.at(u, v, 0), s.normal.at(u, v, 1), s.normal.at(u, v, 2));
      const glsl::vec2 p = glsl::pixel_to_scene(glsl::vec2(u + 0.5, v + 0.5), glsl::vec2(96, 64));
      const double cpu = glsl::diffuse_point(n, glsl::vec3(p, 0.0), light.position, light.falloff_distance);
      ASSERT_NEAR(c.at(u, v, 0), cpu, 2e-5) << "pixel (" << u << ", " << v << ")";
    }
}

// A point light is measured from the true surface where a layer's heights are true depths
// (docs/rendering.md, "Diffuse"): a flat layer (n = (0, 0, 1)) whose absolute displacement puts
// its front at h = s1 (Z + 1) = 0.8 sees a light at (0.5, 0.5, 1) at height 0.2, so
// c_D = 0.2 / sqrt(dx^2 + dy^2 + 0.2^2) with the falloff min(1, (f / r)^2) from r = |L - p|,
// whatever the shadow's gain (0 here). Without the displacement the seed's (x, y, 0) stays.
TEST(Diffuse, APointLightIsMeasuredFromTheTrueSurfaceOfAnAbsoluteDisplacement) {
  const int n = 64;
  Image flat(n, n, 4, 0.0f, Encoding::Data);
  for (std::size_t p = 0; p < flat.pixel_count(); ++p) flat.pixels[p * 4 + 0] = flat.pixels[p * 4 + 1] = 0.5f, flat.pixels[p * 4 + 3] = 1.0f;
  Image disp(n, n, 1, 0.8f, Encoding::Data);  // Z = 2 (0.8) - 1 = 0.6
  Light light;
  light.type = LightType::Point;
  light.position = {0.5, 0.5, 1.0};
  light.falloff_distance = 0.25;
  for (const bool displaced : {true, false}) {
    Scene scene = test::one_layer_scene(light);
    Layer& layer = scene.layers[0];
    layer.shadow.enabled = true;
    layer.shadow.gain = 0.0;
    layer.shadow.film = 0.0;
    layer.shadow.normal_scale = 0.0;
    layer.shadow.displacement_scale = 0.5;
    SceneAssets assets = test::assets_for(scene, flat);
    if (displaced) {
      layer.displacement_mode = DisplacementMode::Absolute;
      attach_displacement(assets.layers[0].shape, disp, DisplacementMode::Absolute);
    }
    render::Renderer r(test::gl_context());
    r.set_scene(scene, assets);
    const Image c = r.render({0, 0, std::nullopt, render::View::Shading});
    const double h = displaced ? 0.5 * (0.6 + 1.0) : 0.0;
    double worst = 0.0;
    for (int v = 0; v < n; ++v)
      for (int u = 0; u < n; ++u) {
        const double x = (u + 0.5) / n, y = (n - (v + 0.5)) / n;
        const glm::dvec3 d = light.position - glm::dvec3(x, y, h);
        const double r2 = glm::dot(d, d), expected = d.z / std::sqrt(r2) * std::min(1.0, 0.25 * 0.25 / r2);
        worst = std::max(worst, std::abs(double(c.at(u, v, 0)) - expected));
      }
    std::printf("%s: worst |c_D - closed form| %.2e\n", displaced ? "absolute displacement" : "painted", worst);
    EXPECT_LT(worst, 2e-5) << (displaced ? "displaced" : "painted");
  }
}

}  // namespace
}  // namespace mock3d
