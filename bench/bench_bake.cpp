// Mesh bake cost (SPEC §9): the GPU baker on a ~100k-triangle torus at 512^2 and 2048^2, with and
// without supersampling, and the CPU reference ray caster beside it at 512^2. Medians of several
// runs, each a whole bake (upload, every pass, readback, finish). Writes the "bake" section of
// DIR/performance.md (DIR from --out, default docs).
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "bench_support.h"
#include "mock3d/core/error.h"
#include "mock3d/core/memory.h"
#include "mock3d/core/mesh.h"
#include "mock3d/core/mesh_bake.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/meshes.h"
#include "mock3d/modeling/mesh_import.h"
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

// One import of `path` in a new process (this program again, with --import-once), in ms; the
// median of 3.
double fresh_process_import_ms(const std::string& path, bool assimp) {
  std::vector<double> t;
  for (int k = 0; k < 3; ++k) {
    static const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();  // not the shell's
    const std::string cmd = "'" + self + "' --import-once '" + path + "'" + (assimp ? " --assimp" : "");
    FILE* pipe = popen(cmd.c_str(), "r");
    double ms = -1.0;
    if (!pipe || std::fscanf(pipe, "%lf", &ms) != 1) ms = -1.0;
    if (pipe) pclose(pipe);
    if (ms < 0.0) fail(path, "the import in a new process failed");
    t.push_back(ms);
  }
  return bench::median(t);
}

// --import-once FILE [--assimp]: imports once, prints the time in ms.
int import_once(const std::string& path, bool assimp) {
  keep_freed_memory();
  modeling::MeshImportOptions o;
  o.obj_through_assimp = assimp;
  const auto t0 = std::chrono::steady_clock::now();
  const modeling::ImportedMesh m = modeling::import_mesh(path, o);
  std::printf("%.3f %zu\n", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(), m.mesh.faces.size());
  return 0;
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
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) out = argv[++i];
    if (std::strcmp(argv[i], "--import-once") == 0 && i + 1 < argc)
      return import_once(argv[i + 1], i + 2 < argc && std::strcmp(argv[i + 2], "--assimp") == 0);
  }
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

  // Import: a torus of about 1M triangles as OBJ, with and without normals, read by mock3d's
  // reader and by assimp, against the bake of it at 512^2, K = 2.
  Mesh big = data::torus(1.0, 0.42, 708, 708);
  const std::string dir = (std::filesystem::temp_directory_path() / "mock3d-bench-bake").string();
  std::filesystem::create_directories(dir);
  write_text_file(dir + "/big.obj", mesh_to_obj(big));
  Mesh bare = big;
  bare.normals.clear();
  write_text_file(dir + "/bare.obj", mesh_to_obj(bare));
  std::vector<std::vector<std::string>> import_rows;
  BakeOptions ob;
  ob.width = ob.height = 512;
  ob.supersample = 2;
  Mesh big_fitted = big;
  apply_fit(big_fitted, fit_to_unit_cube(mesh_bounds(big), {512, 512, 0.05}));
  const double bake_big_ms = bench::median_ms([&] { baker.bake(big_fitted, ob); }, 3);
  for (const char* name : {"big", "bare"}) {
    const std::string path = dir + "/" + name + ".obj";
    modeling::MeshImportOptions ours, theirs;
    theirs.obj_through_assimp = true;
    // Each import in a process of its own, as `mock3d bake` does it: a warm process that
    // imported before reuses its pages and takes a third of the time.
    const double ours_ms = fresh_process_import_ms(path, false), theirs_ms = fresh_process_import_ms(path, true);
    std::fprintf(stderr, "import %s.obj: ours %.0f ms, assimp %.0f ms; bake %.0f ms\n", name, ours_ms, theirs_ms, bake_big_ms);
    import_rows.push_back({std::string(name) == "big" ? "with normals" : "without normals (generated, crease 60)",
                           bench::fmt("%.0f", double(std::filesystem::file_size(path)) / 1e6), bench::fmt("%.0f", ours_ms),
                           bench::fmt("%.0f", theirs_ms), bench::fmt("%.2f", ours_ms / bake_big_ms),
                           bench::fmt("%.1f", theirs_ms / bake_big_ms)});
  }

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
      "Importing a torus of " + std::to_string(big.faces.size()) + " triangles from OBJ, each import in a new process as `mock3d "
      "bake` does it (median of 3, ms), by mock3d's reader (`modeling::import_mesh`) and through assimp (`obj_through_assimp`), "
      "against its bake at 512 x 512, K = 2 (" +
      bench::fmt("%.0f", bake_big_ms) + " ms):\n\n" +
      bench::markdown_table({"file", "MB", "mock3d", "assimp", "mock3d / bake", "assimp / bake"}, import_rows) + "\n" +
      "Device: " + context->description() + ".  \nMachine: " + bench::machine_description() + "; load average " +
      load_before + " before and " + load_average() + " after the runs (identical runs on llvmpipe vary up to 2x).\n";
  bench::write_section(out + "/performance.md", "bake", body);
  std::printf("%s/performance.md\n", out.c_str());
  return 0;
}
