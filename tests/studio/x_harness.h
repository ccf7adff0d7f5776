#pragma once
// Driving a real X11 window from a test (the studio's tests, tests/studio): a child process with
// its stdout read line by line, real input events through xdotool, and the window read back
// through xwd. Runs where DISPLAY names an X server (CTest starts the studio tests under
// xvfb-run).
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "mock3d/core/image.h"

namespace mock3d::test {

/// A child process (argv[0] found on PATH or an absolute path) with its stdout (and, separately,
/// its stderr) captured through pipes; killed (SIGKILL) and reaped when destroyed.
class Child {
 public:
  explicit Child(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env = {});
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  int pid() const { return pid_; }
  /// The next line of stdout (without its newline) within `timeout`, or nullopt (timeout or EOF).
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);
  /// Reads lines until one starts with `prefix`, returning it; nullopt on timeout or EOF. Lines
  /// read on the way are kept in lines() too.
  std::optional<std::string> wait_for(const std::string& prefix, std::chrono::milliseconds timeout);
  /// Every stdout line read so far.
  const std::vector<std::string>& lines() const { return lines_; }
  /// Everything on stderr so far (non-blocking read of what is there).
  std::string stderr_text();
  /// Sends a signal (SIGKILL by default).
  void kill(int signal = 9);
  /// Waits for the process to end within `timeout`; its exit status, or -1 (still running) or
  /// 128 + signal when killed.
  int wait(std::chrono::milliseconds timeout);
  bool running();

 private:
  int pid_ = -1, out_ = -1, err_ = -1;
  std::string buffer_, err_text_;
  std::vector<std::string> lines_;
  int status_ = -1;
  bool reaped_ = false;
};

/// xdotool: the id of the first visible window of process `pid`, within `timeout` (0 if none).
unsigned long find_window(int pid, std::chrono::milliseconds timeout);

/// Real input to a window (xdotool). Coordinates are window-relative pixels.
void mouse_move(unsigned long window, int x, int y);
void mouse_down(int button = 1);
void mouse_up(int button = 1);
/// Press at (x0, y0), move in `steps` steps (each `step_ms` apart) to (x1, y1), release.
void drag(unsigned long window, int x0, int y0, int x1, int y1, int steps = 12, int step_ms = 30, int button = 1);
/// xdotool key syntax: "ctrl+z", "ctrl+shift+z", "Return", "F12".
void key(unsigned long window, const std::string& keys);
void type_text(unsigned long window, const std::string& text);
/// Scroll the wheel at (x, y): positive `clicks` up, negative down.
void scroll(unsigned long window, int x, int y, int clicks);

/// The window's pixels as X has them now (xwd -id), RGB (3 channels, sRGB, 8-bit values as
/// k/255), row 0 on top. Throws mock3d::Error when xwd fails or its output cannot be parsed.
Image capture_window(unsigned long window);

/// True when an X display is there (DISPLAY set and xdotool can talk to it).
bool have_display();

}  // namespace mock3d::test
