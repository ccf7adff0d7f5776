// Sketch solves (modeling/sketch.h): accuracy against time at 512^2, 1 MP and 4 MP, swept over
// the solver's tolerance, on two closed forms (a circle's normals are a hemisphere's; two
// concentric circles give the logarithm); the bundled sketches whole; and the incremental update
// after one curve point moves. Writes the "sketch" section of DIR/performance.md and
// DIR/sketch-accuracy-time.png (gnuplot).
//
//   mock3d-bench-sketch [--out DIR] [--sizes 512,1024,2048]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "bench_support.h"
#include "mock3d/core/error.h"
#include "mock3d/core/memory.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/sketches.h"
#include "mock3d/modeling/sketch.h"
#include "mock3d/modeling/sketch_file.h"

namespace fs = std::filesystem;
using namespace mock3d;
using mock3d::bench::fmt;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string num(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

std::string circle(double cx, double cy, double r, bool clockwise = false) {
  const std::string sweep = clockwise ? "1" : "0";
  return "M " + num(cx + r) + " " + num(cy) + " A " + num(r) + " " + num(r) + " 0 0 " + sweep + " " + num(cx - r) + " " +
         num(cy) + " A " + num(r) + " " + num(r) + " 0 0 " + sweep + " " + num(cx + r) + " " + num(cy) + " Z";
}

modeling::Sketch sketch_of(int n, const std::string& curves) {
  return modeling::parse_sketch("{\"format\": \"mock3d-sketch/1\", \"size\": [" + std::to_string(n) + ", " +
                                    std::to_string(n) + "], \"curves\": [" + curves + "]}",
                                "bench");
}

// The two closed forms, scaled with the canvas (n = 512 is the tests' geometry).
struct ClosedForm {
  std::string name;
  modeling::Sketch sketch;
  std::function<double(const modeling::SketchMaps&)> error;  ///< against the analytic answer
  std::string error_name;
};

ClosedForm hemisphere(int n) {
  const double k = n / 512.0, cx = 256.3 * k, cy = 255.7 * k, r = 200 * k;
  ClosedForm f{"circle -> hemisphere (2 channels)", sketch_of(n, "{\"type\": \"silhouette\", \"path\": \"" + circle(cx, cy, r) + "\"}"),
               {}, "p95 angle to the hemisphere (deg)"};
  f.error = [=](const modeling::SketchMaps& m) {
    std::vector<double> a;
    for (int v = 0; v < n; v += std::max(1, n / 512))
      for (int u = 0; u < n; u += std::max(1, n / 512)) {
        const double x = u + 0.5 - cx, y = -(v + 0.5 - cy);
        if (std::hypot(x, y) > r - 2.0 * k) continue;
        const double ex = x / r, ey = y / r, ez = std::sqrt(1 - ex * ex - ey * ey);
        const double c = ex * double(m.normal.at(u, v, 0)) + ey * double(m.normal.at(u, v, 1)) + ez * double(m.normal.at(u, v, 2));
        a.push_back(std::acos(std::clamp(c, -1.0, 1.0)) * 180 / kPi);
      }
    std::sort(a.begin(), a.end());
    return a[std::size_t(0.95 * double(a.size()))];
  };
  return f;
}

ClosedForm logarithm(int n) {
  const double k = n / 512.0, cx = 256.37 * k, cy = 255.81 * k, r1 = 60 * k, r2 = 150 * k, a = 0.8, b = -0.4;
  ClosedForm f{"concentric circles -> logarithm (1 channel)",
               sketch_of(n, "{\"type\": \"diffusion\", \"target\": \"displacement\", \"value\": 0.8, \"path\": \"" +
                                circle(cx, cy, r1) + "\"}, {\"type\": \"diffusion\", \"target\": \"displacement\", \"value\": -0.4, \"path\": \"" +
                                circle(cx, cy, r2, true) + "\"}"),
               {}, "max error / |b - a|"};
  f.error = [=](const modeling::SketchMaps& m) {
    double worst = 0;
    for (int v = 0; v < n; ++v)
      for (int u = 0; u < n; ++u) {
        const double rho = std::hypot(u + 0.5 - cx, v + 0.5 - cy);
        if (rho <= r1 || rho >= r2) continue;
        const double z = 2.0 * double(m.displacement.at(u, v)) - 1.0;
        worst = std::max(worst, std::fabs(z - (a + (b - a) * std::log(rho / r1) / std::log(r2 / r1))));
      }
    return worst / std::fabs(b - a);
  };
  return f;
}

struct Timed {
  modeling::SketchMaps maps;
  double ms = 0;
  int runs = 0;
};

// Median wall time of cold solves: one run when it takes over 3 s, else the median of 3 (5 under
// 0.3 s) after a first run that warms caches and the allocator.
Timed time_solve(const modeling::Sketch& s, const modeling::SketchOptions& o) {
  Timed t;
  auto once = [&] {
    const auto t0 = std::chrono::steady_clock::now();
    t.maps = modeling::solve_sketch(s, o);
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  const double first = once();
  if (first > 3000) {
    t.ms = first;
    t.runs = 1;
    return t;
  }
  std::vector<double> v;
  const int repeats = first < 300 ? 5 : 3;
  for (int i = 0; i < repeats; ++i) v.push_back(once());
  t.ms = bench::median(v);
  t.runs = repeats;
  return t;
}

int iterations(const modeling::SketchMaps& m) {
  int it = 0;
  for (const auto& r : m.solves) it = std::max(it, r.iterations);
  return it;
}
double residual(const modeling::SketchMaps& m) {
  double r = 0;
  for (const auto& s : m.solves) r = std::max(r, s.relative_residual);
  return r;
}

// Max |difference| of the decoded normals and the displacement between two solves.
double max_difference(const modeling::SketchMaps& a, const modeling::SketchMaps& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.normal.pixels.size(); ++i) d = std::max(d, double(std::fabs(a.normal.pixels[i] - b.normal.pixels[i])));
  for (std::size_t i = 0; i < a.displacement.pixels.size(); ++i)
    d = std::max(d, 2.0 * double(std::fabs(a.displacement.pixels[i] - b.displacement.pixels[i])));
  return d;
}

struct Row {
  std::string form;
  int n;
  double tolerance, ms;
  int runs, iterations;
  double residual, err_truth, err_ref;
};

std::vector<int> parse_sizes(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, ',');) out.push_back(std::stoi(part));
  return out;
}

