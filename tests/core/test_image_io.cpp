// Image files through image_io: round trips per format with the tolerance each format allows,
// colour metadata (data maps untagged, colour images tagged sRGB), PSD reads, and bad input:
// missing, directory, zero-byte, truncated and oversized files, and writes that fail.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "core/core_test_util.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/text_file.h"
#include "support/test_support.h"

namespace fs = std::filesystem;

namespace mock3d {
namespace {

// Small checks are plain functions grouped into one test each: every test runs in a process of
// its own, and starting one costs more than these checks.

using test::expect_error;

// Every sample distinct and spread over [0, 1]: exposes channel swaps and row flips.
Image pattern(int w, int h, int channels, Encoding encoding) {
  Image im(w, h, channels, 0.0f, encoding);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      for (int c = 0; c < channels; ++c) {
        const double x = 0.137 * u + 0.291 * v + 0.419 * c;
        im.at(u, v, c) = float(x - std::floor(x));
      }
  return im;
}

// Smooth (JPEG-friendly) colour: slow ramps in each channel.
Image smooth(int w, int h) {
  Image im(w, h, 3, 0.0f, Encoding::SRGB);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      im.at(u, v, 0) = 0.1f + 0.8f * float(u) / float(w - 1);
      im.at(u, v, 1) = 0.2f + 0.6f * float(v) / float(h - 1);
      im.at(u, v, 2) = 0.5f + 0.3f * std::sin(float(u + v) * 0.05f);
    }
  return im;
}

// Writes `im` as dir/name and reads it back.
Image round_trip(const Image& im, const std::string& dir, const std::string& name, SampleFormat format,
                 ImageRole role) {
  const std::string path = dir + "/" + name;
  write_image(path, im, {format});
  return read_image(path, {role, {}});
}

void expect_close(const Image& got, const Image& want, double tolerance) {
  ASSERT_EQ(got.width, want.width);
  ASSERT_EQ(got.height, want.height);
  ASSERT_EQ(got.channels, want.channels);
  std::string where;
  EXPECT_LE(test::max_abs_diff(got, want, &where), tolerance) << where;
}

void png8_bit_round_trip_within_half_a_step() {
  const std::string dir = test::temp_dir();
  const Image im = pattern(17, 11, 4, Encoding::SRGB);
  const Image back = round_trip(im, dir, "a.png", SampleFormat::U8, ImageRole::Colour);
  expect_close(back, im, 0.5 / 255 + 1e-6);
  EXPECT_EQ(back.encoding, Encoding::SRGB);
  EXPECT_EQ(probe_image(dir + "/a.png").bits, 8);
}

void png16_bit_round_trip_within_half_a_step() {
  const Image im = pattern(13, 7, 3, Encoding::Data);
  const std::string path = test::temp_dir() + "/d.png";
  write_image(path, im);  // Auto: data maps go to 16 bits
  EXPECT_EQ(probe_image(path).bits, 16);
  const Image back = read_image(path, {ImageRole::Data, {}});
  expect_close(back, im, 0.5 / 65535 + 1e-7);
  EXPECT_EQ(back.encoding, Encoding::Data);
}

TEST(ImageIo, PngRoundTripsWithinHalfAStep) {
  {
    SCOPED_TRACE("png8_bit_round_trip_within_half_a_step");
    png8_bit_round_trip_within_half_a_step();
  }
  {
    SCOPED_TRACE("png16_bit_round_trip_within_half_a_step");
    png16_bit_round_trip_within_half_a_step();
  }
}

TEST(ImageIo, TiffRoundTrips8BitColour16BitDataAndFloat) {
  const std::string dir = test::temp_dir();
  const Image colour = pattern(9, 5, 4, Encoding::SRGB);
  expect_close(round_trip(colour, dir, "c.tif", SampleFormat::Auto, ImageRole::Colour), colour, 0.5 / 255 + 1e-6);
  const Image data = pattern(9, 5, 3, Encoding::Data);
  expect_close(round_trip(data, dir, "d.tif", SampleFormat::Auto, ImageRole::Data), data, 0.5 / 65535 + 1e-7);
  Image wide = pattern(9, 5, 1, Encoding::Data);
  wide.at(3, 2) = -2.5f;  // float TIFF keeps values outside [0, 1]
  wide.at(4, 2) = 7.25f;
  expect_close(round_trip(wide, dir, "f.tif", SampleFormat::Float, ImageRole::Data), wide, 0.0);
}

TEST(ImageIo, ExrFloatIsExactAndHalfWithinItsPrecision) {
  const std::string dir = test::temp_dir();
  Image im = pattern(10, 6, 4, Encoding::Data);
  im.at(1, 1, 0) = -3.0f;
  im.at(2, 1, 1) = 1e3f;
  expect_close(round_trip(im, dir, "f.exr", SampleFormat::Float, ImageRole::Data), im, 0.0);
  // Half: 11 significant bits, so a relative error of 2^-11; values here are at most 1000.
  const Image half = round_trip(im, dir, "h.exr", SampleFormat::Auto, ImageRole::Data);
  ASSERT_EQ(half.pixels.size(), im.pixels.size());
  for (std::size_t i = 0; i < im.pixels.size(); ++i)
    ASSERT_NEAR(half.pixels[i], im.pixels[i], std::fabs(double(im.pixels[i])) * std::ldexp(1.0, -11) + 1e-7)
        << "sample " << i;
}

void exr_colour_reads_as_linear_light() {
  const std::string dir = test::temp_dir();
  const Image im = pattern(4, 4, 3, Encoding::Linear);
  const Image back = round_trip(im, dir, "c.exr", SampleFormat::Half, ImageRole::Colour);
  EXPECT_EQ(back.encoding, Encoding::Linear);
}

TEST(ImageIo, JpegIsLossyButClose) {
  const std::string dir = test::temp_dir();
  const Image im = smooth(64, 48);
  const Image back = round_trip(im, dir, "c.jpg", SampleFormat::Auto, ImageRole::Colour);
  ASSERT_EQ(back.channels, 3);
  // Smooth content at OpenImageIO's default quality: every sample within 6/255, mean within 1.5/255.
  std::string where;
  EXPECT_LE(test::max_abs_diff(back, im, &where), 6.0 / 255) << where;
  EXPECT_LE(test::mean_abs_diff(back, im), 1.5 / 255);
  EXPECT_EQ(back.encoding, Encoding::SRGB);
}

void data_maps_carry_no_colour_chunk_and_colour_images_are_tagged_srgb() {
  const std::string dir = test::temp_dir();
  write_image(dir + "/data.png", pattern(8, 8, 4, Encoding::Data));
  write_image(dir + "/colour.png", pattern(8, 8, 4, Encoding::SRGB));
  const auto data_chunks = test::png_chunk_types(test::read_bytes(dir + "/data.png"));
  const auto colour_chunks = test::png_chunk_types(test::read_bytes(dir + "/colour.png"));
  ASSERT_FALSE(data_chunks.empty());
  ASSERT_FALSE(colour_chunks.empty());
  for (const char* c : {"sRGB", "gAMA", "iCCP", "cHRM"})
    EXPECT_EQ(std::count(data_chunks.begin(), data_chunks.end(), c), 0) << "data map has a " << c << " chunk";
  EXPECT_EQ(std::count(colour_chunks.begin(), colour_chunks.end(), "sRGB"), 1) << "colour image is not tagged sRGB";
}

void linear_colour_png_is_read_back_as_linear() {
  const std::string path = test::temp_dir() + "/lin.png";
  write_image(path, pattern(4, 4, 3, Encoding::Linear));
  EXPECT_EQ(read_image(path).encoding, Encoding::Linear);
  EXPECT_EQ(read_image(path, {ImageRole::Data, {}}).encoding, Encoding::Data);  // data is never colour-managed
}

TEST(ImageIo, ColourMetadata) {
  {
    SCOPED_TRACE("data_maps_carry_no_colour_chunk_and_colour_images_are_tagged_srgb");
    data_maps_carry_no_colour_chunk_and_colour_images_are_tagged_srgb();
  }
  {
    SCOPED_TRACE("linear_colour_png_is_read_back_as_linear");
    linear_colour_png_is_read_back_as_linear();
  }
  {
    SCOPED_TRACE("exr_colour_reads_as_linear_light");
    exr_colour_reads_as_linear_light();
  }
}

TEST(ImageIo, ReadsTheMergedImageOfAMinimalPsd) {
  const Image im = pattern(7, 5, 3, Encoding::SRGB);
  const std::string path = test::temp_dir() + "/art.psd";
  test::write_bytes(path, test::minimal_psd(im));
  const ImageHeader h = probe_image(path);
  EXPECT_EQ(h.format, "psd");
  const Image back = read_image(path);
  expect_close(back, im, 0.5 / 255 + 1e-6);
}

TEST(ImageIo, ReadsTheStraightMergedImageOfAPsdWithTransparency) {
  Image im = pattern(6, 4, 4, Encoding::SRGB);
  for (std::size_t p = 0; p < im.pixel_count(); ++p) im.pixels[p * 4 + 3] = 0.25f + 0.75f * float(p % 4) / 3.0f;
  const std::string path = test::temp_dir() + "/layered.psd";
  test::write_bytes(path, test::minimal_psd(im));
  const Image back = read_image(path);
  ASSERT_EQ(back.channels, 4);
  for (int v = 0; v < im.height; ++v)
    for (int u = 0; u < im.width; ++u) {
      const float a = im.at(u, v, 3);
      ASSERT_NEAR(back.at(u, v, 3), a, 0.5 / 255 + 1e-6) << "pixel (" << u << ", " << v << ")";
      for (int c = 0; c < 3; ++c)  // un-matting divides the 8-bit rounding by alpha
        ASSERT_NEAR(back.at(u, v, c), im.at(u, v, c), 1.5 / 255 / double(a))
            << "pixel (" << u << ", " << v << ") channel " << c;
    }
}

// Colour above alpha is where premultiplication shows: straight 0.8 at alpha 0.25 would be
// clamped (divided on write) or scaled to 0.2 (multiplied on read).
Image straight_rgba(Encoding encoding) {
  Image im(2, 1, 4, 0.0f, encoding);
  const float px[8] = {0.8f, 0.4f, 0.2f, 0.25f, 0.6f, 0.9f, 0.3f, 0.0f};
  std::copy(px, px + 8, im.pixels.begin());
  return im;
}

// What the file stores, read with OpenImageIO told not to touch alpha.
Image stored_samples(const std::string& path) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  EXPECT_TRUE(in) << path;
  Image im(in->spec().width, in->spec().height, in->spec().nchannels);
  in->read_image(0, 0, 0, im.channels, OIIO::TypeDesc::FLOAT, im.pixels.data());
  return im;
}

