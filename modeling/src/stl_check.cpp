// check_stl_structure (stl_check.h).
#include "stl_check.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "mock3d/core/error.h"

namespace mock3d::modeling::detail {
namespace {

// Whitespace-separated tokens of an ASCII STL, with the line each starts on.
class Tokens {
 public:
  Tokens(std::string_view text, const std::string& path) : text_(text), path_(path) {}

  bool done() {
    skip_space();
    return at_ >= text_.size();
  }
  int line() const { return line_; }

  std::string_view next() {
    skip_space();
    const std::size_t from = at_;
    while (at_ < text_.size() && !is_space(text_[at_])) ++at_;
    return text_.substr(from, at_ - from);
  }

  // The rest of the current line (a solid's name), without its end.
  void skip_line() {
    while (at_ < text_.size() && text_[at_] != '\n') ++at_;
  }

  void expect(std::string_view word, std::string_view after) {
    const int at_line = (skip_space(), line_);
    const std::string_view got = next();
    if (got != word)
      refuse(at_line, "expected \"" + std::string(word) + "\" after " + std::string(after) + ", found " + shown(got));
  }

  void number(std::string_view what) {
    const int at_line = (skip_space(), line_);
    const std::string_view got = next();
    double v = 0;
    const char* end = got.data() + got.size();
    std::string_view digits = got;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);  // from_chars takes no '+'
    const auto r = std::from_chars(digits.data(), end, v);
    if (got.empty() || r.ptr != end || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range))
      refuse(at_line, std::string(what) + " is " + shown(got) + ", not a number");
  }

  [[noreturn]] void refuse(int at_line, const std::string& why) const {
    fail(path_, "line " + std::to_string(at_line) + ": STL " + why);
  }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
  void skip_space() {
    for (; at_ < text_.size() && is_space(text_[at_]); ++at_)
      if (text_[at_] == '\n') ++line_;
  }
  static std::string shown(std::string_view t) {
    if (t.empty()) return "the end of the file";
    return "\"" + std::string(t.substr(0, 40)) + (t.size() > 40 ? "…\"" : "\"");
  }

  std::string_view text_;
  const std::string& path_;
  std::size_t at_ = 0;
  int line_ = 1;
};

void check_ascii(std::string_view text, const std::string& path) {
  Tokens t(text, path);
  long long facets = 0;
  while (!t.done()) {
    t.expect("solid", facets == 0 ? "the start of the file" : "\"endsolid\"");
    t.skip_line();
    for (;;) {
      if (t.done()) {
        if (facets == 0) t.refuse(t.line(), "solid without facets (no triangles in the file)");
        return;  // no endsolid at the very end: tolerated, as assimp and most readers do
      }
      const int line = t.line();
      const std::string_view word = t.next();
      if (word == "endsolid") {
        t.skip_line();
        break;
      }
      if (word != "facet") t.refuse(line, "expected \"facet\" or \"endsolid\", found \"" + std::string(word.substr(0, 40)) + "\"");
      const std::string f = "facet " + std::to_string(facets + 1);
      t.expect("normal", "\"facet\"");
      for (const char* a : {" normal x", " normal y", " normal z"}) t.number(f + a);
      t.expect("outer", f + "'s normal");
      t.expect("loop", "\"outer\"");
      for (int v = 1; v <= 3; ++v) {
        t.expect("vertex", v == 1 ? std::string("\"outer loop\"") : f + "'s vertex " + std::to_string(v - 1));
        for (const char* a : {" x", " y", " z"}) t.number(f + " vertex " + std::to_string(v) + a);
      }
      const int end_line = t.line();
      const std::string_view close = t.next();
      if (close == "vertex") t.refuse(end_line, f + " has more than 3 vertices (STL facets are triangles)");
      if (close != "endloop")
        t.refuse(end_line, "expected \"endloop\" after " + f + "'s third vertex, found \"" + std::string(close.substr(0, 40)) + "\"");
      t.expect("endfacet", "\"endloop\"");
      ++facets;
    }
    if (facets == 0) t.refuse(t.line(), "solid without facets (no triangles in the file)");
  }
}

}  // namespace

void check_stl_structure(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) fail(path, "cannot read the file");
  std::ifstream in(path, std::ios::binary);
  char head[84] = {};
  in.read(head, std::streamsize(std::min<std::uintmax_t>(size, 84)));
  const std::size_t got = std::size_t(in.gcount());
  std::size_t lead = 0;
  while (lead < got && std::isspace(static_cast<unsigned char>(head[lead]))) ++lead;
  const bool solid = got - lead >= 5 && std::string_view(head + lead, 5) == "solid";
  if (!solid && ext != ".stl") return;
  std::uint32_t count = 0;  // a binary file's triangles, from its header's last 4 bytes
  for (int k = 3; size >= 84 && k >= 0; --k) count = (count << 8) | std::uint8_t(head[80 + k]);
  if (size >= 84 && 84 + 50ull * count == size) return;  // binary, as assimp reads it: its size is its triangle count
  // ASCII, or a binary file whose size does not match its count.
  std::string text(std::size_t(size), '\0');
  in.seekg(0);
  if (!in.read(text.data(), std::streamsize(size))) fail(path, "cannot read the file");
  const bool text_file = text.find('\0') == std::string::npos;  // UTF-8 names are text too
  if (!solid || !text_file) {
    if (size < 84) fail(path, "binary STL shorter than its 84-byte header (" + std::to_string(size) + " bytes)");
    fail(path, "binary STL: its header declares " + std::to_string(count) + " triangles, " + std::to_string(84 + 50ull * count) +
                   " bytes, and the file has " + std::to_string(size) + " (cut short or corrupt)");
  }
  check_ascii(text, path);
}

}  // namespace mock3d::modeling::detail
