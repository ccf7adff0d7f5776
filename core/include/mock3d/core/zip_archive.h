#pragma once
// Zip containers (OpenRaster's .ora) read defensively and written in a fixed member order.
//
// ZipReader refuses, before inflating anything, an archive that could hurt: more than
// ZipLimits::max_members members, a member name that is absolute ("/x", "C:x"), holds a ".."
// element, a backslash or a control character, an encrypted member, or a member whose declared
// size exceeds the limit it is read with. A member is inflated into a buffer of its declared size
// and no more; a member that inflates to another size or fails its CRC is refused. Every failure is
// a mock3d::Error naming the archive and the member.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace mock3d {

struct ZipLimits {
  std::uint64_t max_members = 4096;             ///< members in the central directory
  std::uint64_t max_member_bytes = 1ull << 30;  ///< one member, inflated (1 GiB)
  std::uint64_t max_total_bytes = 4ull << 30;   ///< all members read through one reader (4 GiB)
};

struct ZipMember {
  std::string name;
  std::uint64_t size = 0;             ///< inflated, as declared
  std::uint64_t compressed_size = 0;
  bool stored = false;                ///< kept without compression
};

class ZipReader {
 public:
  /// Opens the archive at `path` (Error naming it when missing, not a zip, or refused above).
  explicit ZipReader(const std::string& path, const ZipLimits& limits = {});
  /// Reads an archive held in memory; `name` names it in errors.
  ZipReader(std::vector<std::uint8_t> bytes, const std::string& name, const ZipLimits& limits = {});
  ~ZipReader();
  ZipReader(const ZipReader&) = delete;
  ZipReader& operator=(const ZipReader&) = delete;

  /// The members in the order the central directory lists them.
  const std::vector<ZipMember>& members() const { return members_; }
  /// The index of the member named `name`, or -1.
  int find(const std::string& name) const;
  /// The member's inflated bytes; at most `max_bytes` (0: the limits' max_member_bytes).
  std::vector<std::uint8_t> read(const std::string& name, std::uint64_t max_bytes = 0);
  const std::string& name() const { return name_; }

 private:
  void open_checked(void* source);
  struct Handle;
  std::unique_ptr<Handle> handle_;
  std::vector<std::uint8_t> memory_;  // the archive when read from memory
  std::vector<ZipMember> members_;
  std::string name_;
  ZipLimits limits_;
  std::uint64_t read_total_ = 0;
};

/// Writes a zip archive with its members in the order added (OpenRaster needs "mimetype" first and
/// stored). `write` goes through a temporary file beside `path` and a rename.
class ZipWriter {
 public:
  void add(const std::string& name, std::vector<std::uint8_t> bytes, bool compress);
  void write(const std::string& path) const;

 private:
  struct Entry {
    std::string name;
    std::vector<std::uint8_t> bytes;
    bool compress;
  };
  std::vector<Entry> entries_;
};

/// True when `name` is a member name ZipReader accepts (relative, no "..", no backslash, no
/// control character, not empty).
bool is_safe_member_name(const std::string& name);

}  // namespace mock3d
