// Fuzz harness: SVG drawings (svg_document.h, svg_path.h) as `mock3d sketch drawing.svg` reads
// them: the document, its elements turned into a sketch, the curves flattened. An input that does
// not start with '<' is taken as path data alone (the d attribute), parsed, flattened and written
// back.
// Property: written-back path data parses again to as many subpaths; flattening yields finite points.
#include <cmath>

#include "fuzz_support.h"
#include "mock3d/modeling/sketch_file.h"
#include "mock3d/modeling/svg_document.h"
#include "mock3d/modeling/svg_path.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mock3d;
  const std::string text = fuzz::text_of(data, size);
  fuzz::refusals_only([&] {
    if (!text.empty() && text[0] == '<') {
      const modeling::SvgDocument doc = modeling::parse_svg_document(text, "fuzz.svg");
      const modeling::Sketch sketch = modeling::sketch_from_svg(doc, "fuzz.svg");
      (void)modeling::sketch_to_json(sketch);
      return;
    }
    const modeling::Path path = modeling::parse_svg_path(text, "d");
    modeling::Path again;
    try {
      again = modeling::parse_svg_path(modeling::to_svg_path_data(path), "written d");
    } catch (const Error& e) {
      fuzz::finding(std::string("path data written back does not parse: ") + e.what());
    }
    if (again.subpaths.size() != path.subpaths.size()) fuzz::finding("path data written back has another number of subpaths");
    for (const modeling::Polyline& line : modeling::flatten_path(path, 0.05))
      for (const auto& p : line.points)
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) fuzz::finding("a flattened path has a non-finite point");
  });
  return 0;
}