bool plot(const std::vector<Row>& rows, const std::vector<int>& sizes, const std::string& png, const fs::path& tmp) {
  const char* colours[] = {"#2166ac", "#e08214", "#1b9e77"};
  std::ostringstream script;
  script << "set terminal pngcairo size 900,420 font 'DejaVu Sans,10'\nset output '" << png << "'\n"
         << "set multiplot layout 1,2 title 'Sketch solves: error against time (median wall time, 2 cores), tolerance 1e-2 .. 1e-6'\n"
         << "set logscale xy\nset grid\nset xlabel 'time (ms)'\nset key below font ',8'\n";
  int file = 0;
  for (const std::string form : {"circle -> hemisphere (2 channels)", "concentric circles -> logarithm (1 channel)"}) {
    script << "set title '" << form << "'\nset ylabel '"
           << (form[0] == 'c' && form[1] == 'i' ? "p95 angle to the hemisphere (deg)" : "max error / |b - a|") << "'\nplot ";
    bool first = true;
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      std::ostringstream data;
      for (const Row& r : rows)
        if (r.form == form && r.n == sizes[k]) data << r.ms << " " << std::max(r.err_truth, 1e-9) << "\n";
      const fs::path f = tmp / fmt("s%d.txt", file++);
      write_text_file(f.string(), data.str());
      script << (first ? "" : ", ") << "'" << f.string() << "' using 1:2 with linespoints pt 7 lw 2 lc rgb '" << colours[k % 3]
             << "' title '" << sizes[k] << "^2'";
      first = false;
    }
    script << "\n";
  }
  script << "unset multiplot\n";
  const fs::path gp = tmp / "plot.gp";
  write_text_file(gp.string(), script.str());
  return std::system(("gnuplot '" + gp.string() + "' 2>/dev/null").c_str()) == 0;
}

