// Fuzz harness: light paths (light_path.h) as `mock3d render --light-path` reads them, and the
// lights they give at frames before, on, between and after their keys, over a scene with a point
// light and a directional light.
// Property: every light at every frame is finite, and a directional light's direction is not zero.
#include <cmath>

#include "fuzz_support.h"
#include "mock3d/core/light_path.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mock3d;
  fuzz::refusals_only([&] {
    const LightPath path = parse_light_path(fuzz::text_of(data, size), "fuzz.json");
    Light point, directional;
    directional.type = LightType::Directional;
    const std::vector<Light> scene_lights = {point, directional};
    const double first = path.first_frame(), last = path.last_frame();
    for (double frame : {first - 3.0, first, first + 0.5, 0.5 * (first + last), last - 0.25, last, last + 7.0}) {
      for (const Light& l : lights_at(path, scene_lights, frame)) {
        const glm::dvec3 v = l.type == LightType::Point ? l.position : l.direction;
        if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(l.falloff_distance)))
          fuzz::finding("a light path gives a non-finite light");
        if (l.type == LightType::Directional && v.x == 0.0 && v.y == 0.0 && v.z == 0.0)
          fuzz::finding("a light path gives a directional light without a direction");
      }
    }
  });
  return 0;
}
