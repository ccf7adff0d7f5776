#include "mock3d/core/zip_archive.h"

#include <zip.h>

#include <filesystem>
#include <system_error>

#include "mock3d/core/error.h"

namespace fs = std::filesystem;

namespace mock3d {

struct ZipReader::Handle {
  zip_t* zip = nullptr;
  ~Handle() {
    if (zip) zip_discard(zip);
  }
};

namespace {

std::string zip_message(int code) {
  zip_error_t e;
  zip_error_init_with_code(&e, code);
  std::string s = zip_error_strerror(&e);
  zip_error_fini(&e);
  return s;
}

std::string in_quotes(const std::string& s) { return "\"" + s + "\""; }

}  // namespace

bool is_safe_member_name(const std::string& name) {
  if (name.empty() || name.size() > 4096 || name.front() == '/') return false;
  std::size_t start = 0;
  bool first = true;
  while (start <= name.size()) {
    const std::size_t end = std::min(name.find('/', start), name.size());
    const std::string element = name.substr(start, end - start);
    if (element == "..") return false;
    if (first && element.find(':') != std::string::npos) return false;  // "C:x", "c:/x"
    first = false;
    start = end + 1;
  }
  for (unsigned char c : name)
    if (c < 0x20 || c == 0x7f || c == '\\') return false;
  return true;
}

ZipReader::ZipReader(const std::string& path, const ZipLimits& limits) : name_(path), limits_(limits) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "no such file");
  if (fs::is_directory(path, ec)) fail(path, "is a directory, not a zip archive");
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* source = zip_source_file_create(path.c_str(), 0, -1, &error);
  if (!source) {
    const std::string why = zip_error_strerror(&error);
    zip_error_fini(&error);
    fail(path, "cannot open: " + why);
  }
  zip_error_fini(&error);
  open_checked(source);
}

ZipReader::ZipReader(std::vector<std::uint8_t> bytes, const std::string& name, const ZipLimits& limits)
    : memory_(std::move(bytes)), name_(name), limits_(limits) {
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* source = zip_source_buffer_create(memory_.empty() ? nullptr : memory_.data(), memory_.size(), 0, &error);
  zip_error_fini(&error);
  if (!source) fail(name, "cannot read the archive from memory");
  open_checked(source);
}

ZipReader::~ZipReader() = default;

void ZipReader::open_checked(void* opaque_source) {
  auto* source = static_cast<zip_source_t*>(opaque_source);
  zip_error_t error;
  zip_error_init(&error);
  handle_ = std::make_unique<Handle>();
  handle_->zip = zip_open_from_source(source, ZIP_RDONLY | ZIP_CHECKCONS, &error);
  if (!handle_->zip) {
    const int code = zip_error_code_zip(&error);
    zip_error_fini(&error);
    zip_source_free(source);
    fail(name_, "not a readable zip archive (" + zip_message(code) + ")");
  }
  zip_error_fini(&error);

  const zip_int64_t n = zip_get_num_entries(handle_->zip, 0);
  if (n < 0) fail(name_, "cannot list the archive's members");
  if (std::uint64_t(n) > limits_.max_members)
    fail(name_, std::to_string(n) + " members, more than the " + std::to_string(limits_.max_members) + " read");
  members_.reserve(std::size_t(n));
  for (zip_int64_t i = 0; i < n; ++i) {
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(handle_->zip, zip_uint64_t(i), 0, &st) != 0 || !(st.valid & ZIP_STAT_NAME))
      fail(name_, "member " + std::to_string(i) + ": unreadable directory entry");
    ZipMember m;
    m.name = st.name;
    if (!is_safe_member_name(m.name))
      fail(name_, in_quotes(m.name) + ": member path is absolute, climbs out with \"..\" or holds a backslash or control character; refused");
    if ((st.valid & ZIP_STAT_ENCRYPTION_METHOD) && st.encryption_method != ZIP_EM_NONE)
      fail(name_, in_quotes(m.name) + ": encrypted members are not read");
    if (!(st.valid & ZIP_STAT_SIZE) || !(st.valid & ZIP_STAT_COMP_SIZE) || !(st.valid & ZIP_STAT_COMP_METHOD))
      fail(name_, in_quotes(m.name) + ": the directory gives no size");
    if (st.comp_method != ZIP_CM_STORE && st.comp_method != ZIP_CM_DEFLATE)
      fail(name_, in_quotes(m.name) + ": compressed with method " + std::to_string(st.comp_method) +
                      "; only stored and deflated members are read");
    m.size = st.size;
    m.compressed_size = st.comp_size;
    m.stored = st.comp_method == ZIP_CM_STORE;
    if (find(m.name) >= 0) fail(name_, in_quotes(m.name) + ": two members of this name");
    members_.push_back(std::move(m));
  }
}