TEST(ImageIo, AlphaIsStraightInMemoryAndInPngAndTiffFiles) {
  const std::string dir = test::temp_dir();
  for (const char* name : {"a.png", "a.tif"})
    for (Encoding e : {Encoding::SRGB, Encoding::Data}) {
      SCOPED_TRACE(name);
      const Image im = straight_rgba(e);
      const std::string path = dir + "/" + name;
      write_image(path, im, {SampleFormat::U16});
      expect_close(stored_samples(path), im, 0.5 / 65535 + 1e-7);
      expect_close(read_image(path, {e == Encoding::Data ? ImageRole::Data : ImageRole::Colour, {}}), im,
                   0.5 / 65535 + 1e-7);
    }
}

TEST(ImageIo, ExrStoresColourPremultipliedAndDataAsIs) {
  const std::string dir = test::temp_dir();
  const Image colour = straight_rgba(Encoding::Linear);
  write_image(dir + "/c.exr", colour, {SampleFormat::Float});
  const Image stored = stored_samples(dir + "/c.exr");
  EXPECT_FLOAT_EQ(stored.at(0, 0, 0), 0.8f * 0.25f);
  EXPECT_FLOAT_EQ(stored.at(0, 0, 3), 0.25f);
  const Image back = read_image(dir + "/c.exr");
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(back.at(0, 0, c), colour.at(0, 0, c), 1e-7) << "channel " << c;
  // Premultiplied storage keeps no colour where alpha is 0: it comes back black, not NaN.
  for (int c = 0; c < 4; ++c) EXPECT_EQ(back.at(1, 0, c), 0.0f) << "channel " << c;

  const Image data = straight_rgba(Encoding::Data);
  write_image(dir + "/d.exr", data, {SampleFormat::Float});
  expect_close(stored_samples(dir + "/d.exr"), data, 0.0);
  expect_close(read_image(dir + "/d.exr", {ImageRole::Data, {}}), data, 0.0);
}

