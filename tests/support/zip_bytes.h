#pragma once
// Zip archives built byte by byte for the tests, from PKWARE's APPNOTE (local headers, central
// directory, end record; stored or raw-deflated members), so that a test can declare sizes,
// names and orders no honest writer would.
#include <zlib.h>

#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mock3d::test {

struct RawMember {
  RawMember(std::string n, std::vector<std::uint8_t> d, bool deflated = false, std::optional<std::uint32_t> declared = std::nullopt)
      : name(std::move(n)), data(std::move(d)), deflate(deflated), declared_size(declared) {}
  std::string name;
  std::vector<std::uint8_t> data;   ///< the member's content (inflated)
  bool deflate = false;
  std::optional<std::uint32_t> declared_size;  ///< the size the headers claim (default: the true one)
};

inline std::vector<std::uint8_t> bytes_of(const std::string& s) { return std::vector<std::uint8_t>(s.begin(), s.end()); }

inline std::vector<std::uint8_t> raw_deflate(const std::vector<std::uint8_t>& in) {
  z_stream z{};
  deflateInit2(&z, 9, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY);
  std::vector<std::uint8_t> out(deflateBound(&z, uLong(in.size())) + 16);
  z.next_in = const_cast<Bytef*>(in.data());
  z.avail_in = uInt(in.size());
  z.next_out = out.data();
  z.avail_out = uInt(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

inline std::vector<std::uint8_t> make_zip(const std::vector<RawMember>& members) {
  std::vector<std::uint8_t> zip, central;
  auto put = [](std::vector<std::uint8_t>& b, std::uint32_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(std::uint8_t(v >> (8 * i)));
  };
  for (const RawMember& m : members) {
    const std::vector<std::uint8_t> body = m.deflate ? raw_deflate(m.data) : m.data;
    const std::uint32_t crc = std::uint32_t(crc32(0, m.data.data(), uInt(m.data.size())));
    const std::uint32_t size = m.declared_size ? *m.declared_size : std::uint32_t(m.data.size());
    const std::uint32_t offset = std::uint32_t(zip.size());
    const std::uint32_t method = m.deflate ? 8 : 0;
    auto common = [&](std::vector<std::uint8_t>& b) {
      put(b, 20, 2), put(b, 0, 2), put(b, method, 2), put(b, 0, 2), put(b, 0x21, 2);  // version, flags, method, time, date
      put(b, crc, 4), put(b, m.deflate ? std::uint32_t(body.size()) : size, 4), put(b, size, 4);
      put(b, std::uint32_t(m.name.size()), 2), put(b, 0, 2);
    };
    put(zip, 0x04034b50, 4);
    common(zip);
    zip.insert(zip.end(), m.name.begin(), m.name.end());
    zip.insert(zip.end(), body.begin(), body.end());
    put(central, 0x02014b50, 4);
    put(central, 20, 2);
    common(central);
    put(central, 0, 2), put(central, 0, 2), put(central, 0, 2), put(central, 0, 4), put(central, offset, 4);
    central.insert(central.end(), m.name.begin(), m.name.end());
  }
  const std::uint32_t cd_offset = std::uint32_t(zip.size());
  zip.insert(zip.end(), central.begin(), central.end());
  put(zip, 0x06054b50, 4), put(zip, 0, 2), put(zip, 0, 2);
  put(zip, std::uint32_t(members.size()), 2), put(zip, std::uint32_t(members.size()), 2);
  put(zip, std::uint32_t(central.size()), 4), put(zip, cd_offset, 4), put(zip, 0, 2);
  return zip;
}

inline void write_bytes(const std::string& path, const std::vector<std::uint8_t>& b) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}

}  // namespace mock3d::test
