// Fuzz harness: OpenRaster files (openraster.h over zip_archive.h) as `mock3d import-ora` reads
// them: the archive and stack.xml, every layer's PNG placed on the canvas, the layer names planned
// into a scene (layered_import.h), and a stored scene file parsed.
// Property: every layer placed on the canvas has the canvas's size.
#include "fuzz_support.h"
#include "mock3d/core/layered_import.h"
#include "mock3d/core/openraster.h"
#include "mock3d/core/scene_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mock3d;
  fuzz::refusals_only([&] {
    OraReader ora(fuzz::bytes_of(data, size), "fuzz.ora", fuzz::fuzz_image_limits());
    const OraDocument& doc = ora.document();
    if (ora.has_member(kOraSceneMember)) {
      const std::vector<std::uint8_t> text = ora.member(kOraSceneMember, 1u << 20);
      fuzz::refusals_only([&] { parse_scene(std::string(text.begin(), text.end()), "fuzz.ora/scene.json", "."); });
    }
    std::vector<SourceLayerName> names;
    for (const OraLayer& l : doc.layers) {
      names.push_back({l.name, l.group});
      fuzz::refusals_only([&] {
        const Image placed = place_on_canvas(ora.image(l.src), l.x, l.y, doc.width, doc.height);
        if (placed.width != doc.width || placed.height != doc.height) fuzz::finding("a layer placed off the canvas's size");
      });
    }
    const NamingPlan plan = plan_by_names("fuzz.ora", names);
    (void)scene_to_json(scene_from_plan(plan, doc.width, doc.height));
  });
  return 0;
}
