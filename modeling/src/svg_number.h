#pragma once
// SVG's number grammar, shared by the path data parser (svg_path.cpp) and the document reader
// (svg_document.cpp) (internal header).
//
//   number   ::= sign? (digits ("." digits?)? | "." digits) exponent?
//   exponent ::= ("e" | "E") sign? digits        (only when digits follow: "1em" is 1 then "em")
//
// So ".5.5" is 0.5 then 0.5 and "-1-2" is -1 then -2. Conversion is locale-independent.
#include <cstddef>
#include <string>
#include <string_view>

namespace mock3d::modeling::detail {

enum class NumberScan {
  Ok,          ///< a finite number was read
  NotANumber,  ///< s[pos] cannot start a number (or pos is at the end)
  Malformed,   ///< a sign or "." with no digit after it
  OutOfRange,  ///< the value overflows a double (1e999); underflow gives 0, not this
};

/// Scans one number starting exactly at s[pos] (no whitespace is skipped). On Ok `value` holds it
/// and `pos` is just past it; otherwise `pos` is unchanged and `end` is where the bad token ends.
NumberScan scan_number(std::string_view s, std::size_t& pos, double& value, std::size_t* end = nullptr);

/// XML/SVG white space: space, tab, CR, LF (and form feed, which SVG path data also allows).
inline bool is_svg_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f';
}

/// Whether `c` may start a number.
inline bool starts_number(char c) {
  return (c >= '0' && c <= '9') || c == '+' || c == '-' || c == '.';
}

/// `c` quoted for a message: 'K' for printable ASCII, else "byte 0xC3".
std::string describe_char(char c);

/// Shortest decimal text that reads back as exactly `v` ("0.1", "-3", "1e+300").
std::string format_number(double v);

}  // namespace mock3d::modeling::detail