// One point of curve `curve` moved by a pixel and back, again and again, in a SketchSolver:
// the median update and its solves.
struct Incremental {
  double ms = 0;
  std::string solves, phases;
};
Incremental incremental(modeling::Sketch s, int curve, int repeats) {
  modeling::SketchSolver solver;
  solver.solve(s);
  std::vector<double> t;
  std::string what, phases;
  for (int i = 0; i < repeats; ++i) {
    modeling::SketchCurve& c = s.curves[std::size_t(curve)];
    c.path.subpaths[0].start += glm::dvec2(0.8, 0.6) * (i % 2 ? -1.0 : 1.0);
    c.path_data = modeling::to_svg_path_data(c.path);
    const auto t0 = std::chrono::steady_clock::now();
    const modeling::SketchMaps& m = solver.solve(s);
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (i + 1 == repeats) {
      int solved = 0, reused = 0, it = 0;
      for (const auto& r : m.solves) {
        if (r.reused) ++reused;
        else {
          ++solved;
          it = std::max(it, r.iterations);
        }
      }
      what = fmt("%d re-solved warm (%d it), %d reused", solved, it, reused);
      for (const auto& [name, ms] : m.phases) phases += (phases.empty() ? "" : ", ") + fmt("%s %.0f", name.c_str(), ms);
    }
  }
  return {bench::median(t), what, phases};
}

}  // namespace

