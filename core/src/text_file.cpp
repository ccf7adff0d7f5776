#include "mock3d/core/text_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "mock3d/core/error.h"

namespace fs = std::filesystem;

namespace mock3d {

std::string read_text_file(const std::string& path, std::size_t max_bytes) {
  std::error_code ec;
  if (!fs::exists(path, ec)) fail(path, "no such file");
  if (fs::is_directory(path, ec)) fail(path, "is a directory");
  auto too_large = [&](std::uintmax_t bytes) {
    fail(path, "is " + std::to_string(bytes >> 20) + " MiB; a text file of mock3d's is at most " + std::to_string(max_bytes >> 20) +
                   " MiB (refused before reading it)");
  };
  const std::uintmax_t size = fs::is_regular_file(path, ec) ? fs::file_size(path, ec) : 0;
  if (!ec && size > max_bytes) too_large(size);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot open: ") + std::strerror(errno));
  // Read in blocks up to the limit: a device or a pipe has no size to check first.
  std::string text;
  char block[1 << 16];
  while (in.read(block, sizeof block) || in.gcount() > 0) {
    text.append(block, std::size_t(in.gcount()));
    if (text.size() > max_bytes) too_large(text.size());
  }
  return text;
}

void write_text_file(const std::string& path, const std::string& text) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) fail(path, "directory " + dir.string() + " does not exist");
  const fs::path tmp = dir / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(path, std::string("cannot write: ") + std::strerror(errno));
    out << text;
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      fail(path, "write failed (disk full?)");
    }
  }
  std::error_code renamed;
  fs::rename(tmp, target, renamed);
  if (renamed) {
    fs::remove(tmp, ec);
    fail(path, "cannot replace the file: " + renamed.message());
  }
}

}  // namespace mock3d
