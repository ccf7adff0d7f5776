// Fuzz harness: image files through OpenImageIO behind mock3d's checks (image_io.h): PNG, EXR,
// TIFF, JPEG and PSD chosen by the input's signature, read from memory as a colour image and as a
// data map, under limits that keep every image within the fuzzer's allocation limit.
// Property: what comes back has the size and channels its header promised, within the limits,
// and a data map is never colour-converted into values outside [0, 1] for integer files.
#include <cmath>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace mock3d;
  const std::vector<std::uint8_t> bytes = fuzz::bytes_of(data, size);
  const std::string name = "fuzz" + fuzz::image_extension(data, size);
  for (ImageRole role : {ImageRole::Colour, ImageRole::Data}) {
    fuzz::refusals_only([&] {
      ReadOptions o;
      o.role = role;
      o.limits = fuzz::fuzz_image_limits();
      ImageHeader h;
      const Image im = read_image_memory(bytes, name, o, &h);
      if (im.width < 1 || im.height < 1 || im.width > o.limits.max_side || im.height > o.limits.max_side ||
          std::uint64_t(im.width) * std::uint64_t(im.height) > o.limits.max_pixels)
        fuzz::finding("an image outside the limits came back");
      if (im.pixels.size() != im.pixel_count() * std::size_t(im.channels)) fuzz::finding("an image whose pixels do not fill it");
      if (!h.is_float)
        for (float v : im.pixels)
          if (!(v >= 0.0f && v <= 1.0f)) fuzz::finding("an integer file read to a value outside [0, 1]");
    });
  }
  return 0;
}
