#include "gl.h"

#include "mock3d/core/error.h"

namespace mock3d::render {

const char* gl_error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY (the image is too large for this GPU)";
    default: return "unknown GL error";
  }
}

void check_gl(const char* what) {
  std::string errors;
  for (int i = 0; i < 8; ++i) {
    const GLenum e = glGetError();
    if (e == GL_NO_ERROR) break;
    errors += (errors.empty() ? "" : ", ") + std::string(gl_error_name(e));
  }
  if (!errors.empty()) fail("OpenGL", std::string(what) + ": " + errors);
}

}  // namespace mock3d::render
