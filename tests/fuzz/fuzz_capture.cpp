// Fuzz harness: photographs as `mock3d capture red-green` takes them (capture.h, foreground.h):
// an image file (by its signature, as fuzz_image.cpp) of at most 96 x 96 pixels, its foreground
// keyed from the border, and the uncalibrated red/green capture.
// Property: the captured shape map has the photo's size and finite values, and its normals are unit.
#include <cmath>

#include "fuzz_support.h"
#include "mock3d/capture/capture.h"
#include "mock3d/capture/foreground.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mock3d;
  fuzz::refusals_only([&] {
    ReadOptions o;
    o.limits = fuzz::fuzz_image_limits();
    o.limits.max_side = 96;
    const Image photo = read_image_memory(fuzz::bytes_of(data, size), "fuzz" + fuzz::image_extension(data, size), o);
    capture::CaptureOptions co;
    (void)capture::find_foreground(photo, co.key, "fuzz photo");
    const capture::Capture c = capture::capture_red_green(photo, co, nullptr, "fuzz photo");
    if (c.shape.width != photo.width || c.shape.height != photo.height) fuzz::finding("a capture of another size than its photo");
    for (float v : c.shape.pixels)
      if (!std::isfinite(v)) fuzz::finding("a captured shape map holds a non-finite value");
    for (std::size_t p = 0; p < c.normal.pixel_count(); ++p) {
      const double x = double(c.normal.pixels[3 * p]), y = double(c.normal.pixels[3 * p + 1]), z = double(c.normal.pixels[3 * p + 2]);
      if (!(std::abs(x * x + y * y + z * z - 1.0) < 1e-3)) fuzz::finding("a captured normal is not of unit length");
    }
  });
  return 0;
}