void missing_file_is_named() {
  const std::string path = test::temp_dir() + "/nothing.png";
  expect_error([&] { read_image(path); }, {path, "no such file"});
  expect_error([&] { probe_image(path); }, {path, "no such file"});
}

void directory_is_refused() {
  const std::string dir = test::temp_dir() + "/a.png";
  fs::create_directories(dir);
  expect_error([&] { read_image(dir); }, {dir, "directory"});
}

void zero_byte_file_is_refused() {
  const std::string path = test::temp_dir() + "/empty.png";
  test::write_bytes(path, {});
  expect_error([&] { read_image(path); }, {path});
}

// A 2x1 grey TIFF of 8-bit samples 128 and 255, SampleFormat 1 (unsigned) or 2 (signed), built by
// hand from the TIFF 6.0 layout: header, one IFD of ten entries, then the strip.
std::vector<std::uint8_t> grey_tiff(int sample_format) {
  std::vector<std::uint8_t> b = {'I', 'I', 42, 0, 8, 0, 0, 0};
  auto le = [&](std::uint32_t v, int bytes) {
    for (int k = 0; k < bytes; ++k) b.push_back(std::uint8_t(v >> (8 * k)));
  };
  const std::uint32_t strip = 8 + 2 + 10 * 12 + 4;
  const std::pair<int, std::uint32_t> entries[] = {{256, 2}, {257, 1}, {258, 8}, {259, 1}, {262, 1},
                                                   {273, strip}, {277, 1}, {278, 1}, {279, 2}, {339, std::uint32_t(sample_format)}};
  le(10, 2);
  for (const auto& [tag, value] : entries) {
    le(std::uint32_t(tag), 2);
    le(tag == 273 || tag == 279 ? 4 : 3, 2);  // LONG for the strip's offset and size, SHORT else
    le(1, 4);
    le(value, 4);
  }
  le(0, 4);  // no next IFD
  b.push_back(128);
  b.push_back(255);
  return b;
}

