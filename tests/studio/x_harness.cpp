// Child processes with piped output, xdotool input and xwd readback (x_harness.h, xwd.h).
#include "x_harness.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <unordered_map>

#include "mock3d/core/error.h"
#include "xwd.h"

extern char** environ;

namespace mock3d::test {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

std::string join_argv(const std::vector<std::string>& argv) {
  std::string text;
  for (const std::string& arg : argv) {
    if (!text.empty()) text += ' ';
    text += arg;
  }
  return text;
}

void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

/// Appends what `fd` (non-blocking) holds now to `into`; closes it and sets it to -1 at EOF.
void drain(int& fd, std::string& into) {
  char buffer[65536];
  while (fd >= 0) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      into.append(buffer, std::size_t(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      return;
    } else {
      close_fd(fd);  // EOF or a real error: nothing more will come
    }
  }
}

/// Milliseconds left until `deadline` for poll(): 0 when past, rounded up otherwise.
int poll_ms(Clock::time_point deadline) {
  const auto left = deadline - Clock::now();
  if (left <= Clock::duration::zero()) return 0;
  const auto ms = std::chrono::ceil<milliseconds>(left).count();
  return int(std::min<long long>(ms, 1 << 30));
}

/// waitpid status to the header's convention: the exit status, or 128 + signal.
int decode_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

struct Spawned {
  pid_t pid = -1;
  int out = -1, err = -1;
};

/// posix_spawnp with stdin from /dev/null and stdout/stderr into fresh pipes (parent ends
/// non-blocking, close-on-exec). `extra_env` entries ("NAME=value") replace or extend environ.
Spawned spawn_piped(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env) {
  const std::string what = argv.empty() ? std::string("child") : argv[0];
  if (argv.empty()) fail(what, "no program to run (empty argv)");

  std::vector<std::string> env_storage;
  for (char** entry = environ; entry && *entry; ++entry) {
    const std::string current(*entry);
    const std::string name = current.substr(0, current.find('='));
    const bool replaced = std::any_of(extra_env.begin(), extra_env.end(),
                                      [&](const std::string& e) { return e.substr(0, e.find('=')) == name; });
    if (!replaced) env_storage.push_back(current);
  }
  for (const std::string& entry : extra_env) {
    if (entry.find('=') == std::string::npos) fail(what, "environment entry \"" + entry + "\" has no '='");
    env_storage.push_back(entry);
  }
  std::vector<char*> envp, args;
  for (std::string& entry : env_storage) envp.push_back(entry.data());
  envp.push_back(nullptr);
  std::vector<std::string> arg_storage = argv;
  for (std::string& arg : arg_storage) args.push_back(arg.data());
  args.push_back(nullptr);

  int out[2], err[2];
  if (::pipe2(out, O_CLOEXEC) != 0) fail(what, std::string("pipe: ") + std::strerror(errno));
  if (::pipe2(err, O_CLOEXEC) != 0) {
    const int e = errno;
    ::close(out[0]);
    ::close(out[1]);
    fail(what, std::string("pipe: ") + std::strerror(e));
  }

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err[1], 2);

  // The child starts with no blocked signals and default dispositions for the ones a test
  // runner might have changed.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t empty, defaults;
  sigemptyset(&empty);
  sigemptyset(&defaults);
  for (int s : {SIGPIPE, SIGINT, SIGTERM, SIGHUP, SIGCHLD, SIGUSR1, SIGUSR2}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attr, &empty);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, args[0], &actions, &attr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(out[1]);
  ::close(err[1]);
  if (rc != 0) {
    ::close(out[0]);
    ::close(err[0]);
    fail(what, std::string("cannot start: ") + std::strerror(rc));
  }
  ::fcntl(out[0], F_SETFL, ::fcntl(out[0], F_GETFL) | O_NONBLOCK);
  ::fcntl(err[0], F_SETFL, ::fcntl(err[0], F_GETFL) | O_NONBLOCK);
  return {pid, out[0], err[0]};
}

struct ToolResult {
  int status = -1;
  std::string out, err;
};

