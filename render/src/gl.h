#pragma once
// OpenGL through libepoxy (it dispatches both GL and EGL; never include <EGL/egl.h> beside it).
#include <epoxy/gl.h>

#include <string>

namespace mock3d::render {

/// Throws Error("OpenGL: <what>: <GL error names>") when glGetError reports anything.
void check_gl(const char* what);

const char* gl_error_name(GLenum e);

}  // namespace mock3d::render
