#pragma once
// Whole-file text I/O with mock3d's rules: errors name the file; writes go to a temporary file
// beside the target and are renamed over it only when complete.
#include <cstddef>
#include <string>

namespace mock3d {

/// The file's contents. Error "<path>: no such file" (or why it cannot be read) otherwise, and
/// for a file over `max_bytes` (a scene, a light path, a document: 64 MiB), refused before it is
/// read (a device or a pipe: once that much has come).
std::string read_text_file(const std::string& path, std::size_t max_bytes = std::size_t(64) << 20);

/// Writes `text` to `path` atomically (temporary file + rename).
void write_text_file(const std::string& path, const std::string& text);

}  // namespace mock3d
