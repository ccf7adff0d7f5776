// Fuzz harness: Photoshop documents as `mock3d import-psd` reads them (image_io.h
// read_image_layers through OpenImageIO): the canvas, each layer as a named subimage at its
// offset under the limits, placed on the canvas, the names planned into a scene; and the merged
// image as a scene names it (read_image).
#include "fuzz_support.h"
#include "mock3d/core/layered_import.h"
#include "mock3d/core/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mock3d;
  const std::string path = fuzz::scratch_file(".psd", data, size);
  ReadOptions o;
  o.role = ImageRole::Data;
  o.limits = fuzz::fuzz_image_limits();
  fuzz::refusals_only([&] {
    ImageHeader canvas;
    const std::vector<ImageLayer> layers = read_image_layers(path, o, &canvas);
    std::vector<SourceLayerName> names;
    for (const ImageLayer& l : layers) {
      names.push_back({l.name, ""});
      const Image placed = place_on_canvas(l.image, l.x, l.y, canvas.width, canvas.height);
      if (placed.width != canvas.width || placed.height != canvas.height) fuzz::finding("a layer placed off the canvas's size");
    }
    if (!layers.empty()) (void)scene_to_json(scene_from_plan(plan_by_names("fuzz.psd", names), canvas.width, canvas.height));
  });
  fuzz::refusals_only([&] { (void)read_image(path, o); });
  return 0;
}
