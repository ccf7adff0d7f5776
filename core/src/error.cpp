#include "mock3d/core/error.h"

namespace mock3d {

std::string Error::one_line(const std::string& message) {
  std::string out;
  out.reserve(message.size());
  static const char* hex = "0123456789abcdef";
  for (const char ch : message) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c >= 0x20 && c != 0x7f) out += ch;
    else if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else out += std::string("\\x") + hex[c >> 4] + hex[c & 15];
  }
  return out;
}

void fail(const std::string& where, const std::string& what) {
  throw Error(where.empty() ? what : where + ": " + what);
}

}  // namespace mock3d
