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
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Throws Error("<where>: <what>"); `where` may be empty.
[[noreturn]] void fail(const std::string& where, const std::string& what);

}  // namespace mock3d
