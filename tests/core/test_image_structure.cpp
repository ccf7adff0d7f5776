// The structure checks run before OpenImageIO opens an image (core/src/image_structure.h): files
// whose declared sizes would make Debian's libraries allocate, loop or crash are refused with
// their part and sizes named, before any large allocation. The files are built byte by byte here
// from the formats' specifications (PNG: ISO/IEC 15948; OpenEXR's file layout; Adobe's PSD
// specification through data/psd_file.h), and the inputs the fuzzers found are replayed from
// tests/fuzz/regressions.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cstring>

#include "core_test_util.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/psd_file.h"
#include "support/test_support.h"

namespace mock3d {
namespace {

using test::expect_error;

void put32(std::vector<std::uint8_t>& b, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) b.push_back(std::uint8_t(v >> s));
}

void chunk(std::vector<std::uint8_t>& png, const char* type, const std::vector<std::uint8_t>& data,
           std::optional<std::uint32_t> declared = std::nullopt) {
  put32(png, declared.value_or(std::uint32_t(data.size())));
  std::vector<std::uint8_t> td(type, type + 4);
  td.insert(td.end(), data.begin(), data.end());
  png.insert(png.end(), td.begin(), td.end());
  put32(png, std::uint32_t(crc32(0, td.data(), uInt(td.size()))));
}

// A 2 x 2 8-bit grey PNG, with an optional chunk before its image data.
std::vector<std::uint8_t> grey_png(const std::function<void(std::vector<std::uint8_t>&)>& before_idat = nullptr,
                                   std::uint32_t width = 2, std::uint32_t height = 2) {
  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<std::uint8_t> ihdr;
  put32(ihdr, width);
  put32(ihdr, height);
  ihdr.insert(ihdr.end(), {8, 0, 0, 0, 0});  // 8 bits, grey, deflate, adaptive filters, no interlace
  chunk(png, "IHDR", ihdr);
  if (before_idat) before_idat(png);
  const std::uint8_t rows[6] = {0, 10, 200, 0, 90, 250};  // filter 0, two pixels, per row
  std::vector<std::uint8_t> z(compressBound(6));
  uLongf zn = uLongf(z.size());
  compress(z.data(), &zn, rows, 6);
  z.resize(zn);
  chunk(png, "IDAT", z);
  chunk(png, "IEND", {});
  return png;
}

ReadOptions data_options() {
  ReadOptions o;
  o.role = ImageRole::Data;
  return o;
}

TEST(ImageStructure, AHandBuiltPngReadsAndItsDeclaredSizesAreChecked) {
  const Image ok = read_image_memory(grey_png(), "ok.png", data_options());
  ASSERT_EQ(ok.width, 2);
  EXPECT_NEAR(ok.at(1, 0), 200.0 / 255.0, 1e-6);
  EXPECT_NEAR(ok.at(0, 1), 90.0 / 255.0, 1e-6);
  // A text chunk that declares 512 MiB in a file of a hundred bytes (what the capture fuzzer
  // found: Debian's OpenImageIO allocated and cleared the whole declared size first).
  const auto liar = grey_png([](auto& png) { chunk(png, "tEXt", {'a', 0, 'b'}, 536870932u); });
  const double before = test::peak_rss_mib();
  expect_error([&] { read_image_memory(liar, "liar.png", data_options()); },
               {"liar.png: PNG chunk tEXt at byte 33 declares 536870932 bytes but 41 remain after its header (truncated or corrupt file)"});
  EXPECT_LT(test::peak_rss_mib() - before, 3.0);
  // Cut short inside a chunk; a first chunk that is not IHDR; a header over the limits.
  const std::vector<std::uint8_t> full = grey_png();
  expect_error([&] { read_image_memory({full.begin(), full.begin() + 40}, "cut.png", data_options()); },
               {"cut.png: PNG chunk header at byte 37 needs 4 bytes but 3 remain (truncated or corrupt file)"});
  std::vector<std::uint8_t> no_ihdr = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  chunk(no_ihdr, "gAMA", {0, 0, 0, 1});
  expect_error([&] { read_image_memory(no_ihdr, "odd.png", data_options()); }, {"odd.png: PNG file does not begin with its 13-byte IHDR chunk"});
  ReadOptions small = data_options();
  small.limits.max_side = 1000;
  expect_error([&] { read_image_memory(grey_png(nullptr, 1001, 1), "wide.png", small); },
               {"wide.png: PNG image is 1001x1, over the limit of 1000 pixels per side", "refused before reading"});
}

TEST(ImageStructure, TheSameChecksGuardFilesOnDisk) {
  const std::string path = test::temp_dir() + "/liar.png";
  const auto liar = grey_png([](auto& png) { chunk(png, "zTXt", {'k', 0, 0}, 0x7ffffff0u); });
  write_text_file(path, std::string(liar.begin(), liar.end()));
  expect_error([&] { read_image(path, data_options()); }, {path + ": PNG chunk zTXt at byte 33 declares 2147483632 bytes"});
  expect_error([&] { probe_image(path); }, {path + ": PNG chunk zTXt"});
}

// An OpenEXR header (little-endian): magic, version 2, attributes, terminator; no pixels.
std::vector<std::uint8_t> exr_header(std::int32_t x1, std::int32_t y1, std::int32_t lie_size = -1, bool short_v2f = false) {
  std::vector<std::uint8_t> b = {0x76, 0x2f, 0x31, 0x01, 2, 0, 0, 0};
  auto le32 = [&](std::uint32_t v) {
    for (int s = 0; s < 32; s += 8) b.push_back(std::uint8_t(v >> s));
  };
  auto attr = [&](const char* name, const char* type, const std::vector<std::uint8_t>& value, std::int32_t size) {
    b.insert(b.end(), name, name + std::strlen(name) + 1);
    b.insert(b.end(), type, type + std::strlen(type) + 1);
    le32(std::uint32_t(size));
    b.insert(b.end(), value.begin(), value.end());
  };
  attr("owner", "string", {'m', 'e'}, lie_size >= 0 ? lie_size : 2);
  std::vector<std::uint8_t> box;
  for (std::int32_t v : {0, 0, x1, y1})
    for (int s = 0; s < 32; s += 8) box.push_back(std::uint8_t(std::uint32_t(v) >> s));
  attr("dataWindow", "box2i", box, 16);
  if (short_v2f) attr("screenWindowCenter", "v2f", {}, 0);  // OpenEXR reads 8 bytes for a v2f whatever the size says
  b.push_back(0);
  return b;
}

TEST(ImageStructure, ExrHeadersAreWalkedBeforeOpenExrSizesAnything) {
  expect_error([&] { read_image_memory(exr_header(3, 3, 1 << 30), "big.exr", data_options()); },
               {"big.exr: EXR attribute owner at byte 8 declares 1073741824 bytes but 40 remain (truncated or corrupt file)"});
  ReadOptions o = data_options();
  o.limits.max_side = 4096;
  expect_error([&] { read_image_memory(exr_header(9, 99999), "tall.exr", o); },
               {"tall.exr: EXR data window is 10x100000, over the limit of 4096 pixels per side"});
  // Within the limits but far taller than an offset table the file could hold.
  expect_error([&] { read_image_memory(exr_header(0, 3999), "thin.exr", o); },
               {"thin.exr: EXR data window of 4000 rows needs a longer offset table than the file's"});
  // An attribute of a fixed-size type declaring another size: OpenEXR would read the type's 8 bytes,
  // lose its place and take what follows for an attribute of 1.8 GB (the image fuzzer's input).
  expect_error([&] { read_image_memory(exr_header(3, 3, -1, true), "short.exr", data_options()); },
               {"short.exr: EXR attribute screenWindowCenter at byte 64 of type v2f declares 0 bytes; the type holds 8 (corrupt file)"});
  const auto slow = test::read_bytes(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/image/exr_attribute_size_unlike_its_type.exr");
  expect_error([&] { read_image_memory(slow, "slow.exr", data_options()); }, {"slow.exr: EXR attribute", "the type holds"});
  // Types OpenEXR reads by their own structure, not by their declared size: a channel list runs to
  // its empty name, a preview is its width x height, a string vector its strings' lengths.
  auto header_with = [](const char* name, const char* type, std::vector<std::uint8_t> value, std::int32_t size) {
    std::vector<std::uint8_t> b = exr_header(3, 3);
    b.pop_back();  // the terminator
    b.insert(b.end(), name, name + std::strlen(name) + 1);
    b.insert(b.end(), type, type + std::strlen(type) + 1);
    for (int s = 0; s < 32; s += 8) b.push_back(std::uint8_t(std::uint32_t(size) >> s));
    b.insert(b.end(), value.begin(), value.end());
    b.push_back(0);
    return b;
  };
  const std::vector<std::uint8_t> channel_r = {'R', 0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};  // half, 1x1
  std::vector<std::uint8_t> chlist = channel_r;
  chlist.push_back(0);
  std::vector<std::uint8_t> padded = chlist;
  padded.insert(padded.end(), {0, 0});
  std::vector<std::uint8_t> bad_type = chlist;
  bad_type[2] = 7;
  const std::vector<std::uint8_t> preview = {200, 0, 0, 0, 100, 0, 0, 0};  // 200x100 and no pixels
  const std::vector<std::uint8_t> strings = {3, 0, 0, 0, 'a', 'b', 'c', 0xff, 0xff, 0xff, 0x7f};
  const std::vector<std::pair<std::vector<std::uint8_t>, std::string>> cases = {
      {header_with("channels", "chlist", chlist, 17), "channels, channel R at byte 98 needs 4 bytes but 3 remain"},
      {header_with("channels", "chlist", padded, 21), "channels at byte 64 of type chlist declares 21 bytes; its channels end 2 bytes before them"},
      {header_with("channels", "chlist", bad_type, 19), "channel R has pixel type 7 and sampling 1x1"},
      {header_with("preview", "preview", preview, 8), "preview at byte 64 of type preview declares 8 bytes; a 200x100 preview takes 80008"},
      {header_with("tags", "stringvector", strings, 11), "tags at byte 64 of type stringvector declares 11 bytes; one of its strings declares 2147483647 of the 0 left"},
      {header_with("weights", "floatvector", {0, 0, 0, 0, 0, 0}, 6), "a float vector holds whole 4-byte floats"}};
  for (const auto& [bytes, why] : cases) expect_error([&] { read_image_memory(bytes, "x.exr", data_options()); }, {"x.exr: EXR attribute ", why});
  // What fills its size exactly still opens (and then fails for its missing pixels, past the walk).
  for (const auto& ok : {header_with("channels", "chlist", chlist, 19), header_with("tags", "stringvector", {3, 0, 0, 0, 'a', 'b', 'c'}, 7)})
    try {
      read_image_memory(ok, "ok.exr", data_options());
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).find("EXR attribute"), std::string::npos) << e.what();
    }
  // The fuzzer's input: a channel list whose channels (one sampled 0x1) ran past its 73 declared
  // bytes, after which OpenEXR read a 1.6 GB attribute size (3.6 s under the sanitizers).
  const auto lost = test::read_bytes(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/image/exr_channel_list_unlike_its_size.exr");
  expect_error([&] { read_image_memory(lost, "lost.exr", data_options()); }, {"lost.exr: EXR attribute channels at byte 46: channel G has pixel type 1 and sampling 0x1"});
  // The fuzzer's input: a data window of 2^31 rows.
  const auto found = test::read_bytes(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/image/exr_data_window_allocation.exr");
  expect_error([&] { read_image_memory(found, "found.exr", data_options()); }, {"found.exr: EXR"});
}

std::vector<std::uint8_t> small_psd() {
  std::vector<float> merged(6 * 4 * 4, 0.5f), layer(3 * 2 * 4, 0.25f);
  const std::string path = test::temp_dir() + "/small.psd";
  data::write_psd(path, 6, 4, {{"ball.shape", 1, 1, 3, 2, layer}}, merged);
  return test::read_bytes(path);
}

// The offset of the first layer record's channel entries (past its rectangle and channel count).
std::size_t first_channel_entry(const std::vector<std::uint8_t>& psd) {
  auto be32 = [&](std::size_t at) { return std::size_t(psd[at]) << 24 | std::size_t(psd[at + 1]) << 16 | std::size_t(psd[at + 2]) << 8 | psd[at + 3]; };
  std::size_t at = 26;
  at += 4 + be32(at);  // colour mode data
  at += 4 + be32(at);  // image resources
  return at + 4 + 4 + 2 + 16 + 2;  // section and layer info lengths, the count, the rectangle, the channel count
}

// OpenImageIO 2.4 reads PSD from files only (its PSD reader takes no memory proxy), so these go
// through files, as `import-psd` and a scene's images do.
Image read_psd_bytes(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  const std::string path = test::temp_dir() + "/" + name;
  test::write_bytes(path, bytes);
  return read_image(path, data_options());
}

TEST(ImageStructure, PsdLayerRecordsNeedTheirColourChannelsOnceAndDataThatFits) {
  const std::vector<std::uint8_t> ok = small_psd();
  EXPECT_EQ(read_psd_bytes(ok, "ok.psd").width, 6);
  // From memory the reader would open a file named memory.psd in the current folder instead.
  expect_error([&] { read_image_memory(ok, "layer.psd", data_options()); },
               {"layer.psd: OpenImageIO reads psd images from files only, not from memory"});
  const std::size_t entry = first_channel_entry(ok);  // ids -1, 0, 1, 2 at entry + 6k
  std::vector<std::uint8_t> twice = ok;
  twice[entry + 12 + 1] = 0;  // green (1) becomes red (0)
  expect_error([&] { read_psd_bytes(twice, "twice.psd"); }, {"twice.psd: PSD layer record 0: channel 0 twice"});
  std::vector<std::uint8_t> odd = ok;
  odd[entry + 12 + 1] = 7;
  expect_error([&] { read_psd_bytes(odd, "odd.psd"); }, {"odd.psd: PSD layer record 0: channel id 7 for its colour mode"});
  std::vector<std::uint8_t> long_channel = ok;
  long_channel[entry + 2] = 0x10;  // alpha's length: 2^28 + 8 bytes
  expect_error([&] { read_psd_bytes(long_channel, "long.psd"); }, {"long.psd: PSD layer 0 channel -1 data", "remain"});
  const std::vector<std::uint8_t> cut(ok.begin(), ok.end() - 10);
  expect_error([&] { read_psd_bytes(cut, "cut.psd"); }, {"cut.psd: PSD image data: raw data of", "needed (truncated or corrupt file)"});
  const auto found = test::read_bytes(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/psd/psd_declared_sizes_allocation.psd");
  expect_error([&] { read_psd_bytes(found, "found.psd"); }, {"found.psd: PSD"});
  // The merged image's channels are the header's: an RGB header of 1 channel crashed OpenImageIO's
  // PSD reader (SEGV in read_channel_row, the psd fuzzer's input).
  std::vector<std::uint8_t> one = ok;
  one[12] = 0;
  one[13] = 1;
  expect_error([&] { read_psd_bytes(one, "one.psd"); }, {"one.psd: PSD header: 1 channel for a colour mode of 3 (corrupt file)"});
  const auto crash = test::read_bytes(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/psd/psd_rgb_header_of_one_channel.psd");
  expect_error([&] { read_psd_bytes(crash, "crash.psd"); }, {"crash.psd: PSD header: 1 channel for a colour mode of 3"});
  // A negative layer count gives the merged image an alpha channel, which OpenImageIO then reads:
  // an RGB header of 3 channels with it crashed the reader too (the psd fuzzer's second input).
  const auto alpha = test::read_bytes(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/psd/psd_merged_alpha_without_its_channel.psd");
  expect_error([&] { read_psd_bytes(alpha, "alpha.psd"); },
               {"alpha.psd: PSD header: 3 channels, but its negative layer count gives the merged image an alpha channel: 4 or more needed"});
  // Bitmap mode is 1 bit a sample: a bitmap header of depth 8 crashed the reader (a null pointer in
  // bitmap_to_rgb, the psd fuzzer's third input), and 1 bit is bitmap mode's alone.
  const auto bitmap = test::read_bytes(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/psd/psd_bitmap_mode_of_8_bits.psd");
  expect_error([&] { read_psd_bytes(bitmap, "bitmap.psd"); }, {"bitmap.psd: PSD header: bitmap mode at depth 8 (bitmap images are 1 bit a sample"});
  std::vector<std::uint8_t> one_bit = ok;
  one_bit[22] = 0;
  one_bit[23] = 1;  // depth 1, RGB mode
  expect_error([&] { read_psd_bytes(one_bit, "one_bit.psd"); }, {"one_bit.psd: PSD header: colour mode 3 at depth 1"});
  std::vector<std::uint8_t> positive = alpha;
  positive[0x2a] = 0;  // the same file with a layer count of +3 gets past the walk
  positive[0x2b] = 3;
  try {
    read_psd_bytes(positive, "positive.psd");
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).find("alpha channel"), std::string::npos) << e.what();
  }
}

TEST(ImageStructure, PremultipliedColourOverItsAlphaReadsAtMostOne) {
  // Found by the image fuzzer: a TIFF with associated alpha whose colour exceeds its alpha (a
  // malformed file) was divided into values over 1, outside what an integer file can mean.
  const auto found = test::read_bytes(std::string(MOCK3D_SOURCE_DIR) + "/tests/fuzz/regressions/image/tiff_premultiplied_colour_over_alpha.tif");
  ReadOptions colour;
  const Image im = read_image_memory(found, "found.tif", colour);
  ASSERT_EQ(im.channels, 4);
  float hi = 0;
  for (float v : im.pixels) hi = std::max(hi, v);
  EXPECT_LE(hi, 1.0f);
  EXPECT_GT(hi, 0.5f);
}

}  // namespace
}  // namespace mock3d
