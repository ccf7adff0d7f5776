// Fuzz harness: sketch files (sketch_file.h) and raster line drawings (line_drawing.h, a PNG by its
// signature) as `mock3d sketch` reads them, then the sketch solved at a small size (scaled_sketch,
// at most 40 pixels a side, one thread: the curves are rasterised and every map solved).
// Property: an accepted sketch file written back reads again, and the solved maps are finite.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "fuzz_support.h"
#include "mock3d/modeling/line_drawing.h"
#include "mock3d/modeling/sketch.h"
#include "mock3d/modeling/sketch_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mock3d;
  fuzz::refusals_only([&] {
    modeling::Sketch sketch;
    if (size >= 4 && std::memcmp(data, "\x89PNG", 4) == 0) {
      ReadOptions o;
      o.limits = fuzz::fuzz_image_limits();
      o.limits.max_pixels = 1u << 16;  // tracing is per pixel: 256 x 256 at most
      const Image drawing = read_image_memory(fuzz::bytes_of(data, size), "fuzz.png", o);
      sketch = modeling::sketch_from_line_drawing(modeling::trace_line_drawing(drawing, {}, "fuzz.png"), "fuzz.png");
    } else {
      sketch = modeling::parse_sketch(fuzz::text_of(data, size), "fuzz.json");
      try {
        modeling::parse_sketch(modeling::sketch_to_json(sketch), "written.json");
      } catch (const Error& e) {
        fuzz::finding(std::string("an accepted sketch written back does not read again: ") + e.what());
      }
    }
    const double factor = std::min(1.0, 40.0 / double(std::max(sketch.width, sketch.height)));
    modeling::SketchOptions so;
    so.threads = 1;
    so.max_iterations = 50;
    const modeling::SketchMaps maps = modeling::solve_sketch(modeling::scaled_sketch(sketch, factor), so);
    for (const Image* im : {&maps.shape, &maps.displacement, &maps.colour, &maps.gloss})
      for (float v : im->pixels)
        if (!std::isfinite(v)) fuzz::finding("a solved sketch map holds a non-finite value");
  });
  return 0;
}
