#include "mock3d/render/shader_source.h"

#include <map>

#include "mock3d/core/error.h"

namespace mock3d::render {

const std::string& shader_source(const std::string& name) {
  static const std::map<std::string, std::string> table = [] {
    std::map<std::string, std::string> t;
    for (int i = 0; i < detail::kEmbeddedShaderCount; ++i)
      t[detail::kEmbeddedShaders[i].name] = detail::kEmbeddedShaders[i].source;
    return t;
  }();
  auto it = table.find(name);
  if (it == table.end()) fail("shader " + name, "is not embedded in this build (add it to render/CMakeLists.txt)");
  return it->second;
}

}  // namespace mock3d::render
