#pragma once
// OpenGL 3.3 core contexts behind one interface, two backends:
//  - headless EGL (device platform, preferring a real GPU over llvmpipe; then the surfaceless
//    platform; then the default display), for the CLI, tests and pipelines;
//  - a GLFW window, for the studio.
// Environment overrides: MOCK3D_EGL_PLATFORM=device|surfaceless|default picks the EGL platform,
// MOCK3D_EGL_DEVICE=<index>|software picks the device. Failures are mock3d::Errors that say what
// to install or set.
#include <memory>
#include <string>

namespace mock3d::render {

class GLContext {
 public:
  virtual ~GLContext() = default;
  virtual void make_current() = 0;
  /// "EGL device 0 (llvmpipe (LLVM 15.0.6, 256 bits)), OpenGL 4.5 core"
  virtual std::string description() const = 0;
  /// True when the context renders in software (llvmpipe, softpipe, swrast).
  virtual bool is_software() const = 0;
};

/// A headless context, current on return.
std::unique_ptr<GLContext> create_headless_context();

class WindowContext : public GLContext {
 public:
  virtual void* native_window() const = 0;  ///< the GLFWwindow*
  virtual void swap_buffers() = 0;
  virtual bool should_close() const = 0;
};

/// A visible window of the given size with a current context. Needs a display (DISPLAY or a
/// Wayland session); `xvfb-run` provides one on servers.
std::unique_ptr<WindowContext> create_window_context(int width, int height, const std::string& title);

}  // namespace mock3d::render
