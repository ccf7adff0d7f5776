// studio_x_probe: a tiny GLFW + OpenGL window for the X harness's own tests (test_x_harness.cpp).
//
// Opens a 400x300 window and draws a known pattern: the top 200 rows red on the left half and
// blue on the right half, the bottom 100 rows in a background colour, dark grey (32, 32, 32) at
// first, green (0, 255, 0) after a left-button press and yellow (255, 255, 0) after key 'a'.
// Prints, one line each, flushed, window-relative integer coordinates:
//   ready                      after the first frames are on screen
//   press X Y / release X Y    left button
//   motion X Y                 cursor motion while the left button is held
//   button N press|release X Y other buttons (GLFW numbering)
//   key NAME                   a key press (NAME as GLFW names it, or its key code)
//   char C                     a typed character (ASCII; others as U+XXXX)
//   scroll DX DY               the wheel
// Exits when the window is closed.
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <epoxy/gl.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace {

struct Colour {
  float r, g, b;
};

Colour background{32 / 255.0f, 32 / 255.0f, 32 / 255.0f};
bool dragging = false;

void say(const char* format, ...) {
  va_list args;
  va_start(args, format);
  std::vfprintf(stdout, format, args);
  va_end(args);
  std::fputc('\n', stdout);
  std::fflush(stdout);
}

void cursor(GLFWwindow* window, int* x, int* y) {
  double cx = 0, cy = 0;
  glfwGetCursorPos(window, &cx, &cy);
  *x = int(std::floor(cx));
  *y = int(std::floor(cy));
}

void on_button(GLFWwindow* window, int button, int action, int /*mods*/) {
  int x = 0, y = 0;
  cursor(window, &x, &y);
  if (button == GLFW_MOUSE_BUTTON_LEFT) {
    dragging = action == GLFW_PRESS;
    if (dragging) background = {0.0f, 1.0f, 0.0f};
    say("%s %d %d", dragging ? "press" : "release", x, y);
  } else {
    say("button %d %s %d %d", button, action == GLFW_PRESS ? "press" : "release", x, y);
  }
}

void on_motion(GLFWwindow* /*window*/, double x, double y) {
  if (dragging) say("motion %d %d", int(std::floor(x)), int(std::floor(y)));
}

void on_key(GLFWwindow* /*window*/, int key, int scancode, int action, int /*mods*/) {
  if (action != GLFW_PRESS) return;
  if (key == GLFW_KEY_A) background = {1.0f, 1.0f, 0.0f};
  const char* name = glfwGetKeyName(key, scancode);
  if (name != nullptr) {
    say("key %s", name);
  } else {
    say("key %d", key);
  }
}

void on_char(GLFWwindow* /*window*/, unsigned int codepoint) {
  if (codepoint >= 0x20 && codepoint < 0x7f) {
    say("char %c", char(codepoint));
  } else {
    say("char U+%04X", codepoint);
  }
}

void on_scroll(GLFWwindow* /*window*/, double dx, double dy) {
  say("scroll %g %g", dx, dy);
}

void on_error(int code, const char* description) {
  std::fprintf(stderr, "studio_x_probe: GLFW error %d: %s\n", code, description);
}

void draw(GLFWwindow* window) {
  int width = 0, height = 0;
  glfwGetFramebufferSize(window, &width, &height);
  glViewport(0, 0, width, height);
  glDisable(GL_SCISSOR_TEST);
  glClearColor(background.r, background.g, background.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  // GL counts rows from the bottom: the window's top 200 rows are [height - 200, height).
  const int band = std::min(200, height);
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, height - band, width / 2, band);
  glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glScissor(width / 2, height - band, width - width / 2, band);
  glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
}

}  // namespace

int main() {
  glfwSetErrorCallback(on_error);
  if (!glfwInit()) return 1;
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  GLFWwindow* window = glfwCreateWindow(400, 300, "studio_x_probe", nullptr, nullptr);
  if (window == nullptr) {
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(0);
  glfwSetMouseButtonCallback(window, on_button);
  glfwSetCursorPosCallback(window, on_motion);
  glfwSetKeyCallback(window, on_key);
  glfwSetCharCallback(window, on_char);
  glfwSetScrollCallback(window, on_scroll);

  for (int frame = 0; !glfwWindowShouldClose(window); ++frame) {
    draw(window);
    glfwSwapBuffers(window);
    if (frame == 2) {
      glFinish();
      say("ready");
    }
    glfwWaitEventsTimeout(0.01);
  }
  glfwDestroyWindow(window);
  glfwTerminate();
  return 0;
}