// Found by the image fuzzer: a TIFF of signed samples read into [-1, 1].
TEST(ImageIo, SignedIntegerSamplesAreRefused) {
  ReadOptions data;
  data.role = ImageRole::Data;
  const Image grey = read_image_memory(grey_tiff(1), "unsigned.tif", data);
  ASSERT_EQ(grey.width, 2);
  EXPECT_FLOAT_EQ(grey.at(0, 0), 128.0f / 255.0f);
  EXPECT_FLOAT_EQ(grey.at(1, 0), 1.0f);
  expect_error([&] { read_image_memory(grey_tiff(2), "signed.tif", data); },
               {"signed.tif: signed integer samples (int8); mock3d reads unsigned 8-, 16- or 32-bit samples and float ones"});
  const std::string path = test::temp_dir() + "/signed.tif";
  const std::vector<std::uint8_t> bytes = grey_tiff(2);
  write_text_file(path, std::string(bytes.begin(), bytes.end()));
  expect_error([&] { read_image(path); }, {path + ": signed integer samples (int8)"});
  const auto found = test::read_bytes(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/image/tiff_signed_samples.tif");
  expect_error([&] { read_image_memory(found, "found.tif", data); }, {"found.tif: signed integer samples"});
}

TEST(ImageIo, UnreadableFilesAreNamed) {
  {
    SCOPED_TRACE("missing_file_is_named");
    missing_file_is_named();
  }
  {
    SCOPED_TRACE("directory_is_refused");
    directory_is_refused();
  }
  {
    SCOPED_TRACE("zero_byte_file_is_refused");
    zero_byte_file_is_refused();
  }
}

TEST(ImageIo, TruncatedPngIsRefused) {
  const std::string path = test::temp_dir() + "/cut.png";
  write_image(path, pattern(64, 64, 4, Encoding::Data));
  std::vector<std::uint8_t> bytes = test::read_bytes(path);
  ASSERT_GT(bytes.size(), 200u);
  bytes.resize(bytes.size() / 2);
  test::write_bytes(path, bytes);
  expect_error([&] { read_image(path, {ImageRole::Data, {}}); }, {path, "truncated or corrupt"});
}

TEST(ImageIo, HugePngHeaderIsRefusedBeforeAllocation) {
  // 65535 x 65535 x 3 x 16 bits would be 24 GiB of file samples and 48 GiB as floats.
  const std::string path = test::temp_dir() + "/huge.png";
  test::write_bytes(path, test::png_with_header(65535, 65535, 16, 2));
  const ImageHeader h = probe_image(path);  // the header itself reads fine
  EXPECT_EQ(h.width, 65535);
  EXPECT_EQ(h.bits, 16);
  expect_error([&] { read_image(path, {ImageRole::Data, {}}); }, {path, "65535x65535", "refused before reading"});
  // This test runs in a process of its own (gtest_discover_tests), so the peak is this test's.
  EXPECT_LT(test::peak_rss_mib(), 200.0);
}

TEST(ImageIo, TooManyPixelsWithinTheSideLimitIsRefusedToo) {
  const std::string path = test::temp_dir() + "/big.png";
  test::write_bytes(path, test::png_with_header(20000, 20000, 16, 6));  // 400 megapixels
  ImageLimits limits;
  ASSERT_LE(20000, limits.max_side);
  expect_error([&] { read_image(path, {ImageRole::Data, limits}); }, {path, "megapixels", "refused before reading"});
  EXPECT_LT(test::peak_rss_mib(), 200.0);
}

TEST(ImageIo, LimitsAreTheCallersToSet) {
  const std::string path = test::temp_dir() + "/small.png";
  write_image(path, pattern(40, 30, 3, Encoding::Data));
  ImageLimits tight;
  tight.max_side = 32;
  expect_error([&] { read_image(path, {ImageRole::Data, tight}); }, {path, "40x30"});
  tight.max_side = 64;
  EXPECT_NO_THROW(read_image(path, {ImageRole::Data, tight}));
}

// A write that fails must leave an existing file as it was, and no temporary file behind.
class FailedWrite : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = test::temp_dir();
    before = pattern(5, 5, 3, Encoding::SRGB);
  }
  void expect_untouched(const std::string& path, const std::vector<std::string>& files_before) {
    EXPECT_EQ(test::list_dir(fs::path(path).parent_path().string()), files_before)
        << "files changed (temporary left behind?)";
    const Image now = read_image(path);
    EXPECT_EQ(test::max_abs_diff(now, before), 0.0) << "the existing file changed";
  }
  std::string dir;
  Image before;
};

