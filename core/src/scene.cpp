#include "mock3d/core/scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "mock3d/core/error.h"
#include "mock3d/core/glsl_math.h"

namespace mock3d {

int Controls::per_axis() const {
  if (axes < 1 || images.empty()) return 0;
  const int k = int(std::lround(std::pow(double(images.size()), 1.0 / double(axes))));
  for (int cand = std::max(k - 1, 2); cand <= k + 1; ++cand) {
    std::size_t n = 1;
    for (int a = 0; a < axes; ++a) n *= std::size_t(cand);
    if (n == images.size()) return cand;
  }
  return 0;
}

std::string Scene::resolve(const std::string& path) const {
  if (path.empty()) return path;
  const std::filesystem::path p(path);
  if (p.is_absolute() || base_dir.empty()) return path;
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

double Billboard::depth_at(double x, double y) const { return glsl::card_depth(glsl::vec2(x, y), centre, normal); }

Billboard Billboard::resolved(double ex, double ey) const {
  Billboard b = *this;
  if (!centre_given) b.centre = {0.5 * ex, 0.5 * ey, 0.5};
  if (!size_given) b.size = {ex, ey};
  b.centre_given = b.size_given = true;
  return b;
}

void Billboard::frame(glm::dvec3& ex, glm::dvec3& ey) const {
  ex = glm::dvec3(1.0, 0.0, -normal.x / normal.z);
  ex /= std::sqrt(ex.x * ex.x + ex.z * ex.z);
  ey = glm::dvec3(normal.y * ex.z - normal.z * ex.y, normal.z * ex.x - normal.x * ex.z, normal.x * ex.y - normal.y * ex.x);
}

std::array<double, 4> Billboard::pixel_rect(int width, int height) const {
  const double S = std::max(width, height), ey = height / S;
  return {(centre.x - 0.5 * size.x) * S, (ey - (centre.y + 0.5 * size.y)) * S, size.x * S, size.y * S};
}

LayerPlacement layer_placement(const Layer& layer, int width, int height) {
  LayerPlacement p;
  if (!layer.billboard) return p;
  const double S = std::max(width, height);
  const Billboard b = layer.billboard->resolved(width / S, height / S);
  const std::array<double, 4> r = b.pixel_rect(width, height);
  p.rect = {r[0] / width, r[1] / height, r[2] / width, r[3] / height};
  b.frame(p.ex, p.ey);
  p.en = b.normal;
  p.centre = b.centre;
  p.card = true;
  return p;
}

bool Scene::has_billboards() const {
  for (const Layer& l : layers)
    if (l.billboard) return true;
  return false;
}

namespace {

std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

}  // namespace

void check_billboards(const Scene& scene, int width, int height) {
  const double S = std::max(width, height), ex = width / S, ey = height / S;
  const double eps = 1e-9;
  for (std::size_t i = 0; i < scene.layers.size(); ++i) {
    if (!scene.layers[i].billboard) continue;
    const Billboard b = scene.layers[i].billboard->resolved(ex, ey);
    const std::string key = "layers[" + std::to_string(i) + "].billboard";
    const char* names[4] = {"bottom left", "bottom right", "top left", "top right"};
    for (int c = 0; c < 4; ++c) {
      const double x = b.centre.x + (c % 2 == 0 ? -0.5 : 0.5) * b.size.x;
      const double y = b.centre.y + (c < 2 ? -0.5 : 0.5) * b.size.y;
      const double d = b.depth_at(x, y);
      const std::string at = ": the " + std::string(names[c]) + " corner (" + num(x) + ", " + num(y) + ", " + num(d) + ")";
      if (x < -eps || x > ex + eps)
        fail(scene.source_path, key + at + " leaves the image (x must be in [0, " + num(ex) + "]); move the centre or shrink the size");
      if (y < -eps || y > ey + eps)
        fail(scene.source_path, key + at + " leaves the image (y must be in [0, " + num(ey) + "]); move the centre or shrink the size");
      if (d < -eps || d > 1 + eps)
        fail(scene.source_path, key + at + " leaves the unit cube (depth must be in [0, 1]); move the centre's z, tilt the "
                                           "normal toward (0, 0, 1) or shrink the size");
    }
  }
}

}  // namespace mock3d
