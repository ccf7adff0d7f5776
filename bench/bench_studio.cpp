// The studio while a light is dragged: the 512^2 full-stack torus of `mock3d-bench-render --cost`
// (ambient occlusion, shadows, reflection, refraction) opened in `mock3d studio --trace`, its
// light handle dragged along an arc with real X input (xdotool, as tests/studio does), once with
// the automatic coarser preview and once with `--preview 1` (full quality at every step). From the
// studio's own trace: the render time and the frame period of each frame that rendered while the
// handle moved, and, after the release, the time until the full render is on screen. Writes the
// "studio" section of DIR/performance.md.
//
//   mock3d-bench-studio [--out DIR] [--size N] [--repeats R]
//
// Needs an X display; without one it runs itself again under `xvfb-run -a`.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bench_scenes.h"
#include "bench_support.h"
#include "mock3d/core/error.h"
#include "x_harness.h"

namespace fs = std::filesystem;
using namespace mock3d;
using namespace std::chrono_literals;
using bench::fmt;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Stamped {
  Clock::time_point t;
  std::string line;
};

struct Drag {
  std::vector<double> render_ms, frame_ms;  ///< per frame that rendered while the handle moved
  double release_ms = 0;                    ///< mouse up -> the full render's trace line
  double full_ms = 0;                       ///< that render's own time
  int steps = 0;
};

/// One studio session: open the scene, then `drags` times drag the light's handle along half a
/// turn about the image centre and release (the automatic preview may adapt between drags).
std::vector<Drag> drag_session(const std::string& scene, int preview, int drags) {
  test::Child studio({MOCK3D_CLI, "studio", "--trace", "--size", "1400x900", "--preview", std::to_string(preview), scene});
  const auto ready = studio.wait_for("ready", 120s);
  if (!ready) fail("studio", "did not get ready: " + studio.stderr_text());
  const unsigned long win = test::find_window(studio.pid(), 10s);
  if (!win) fail("studio", "no window");
  int ix = 0, iy = 0, iw = 0, ih = 0, hx = 0, hy = 0;
  double zoom = 0, lx, ly, lz;
  char kind[16] = {};  // point or directional: either has a handle to drag
  for (const std::string& l : studio.lines()) {
    std::sscanf(l.c_str(), "layout image %d %d %d %d zoom %lf", &ix, &iy, &iw, &ih, &zoom);
    std::sscanf(l.c_str(), "light 0 %15s %lf %lf %lf handle %d %d", kind, &lx, &ly, &lz, &hx, &hy);
  }
  if (iw == 0 || hx == 0) fail("studio", "no layout or light in the trace");

  // Every line with the time it arrived, read while this thread moves the mouse.
  std::vector<Stamped> lines;
  std::mutex m;
  std::atomic<bool> stop{false};
  std::thread reader([&] {
    while (!stop) {
      auto line = studio.read_line(50ms);
      if (!line) continue;
      std::lock_guard<std::mutex> lock(m);
      lines.push_back({Clock::now(), *line});
    }
  });
  struct Join {  // also when an xdotool call throws
    std::atomic<bool>& stop;
    std::thread& t;
    ~Join() {
      stop = true;
      if (t.joinable()) t.join();
    }
  } join{stop, reader};

  // Each drag starts on the handle and follows half a turn about the image centre at 0.3 of the
  // image's side (reaching that radius over its first ten steps), there and back again.
  const double cx = ix + 0.5 * iw, cy = iy + 0.5 * ih, R = 0.3 * iw;
  std::vector<Clock::time_point> downs, ups;
  std::vector<Drag> out(static_cast<std::size_t>(drags));
  for (int k = 0; k < drags; ++k) {
    {  // the handle where the last light line put it
      std::lock_guard<std::mutex> lock(m);
      for (const Stamped& st : lines) std::sscanf(st.line.c_str(), "light 0 %15s %lf %lf %lf handle %d %d", kind, &lx, &ly, &lz, &hx, &hy);
    }
    Drag& d = out[std::size_t(k)];
    d.steps = 60;
    const double r0 = std::hypot(hx - cx, hy - cy), a = std::atan2(hy - cy, hx - cx);
    test::mouse_move(win, hx, hy);
    std::this_thread::sleep_for(300ms);
    downs.push_back(Clock::now());
    test::mouse_down();
    const double dir = k % 2 == 0 ? -1.0 : 1.0;
    for (int i = 1; i <= d.steps; ++i) {
      const double b = a + dir * kPi * i / d.steps, r = i >= 10 ? R : r0 + (R - r0) * i / 10.0;
      test::mouse_move(win, int(std::lround(cx + r * std::cos(b))), int(std::lround(cy + r * std::sin(b))));
      std::this_thread::sleep_for(8ms);
    }
    ups.push_back(Clock::now());
    test::mouse_up();
    std::this_thread::sleep_for(3s);
  }
  stop = true;
  reader.join();

  // While it moved: each render line, and the frame line that follows it (the period of the
  // frame that rendered, input and interface included). After the release: the full render.
  for (int k = 0; k < drags; ++k) {
    Drag& d = out[std::size_t(k)];
    const auto down = downs[std::size_t(k)], up = ups[std::size_t(k)];
    const auto end = k + 1 < drags ? downs[std::size_t(k) + 1] : Clock::time_point::max();
    bool after_render = false;
    for (const Stamped& s : lines) {
      if (s.t < down || s.t >= end) continue;
      double v = 0;
      char what[16] = {};
      if (s.t < up && std::sscanf(s.line.c_str(), "render %15s %lf", what, &v) == 2) {
        d.render_ms.push_back(v);
        after_render = true;
      } else if (s.t < up && after_render && std::sscanf(s.line.c_str(), "frame %lf", &v) == 1) {
        d.frame_ms.push_back(v);
        after_render = false;
      } else if (s.t >= up && d.release_ms == 0 && std::sscanf(s.line.c_str(), "render full %lf", &v) == 1) {
        d.release_ms = std::chrono::duration<double, std::milli>(s.t - up).count();
        d.full_ms = v;
      }
    }
  }
  if (std::getenv("MOCK3D_BENCH_STUDIO_DUMP"))
    for (const Stamped& s : lines)
      std::fprintf(stderr, "%8.1f %s\n", std::chrono::duration<double, std::milli>(s.t - downs[0]).count(), s.line.c_str());
  studio.kill(SIGKILL);
  studio.wait(10s);
  // The edit was never saved: without this the next session would open on the recovery offer.
  std::error_code ec;
  const fs::path p(scene);
  fs::remove(p.parent_path() / ("." + p.filename().string() + ".autosave"), ec);
  return out;
}

