#include "mock3d/core/scene.h"

#include <cmath>
#include <filesystem>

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

}  // namespace mock3d