/// Runs a short-lived program to completion, collecting its output; killed when it runs past
/// `timeout` (then Error).
ToolResult run_tool(const std::vector<std::string>& argv, milliseconds timeout = milliseconds(10000)) {
  Spawned child = spawn_piped(argv, {});
  ToolResult result;
  const auto deadline = Clock::now() + timeout;
  while (child.out >= 0 || child.err >= 0) {
    pollfd fds[2] = {{child.out, POLLIN, 0}, {child.err, POLLIN, 0}};
    const int ready = ::poll(fds, 2, poll_ms(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0 && Clock::now() >= deadline) {
      ::kill(child.pid, SIGKILL);
      ::waitpid(child.pid, nullptr, 0);
      close_fd(child.out);
      close_fd(child.err);
      fail(join_argv(argv), "did not finish within " + std::to_string(timeout.count()) + " ms");
    }
    if (fds[0].revents) drain(child.out, result.out);
    if (fds[1].revents) drain(child.err, result.err);
  }
  int status = 0;
  while (::waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.status = decode_status(status);
  return result;
}

/// run_tool, throwing Error unless the program exits with status 0.
std::string run_checked(const std::vector<std::string>& argv, milliseconds timeout = milliseconds(10000)) {
  ToolResult result = run_tool(argv, timeout);
  if (result.status != 0) {
    std::string err = result.err;
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    std::replace(err.begin(), err.end(), '\n', ' ');
    fail(join_argv(argv), "exited with status " + std::to_string(result.status) + (err.empty() ? "" : ": " + err));
  }
  return result.out;
}

std::string window_arg(unsigned long window) {
  return std::to_string(window);
}

// --- XWD -----------------------------------------------------------------------------------------

std::uint32_t read_be32(const std::string& bytes, std::size_t offset) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + offset;
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | std::uint32_t(p[3]);
}

std::uint16_t read_be16(const std::string& bytes, std::size_t offset) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data()) + offset;
  return std::uint16_t((unsigned(p[0]) << 8) | unsigned(p[1]));
}

/// One colour component of a TrueColor pixel as an 8-bit value over 255.
float mask_component(std::uint32_t pixel, std::uint32_t mask) {
  int shift = 0;
  while (((mask >> shift) & 1u) == 0) ++shift;
  const std::uint32_t max = mask >> shift;
  const std::uint32_t value = (pixel & mask) >> shift;
  const double k = std::round(double(value) * 255.0 / double(max));
  return float(k / 255.0);
}

}  // namespace