/// Without a display: run this program again under xvfb-run (once).
void ensure_display(int argc, char** argv) {
  if (test::have_display()) return;
  if (std::getenv("MOCK3D_BENCH_STUDIO_XVFB")) fail("display", "no X display even under xvfb-run");
  setenv("MOCK3D_BENCH_STUDIO_XVFB", "1", 1);
  std::vector<std::string> a = {"xvfb-run", "-a", "-s", "-screen 0 1600x1000x24"};
  for (int i = 0; i < argc; ++i) a.push_back(argv[i]);
  std::vector<char*> c;
  for (std::string& s : a) c.push_back(s.data());
  c.push_back(nullptr);
  execvp("xvfb-run", c.data());
  fail("display", "no X display and xvfb-run could not be started (apt install xvfb)");
}

/// The three rows of one scene: the default preview's first drag (1/2 of the size at 512^2), its
/// later drags (coarser if the first one's renders took over 60 ms), and full quality at every
/// step; and a line on how they compare with the target of 10 frames/s.
struct SceneRows {
  std::vector<std::vector<std::string>> rows;
  std::string note;
};

SceneRows drag_rows(const std::string& scene, const std::string& name, int repeats) {
  struct Row {
    std::string name;
    std::vector<double> render, frame, release, full;
    int renders = 0, steps = 0;
  };
  Row rows_of[3] = {{"default preview, first drag", {}, {}, {}, {}, 0, 0},
                    {"default preview, later drags", {}, {}, {}, {}, 0, 0},
                    {"full quality at every step (`--preview 1`)", {}, {}, {}, {}, 0, 0}};
  auto add = [](Row& row, const Drag& d) {
    row.render.insert(row.render.end(), d.render_ms.begin(), d.render_ms.end());
    row.frame.insert(row.frame.end(), d.frame_ms.begin(), d.frame_ms.end());
    row.release.push_back(d.release_ms);
    row.full.push_back(d.full_ms);
    row.renders += int(d.render_ms.size());
    row.steps += d.steps;
  };
  for (int r = 0; r < repeats; ++r) {
    const std::vector<Drag> p = drag_session(scene, 0, 3);
    add(rows_of[0], p[0]);
    add(rows_of[1], p[1]);
    add(rows_of[1], p[2]);
    const std::vector<Drag> f = drag_session(scene, 1, 1);
    add(rows_of[2], f[0]);
    std::fprintf(stderr, "%s, run %d: preview renders %.0f, %.0f, %.0f ms; full quality %.0f ms; full after release %.0f ms\n",
                 name.c_str(), r + 1, bench::median(p[0].render_ms), bench::median(p[1].render_ms),
                 bench::median(p[2].render_ms), bench::median(f[0].render_ms), p[0].release_ms);
  }
  SceneRows out;
  double frame_of[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    Row& row = rows_of[k];
    if (row.frame.empty()) fail("studio", "no frame rendered while the handle moved (" + name + ", " + row.name + ")");
    frame_of[k] = bench::median(row.frame);
    out.rows.push_back({k == 0 ? name : "", row.name, fmt("%.1f", bench::median(row.render)), fmt("%.1f", frame_of[k]),
                        fmt("%.0f", 1000.0 / frame_of[k]), fmt("%d of %d", row.renders, row.steps),
                        fmt("%.0f", bench::median(row.release)), fmt("%.0f", bench::median(row.full))});
  }
  out.note = fmt("- %s: the default preview's frames are %.1f (first drag) and %.1f (later drags) times faster than full "
                 "quality's; the target while dragging is 100 ms a frame (10 frames/s) or less: %s on the first drag, %s on "
                 "later ones, %s at full quality.\n",
                 name.c_str(), frame_of[2] / frame_of[0], frame_of[2] / frame_of[1], frame_of[0] <= 100 ? "met" : "not met",
                 frame_of[1] <= 100 ? "met" : "not met", frame_of[2] <= 100 ? "met" : "not met");
  out.note[2] = char(std::toupper(static_cast<unsigned char>(out.note[2])));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string out = "docs";
    int size = 512, repeats = 3;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--out" && i + 1 < argc) out = argv[++i];
      else if (a == "--size" && i + 1 < argc) size = std::atoi(argv[++i]);
      else if (a == "--repeats" && i + 1 < argc) repeats = std::atoi(argv[++i]);
      else fail(a, "usage: mock3d-bench-studio [--out DIR] [--size N] [--repeats R]");
    }
    if (size < 64 || size > 2048) fail("--size", "must be 64 to 2048");
    if (repeats < 1) fail("--repeats", "must be >= 1");
    ensure_display(argc, argv);

    bench::Bench b = bench::torus_scene(size);
    bench::enable_all(b.scene.layers[0]);
    const std::string dir = (fs::temp_directory_path() / fmt("mock3d-bench-studio-%d", int(::getpid()))).string();
    const std::string torus = bench::write_bench_scene(b, dir);
    // The bundled demo, as `make demo` writes it: the scene the README opens in the studio.
    const std::string examples = (fs::path(dir) / "examples").string();
    {
      test::Child make({MOCK3D_CLI, "make-examples", examples});
      if (make.wait(120s) != 0) fail("make-examples", "could not write the example scenes: " + make.stderr_text());
    }
    const std::string demo = (fs::path(examples) / "demo" / "scene.json").string();

    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> notes;
    const std::string torus_name = fmt("the %d^2 torus", size);
    for (const auto& [scene, name] : {std::pair{torus, torus_name}, std::pair{demo, std::string("the demo")}}) {
      const SceneRows r = drag_rows(scene, name, repeats);
      rows.insert(rows.end(), r.rows.begin(), r.rows.end());
      notes.push_back(r.note);
    }
    fs::remove_all(dir);

    std::string md = "## The studio (`mock3d studio`): a light dragged\n\n";
    md += fmt("Measured on %s, Mesa llvmpipe, under Xvfb, with `build/bench/mock3d-bench-studio` (medians of %d drags of 60 "
              "steps each, 8 ms apart, of the first light). Two scenes: the %d^2 full-stack torus (one layer: ambient "
              "occlusion, shadows, reflection, refraction), and the bundled demo that the README opens in the studio "
              "(640 x 480, a painted wall and three cards: self and cast shadows between cards, reflections, "
              "refraction). Frame: the period of a frame that rendered, input and interface included (the studio's "
              "`frame` trace); after release: from the mouse button's release to the full render's trace line.\n\n",
              bench::machine_description().c_str(), repeats, size);
    md += bench::markdown_table({"scene", "while dragging", "render ms", "frame ms", "frames/s", "renders / mouse steps",
                                 "full render on screen after release, ms", "that render, ms"},
                                rows);
    md += "\n";
    for (const std::string& n : notes) md += n;
    bench::write_section((fs::path(out) / "performance.md").string(), "studio", md);
    std::printf("%s\n", (fs::path(out) / "performance.md").string().c_str());
    return 0;
  } catch (const Error& e) {
    std::fprintf(stderr, "mock3d-bench-studio: error: %s\n", e.what());
    return 2;
  }
}
