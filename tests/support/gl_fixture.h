#pragma once
// One headless GL context per test process (EGL; llvmpipe where there is no GPU).
#include <memory>

#include "mock3d/render/context.h"

namespace mock3d::test {

inline render::GLContext& gl_context() {
  static std::unique_ptr<render::GLContext> context = render::create_headless_context();
  context->make_current();
  return *context;
}

}  // namespace mock3d::test
