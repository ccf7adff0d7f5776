#include "mock3d/data/capture_examples.h"

#include <cstdio>
#include <filesystem>

#include "mock3d/core/image_io.h"
#include "mock3d/data/photos.h"

namespace fs = std::filesystem;

namespace mock3d::data {

std::vector<CaptureExample> write_capture_examples(const std::string& dir) {
  std::vector<CaptureExample> out;
  const int n = 384;
  const PhotoSubject torus = torus_subject(n), sphere = sphere_subject(n);
  {
    CaptureExample e;
    e.folder = (fs::path(dir) / "capture_red_green").string();
    fs::create_directories(e.folder);
    const Shot shot = red_green_shot(45);
    e.photos = {(fs::path(e.folder) / "photo.png").string()};
    e.spheres = {(fs::path(e.folder) / "sphere.png").string()};
    write_image(e.photos[0], photograph(torus, shot));
    write_image(e.spheres[0], photograph(sphere, shot));
    out.push_back(e);
  }
  {
    CaptureExample e;
    e.folder = (fs::path(dir) / "capture_lights").string();
    fs::create_directories(e.folder);
    const char* names[] = {"left", "right", "top", "bottom"};
    int k = 0;
    for (const Shot& shot : four_light_shots(45)) {
      const std::string name = names[k++];
      e.photos.push_back((fs::path(e.folder) / (name + ".png")).string());
      e.spheres.push_back((fs::path(e.folder) / ("sphere-" + name + ".png")).string());
      write_image(e.photos.back(), photograph(torus, shot));
      write_image(e.spheres.back(), photograph(sphere, shot));
      char d[96];
      std::snprintf(d, sizeof d, "%.6f,%.6f,%.6f", shot.lights[0].direction.x, shot.lights[0].direction.y,
                    shot.lights[0].direction.z);
      e.dirs.push_back(d);
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace mock3d::data
