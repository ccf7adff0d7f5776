#include "mock3d/core/image_io.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "image_structure.h"
#include "mock3d/core/error.h"
#include "mock3d/core/utf8.h"

namespace fs = std::filesystem;

namespace mock3d {
namespace {

std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? "unknown error" : s;
}

// An open reader and the proxy it reads from (which must outlive it).
struct OpenInput {
  std::unique_ptr<OIIO::ImageInput> in;
  std::unique_ptr<OIIO::Filesystem::IOMemReader> proxy;
  OIIO::ImageInput* operator->() const { return in.get(); }
  OIIO::ImageInput& operator*() const { return *in; }
};

// The file's extension without its dot, in lower case ("" for none).
std::string extension_of(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  if (!ext.empty()) ext.erase(0, 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

// Checks the file's structure (image_structure.h) and returns the format its signature names
// ("" for none of those checked).
std::string checked_signature(const std::string& path, const ImageLimits& limits, const std::vector<std::uint8_t>* memory) {
  if (memory) {
    const detail::MemorySource src(memory->data(), memory->size());
    detail::check_image_structure(src, path, limits);
    return detail::signature_format(src);
  }
  const detail::FileSource src(path);
  detail::check_image_structure(src, path, limits);
  return detail::signature_format(src);
}

// The reader for a file: the one its signature names, else the one its extension names, and no
// other. Left to itself OpenImageIO tries every reader it has on a file its first choice refuses,
// which would open every one of them (LibRaw, FITS, DPX, ...) to files from elsewhere. Camera raw
// files (.dng, .nef, .cr2) begin as TIFF files do: their extension's raw reader wins. Created from
// a format name or a bare extension, for which OpenImageIO returns that reader as it is (given a
// file name or a proxy, create() checks the bytes with it and, when they do not pass, tries the
// others).
std::unique_ptr<OIIO::ImageInput> reader_for(const std::string& path, const std::string& signature, const std::string& ext) {
  std::string by = signature.empty() ? ext : signature;
  if (signature == "tiff" && !ext.empty()) {
    auto named = OIIO::ImageInput::create(ext);
    if (named && std::string(named->format_name()) == "raw") by = ext;
  }
  auto in = by.empty() ? nullptr : OIIO::ImageInput::create(by);
  if (!in)
    fail(path, "cannot read image: no reader for " + (ext.empty() ? std::string("a file without an extension") : "\"." + ext + "\" files") +
                   " (" + one_line(OIIO::geterror()) + ")");
  return in;
}

// Opens `path`, or with `memory` the file's bytes, which `path` then only names (its extension
// picks the reader where the bytes' signature does not). The structure is checked first.
OpenInput open_input(const std::string& path, const ImageLimits& limits, const std::vector<std::uint8_t>* memory = nullptr) {
  std::error_code ec;
  if (!memory && !fs::exists(path, ec)) fail(path, "no such file");
  if (!memory && fs::is_directory(path, ec)) fail(path, "is a directory, not an image");
  const std::string signature = checked_signature(path, limits, memory);
  const std::string ext = extension_of(path);
  auto in = reader_for(path, signature, ext);
  // OpenImageIO 2.4's PSD reader claims proxy support but opens a file named "memory.psd" in the
  // current folder instead; readers without it would do the same.
  if (memory && (std::string(in->format_name()) == "psd" || !in->supports("ioproxy")))
    fail(path, "OpenImageIO reads " + std::string(in->format_name()) + " images from files only, not from memory");
  OpenInput out;
  if (memory) out.proxy = std::make_unique<OIIO::Filesystem::IOMemReader>(memory->data(), memory->size());
  OIIO::Filesystem::IOProxy* proxy = out.proxy.get();
  // Deliver alpha as the file stores it: without this hint OpenImageIO premultiplies the colour
  // of unassociated-alpha files (PNG, TIFF, TGA) by alpha on read.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  // The reader takes its proxy from the configuration as it opens.
  if (proxy) config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
  // From memory OpenImageIO is given a plain name with the extension only: it refuses some names
  // (with spaces or a colon) even when it reads through the proxy.
  const std::string name = proxy ? "memory." + ext : path;
  OIIO::ImageSpec spec;
  if (!in->open(name, spec, config)) fail(path, "cannot read image: " + one_line(in->geterror()));
  out.in = std::move(in);
  return out;
}

// True when the pixels delivered hold alpha-premultiplied (associated) colour, as OpenEXR always
// does. PSD's merged image comes back straight with the hint, but OpenImageIO 2.4 tags only the
// last subimage's spec as such, so PSD is named here.
bool stores_associated_alpha(OIIO::ImageInput& in) {
  const OIIO::ImageSpec& spec = in.spec();
  if (spec.alpha_channel < 0 || std::string(in.format_name()) == "psd") return false;
  return spec.get_int_attribute("oiio:UnassociatedAlpha", 0) == 0;
}

// Straight <-> premultiplied alpha for the colour channels of an image with alpha last (2 or 4
// channels). Dividing leaves pixels with alpha 0 unchanged; `at_most_one` clamps the quotient to 1
// (an integer file's colour cannot exceed its alpha, except in a malformed one).
void multiply_alpha(Image& image, bool divide, bool at_most_one = false) {
  if (image.channels != 2 && image.channels != 4) return;
  const int alpha = image.channels - 1;
  for (std::size_t p = 0; p < image.pixel_count(); ++p) {
    float* px = &image.pixels[p * std::size_t(image.channels)];
    if (divide && !(px[alpha] > 0.0f)) continue;
    for (int c = 0; c < alpha; ++c) {
      px[c] = divide ? px[c] / px[alpha] : px[c] * px[alpha];
      if (at_most_one) px[c] = std::min(px[c], 1.0f);
    }
  }
}

ImageHeader header_of(const OIIO::ImageInput& in) {
  const OIIO::ImageSpec& spec = in.spec();
  ImageHeader h;
  h.width = spec.width;
  h.height = spec.height;
  h.channels = spec.nchannels;
  h.format = in.format_name();
  h.bits = int(spec.format.size() * 8);
  h.is_float = spec.format.basetype == OIIO::TypeDesc::FLOAT || spec.format.basetype == OIIO::TypeDesc::HALF ||
               spec.format.basetype == OIIO::TypeDesc::DOUBLE;
  h.has_alpha = spec.alpha_channel >= 0 || spec.nchannels == 4 || spec.nchannels == 2;
  h.colour_space = spec.get_string_attribute("oiio:ColorSpace");
  return h;
}

void check_limits(const std::string& path, const ImageHeader& h, const ImageLimits& limits) {
  if (h.width <= 0 || h.height <= 0) fail(path, "image has no pixels (" + std::to_string(h.width) + "x" + std::to_string(h.height) + ")");
  if (h.channels <= 0 || h.channels > limits.max_channels)
    fail(path, std::to_string(h.channels) + " channels; at most " + std::to_string(limits.max_channels) + " are read");
  if (h.width > limits.max_side || h.height > limits.max_side)
    fail(path, std::to_string(h.width) + "x" + std::to_string(h.height) + " exceeds the limit of " +
                   std::to_string(limits.max_side) + " pixels per side; refused before reading (scale it down first)");
  const std::uint64_t n = std::uint64_t(h.width) * std::uint64_t(h.height);
  if (n > limits.max_pixels)
    fail(path, std::to_string(h.width) + "x" + std::to_string(h.height) + " is " + std::to_string(n / 1000000) +
                   " megapixels, over the limit of " + std::to_string(limits.max_pixels / 1000000) +
                   "; refused before reading (scale it down first)");
}

// Integer samples are unsigned (docs/conventions.md: an integer file's range is [0, 1]): OpenImageIO
// reads signed ones (a TIFF's SampleFormat 2) into [-1, 1], which no map of mock3d means.
void check_unsigned_or_float(const OIIO::ImageSpec& spec, const std::string& path) {
  auto is_signed = [](OIIO::TypeDesc t) {
    return t.basetype == OIIO::TypeDesc::INT8 || t.basetype == OIIO::TypeDesc::INT16 || t.basetype == OIIO::TypeDesc::INT32 ||
           t.basetype == OIIO::TypeDesc::INT64;
  };
  bool any = is_signed(spec.format);
  for (const OIIO::TypeDesc& t : spec.channelformats) any = any || is_signed(t);
  if (any)
    fail(path, std::string("signed integer samples (") + spec.format.c_str() +
                   "); mock3d reads unsigned 8-, 16- or 32-bit samples and float ones: save the image in one of those");
}

}  // namespace

ImageHeader probe_image(const std::string& path) {
  ImageLimits any;  // the header is returned for the caller to judge; only the structure is checked
  any.max_side = std::numeric_limits<int>::max();
  any.max_pixels = std::numeric_limits<std::uint64_t>::max();
  auto in = open_input(path, any);
  ImageHeader h = header_of(*in);
  in->close();
  return h;
}

namespace {

// Reads the current subimage of `in` (named `path` in errors) under the options' limits.
Image read_open_input(OIIO::ImageInput& in, const std::string& path, const ReadOptions& options, int subimage = 0) {
  const ImageHeader h = header_of(in);
  check_limits(path, h, options.limits);  // before any allocation of pixels
  check_unsigned_or_float(in.spec(), path);

  Image image;
  image.width = h.width;
  image.height = h.height;
  image.channels = h.channels;
  image.pixels.resize(std::size_t(h.width) * std::size_t(h.height) * std::size_t(h.channels));
  if (!in.read_image(subimage, 0, 0, h.channels, OIIO::TypeDesc::FLOAT, image.pixels.data())) {
    const std::string why = one_line(in.geterror());
    fail(path, "cannot read pixels (truncated or corrupt file?): " + why);
  }
  const bool associated = stores_associated_alpha(in);
  // In memory alpha is straight (docs/conventions.md); data maps stay exactly as stored.
  if (associated && options.role == ImageRole::Colour) multiply_alpha(image, true, !h.is_float);

  if (options.role == ImageRole::Data) {
    image.encoding = Encoding::Data;
  } else {
    std::string cs = h.colour_space;
    std::transform(cs.begin(), cs.end(), cs.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    const bool linear = cs == "linear" || cs == "scene_linear" || cs == "lin_srgb" ||
                        (h.is_float && cs != "srgb");
    image.encoding = linear ? Encoding::Linear : Encoding::SRGB;
  }
  return image;
}

}  // namespace

Image read_image(const std::string& path, const ReadOptions& options) {
  auto in = open_input(path, options.limits);
  Image image = read_open_input(*in, path, options);
  in->close();
  return image;
}

Image read_image_memory(const std::vector<std::uint8_t>& bytes, const std::string& name, const ReadOptions& options,
                        ImageHeader* header) {
  auto in = open_input(name, options.limits, &bytes);
  if (header) *header = header_of(*in);
  Image image = read_open_input(*in, name, options);
  in->close();
  return image;
}

std::vector<ImageLayer> read_image_layers(const std::string& path, const ReadOptions& options, ImageHeader* canvas) {
  auto in = open_input(path, options.limits);
  const ImageHeader merged = header_of(*in);
  check_limits(path, merged, options.limits);
  if (canvas) *canvas = merged;
  std::vector<ImageLayer> layers;
  for (int s = 1; in->seek_subimage(s, 0); ++s) {
    const OIIO::ImageSpec& spec = in->spec();
    if (s > 1024) fail(path, "more than 1024 layers");
    if (spec.width <= 0 || spec.height <= 0) continue;  // group markers and empty layers hold no pixels
    ImageLayer layer;
    layer.name = as_utf8(spec.get_string_attribute("oiio:subimagename"));  // legacy PSD names: Windows-1252
    layer.x = spec.x;
    layer.y = spec.y;
    layer.bits = int(spec.format.size() * 8);
    const std::string where = path + " (layer " + std::to_string(s) + (layer.name.empty() ? "" : " \"" + layer.name + "\"") + ")";
    layer.image = read_open_input(*in, where, options, s);
    layers.push_back(std::move(layer));
  }
  in->close();
  return layers;
}

std::vector<std::uint8_t> encode_png(const Image& image, int bits) {
  if (image.empty()) fail("", "refusing to encode an empty image");
  if (bits != 8 && bits != 16) fail("", "PNG samples are 8 or 16 bits, not " + std::to_string(bits));
  std::vector<unsigned char> bytes;
  OIIO::Filesystem::IOVecOutput proxy(bytes);
  auto out = OIIO::ImageOutput::create("image.png");
  if (!out) fail("", "no PNG writer: " + one_line(OIIO::geterror()));
  OIIO::ImageSpec spec(image.width, image.height, image.channels, bits == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16);
  if (image.channels == 4 || image.channels == 2) {
    spec.alpha_channel = image.channels - 1;
    spec.attribute("oiio:UnassociatedAlpha", 1);
  }
  if (image.encoding == Encoding::Data) spec.erase_attribute("oiio:ColorSpace");
  else spec.attribute("oiio:ColorSpace", image.encoding == Encoding::Linear ? "Linear" : "sRGB");
  spec.attribute("png:compressionLevel", 6);
  std::vector<float> samples = image.pixels;
  for (float& x : samples) x = std::isfinite(x) ? std::clamp(x, 0.0f, 1.0f) : 0.0f;
  out->set_ioproxy(&proxy);
  if (!out->open("image.png", spec) || !out->write_image(OIIO::TypeDesc::FLOAT, samples.data()) || !out->close())
    fail("", "PNG encoding failed: " + one_line(out->geterror()));
  return std::vector<std::uint8_t>(bytes.begin(), bytes.end());
}

namespace {

// The folder `path` goes in exists; returns it.
fs::path existing_folder_of(const std::string& path) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) fail(path, "directory " + dir.string() + " does not exist");
  return dir;
}

}  // namespace

void check_image_target(const std::string& path) {
  existing_folder_of(path);
  std::error_code ec;
  if (fs::is_directory(path, ec)) fail(path, "is a folder; name a file to write");
  if (!OIIO::ImageOutput::create(path)) fail(path, "cannot write this format: " + one_line(OIIO::geterror()) + " (write .png, .tif or .exr)");
}

void write_image(const std::string& path, const Image& image, const WriteOptions& options) {
  if (image.empty()) fail(path, "refusing to write an empty image");
  const fs::path target(path);
  const fs::path dir = existing_folder_of(path);
  std::error_code ec;

  auto out = OIIO::ImageOutput::create(path);
  if (!out) fail(path, "cannot write this format: " + one_line(OIIO::geterror()));
  const std::string fmt = out->format_name();
  const bool is_exr = fmt == "openexr";
  const bool is_8bit_only = fmt == "jpeg" || fmt == "bmp" || fmt == "targa";

  OIIO::TypeDesc type = OIIO::TypeDesc::UINT8;
  switch (options.format) {
    case SampleFormat::Auto:
      if (is_exr) type = OIIO::TypeDesc::HALF;
      else if (image.encoding == Encoding::Data && !is_8bit_only) type = OIIO::TypeDesc::UINT16;
      else type = OIIO::TypeDesc::UINT8;
      break;
    case SampleFormat::U8: type = OIIO::TypeDesc::UINT8; break;
    case SampleFormat::U16: type = OIIO::TypeDesc::UINT16; break;
    case SampleFormat::Half: type = OIIO::TypeDesc::HALF; break;
    case SampleFormat::Float: type = OIIO::TypeDesc::FLOAT; break;
  }
  const bool integer = type == OIIO::TypeDesc::UINT8 || type == OIIO::TypeDesc::UINT16;

  OIIO::ImageSpec spec(image.width, image.height, image.channels, type);
  if (image.channels == 4 || image.channels == 2) {
    spec.alpha_channel = image.channels - 1;
    spec.attribute("oiio:UnassociatedAlpha", 1);  // store straight alpha, do not divide by it
  }
  if (image.encoding == Encoding::Data) {
    spec.erase_attribute("oiio:ColorSpace");  // data maps carry no colour chunk (no gAMA/sRGB)
  } else {
    spec.attribute("oiio:ColorSpace", image.encoding == Encoding::Linear ? "Linear" : "sRGB");
  }
  if (fmt == "png") spec.attribute("png:compressionLevel", 6);

  Image samples_image = image;
  // OpenEXR always stores premultiplied colour (and ignores oiio:UnassociatedAlpha).
  if (is_exr && image.encoding != Encoding::Data) multiply_alpha(samples_image, false);
  std::vector<float>& samples = samples_image.pixels;
  for (float& x : samples) {
    if (!std::isfinite(x)) x = 0.0f;
    if (integer) x = std::clamp(x, 0.0f, 1.0f);
  }

  const fs::path tmp = dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()));
  if (!out->open(tmp.string(), spec)) fail(path, "cannot open for writing: " + one_line(out->geterror()));
  const bool ok = out->write_image(OIIO::TypeDesc::FLOAT, samples.data());
  const std::string write_error = ok ? std::string() : one_line(out->geterror());
  const bool closed = out->close();
  if (!ok || !closed) {
    fs::remove(tmp, ec);
    fail(path, "write failed: " + (ok ? one_line(out->geterror()) : write_error));
  }
  std::error_code renamed;
  fs::rename(tmp, target, renamed);
  if (renamed) {
    fs::remove(tmp, ec);
    fail(path, "cannot replace the file: " + renamed.message());
  }
}

}  // namespace mock3d
