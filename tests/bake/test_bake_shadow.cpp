// A baked absolute displacement used as the height source (SPEC §3, §9): a tall box standing on a
// flat base casts a shadow on the base whose length is the box's height over tan(elevation).
// The march here is a plain CPU one over the map as written to (and read back from) its 16-bit
// file: the renderer's shadow pass takes the same map, with the same height rule.
#include <cmath>

#include <gtest/gtest.h>

#include "bake/bake_test_util.h"
#include "mock3d/core/image_io.h"
#include "mock3d/data/meshes.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

// Height of an absolute displacement (SPEC §3): s1 (Z - Z_base) with Z = 2 value - 1 and
// Z_base = -1. The bake writes value = front depth in a cube 1 scene unit deep, so s1 = 0.5 gives
// heights in scene units, the units of the image plane.
constexpr double kS1 = 0.5;
double height(const Image& disp, int u, int v) { return kS1 * ((2.0 * double(disp.at(u, v)) - 1.0) + 1.0); }

// Whether pixel (u, v) is shadowed from a directional light whose direction projects onto the
// image plane along the unit scene vector `dir` (y up) at elevation atan(tan_elevation): march
// from the pixel centre toward the light in half-pixel steps, nearest texel, until the image edge
// or the ray is above every height; shadowed where a sample rises above the ray.
bool shadowed(const Image& disp, int u, int v, glm::dvec2 dir, double tan_elevation, double max_height) {
  const double s = std::max(disp.width, disp.height), step = 0.5 / s;
  const glm::dvec2 p = test::pixel_centre(u, v, disp.width, disp.height);
  const double h0 = height(disp, u, v);
  for (double t = step;; t += step) {
    const double ray = h0 + t * tan_elevation;
    if (ray > max_height) return false;
    const glm::dvec2 q = p + t * dir;
    const int qu = int(std::floor(q.x * s)), qv = int(std::floor((disp.height / s - q.y) * s));
    if (qu < 0 || qv < 0 || qu >= disp.width || qv >= disp.height) return false;
    if (height(disp, qu, qv) > ray + 1e-9) return true;
  }
}

TEST(BakeShadow, TallBoxCastsAShadowOfHeightOverTanElevationOnTheBase) {
  BakeOptions o;
  o.width = o.height = 256;
  MeshFit fit;
  // Base: x, y in [-1, 1], z in [0, 0.1]; tower: x in [0.1, 0.4], y in [-0.15, 0.15], z up to 0.9.
  const Mesh mesh = test::fitted(data::example_mesh("tower"), o, 0.05, &fit);
  const BakedMaps maps = test::bake_with(test::Baker::Gpu, mesh, o);
  const std::string file = test::temp_dir() + "/tower-displacement.png";
  write_image(file, maps.displacement);  // 16-bit, as `mock3d bake` writes it
  ReadOptions ro;
  ro.role = ImageRole::Data;
  const Image disp = read_image(file, ro);

  const double box_height = (0.9 - 0.1) * fit.scale;  // above the base's top, scene units
  const double s = 256.0;
  const int row = int((1 - fit.apply({0, 0, 0}).y) * s);                   // through the tower's middle
  const int tower_left = int(std::ceil(fit.apply({0.1, 0, 0}).x * s - 0.5));  // first pixel centre on the tower
  const double max_height = height(disp, tower_left + 3, row);
  EXPECT_NEAR(max_height - height(disp, 20, row), box_height, 1e-4) << "the baked heights themselves";

  std::vector<double> elevations, lengths;
  for (const double degrees : {40.0, 50.0, 60.0, 70.0}) {
    const double tan_e = std::tan(degrees * M_PI / 180);
    const glm::dvec2 toward_light(1.0, 0.0);  // light to the right: the shadow falls to the left
    int shadow_pixels = 0;
    for (int u = tower_left - 1; u >= 0 && shadowed(disp, u, row, toward_light, tan_e, max_height); --u) ++shadow_pixels;
    const double expected = box_height / tan_e, measured = shadow_pixels / s;
    EXPECT_NEAR(measured, expected, 2.0 / s) << "elevation " << degrees << " degrees";
    // Nothing is shadowed beyond it, nor beside the tower (rows above and below its footprint).
    const int end = tower_left - 1 - shadow_pixels;
    const int base_left = int(std::ceil(fit.apply({-1, 0, 0}).x * s));  // off the base, its own side shadows the ground
    for (int u = std::max(end - 20, base_left + 1); u < end - 1; ++u)
      ASSERT_FALSE(shadowed(disp, u, row, toward_light, tan_e, max_height)) << "pixel " << u << " past the shadow's end";
    const int beside = int((1 - fit.apply({0, 0.25, 0}).y) * s);
    ASSERT_FALSE(shadowed(disp, tower_left - 10, beside, toward_light, tan_e, max_height));
    elevations.push_back(degrees);
    lengths.push_back(measured);
  }
  EXPECT_LT(test::kendall_tau(elevations, lengths), -0.99);  // higher light, shorter shadow
}

}  // namespace
}  // namespace mock3d
