// Mesh bake cost (SPEC §9): the GPU baker on a ~100k-triangle torus at 512^2 and 2048^2, with and
// without supersampling, and the CPU reference ray caster beside it at 512^2. Medians of several
// runs, each a whole bake (upload, every pass, readback, finish). Writes the "bake" section of
// DIR/performance.md (DIR from --out, default docs).
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "bench_support.h"
#include "mock3d/core/memory.h"
#include "mock3d/core/mesh.h"
#include "mock3d/core/mesh_bake.h"
#include "mock3d/data/meshes.h"
#include "mock3d/modeling/mesh_raycast.h"
#include "mock3d/render/bake.h"
#include "mock3d/render/context.h"

namespace mock3d {
namespace {

struct Row {
  int size, K;
  double total_ms, draw_ms, readback_ms, finish_ms;
};

// The 1-minute load average (other work on the machine inflates every figure).
std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string first;
  in >> first;
  return first.empty() ? "unknown" : first;
}

// Median time to allocate and first touch 64 MiB (one 2048^2 RGBA float image): on virtual
// machines page faults can dominate the CPU side of a large bake (readback, finish).
double first_touch_ms() {
  return bench::median_ms([] { std::vector<float> v(std::size_t(2048) * 2048 * 4, 1.0f); }, 5);
}

Mesh benchmark_mesh() {
  Mesh m = data::torus(1.0, 0.42, 224, 224);  // 100352 triangles
  transform_mesh(m, axis_rotation('y', 20) * axis_rotation('x', -50), glm::dvec3(0.0));  // overlapping layers
  return m;
}

Row time_gpu(render::MeshBaker& baker, const Mesh& mesh, int size, int K, int repeats) {
  BakeOptions o;
  o.width = o.height = size;
  o.supersample = K;
  Mesh fitted = mesh;
  apply_fit(fitted, fit_to_unit_cube(mesh_bounds(mesh), {size, size, 0.05}));
  std::vector<double> draw, read, finish;
  const double total = bench::median_ms(
      [&] {
        baker.bake(fitted, o);
        draw.push_back(baker.stats().draw_ms);
        read.push_back(baker.stats().readback_ms);
        finish.push_back(baker.stats().finish_ms);
      },
      repeats);
  return {size, K, total, bench::median(draw), bench::median(read), bench::median(finish)};
}

}  // namespace
}  // namespace mock3d

int main(int argc, char** argv) {
  mock3d::keep_freed_memory();  // as the mock3d command does: timings without fresh-page faults
  using namespace mock3d;
  std::string out = "docs";
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
  const Mesh mesh = benchmark_mesh();
  const std::string load_before = load_average();
  auto context = render::create_headless_context();
  render::MeshBaker baker(*context);

  std::vector<std::vector<std::string>> rows;
  for (const int size : {512, 2048})
    for (const int K : {1, 2, 4}) {
      const Row r = time_gpu(baker, mesh, size, K, size > 1000 && K > 2 ? 3 : 5);
      std::fprintf(stderr, "bake %d^2 K=%d: %.1f ms\n", size, K, r.total_ms);
      rows.push_back({bench::fmt("%d x %d", size, size), bench::fmt("%d (%d)", K, K * K), bench::fmt("%.0f", r.total_ms),
                      bench::fmt("%.0f", r.draw_ms), bench::fmt("%.1f", r.draw_ms / (K * K)), bench::fmt("%.0f", r.readback_ms),
                      bench::fmt("%.0f", r.finish_ms)});
    }

  BakeOptions o;
  o.width = o.height = 512;
  Mesh fitted = mesh;
  apply_fit(fitted, fit_to_unit_cube(mesh_bounds(mesh), {512, 512, 0.05}));
  const double cpu_ms = bench::median_ms([&] { modeling::raycast_bake(fitted, o); }, 3);
  std::fprintf(stderr, "CPU reference 512^2: %.1f ms\n", cpu_ms);
  const double touch_ms = first_touch_ms();

  std::string body =
      "### Mesh bake (`mock3d bake`)\n\n"
      "GPU bake of a torus of " + std::to_string(mesh.faces.size()) +
      " triangles, tilted so that it overlaps itself (front, peel and resolve pass per sample; "
      "K x K samples per pixel). Median wall time of whole bakes in ms: upload, passes, readback of the two "
      "sum images, and the CPU finish (normalising normals, encoding).\n\n" +
      bench::markdown_table({"size", "K (samples)", "total", "passes", "passes per sample", "readback", "finish"}, rows) +
      "\n" +
      bench::fmt("CPU reference ray caster (`modeling::raycast_bake`, one thread, double), same mesh at 512 x 512, K = 1: "
                 "%.0f ms.\n\n", cpu_ms) +
      bench::fmt("Allocating and first touching 64 MiB (one 2048 x 2048 RGBA float image) takes %.0f ms here: at 2048 x 2048 "
                 "the readback (128 MiB) and the finish (160 MiB of maps) are mostly that, not arithmetic.\n\n", touch_ms) +
      "Device: " + context->description() + ".  \nMachine: " + bench::machine_description() + "; load average " +
      load_before + " before and " + load_average() + " after the runs (identical runs on llvmpipe vary up to 2x).\n";
  bench::write_section(out + "/performance.md", "bake", body);
  std::printf("%s/performance.md\n", out.c_str());
  return 0;
}