int ZipReader::find(const std::string& name) const {
  for (std::size_t i = 0; i < members_.size(); ++i)
    if (members_[i].name == name) return int(i);
  return -1;
}

std::vector<std::uint8_t> ZipReader::read(const std::string& name, std::uint64_t max_bytes) {
  const int index = find(name);
  if (index < 0) fail(name_, in_quotes(name) + ": no such member");
  const ZipMember& m = members_[std::size_t(index)];
  const std::uint64_t limit = max_bytes ? std::min(max_bytes, limits_.max_member_bytes) : limits_.max_member_bytes;
  if (m.size > limit)
    fail(name_, in_quotes(name) + ": declares " + std::to_string(m.size) + " bytes inflated, over the limit of " +
                    std::to_string(limit) + "; refused before inflating");
  if (read_total_ + m.size > limits_.max_total_bytes)
    fail(name_, in_quotes(name) + ": the members read would exceed " + std::to_string(limits_.max_total_bytes) +
                    " bytes in all; refused before inflating");
  zip_file_t* file = zip_fopen_index(handle_->zip, zip_uint64_t(index), 0);
  if (!file) fail(name_, in_quotes(name) + ": cannot open the member (" + std::string(zip_strerror(handle_->zip)) + ")");
  std::vector<std::uint8_t> bytes(std::size_t(m.size) + 1);  // one more, to see a member that inflates past its size
  std::uint64_t got = 0;
  std::string error;
  while (got < bytes.size()) {
    const zip_int64_t r = zip_fread(file, bytes.data() + got, bytes.size() - got);
    if (r < 0) {
      error = zip_file_strerror(file);
      break;
    }
    if (r == 0) break;
    got += std::uint64_t(r);
  }
  zip_fclose(file);
  if (!error.empty()) fail(name_, in_quotes(name) + ": corrupt member (" + error + ")");
  if (got != m.size)
    fail(name_, in_quotes(name) + ": inflates to " + (got > m.size ? "more" : "fewer") + " than its declared " +
                    std::to_string(m.size) + " bytes; refused");
  bytes.resize(std::size_t(got));
  read_total_ += got;
  return bytes;
}

void ZipWriter::add(const std::string& name, std::vector<std::uint8_t> bytes, bool compress) {
  if (!is_safe_member_name(name)) fail(name, "not a safe zip member name");
  entries_.push_back({name, std::move(bytes), compress});
}

void ZipWriter::write(const std::string& path) const {
  int code = 0;
  zip_t* zip = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  if (!zip) fail(path, "cannot create the archive (" + zip_message(code) + ")");
  auto abandon = [&](const std::string& why) {
    zip_discard(zip);
    fail(path, why);
  };
  // A fixed time on every member, so that the same scene exports to the same bytes.
  const time_t when = 946684800;  // 2000-01-01
  for (const Entry& e : entries_) {
    zip_source_t* source = zip_source_buffer(zip, e.bytes.empty() ? nullptr : e.bytes.data(), e.bytes.size(), 0);
    if (!source) abandon(e.name + ": " + zip_strerror(zip));
    const zip_int64_t index = zip_file_add(zip, e.name.c_str(), source, ZIP_FL_ENC_UTF_8);
    if (index < 0) {
      zip_source_free(source);
      abandon(e.name + ": " + zip_strerror(zip));
    }
    if (zip_set_file_compression(zip, zip_uint64_t(index), e.compress ? ZIP_CM_DEFLATE : ZIP_CM_STORE, 0) != 0 ||
        zip_file_set_mtime(zip, zip_uint64_t(index), when, 0) != 0)
      abandon(e.name + ": " + zip_strerror(zip));
  }
  if (zip_close(zip) != 0) abandon(std::string("write failed: ") + zip_strerror(zip));
}

}  // namespace mock3d