int main(int argc, char** argv) {
  mock3d::keep_freed_memory();
  std::string out = "docs";
  std::vector<int> sizes = {512, 1024, 2048};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--sizes" && i + 1 < argc) sizes = parse_sizes(argv[++i]);
    else {
      std::fprintf(stderr, "usage: %s [--out DIR] [--sizes 512,1024,2048]\n", argv[0]);
      return 2;
    }
  }
  try {
    fs::create_directories(out);
    std::vector<Row> rows;
    for (const int n : sizes)
      for (const ClosedForm& f : {hemisphere(n), logarithm(n)}) {
        modeling::SketchOptions tight;
        tight.tolerance = 1e-10;
        tight.max_iterations = 400;
        const modeling::SketchMaps reference = modeling::solve_sketch(f.sketch, tight);
        for (const double tol : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
          modeling::SketchOptions o;
          o.tolerance = tol;
          const Timed t = time_solve(f.sketch, o);
          rows.push_back({f.name, n, tol, t.ms, t.runs, iterations(t.maps), residual(t.maps), f.error(t.maps),
                          max_difference(t.maps, reference)});
          std::fprintf(stderr, "%5d %-45s tol %.0e %9.1f ms %3d it err %.3g\n", n, f.name.c_str(), tol, t.ms,
                       rows.back().iterations, rows.back().err_truth);
        }
      }
    std::vector<std::vector<std::string>> closed;
    for (const Row& r : rows)
      closed.push_back({r.form, fmt("%d^2", r.n), fmt("%.0e", r.tolerance), fmt("%.1f", r.ms), fmt("%d", r.runs),
                        fmt("%d", r.iterations), fmt("%.1e", r.residual), fmt("%.3g", r.err_truth), fmt("%.1e", r.err_ref)});

    // The bundled sketches, whole, at each size (cold, to the default tolerance 1e-4).
    std::vector<std::vector<std::string>> whole;
    std::vector<std::vector<std::string>> incr;
    for (const data::SketchExample& e : data::sketch_examples()) {
      const modeling::Sketch base = modeling::parse_sketch(e.json, e.name);
      for (const int n : sizes) {
        const modeling::Sketch s = modeling::scaled_sketch(base, n / 512.0);
        const Timed t = time_solve(s, {});
        std::string parts;
        for (const auto& r : t.maps.solves)
          parts += (parts.empty() ? "" : ", ") + fmt("%s %.0f", r.what.c_str(), r.ms);
        whole.push_back({e.name, fmt("%d^2", n), fmt("%.0f", t.ms), fmt("%d", t.runs), fmt("%zu", t.maps.solves.size()),
                         fmt("%d", iterations(t.maps)), fmt("%.1e", residual(t.maps)), parts});
        std::fprintf(stderr, "%-8s %5d whole %9.1f ms\n", e.name.c_str(), n, t.ms);
        if (n > 1024) continue;
        // The edit an artist makes most: a point of the main outline (the first silhouette that
        // is not the leaf's stem) or of the bottle's label step.
        int curve = 0;
        if (e.name == "leaf") curve = 1;
        if (e.name == "bottle") curve = 1;
        const Incremental inc = incremental(s, curve, 7);
        incr.push_back({e.name, fmt("%d^2", n), s.curves[std::size_t(curve)].name.empty() ? "the label's displacement step"
                                                                                            : "outline of " + s.curves[std::size_t(curve)].name,
                        fmt("%.1f", inc.ms), inc.solves, inc.phases});
        std::fprintf(stderr, "%-8s %5d incremental %7.1f ms (%s)\n", e.name.c_str(), n, inc.ms, inc.solves.c_str());
      }
    }
    const std::string png = (fs::path(out) / "sketch-accuracy-time.png").string();
    const fs::path tmp = fs::temp_directory_path() / ("mock3d-bench-sketch-" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    const bool plotted = plot(rows, sizes, fs::absolute(png).string(), tmp);
    fs::remove_all(tmp);

    std::ostringstream md;
    md << "## Sketching (`mock3d sketch`, `modeling::solve_sketch`, `modeling::SketchSolver`)\n\n"
       << "Machine: " << bench::machine_description()
       << ". Medians of 3 to 5 runs after a warm-up (one run above 3 s); solves use both cores (channels share one "
          "multigrid hierarchy; see docs/sketch-format.md, \"How a sketch is solved\").\n\n"
       << "### Accuracy against the solver's tolerance\n\n"
       << "Two closed forms (the tests' geometry scaled with the canvas): a circle's outward normals interpolated "
          "harmonically are exactly a hemisphere's; two concentric circles with values 0.8 and -0.4 give "
          "a + (b - a) ln(r/r1)/ln(r2/r1). Error against the closed form (what the discretisation leaves, the flattening "
          "at 0.01 px included), and max |difference| against the same sketch solved to 1e-10 (what the tolerance "
          "leaves).\n\n"
       << bench::markdown_table({"problem", "size", "tolerance", "ms", "runs", "iterations", "residual reached",
                                 "error vs closed form", "max diff vs converged"},
                                closed)
       << "\n" << (plotted ? "![error against time](sketch-accuracy-time.png)\n\n" : "")
       << "### The bundled sketches, whole\n\n"
       << "Every solve of the sketch, cold, to the default tolerance 1e-4 (`solve_sketch`), scaled with "
          "`scaled_sketch` from their 512 x 512 canvases. Times of each solve in ms (solves run side by side, so they add "
          "up to more than the whole). The blur-width fields stop at 1e-2 (a smooth field seen only through the "
          "blur), hence a max residual above 1e-4 where a sketch blurs.\n\n"
       << bench::markdown_table({"sketch", "size", "ms", "runs", "solves", "max iterations", "max residual", "solves (ms)"}, whole)
       << "\n### Incremental updates\n\n"
       << "A `SketchSolver` that solved the sketch once, then one point of one curve moved by a pixel and back, seven "
          "times: the median time of `solve()` (re-flattening the moved curve, rebuilding its solves, the warm re-solve "
          "and compositing every map), what it re-solved, and where the last update's time went (ms: checking the "
          "sketch, the moved curve's geometry — its fill, coverage and distance to the outline —, the solves, "
          "compositing, writing the maps). A studio that drags at half resolution (`scaled_sketch(s, 0.5)`) pays "
          "the 512^2 rows for a 1 MP sketch while the mouse moves.\n\n"
       << bench::markdown_table({"sketch", "size", "moved", "update ms", "solves", "where the time goes (ms)"}, incr);
    bench::write_section((fs::path(out) / "performance.md").string(), "sketch", md.str());
    std::printf("%s\n", (fs::path(out) / "performance.md").string().c_str());
  } catch (const mock3d::Error& e) {
    std::fprintf(stderr, "mock3d-bench-sketch: %s\n", e.what());
    return 2;
  }
  return 0;
}
