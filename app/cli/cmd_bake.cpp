// `mock3d bake`: meshes -> shape maps + absolute displacement + a scene that renders them
// (SPEC §9, docs/baking.md); `mock3d make-mesh`: the generated example meshes as OBJ files.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "commands.h"
#include "mock3d/core/memory.h"
#include "progress.h"
#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/mesh.h"
#include "mock3d/core/mesh_bake.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/meshes.h"
#include "mock3d/modeling/bake_scene.h"
#include "mock3d/modeling/mesh_import.h"
#include "mock3d/render/bake.h"
#include "mock3d/render/renderer.h"

namespace fs = std::filesystem;

namespace mock3d::app {
namespace {


/// "y:30,x:-20" -> the rotations applied in that order (degrees, right-handed, scene axes).
glm::dmat3 parse_rotation(const std::string& text) {
  glm::dmat3 r(1.0);
  if (text.empty()) return r;
  std::stringstream s(text);
  std::string part;
  while (std::getline(s, part, ',')) {
    const auto colon = part.find(':');
    if (colon != 1 || std::string("xyzXYZ").find(part[0]) == std::string::npos)
      fail("--rotate", "\"" + part + "\" is not AXIS:DEGREES (e.g. y:30,x:-20)");
    double degrees = 0.0;
    try {
      std::size_t used = 0;
      degrees = std::stod(part.substr(2), &used);
      if (used != part.size() - 2 || !std::isfinite(degrees)) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      fail("--rotate", "\"" + part.substr(2) + "\" is not a number of degrees");
    }
    r = axis_rotation(part[0], degrees) * r;
  }
  return r;
}

void parse_bake_size(const std::string& text, int& w, int& h) {
  if (text.find('x') != std::string::npos) return parse_size(text, "--size", w, h);
  try {
    std::size_t used = 0;
    w = h = std::stoi(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
  } catch (const std::exception&) {
    fail("--size", "\"" + text + "\" is not a size like 512 or 640x480");
  }
  if (w < 1 || w > 16384) fail("--size", "sizes are 1 to 16384 pixels per side");
}

/// `base` with "-suffix" before its extension: out/shape.png + "displacement" -> out/shape-displacement.png
std::string sibling(const std::string& base, const std::string& suffix, const std::string& ext) {
  const fs::path p(base);
  return (p.parent_path() / (p.stem().string() + "-" + suffix + ext)).string();
}

/// Refuses, before any work, a data map that could not be written: JPEG (8 bits, lossy), a
/// missing folder, a folder in its place, a format nothing writes.
void check_data_map_target(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".jpg" || ext == ".jpeg") fail(path, "data maps need 16-bit PNG, TIFF or EXR, not JPEG");
  check_image_target(path);
}

BakeOptions bake_options(const BakeArgs& a) {
  // The options by their own names, before any mesh is read (the library's checks name its labels).
  if (!(a.margin >= 0.0 && a.margin < 0.5)) fail("--margin", "must be in [0, 0.5) scene units");
  if (!(a.crease >= 0.0 && a.crease <= 175.0)) fail("--crease", "must be in [0, 175] degrees");
  if (a.supersample < 1 || a.supersample > 16) fail("--supersample", "must be 1 to 16 (samples per pixel per axis)");
  if (!(a.thickness_scale > 0.0 && std::isfinite(a.thickness_scale))) fail("--thickness-scale", "must be a finite number > 0");
  BakeOptions opt;
  parse_bake_size(a.size, opt.width, opt.height);
  opt.supersample = a.supersample;
  opt.thickness_scale = a.thickness_scale;
  if (a.thickness != "first" && a.thickness != "farthest") fail("--thickness", "\"" + a.thickness + "\" is not first or farthest");
  opt.thickness = a.thickness == "first" ? ThicknessMode::FirstLayer : ThicknessMode::Farthest;
  check_bake_options(opt);
  return opt;
}

/// Refuses, before any mesh is read, a bake that needs more memory than the machine has
/// (docs/conventions.md, "Sizes and limits"), naming the size that would fit.
void check_bake_memory(const BakeArgs& a, const BakeOptions& opt) {
  const unsigned long long available = available_memory_bytes();
  if (available == 0) return;
  unsigned long long file_bytes = 0;
  std::error_code ec;
  for (const std::string& m : a.meshes) {
    const auto n = fs::file_size(m, ec);
    if (!ec) file_bytes += n;
  }
  const unsigned long long need = estimate_bake_bytes(opt, file_bytes);
  if (need <= available) return;
  BakeOptions unit = opt;
  unit.width = unit.height = 1;
  const unsigned long long fixed = estimate_bake_bytes(unit, file_bytes);
  const double scale = available > fixed ? std::sqrt(double(available - fixed) / double(need - fixed)) : 0.0;
  const int fw = int(opt.width * scale), fh = int(opt.height * scale);
  fail("--size", std::to_string(opt.width) + "x" + std::to_string(opt.height) + " needs about " + format_gigabytes(need) +
                     " of memory and " + format_gigabytes(available) + " are available" +
                     (fw >= 1 && fh >= 1 ? "; at most about " + std::to_string(fw) + "x" + std::to_string(fh) + " would fit" : ""));
}

/// Imports and orients every mesh and fits them all with one fit, so they keep their places.
std::vector<Mesh> load_meshes(const BakeArgs& a, const BakeOptions& opt, MeshFit& fit) {
  if (a.up != "y" && a.up != "z") fail("--up", "\"" + a.up + "\" is not y or z");
  const glm::dmat3 orient = parse_rotation(a.rotate) * up_axis_to_y(a.up == "z" ? UpAxis::Z : UpAxis::Y);
  modeling::MeshImportOptions import;
  import.crease_degrees = a.crease;
  std::vector<Mesh> meshes;
  MeshBounds all;
  for (const std::string& path : a.meshes) {
    const auto t_import = std::chrono::steady_clock::now();
    modeling::ImportedMesh in = modeling::import_mesh(path, import);
    if (a.stats)
      std::fprintf(stderr, "%s: import %.1f ms (%zu triangles)\n", path.c_str(),
                   std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_import).count(), in.mesh.faces.size());
    if (in.degenerate_removed > 0)
      std::fprintf(stderr, "mock3d: note: %s: %zu degenerate face(s) skipped\n", path.c_str(), in.degenerate_removed);
    transform_mesh(in.mesh, orient, glm::dvec3(0.0));
    const MeshBounds b = mesh_bounds(in.mesh);
    all.min = all.valid ? glm::min(all.min, b.min) : b.min;
    all.max = all.valid ? glm::max(all.max, b.max) : b.max;
    all.valid = true;
    meshes.push_back(std::move(in.mesh));
  }
  fit = fit_to_unit_cube(all, {opt.width, opt.height, a.margin});
  for (Mesh& m : meshes) apply_fit(m, fit);
  return meshes;
}

/// Bakes mesh `i` of the command line (already fitted) and writes its two maps; returns what the scene needs of them.
modeling::BakedLayer bake_layer(render::MeshBaker& baker, const Mesh& mesh, const BakeOptions& opt, const BakeArgs& a, std::size_t i,
                                StagedOutputs& out) {
  const std::string ext = fs::path(a.output).extension().string();
  modeling::BakedLayer o;
  o.mesh = a.meshes[i];
  o.shape = a.meshes.size() == 1 ? a.output : sibling(a.output, std::to_string(i + 1), ext);
  o.displacement = !a.displacement.empty() ? a.displacement : sibling(o.shape, "displacement", ext);
  o.front_z = mesh_bounds(mesh).max.z;
  const BakedMaps maps = baker.bake(mesh, opt);
  // The foot: the lowest covered pixel (the last row with coverage), its front depth z_f.
  const double S = std::max(opt.width, opt.height);
  for (int v = maps.coverage.height - 1, found = 0; v >= 0 && !found; --v)
    for (int u = 0; u < maps.coverage.width; ++u)
      if (maps.coverage.at(u, v) > 0.5f) {
        o.foot_y = (maps.coverage.height - v - 0.5) / S;
        o.foot_z = double(maps.displacement.at(u, v));
        found = 1;
        break;
      }
  out.data_map(o.shape, maps.shape);
  out.data_map(o.displacement, maps.displacement);
  const render::BakeStats& st = baker.stats();
  if (a.stats)
    std::fprintf(stderr, "%s: %zu triangles, %dx%d, %d sample(s)/pixel: bake %.1f ms (passes %.1f, readback %.1f, finish %.1f)\n",
                 o.mesh.c_str(), st.triangles, opt.width, opt.height, st.samples, st.total_ms, st.draw_ms, st.readback_ms,
                 st.finish_ms);
  return o;
}

}  // namespace

