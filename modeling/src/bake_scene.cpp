#include "mock3d/modeling/bake_scene.h"

#include <algorithm>
#include <filesystem>

namespace fs = std::filesystem;

namespace mock3d::modeling {
namespace {

std::string relative_to(const std::string& path, const std::string& dir) {
  return fs::proximate(fs::absolute(path), fs::absolute(dir.empty() ? "." : dir)).generic_string();
}

}  // namespace

Scene baked_scene(std::vector<BakedLayer> layers, const std::string& scene_path) {
  std::stable_sort(layers.begin(), layers.end(), [](const BakedLayer& a, const BakedLayer& b) { return a.front_z < b.front_z; });
  const std::string dir = fs::path(scene_path).parent_path().string();
  Scene s;
  s.background = {"", {0.80, 0.83, 0.88, 1.0}};
  Light light;
  light.type = LightType::Directional;
  light.direction = {-0.45, 0.55, 0.70};
  s.lights = {light};
  for (const BakedLayer& o : layers) {
    Layer l;
    l.name = fs::path(o.mesh).stem().string();
    l.shape = relative_to(o.shape, dir);
    l.displacement = relative_to(o.displacement, dir);
    l.displacement_mode = DisplacementMode::Absolute;
    l.controls.images = {ColourSource{"", {0.12, 0.11, 0.17, 1.0}}, ColourSource{"", {0.95, 0.83, 0.66, 1.0}}};
    l.shadow.enabled = true;
    l.shadow.normal_scale = 0.0;
    l.shadow.displacement_scale = 0.5;
    l.shadow.thickness_scale = 1.0;
    l.shadow.quantum = 0.0;
    l.ao.enabled = true;
    s.layers.push_back(l);
  }
  return s;
}

}  // namespace mock3d::modeling
