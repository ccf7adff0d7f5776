#pragma once
// mock3d::Error — the one exception type the library throws for bad input.
//
// Its message is a single line that names the thing at fault first (a file, a scene key, a pixel)
// and then the cause, ideally with what to do about it:
//   "scene.json: layers[0].shap: unknown key (did you mean \"shape\"?)"
// The CLI prints it as "mock3d: error: <message>" and exits with status 2.
#include <stdexcept>
#include <string>

namespace mock3d {

class Error : public std::runtime_error {
 public:
  /// Control characters in `message` (a newline in a name read from a file, say) are written as
  /// escapes (\n, \r, \t, \xNN), so that the message stays one line whatever it quotes.
  explicit Error(const std::string& message) : std::runtime_error(one_line(message)) {}

  static std::string one_line(const std::string& message);
};

/// Throws Error("<where>: <what>"); `where` may be empty.
[[noreturn]] void fail(const std::string& where, const std::string& what);

}  // namespace mock3d