std::string bake_meshes(const BakeArgs& a, render::GLContext& context, MeshFit* fit_out, StagedOutputs* into, Scene* scene_out) {
  if (a.output.empty()) fail("-o", "give the shape map to write, e.g. -o shape.png");
  if (a.meshes.size() > 1 && !a.displacement.empty())
    fail("--displacement", "with several meshes each layer's displacement map is named after its shape map");
  // Every output is staged and renamed into place together at the end (nothing is replaced
  // when any of them fails); what could stop them is checked before the work.
  check_data_map_target(a.output);
  if (!a.displacement.empty()) check_data_map_target(a.displacement);
  const std::string scene_path = a.scene.empty() ? sibling(a.output, "scene", ".json") : a.scene;
  StagedOutputs own;
  StagedOutputs& out = into ? *into : own;
  const std::string scene_tmp = out.stage(scene_path);  // staged first: its folder is checked now
  const BakeOptions opt = bake_options(a);
  check_bake_memory(a, opt);
  MeshFit fit;
  const std::vector<Mesh> meshes = load_meshes(a, opt, fit);
  if (fit_out) *fit_out = fit;
  context.make_current();
  render::MeshBaker baker(context);
  std::vector<modeling::BakedLayer> outputs;
  Progress progress(a.quiet || !a.print_files);  // the studio has its own
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    progress.show("bake: mesh " + std::to_string(i + 1) + " of " + std::to_string(meshes.size()) + " (" + a.meshes[i] + "), " +
                  std::to_string(opt.width) + "x" + std::to_string(opt.height) + ", " + std::to_string(opt.supersample) + "x" +
                  std::to_string(opt.supersample) + " samples");
    outputs.push_back(bake_layer(baker, meshes[i], opt, a, i, out));
  }
  progress.clear();
  modeling::BakedSceneOptions so;
  so.width = opt.width;
  so.height = opt.height;
  if (a.floor) {  // a flat sheet's map: the floor card's shape
    so.floor_shape = sibling(a.output, "floor", ".png");
    Image flat(64, 64, 4, 0.0f, Encoding::Data);
    for (std::size_t p = 0; p < flat.pixel_count(); ++p) {
      flat.pixels[p * 4 + 0] = flat.pixels[p * 4 + 1] = 0.5f;
      flat.pixels[p * 4 + 3] = 1.0f;
    }
    out.data_map(so.floor_shape, flat);
  }
  Scene scene = modeling::baked_scene(outputs, scene_path, so);
  save_scene(scene, scene_tmp);
  if (scene_out) {  // as load_scene would give it: its paths resolve beside the scene file
    scene.source_path = scene_path;
    const fs::path sp(scene_path);
    scene.base_dir = sp.has_parent_path() ? sp.parent_path().string() : std::string(".");
    *scene_out = scene;
  }
  if (!into) {
    const std::vector<std::string> written = out.commit();
    if (a.print_files)
      for (const std::string& f : written)
        if (f != scene_path) std::printf("%s\n", f.c_str());
  }
  return scene_path;
}

