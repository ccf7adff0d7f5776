// The structure checks of image_structure.h: PNG chunks, EXR header attributes, PSD sections.
#include "image_structure.h"

#include <algorithm>
#include <cstring>
#include <set>

#include "mock3d/core/error.h"

namespace mock3d::detail {

bool MemorySource::read(std::uint64_t offset, void* out, std::size_t n) const {
  if (offset > size_ || n > size_ - offset) return false;
  std::memcpy(out, data_ + offset, n);
  return true;
}

FileSource::FileSource(const std::string& path) : file_(std::fopen(path.c_str(), "rb")) {
  if (!file_) fail(path, "cannot open the file");
  if (std::fseek(file_, 0, SEEK_END) == 0) {
    const long end = std::ftell(file_);
    size_ = end > 0 ? std::uint64_t(end) : 0;
  }
}
FileSource::~FileSource() {
  if (file_) std::fclose(file_);
}
bool FileSource::read(std::uint64_t offset, void* out, std::size_t n) const {
  if (offset > size_ || n > size_ - offset) return false;
  if (std::fseek(file_, long(offset), SEEK_SET) != 0) return false;
  return std::fread(out, 1, n, file_) == n;
}

namespace {

// A cursor over a ByteSource: big-endian reads (PNG, PSD) or little-endian (EXR) that refuse to
// run past `end`, naming `what` was being read.
class Reader {
 public:
  Reader(const ByteSource& src, std::string name, bool big_endian)
      : src_(src), name_(std::move(name)), big_(big_endian), end_(src.size()) {}
  std::uint64_t pos = 0;

  std::uint64_t left() const { return end_ > pos ? end_ - pos : 0; }
  [[noreturn]] void refuse(const std::string& what) const { fail(name_, what); }
  void need(std::uint64_t n, const std::string& what) const {
    if (n > left())
      refuse(what + " at byte " + std::to_string(pos) + " needs " + std::to_string(n) + " bytes but " + std::to_string(left()) +
             " remain (truncated or corrupt file)");
  }
  std::uint64_t uint(int bytes, const std::string& what) {
    need(std::uint64_t(bytes), what);
    std::uint8_t b[8] = {};
    src_.read(pos, b, std::size_t(bytes));
    pos += std::uint64_t(bytes);
    std::uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v |= std::uint64_t(b[big_ ? bytes - 1 - i : i]) << (8 * i);
    return v;
  }
  std::int64_t sint(int bytes, const std::string& what) {
    const std::uint64_t u = uint(bytes, what);
    const std::uint64_t sign = std::uint64_t(1) << (8 * bytes - 1);
    return (u & sign) ? std::int64_t(u) - std::int64_t(sign) - std::int64_t(sign) : std::int64_t(u);
  }
  std::string chars(std::size_t n, const std::string& what) {
    need(n, what);
    std::string s(n, '\0');
    src_.read(pos, s.data(), n);
    pos += n;
    return s;
  }
  void skip(std::uint64_t n, const std::string& what) {
    need(n, what);
    pos += n;
  }
  /// Narrows the readable range to `n` bytes from here (a section); returns the old end.
  std::uint64_t enter(std::uint64_t n, const std::string& what) {
    need(n, what);
    const std::uint64_t old = end_;
    end_ = pos + n;
    return old;
  }
  /// Leaves a section: continues after it, with the enclosing end.
  void leave(std::uint64_t old_end) {
    pos = end_;
    end_ = old_end;
  }