TEST_F(FailedWrite, UnsupportedExtensionKeepsTheExistingFile) {
  // The existing file has a name OpenImageIO cannot write; it still reads (by content).
  const std::string path = dir + "/keep.unknownext";
  write_image(dir + "/keep.png", before);
  fs::rename(dir + "/keep.png", path);
  const auto files = test::list_dir(dir);
  const auto bytes = test::read_bytes(path);
  expect_error([&] { write_image(path, pattern(6, 6, 3, Encoding::SRGB)); }, {path, "cannot write this format"});
  EXPECT_EQ(test::list_dir(dir), files);
  EXPECT_EQ(test::read_bytes(path), bytes) << "the existing file changed";
}

TEST_F(FailedWrite, TargetThatIsADirectoryLeavesNoTemporary) {
  // The temporary is written completely, then the rename fails: it must be removed.
  const std::string path = dir + "/out.png";
  fs::create_directories(path);
  fs::create_directories(dir + "/other");
  const auto files = test::list_dir(dir);
  expect_error([&] { write_image(path, before); }, {path, "cannot replace"});
  EXPECT_EQ(test::list_dir(dir), files);
  EXPECT_TRUE(fs::is_directory(path));
}

TEST_F(FailedWrite, ReadOnlyDirectoryKeepsTheExistingFile) {
  const std::string ro = dir + "/ro";
  fs::create_directories(ro);
  const std::string path = ro + "/keep.png";
  write_image(path, before);
  ::chmod(ro.c_str(), 0555);
  if (::access(ro.c_str(), W_OK) == 0) {
    ::chmod(ro.c_str(), 0755);
    GTEST_SKIP() << "running as a user who may write into read-only folders (root); "
                    "FailedWrite.ReadOnlySystemFolder covers the same path";
  }
  const auto files = test::list_dir(ro);
  expect_error([&] { write_image(path, pattern(5, 5, 3, Encoding::SRGB)); }, {path});
  ::chmod(ro.c_str(), 0755);
  expect_untouched(path, files);
}