namespace {

void run_bake(const BakeArgs& a) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto context = render::create_headless_context();
  MeshFit fit;
  if (!a.render.empty()) check_image_target(a.render);
  StagedOutputs out;  // the maps, the scene and the render, all or nothing
  Scene scene;
  const std::string scene_path = bake_meshes(a, *context, &fit, &out, &scene);
  if (!a.render.empty()) out.render(scene, a.render);
  const std::vector<std::string> written = out.commit();
  if (a.print_files)
    for (const std::string& f : written)
      if (f != scene_path && f != a.render) std::printf("%s\n", f.c_str());
  std::printf("%s\n", scene_path.c_str());
  if (!a.render.empty()) std::printf("%s\n", a.render.c_str());
  if (a.stats) {
    auto ms = [](auto d) { return std::chrono::duration<double, std::milli>(d).count(); };
    std::fprintf(stderr, "device: %s\nfit: scale %.6g, offset (%.4g, %.4g, %.4g)\n", context->description().c_str(), fit.scale,
                 fit.offset.x, fit.offset.y, fit.offset.z);
    std::fprintf(stderr, "whole command %.1f ms\n", ms(Clock::now() - t0));
  }
}

}  // namespace

void register_bake(CLI::App& app) {
  auto a = std::make_shared<BakeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bake", "Bake meshes (OBJ, PLY, STL, glTF, FBX, ...) into shape maps with absolute displacement and a scene");
  cmd->add_option("mesh", a->meshes, "Mesh file(s); several give one layer each, fitted together")->required();
  cmd->add_option("-o,--output", a->output, "Shape map to write (16-bit .png/.tif, or float .exr)")->required();
  cmd->add_option("--size", a->size, "Output size N or WxH in pixels")->capture_default_str();
  cmd->add_option("--supersample", a->supersample, "K: K x K samples per pixel (1 to 16)")->capture_default_str();
  cmd->add_option("--up", a->up, "Up axis of the file: y (OBJ, glTF, Blender's default export) or z (its -Y faces you)")
      ->capture_default_str();
  cmd->add_option("--rotate", a->rotate, "Rotations AXIS:DEGREES applied in order, right-handed, e.g. y:30,x:-20 "
                                         "(x:-30 tilts the top toward you)");
  cmd->add_option("--margin", a->margin, "Free border around the fitted mesh, scene units")->capture_default_str();
  cmd->add_option("--thickness", a->thickness, "first (first surface behind the front) or farthest")->capture_default_str();
  cmd->add_option("--thickness-scale", a->thickness_scale, "T = scale x thickness in scene units, clamped to 1")
      ->capture_default_str();
  cmd->add_option("--crease", a->crease, "Degrees: where a file has no normals, smooth across gentler edges only")
      ->capture_default_str();
  cmd->add_option("--displacement", a->displacement, "Displacement map to write (default: <output>-displacement)");
  cmd->add_option("--scene", a->scene, "Scene file to write (default: <output>-scene.json)");
  cmd->add_option("--render", a->render, "Also render the scene with its default colours to this image");
  cmd->add_flag("--floor", a->floor,
                "Add a floor card under the meshes that receives their shadows (a billboard scene; docs/baking.md)");
  cmd->add_flag("--stats", a->stats, "Print the device and timings");
  cmd->add_flag("--quiet", a->quiet, "No progress line (there is none anyway when stderr is not a terminal)");
  cmd->callback([a] { run_bake(*a); });
}

void register_make_mesh(CLI::App& app) {
  auto name = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  std::string names;
  for (const std::string& n : data::example_mesh_names()) names += (names.empty() ? "" : ", ") + n;
  CLI::App* cmd = app.add_subcommand("make-mesh", "Write a generated example mesh as an OBJ file (to try `mock3d bake` on)");
  cmd->add_option("name", *name, "One of " + names)->required();
  cmd->add_option("-o,--output", *out, "OBJ file to write")->required();
  cmd->callback([name, out] {
    write_text_file(*out, mesh_to_obj(data::example_mesh(*name)));
    std::printf("%s\n", out->c_str());
  });
}

}  // namespace mock3d::app
