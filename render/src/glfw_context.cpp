// A visible OpenGL 3.3 core window through GLFW, for the studio.
#include <epoxy/gl.h>

#include <GLFW/glfw3.h>

#include <string>

#include "mock3d/core/error.h"
#include "mock3d/render/context.h"

namespace mock3d::render {
namespace {

std::string g_glfw_error;
void on_glfw_error(int, const char* description) { g_glfw_error = description ? description : "unknown"; }

class GlfwContext final : public WindowContext {
 public:
  GlfwContext(int width, int height, const std::string& title) {
    glfwSetErrorCallback(on_glfw_error);
    if (!glfwInit())
      fail("window", "cannot start GLFW (" + g_glfw_error +
                         "); there is no display: run under `xvfb-run -a -s \"-screen 0 1280x720x24\"` or use the headless CLI");
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
    window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!window_) {
      glfwTerminate();
      fail("window", "cannot open an OpenGL 3.3 core window (" + g_glfw_error + ")");
    }
    glfwMakeContextCurrent(window_);
    glfwSwapInterval(1);
    const char* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const char* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    renderer_ = r ? r : "unknown";
    description_ = "GLFW window (" + renderer_ + "), OpenGL " + (v ? v : "?");
  }
  ~GlfwContext() override {
    if (window_) glfwDestroyWindow(window_);
    glfwTerminate();
  }
  void make_current() override { glfwMakeContextCurrent(window_); }
  std::string description() const override { return description_; }
  bool is_software() const override { return renderer_.find("llvmpipe") != std::string::npos; }
  void* native_window() const override { return window_; }
  void swap_buffers() override { glfwSwapBuffers(window_); }
  bool should_close() const override { return glfwWindowShouldClose(window_); }

 private:
  GLFWwindow* window_ = nullptr;
  std::string renderer_, description_;
};

}  // namespace

std::unique_ptr<WindowContext> create_window_context(int width, int height, const std::string& title) {
  return std::make_unique<GlfwContext>(width, height, title);
}

}  // namespace mock3d::render
