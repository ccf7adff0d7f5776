#pragma once
// Whole-file text I/O with mock3d's rules: errors name the file; writes go to a temporary file
// beside the target and are renamed over it only when complete.
#include <string>

namespace mock3d {

/// The file's contents. Error "<path>: no such file" (or why it cannot be read) otherwise.
std::string read_text_file(const std::string& path);

/// Writes `text` to `path` atomically (temporary file + rename).
void write_text_file(const std::string& path, const std::string& text);

}  // namespace mock3d