Image decode_xwd(const std::string& bytes, const std::string& where) {
  constexpr std::size_t header_fields = 25, header_bytes = header_fields * 4;
  if (bytes.size() < header_bytes) {
    fail(where, "not an XWD file: " + std::to_string(bytes.size()) + " bytes, shorter than its header");
  }
  std::uint32_t h[header_fields];
  for (std::size_t i = 0; i < header_fields; ++i) h[i] = read_be32(bytes, 4 * i);
  const std::uint32_t header_size = h[0], file_version = h[1], pixmap_format = h[2];
  const std::uint32_t width = h[4], height = h[5], byte_order = h[7];
  const std::uint32_t bits_per_pixel = h[11], bytes_per_line = h[12], visual_class = h[13];
  const std::uint32_t red_mask = h[14], green_mask = h[15], blue_mask = h[16], ncolors = h[19];

  if (file_version != 7) fail(where, "XWD file version " + std::to_string(file_version) + ", expected 7");
  if (pixmap_format != 2) {
    fail(where, "XWD pixmap format " + std::to_string(pixmap_format) + ", only ZPixmap (2) is read");
  }
  if (header_size < header_bytes || header_size > bytes.size()) {
    fail(where, "XWD header size " + std::to_string(header_size) + " is outside the file");
  }
  if (width == 0 || height == 0 || width > 65536 || height > 65536) {
    fail(where, "XWD image size " + std::to_string(width) + "x" + std::to_string(height) + " is not plausible");
  }
  if (bits_per_pixel != 8 && bits_per_pixel != 16 && bits_per_pixel != 24 && bits_per_pixel != 32) {
    fail(where, "XWD bits per pixel " + std::to_string(bits_per_pixel) + " is not supported (8, 16, 24, 32)");
  }
  if (byte_order > 1) fail(where, "XWD byte order " + std::to_string(byte_order) + " is neither 0 nor 1");
  const std::size_t pixel_bytes = bits_per_pixel / 8;
  if (std::size_t(bytes_per_line) < std::size_t(width) * pixel_bytes) {
    fail(where, "XWD bytes per line " + std::to_string(bytes_per_line) + " is too small for " + std::to_string(width) +
                    " pixels of " + std::to_string(bits_per_pixel) + " bits");
  }
  if (ncolors > 65536) fail(where, "XWD colormap of " + std::to_string(ncolors) + " entries is not plausible");
  const std::size_t colors_offset = header_size;
  const std::size_t pixels_offset = colors_offset + std::size_t(ncolors) * 12;
  const std::size_t pixels_size = std::size_t(height) * std::size_t(bytes_per_line);
  if (pixels_offset > bytes.size() || bytes.size() - pixels_offset < pixels_size) {
    fail(where, "XWD file truncated: " + std::to_string(bytes.size()) + " bytes, " +
                    std::to_string(pixels_offset + pixels_size) + " needed for " + std::to_string(width) + "x" +
                    std::to_string(height));
  }

  // TrueColor (4) and DirectColor (5) carry the colour in the pixel; the others index a colormap.
  const bool masked = visual_class == 4 || visual_class == 5;
  if (masked && (red_mask == 0 || green_mask == 0 || blue_mask == 0)) {
    fail(where, "XWD TrueColor image without colour masks");
  }
  std::unordered_map<std::uint32_t, std::array<float, 3>> colormap;
  if (!masked) {
    for (std::size_t i = 0; i < ncolors; ++i) {
      const std::size_t at = colors_offset + 12 * i;
      std::array<float, 3> rgb{};
      for (int c = 0; c < 3; ++c) {
        rgb[std::size_t(c)] = float(std::round(read_be16(bytes, at + 4 + 2 * std::size_t(c)) / 257.0) / 255.0);
      }
      colormap[read_be32(bytes, at)] = rgb;
    }
  }

  Image image(int(width), int(height), 3, 0.0f, Encoding::SRGB);
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data()) + pixels_offset;
  for (std::uint32_t v = 0; v < height; ++v) {
    const unsigned char* row = data + std::size_t(v) * bytes_per_line;
    float* out = image.row(int(v));
    for (std::uint32_t u = 0; u < width; ++u, out += 3) {
      const unsigned char* p = row + std::size_t(u) * pixel_bytes;
      std::uint32_t pixel = 0;
      for (std::size_t b = 0; b < pixel_bytes; ++b) {
        const std::size_t shift = byte_order == 0 ? 8 * b : 8 * (pixel_bytes - 1 - b);  // 0: LSBFirst
        pixel |= std::uint32_t(p[b]) << shift;
      }
      if (masked) {
        out[0] = mask_component(pixel, red_mask);
        out[1] = mask_component(pixel, green_mask);
        out[2] = mask_component(pixel, blue_mask);
      } else {
        const auto found = colormap.find(pixel);
        if (found == colormap.end()) {
          fail(where, "XWD pixel (" + std::to_string(u) + ", " + std::to_string(v) + ") value " +
                          std::to_string(pixel) + " is not in the file's colormap");
        }
        std::copy(found->second.begin(), found->second.end(), out);
      }
    }
  }
  return image;
}

// --- Child -----------------------------------------------------------------------------------------

Child::Child(const std::vector<std::string>& argv, const std::vector<std::string>& extra_env) {
  const Spawned spawned = spawn_piped(argv, extra_env);
  pid_ = spawned.pid;
  out_ = spawned.out;
  err_ = spawned.err;
}

Child::~Child() {
  if (!reaped_ && pid_ > 0) {
    ::kill(pid_, SIGKILL);
    while (::waitpid(pid_, nullptr, 0) < 0 && errno == EINTR) {
    }
  }
  close_fd(out_);
  close_fd(err_);
}

std::optional<std::string> Child::read_line(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    const std::size_t newline = buffer_.find('\n');
    if (newline != std::string::npos) {
      lines_.push_back(buffer_.substr(0, newline));
      buffer_.erase(0, newline + 1);
      return lines_.back();
    }
    if (out_ < 0) {  // EOF: an unterminated last line still counts, then nothing
      if (buffer_.empty()) return std::nullopt;
      lines_.push_back(std::move(buffer_));
      buffer_.clear();
      return lines_.back();
    }
    pollfd fds[2] = {{out_, POLLIN, 0}, {err_, POLLIN, 0}};  // stderr drained too, so it never fills
    const int ready = ::poll(fds, 2, poll_ms(deadline));
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) fail("child " + std::to_string(pid_), std::string("poll: ") + std::strerror(errno));
    if (fds[1].revents) drain(err_, err_text_);
    if (fds[0].revents) {
      drain(out_, buffer_);
    } else if (Clock::now() >= deadline) {
      return std::nullopt;
    }
  }
}

std::optional<std::string> Child::wait_for(const std::string& prefix, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    const auto left = std::max(milliseconds(0), std::chrono::ceil<milliseconds>(deadline - Clock::now()));
    std::optional<std::string> line = read_line(left);
    if (!line) return std::nullopt;
    if (line->compare(0, prefix.size(), prefix) == 0) return line;
    if (Clock::now() >= deadline) return std::nullopt;  // a chatty child cannot keep us here
  }
}