TEST_F(FailedWrite, ReadOnlySystemFolder) {
  // /proc refuses new files even for root.
  if (!fs::is_directory("/proc")) GTEST_SKIP() << "no /proc on this system";
  expect_error([&] { write_image("/proc/mock3d-test.png", before); },
               {"/proc/mock3d-test.png", "cannot open for writing"});
  EXPECT_FALSE(fs::exists("/proc/mock3d-test.png"));
}

TEST_F(FailedWrite, MissingDirectoryIsNamed) {
  const std::string path = dir + "/no/such/dir/out.png";
  expect_error([&] { write_image(path, before); }, {path, "does not exist"});
}

TEST_F(FailedWrite, SuccessfulWriteReplacesTheFileAndLeavesOnlyIt) {
  const std::string path = dir + "/out.png";
  write_image(path, before);
  const Image after = pattern(6, 6, 3, Encoding::SRGB);
  write_image(path, after);
  EXPECT_EQ(test::list_dir(dir), std::vector<std::string>{"out.png"});
  EXPECT_EQ(read_image(path).width, 6);
}

void non_finite_samples_are_written_as_zero() {
  const std::string dir = test::temp_dir();
  Image im(3, 1, 1, 0.5f, Encoding::Data);
  im.at(0, 0) = std::nanf("");
  im.at(1, 0) = INFINITY;
  const Image back = round_trip(im, dir, "nan.exr", SampleFormat::Float, ImageRole::Data);
  EXPECT_EQ(back.at(0, 0), 0.0f);
  EXPECT_EQ(back.at(1, 0), 0.0f);
  EXPECT_EQ(back.at(2, 0), 0.5f);
}

void empty_image_is_not_written() {
  const std::string path = test::temp_dir() + "/e.png";
  expect_error([&] { write_image(path, Image()); }, {path, "empty"});
  EXPECT_FALSE(fs::exists(path));
}

TEST(ImageIo, NonFiniteAndEmptyWrites) {
  {
    SCOPED_TRACE("non_finite_samples_are_written_as_zero");
    non_finite_samples_are_written_as_zero();
  }
  {
    SCOPED_TRACE("empty_image_is_not_written");
    empty_image_is_not_written();
  }
}

}  // namespace
}  // namespace mock3d