 private:
  const ByteSource& src_;
  std::string name_;
  bool big_;
  std::uint64_t end_;
};

void check_size(Reader& r, const std::string& what, std::int64_t w, std::int64_t h, const ImageLimits& limits) {
  if (w > limits.max_side || h > limits.max_side || std::uint64_t(w) * std::uint64_t(h) > limits.max_pixels)
    r.refuse(what + " is " + std::to_string(w) + "x" + std::to_string(h) + ", over the limit of " + std::to_string(limits.max_side) +
             " pixels per side and " + std::to_string(limits.max_pixels / 1000000) + " megapixels; refused before reading");
}

// --- PNG: 8-byte signature, then chunks (length, type, data, CRC) up to IEND ---

void check_png(Reader& r, const ImageLimits& limits) {
  r.skip(8, "PNG signature");
  for (int k = 0; r.left() > 0; ++k) {
    const std::uint64_t at = r.pos;
    const std::uint64_t length = r.uint(4, "PNG chunk header");
    const std::string type = r.chars(4, "PNG chunk header");
    for (char c : type)
      if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z')))
        r.refuse("PNG chunk at byte " + std::to_string(at) + " has no chunk type (corrupt file)");
    if (length > 0x7fffffffu) r.refuse("PNG chunk " + type + " at byte " + std::to_string(at) + " declares more than 2^31 bytes");
    if (k == 0 && (type != "IHDR" || length != 13)) r.refuse("PNG file does not begin with its 13-byte IHDR chunk (corrupt file)");
    if (k == 0) {
      const std::uint64_t w = r.uint(4, "PNG IHDR"), h = r.uint(4, "PNG IHDR");
      if (w == 0 || h == 0) r.refuse("PNG image has no pixels (" + std::to_string(w) + "x" + std::to_string(h) + ")");
      check_size(r, "PNG image", std::int64_t(w), std::int64_t(h), limits);
      r.skip(length - 8 + 4, "PNG chunk IHDR");
    } else {
      if (length + 4 > r.left())
        r.refuse("PNG chunk " + type + " at byte " + std::to_string(at) + " declares " + std::to_string(length) + " bytes but " +
                 std::to_string(r.left() < 4 ? 0 : r.left() - 4) + " remain after its header (truncated or corrupt file)");
      r.skip(length + 4, "PNG chunk " + type);
    }
    if (type == "IEND") return;
  }
}

// --- EXR: magic, version, then header attributes (name, type, size, value) ---

std::string exr_cstring(Reader& r, const std::string& what) {
  std::string s;
  while (true) {
    const char c = char(r.uint(1, what));
    if (c == '\0') return s;
    if (s.size() >= 255) r.refuse(what + " longer than 255 characters (corrupt file)");
    s += c;
  }
}

// The size of the EXR attribute types whose values have one: OpenEXR reads that many bytes
// whatever size the file declares, and loses its place in the header when they differ (and then
// takes what follows for an attribute of a size the file never declared). 0: variable or unknown.
int exr_type_size(const std::string& type) {
  static const std::pair<const char*, int> kSizes[] = {
      {"box2i", 16}, {"box2f", 16}, {"v2i", 8},  {"v2f", 8},   {"v2d", 16},           {"v3i", 12},         {"v3f", 12},
      {"v3d", 24},   {"int", 4},    {"float", 4}, {"double", 8}, {"compression", 1},    {"lineOrder", 1},    {"envmap", 1},
      {"deepImageState", 1},        {"rational", 8},           {"timecode", 8},       {"keycode", 28},     {"chromaticities", 32},
      {"m33f", 36},  {"m33d", 72},  {"m44f", 64}, {"m44d", 128}, {"tiledesc", 9}};
  for (const auto& [name, size] : kSizes)
    if (type == name) return size;
  return 0;
}

// The attribute types OpenEXR reads by their own structure rather than by the size declared for
// them: a channel list up to its terminating empty name, a preview by its width and height, a
// string vector by each string's length. Their structure must fill the declared size exactly, or
// OpenEXR loses its place in the header as it would for a fixed-size type declaring another size.
// Other types: a float vector must be whole floats, an ID manifest must hold its 4-byte length.
void check_exr_value(Reader& r, const std::string& name, const std::string& type, std::uint64_t size, std::uint64_t at) {
  const std::string what = "EXR attribute " + name + " at byte " + std::to_string(at);
  auto inexact = [&](const std::string& part) {
    r.refuse(what + " of type " + type + " declares " + std::to_string(size) + " bytes; " + part + " (corrupt file)");
  };
  const std::string inner = "EXR attribute " + name;
  if (type == "chlist") {
    const std::uint64_t old = r.enter(size, what);
    for (int c = 0;; ++c) {
      if (r.left() == 0) inexact("its channels run past them without the list's terminator");
      const std::string channel = exr_cstring(r, inner + ", a channel name");
      if (channel.empty()) break;
      if (c >= 1024) r.refuse(what + " lists more than 1024 channels (corrupt file)");
      const std::string of = inner + ", channel " + channel;
      const std::int64_t pixel_type = r.sint(4, of);
      r.skip(4, of);  // pLinear and 3 reserved bytes
      const std::int64_t xs = r.sint(4, of), ys = r.sint(4, of);
      if (pixel_type < 0 || pixel_type > 2 || xs < 1 || ys < 1)
        r.refuse(what + ": channel " + channel + " has pixel type " + std::to_string(pixel_type) + " and sampling " + std::to_string(xs) +
                 "x" + std::to_string(ys) + " (types 0-2 and samplings of 1 or more exist; corrupt file)");
    }
    if (r.left() != 0) inexact("its channels end " + std::to_string(r.left()) + " bytes before them");
    r.leave(old);
  } else if (type == "preview") {
    const std::uint64_t old = r.enter(size, what);
    const std::uint64_t w = r.uint(4, inner + ", its width"), h = r.uint(4, inner + ", its height");
    if (w * h * 4 != r.left()) inexact("a " + std::to_string(w) + "x" + std::to_string(h) + " preview takes " + std::to_string(8 + 4 * w * h));
    r.leave(old);
  } else if (type == "stringvector") {
    const std::uint64_t old = r.enter(size, what);
    while (r.left() > 0) {
      const std::int64_t n = r.sint(4, inner + ", a string's length");
      if (n < 0 || std::uint64_t(n) > r.left()) inexact("one of its strings declares " + std::to_string(n) + " of the " + std::to_string(r.left()) + " left");
      r.skip(std::uint64_t(n), what);
    }
    r.leave(old);
  } else if (type == "floatvector" && size % 4 != 0) {
    inexact("a float vector holds whole 4-byte floats");
  } else if (type == "idmanifest" && size < 4) {
    inexact("an ID manifest starts with its 4-byte length");
  } else {
    r.skip(size, what);
  }
}

void check_exr(Reader& r, const ImageLimits& limits) {
  r.skip(4, "EXR magic");
  const std::uint64_t version = r.uint(4, "EXR version");
  const bool multipart = (version & 0x1000) != 0;
  const std::uint64_t file_size = r.left() + 8;
  for (int part = 0; part < 1024; ++part) {
    if (multipart && part > 0) {
      std::uint8_t next = 0;
      if (r.left() < 1) r.refuse("EXR headers end without their terminator (truncated file)");
      next = std::uint8_t(r.uint(1, "EXR header list"));
      if (next == 0) return;
      r.pos -= 1;
    }
    bool data_window = false;
    for (int a = 0; a < 4096; ++a) {
      const std::uint64_t at = r.pos;
      const std::string name = exr_cstring(r, "EXR attribute name");
      if (name.empty()) break;
      const std::string type = exr_cstring(r, "EXR attribute " + name + "'s type");
      const std::int64_t size = r.sint(4, "EXR attribute " + name + "'s size");
      if (size < 0) r.refuse("EXR attribute " + name + " declares a negative size (corrupt file)");
      if (std::uint64_t(size) > r.left())
        r.refuse("EXR attribute " + name + " at byte " + std::to_string(at) + " declares " + std::to_string(size) + " bytes but " +
                 std::to_string(r.left()) + " remain (truncated or corrupt file)");
      const int natural = exr_type_size(type);
      if (natural > 0 && size != natural)
        r.refuse("EXR attribute " + name + " at byte " + std::to_string(at) + " of type " + type + " declares " + std::to_string(size) +
                 " bytes; the type holds " + std::to_string(natural) + " (corrupt file)");
      if (name == "dataWindow" && type == "box2i" && size == 16) {
        const std::int64_t x0 = r.sint(4, "dataWindow"), y0 = r.sint(4, "dataWindow");
        const std::int64_t x1 = r.sint(4, "dataWindow"), y1 = r.sint(4, "dataWindow");
        const std::int64_t w = x1 - x0 + 1, h = y1 - y0 + 1;
        if (w < 1 || h < 1) r.refuse("EXR data window has no pixels (" + std::to_string(w) + "x" + std::to_string(h) + ")");
        check_size(r, "EXR data window", w, h, limits);
        // At most 32 scanlines a chunk, and every chunk has an 8-byte offset in the file.
        if (std::uint64_t(h) > 4 * file_size + 32)
          r.refuse("EXR data window of " + std::to_string(h) + " rows needs a longer offset table than the file's " +
                   std::to_string(file_size) + " bytes (corrupt file)");
        data_window = true;
      } else {
        check_exr_value(r, name, type, std::uint64_t(size), at);
      }
    }
    if (!data_window) r.refuse("EXR header has no dataWindow (corrupt file)");
    if (!multipart) return;
  }
  r.refuse("EXR file has more than 1024 parts");
}

// --- PSD (and PSB): header, colour mode data, image resources, layers and masks, image data ---

void check_rle_or_raw(Reader& r, int compression, std::uint64_t bytes, std::uint64_t rows, std::uint64_t row_bytes,
                      std::uint64_t planes, bool psb, const std::string& what) {
  if (compression == 0) {
    if (bytes < rows * row_bytes * planes)
      r.refuse(what + ": raw data of " + std::to_string(bytes) + " bytes, " + std::to_string(rows * row_bytes * planes) +
               " needed (truncated or corrupt file)");
  } else if (compression == 1) {
    const int count_bytes = psb ? 4 : 2;
    const std::uint64_t table = rows * planes * std::uint64_t(count_bytes);
    if (table > bytes) r.refuse(what + ": RLE row table of " + std::to_string(table) + " bytes in " + std::to_string(bytes));
    const std::uint64_t at = r.pos;
    const std::string counts = r.chars(std::size_t(table), what + " RLE row table");  // one read, then parsed
    r.pos = at;
    std::uint64_t sum = 0;
    for (std::size_t k = 0; k < counts.size(); k += std::size_t(count_bytes)) {
      std::uint64_t v = 0;
      for (int b = 0; b < count_bytes; ++b) v = (v << 8) | std::uint8_t(counts[k + std::size_t(b)]);
      sum += v;
    }
    if (sum > bytes - table)
      r.refuse(what + ": RLE rows of " + std::to_string(sum) + " bytes in " + std::to_string(bytes - table) + " (corrupt file)");
  } else if (compression != 2 && compression != 3) {
    r.refuse(what + ": compression " + std::to_string(compression) + " is none Photoshop defines (0 to 3)");
  }
}

void check_psd(Reader& r, const ImageLimits& limits) {
  r.skip(4, "PSD signature");
  const std::uint64_t version = r.uint(2, "PSD header");
  if (version != 1 && version != 2) r.refuse("PSD version " + std::to_string(version) + " (1 is PSD, 2 is PSB)");
  const bool psb = version == 2;
  const int len_bytes = psb ? 8 : 4;
  r.skip(6, "PSD header");
  const std::uint64_t channels = r.uint(2, "PSD header");
  const std::uint64_t height = r.uint(4, "PSD header"), width = r.uint(4, "PSD header");
  const std::uint64_t depth = r.uint(2, "PSD header"), mode = r.uint(2, "PSD header");
  if (channels < 1 || channels > 56) r.refuse("PSD header: " + std::to_string(channels) + " channels (1 to 56)");
  if (width < 1 || height < 1) r.refuse("PSD canvas has no pixels (" + std::to_string(width) + "x" + std::to_string(height) + ")");
  check_size(r, "PSD canvas", std::int64_t(width), std::int64_t(height), limits);
  if (depth != 1 && depth != 8 && depth != 16 && depth != 32) r.refuse("PSD header: depth " + std::to_string(depth) + " (1, 8, 16 or 32)");
  if (mode > 9 || mode == 5 || mode == 6) r.refuse("PSD header: colour mode " + std::to_string(mode) + " is none Photoshop defines");
  // Bitmap images are 1 bit a sample and nothing else is: OpenImageIO's bitmap conversion crashed
  // on a bitmap header of depth 8 (a null pointer in bitmap_to_rgb).
  if ((mode == 0) != (depth == 1))
    r.refuse("PSD header: " + std::string(mode == 0 ? "bitmap mode" : "colour mode " + std::to_string(mode)) + " at depth " +
             std::to_string(depth) + " (bitmap images are 1 bit a sample, the other modes 8, 16 or 32; corrupt file)");
  auto row_bytes = [&](std::uint64_t w) { return depth == 1 ? (w + 7) / 8 : w * (depth / 8); };
  const int colour = mode == 1 ? 1 : (mode == 3 || mode == 9) ? 3 : mode == 4 ? 4 : 0;  // colour channels a layer needs
  // The merged image has the header's channels; OpenImageIO reads the mode's colour channels from
  // it whatever their count (an RGB header of 1 channel crashed its PSD reader).
  if (channels < std::uint64_t(colour))
    r.refuse("PSD header: " + std::to_string(channels) + " channel" + (channels == 1 ? "" : "s") + " for a colour mode of " +
             std::to_string(colour) + " (corrupt file)");

  const std::uint64_t colour_data = r.uint(4, "PSD colour mode data");
  r.skip(colour_data, "PSD colour mode data");

  std::uint64_t old = r.enter(r.uint(4, "PSD image resources"), "PSD image resources");
  while (r.left() > 0) {
    const std::string sig = r.chars(4, "PSD image resource");
    if (sig != "8BIM" && sig != "MeSa" && sig != "AgHg" && sig != "PHUT" && sig != "DCSR")
      r.refuse("PSD image resource at byte " + std::to_string(r.pos - 4) + " has no signature (corrupt file)");
    r.skip(2, "PSD image resource");
    const std::uint64_t name = r.uint(1, "PSD image resource name");
    r.skip(name + ((name + 1) % 2), "PSD image resource name");
    const std::uint64_t size = r.uint(4, "PSD image resource");
    r.skip(size + size % 2 > r.left() ? size : size + size % 2, "PSD image resource data");
  }
  r.leave(old);

  old = r.enter(r.uint(len_bytes, "PSD layer and mask information"), "PSD layer and mask information");
  if (r.left() > 0) {
    const std::uint64_t info = r.uint(len_bytes, "PSD layer information");
    const std::uint64_t old_info = r.enter(info, "PSD layer information");
    if (info > 0) {
      const std::int64_t signed_count = r.sint(2, "PSD layer count");
      const std::int64_t count = std::abs(signed_count);
      // A negative count says the merged image's first extra channel is its alpha: OpenImageIO
      // then reads one channel more than the mode's from it (and crashed when the header had none).
      if (signed_count < 0 && channels < std::uint64_t(std::max(colour, 1)) + 1)
        r.refuse("PSD header: " + std::to_string(channels) + " channel" + (channels == 1 ? "" : "s") +
                 ", but its negative layer count gives the merged image an alpha channel: " +
                 std::to_string(std::max(colour, 1) + 1) + " or more needed (corrupt file)");
      if (count > 1024 * 4) r.refuse("PSD file declares " + std::to_string(count) + " layers");
      struct Channel {
        std::int64_t id;
        std::uint64_t length;
      };
      struct Record {
        std::int64_t w, h;
        std::vector<Channel> channels;
      };
      std::vector<Record> records;
      for (std::int64_t l = 0; l < count; ++l) {
        const std::string what = "PSD layer record " + std::to_string(l);
        const std::int64_t top = r.sint(4, what), left = r.sint(4, what), bottom = r.sint(4, what), right = r.sint(4, what);
        Record rec{right - left, bottom - top, {}};
        if (rec.w < 0 || rec.h < 0) r.refuse(what + ": rectangle with negative size (corrupt file)");
        check_size(r, what + "'s rectangle", rec.w, rec.h, limits);
        const std::uint64_t n = r.uint(2, what);
        if (n > 56) r.refuse(what + ": " + std::to_string(n) + " channels (at most 56)");
        std::set<std::int64_t> ids;
        for (std::uint64_t c = 0; c < n; ++c) {
          const std::int64_t id = r.sint(2, what + " channel");
          const std::uint64_t length = r.uint(len_bytes, what + " channel");
          if (id < -3 || (colour > 0 && id >= colour)) r.refuse(what + ": channel id " + std::to_string(id) + " for its colour mode");
          if (!ids.insert(id).second) r.refuse(what + ": channel " + std::to_string(id) + " twice");
          if (length < 2) r.refuse(what + ": channel " + std::to_string(id) + " of " + std::to_string(length) + " bytes (corrupt file)");
          rec.channels.push_back({id, length});
        }
        for (int c = 0; c < colour; ++c)
          if (rec.w > 0 && rec.h > 0 && !ids.count(c)) r.refuse(what + ": colour channel " + std::to_string(c) + " is missing");
        if (r.chars(4, what + " blend mode") != "8BIM") r.refuse(what + ": no blend mode signature (corrupt file)");
        r.skip(8, what);
        const std::uint64_t extra = r.uint(4, what + " extra data");
        const std::uint64_t old_extra = r.enter(extra, what + " extra data");
        r.skip(r.uint(4, what + " mask data"), what + " mask data");
        r.skip(r.uint(4, what + " blending ranges"), what + " blending ranges");
        const std::uint64_t name = r.uint(1, what + " name");
        r.skip(name, what + " name");
        r.leave(old_extra);
        records.push_back(std::move(rec));
      }
      for (std::size_t l = 0; l < records.size(); ++l)
        for (const Channel& c : records[l].channels) {
          const std::string what = "PSD layer " + std::to_string(l) + " channel " + std::to_string(c.id);
          r.need(c.length, what + " data");
          const std::uint64_t start = r.pos;
          const int compression = int(r.uint(2, what));
          if (c.id >= -1 && records[l].w > 0 && records[l].h > 0)
            check_rle_or_raw(r, compression, c.length - 2, std::uint64_t(records[l].h), row_bytes(std::uint64_t(records[l].w)), 1,
                             psb, what);
          else if (compression > 3)
            r.refuse(what + ": compression " + std::to_string(compression) + " is none Photoshop defines (0 to 3)");
          r.pos = start + c.length;
        }
    }
    r.leave(old_info);
  }
  r.leave(old);

  const int compression = int(r.uint(2, "PSD image data"));
  check_rle_or_raw(r, compression, r.left(), height, row_bytes(width), channels, psb, "PSD image data");
}

bool starts_with(const ByteSource& src, const char* magic, std::size_t n) {
  std::uint8_t b[8] = {};
  return src.read(0, b, n) && std::memcmp(b, magic, n) == 0;
}

}  // namespace

std::string signature_format(const ByteSource& src) {
  if (starts_with(src, "\x89PNG\r\n\x1a\n", 8)) return "png";
  if (starts_with(src, "\x76\x2f\x31\x01", 4)) return "openexr";
  if (starts_with(src, "II*\0", 4) || starts_with(src, "MM\0*", 4)) return "tiff";
  if (starts_with(src, "\xff\xd8\xff", 3)) return "jpeg";
  if (starts_with(src, "8BPS", 4)) return "psd";
  return "";
}

void check_image_structure(const ByteSource& src, const std::string& name, const ImageLimits& limits) {
  if (starts_with(src, "\x89PNG\r\n\x1a\n", 8)) {
    Reader r(src, name, true);
    check_png(r, limits);
  } else if (starts_with(src, "\x76\x2f\x31\x01", 4)) {
    Reader r(src, name, false);
    check_exr(r, limits);
  } else if (starts_with(src, "8BPS", 4)) {
    Reader r(src, name, true);
    check_psd(r, limits);
  }
}

}  // namespace mock3d::detail
