#pragma once
// The GLSL of every stage, validated and embedded at build time (cmake/EmbedShaders.cmake).
#include <string>

namespace mock3d::render {

/// The flattened source of an embedded stage ("composite.frag"); Error if there is none.
const std::string& shader_source(const std::string& name);

namespace detail {
struct EmbeddedShader {
  const char* name;
  const char* source;
};
extern const EmbeddedShader kEmbeddedShaders[];
extern const int kEmbeddedShaderCount;
}  // namespace detail
}  // namespace mock3d::render
