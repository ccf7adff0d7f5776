#pragma once
// Text from files that are not JSON (SVG and OpenRaster XML, PSD layer names) may hold bytes that
// are not UTF-8, which a scene or sketch file (JSON, UTF-8 only) cannot store.
#include <string>

namespace mock3d {

/// True when `s` is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
bool is_utf8(const std::string& s);

/// `s` when it is UTF-8; otherwise its bytes read as Windows-1252 (what Photoshop's legacy layer
/// names and most 8-bit text are) and written as UTF-8, so every name survives as readable text.
std::string as_utf8(const std::string& s);

}  // namespace mock3d