std::string Child::stderr_text() {
  drain(err_, err_text_);
  return err_text_;
}

void Child::kill(int signal) {
  if (!reaped_ && pid_ > 0) ::kill(pid_, signal);
}

int Child::wait(std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!reaped_) {
    int status = 0;
    const pid_t done = ::waitpid(pid_, &status, WNOHANG);
    if (done == pid_) {
      reaped_ = true;
      status_ = decode_status(status);
      break;
    }
    if (done < 0 && errno != EINTR) {  // not our child any more (reaped elsewhere): nothing to wait for
      reaped_ = true;
      status_ = -1;
      break;
    }
    // Keep the pipes flowing so a chatty child cannot block on a full pipe while we wait.
    drain(out_, buffer_);
    drain(err_, err_text_);
    if (Clock::now() >= deadline) return -1;
    std::this_thread::sleep_for(milliseconds(2));
  }
  return status_;
}

bool Child::running() {
  return wait(milliseconds(0)) == -1 && !reaped_;
}

// --- xdotool ---------------------------------------------------------------------------------------

unsigned long find_window(int pid, std::chrono::milliseconds timeout) {
  const auto deadline = Clock::now() + timeout;
  for (;;) {
    const ToolResult found = run_tool({"xdotool", "search", "--onlyvisible", "--pid", std::to_string(pid)});
    if (found.status == 0) {
      const unsigned long window = std::strtoul(found.out.c_str(), nullptr, 10);  // the first line
      if (window != 0) return window;
    }
    if (Clock::now() >= deadline) return 0;
    std::this_thread::sleep_for(milliseconds(25));
  }
}

void mouse_move(unsigned long window, int x, int y) {
  run_checked({"xdotool", "mousemove", "--window", window_arg(window), std::to_string(x), std::to_string(y)});
}

void mouse_down(int button) {
  run_checked({"xdotool", "mousedown", std::to_string(button)});
}

void mouse_up(int button) {
  run_checked({"xdotool", "mouseup", std::to_string(button)});
}

void drag(unsigned long window, int x0, int y0, int x1, int y1, int steps, int step_ms, int button) {
  steps = std::max(steps, 1);
  const milliseconds pause(std::max(step_ms, 0));
  mouse_move(window, x0, y0);
  std::this_thread::sleep_for(pause);
  mouse_down(button);
  for (int i = 1; i <= steps; ++i) {
    std::this_thread::sleep_for(pause);
    const double t = double(i) / double(steps);
    mouse_move(window, int(std::lround(x0 + (x1 - x0) * t)), int(std::lround(y0 + (y1 - y0) * t)));
  }
  std::this_thread::sleep_for(pause);
  mouse_up(button);
}

// Keys go through XTEST to the focused window (as a person's would), so the window is focused
// first; `key --window` would use XSendEvent, which toolkits may treat differently.
void key(unsigned long window, const std::string& keys) {
  run_checked({"xdotool", "windowfocus", window_arg(window), "key", keys});
}

void type_text(unsigned long window, const std::string& text) {
  run_checked({"xdotool", "windowfocus", window_arg(window), "type", "--", text});
}

void scroll(unsigned long window, int x, int y, int clicks) {
  std::vector<std::string> argv = {"xdotool",          "mousemove",       "--window",
                                   window_arg(window), std::to_string(x), std::to_string(y)};
  if (clicks != 0) {
    const std::vector<std::string> click = {
        "click",   "--repeat", std::to_string(std::abs(clicks)),
        "--delay", "10",       clicks > 0 ? "4" : "5"};  // X buttons 4/5: wheel up/down
    argv.insert(argv.end(), click.begin(), click.end());
  }
  run_checked(argv);
}

// --- xwd -------------------------------------------------------------------------------------------

Image capture_window(unsigned long window) {
  const std::vector<std::string> argv = {"xwd", "-id", window_arg(window), "-silent", "-nobdrs"};
  return decode_xwd(run_checked(argv), join_argv(argv));
}

bool have_display() {
  static std::string checked_display;
  static bool checked = false, answer = false;
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') return false;
  if (checked && checked_display == display) return answer;
  try {
    answer = run_tool({"xdotool", "getdisplaygeometry"}, milliseconds(5000)).status == 0;
  } catch (const Error&) {
    answer = false;  // xdotool missing or hung
  }
  checked = true;
  checked_display = display;
  return answer;
}

}  // namespace mock3d::test
