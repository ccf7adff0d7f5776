// `mock3d import-ora | export-ora | import-psd`: scenes to and from the layered files artists paint
// in (docs/layered-files.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "commands.h"
#include "progress.h"
#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/layered_import.h"
#include "mock3d/core/openraster.h"
#include "mock3d/core/output_set.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/render/renderer.h"

namespace fs = std::filesystem;

namespace mock3d::app {
namespace {

constexpr std::uint64_t kMaxSceneJsonBytes = 16u << 20;

struct ImportArgs {
  std::string input, output;
  std::string settings;  ///< --settings: a scene whose parameters the layers of the same names take
  bool by_names = false, quiet = false;
  bool warn = true;  ///< say which layers were left out
};

struct ExportArgs {
  std::string scene, output;
  bool quiet = false;
};

/// A file an import writes beside its scene.
struct FileOut {
  std::string name;  ///< file name in the scene's folder
  std::vector<std::uint8_t> bytes;
};

// Refuses an -o that cannot be a scene file before anything is read.
void check_scene_output(const std::string& output) {
  std::error_code ec;
  if (output.empty()) fail("-o", "give the scene file to write (e.g. -o apple/scene.json)");
  if (fs::is_directory(output, ec)) fail(output, "is a folder; give the scene file's path inside it (e.g. " + (fs::path(output) / "scene.json").string() + ")");
  const fs::path parent = fs::path(output).parent_path();
  for (fs::path p = parent; !p.empty(); p = p.parent_path()) {
    if (fs::exists(p, ec) && !fs::is_directory(p, ec)) fail(output, p.string() + " is a file, so the folder cannot be created");
    if (p == p.parent_path()) break;
  }
}

// Writes the files and the scene all or nothing, creating the scene's folder (removed again when
// nothing could be written into it).
void write_import(const std::string& scene_path, const Scene& scene, const std::vector<FileOut>& files) {
  const fs::path folder = fs::path(scene_path).parent_path();
  std::error_code ec;
  // The outermost folder that does not exist yet: removed again on failure.
  fs::path created;
  for (fs::path p = folder; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    created = p;
    if (p == p.parent_path()) break;
  }
  if (!folder.empty()) {
    fs::create_directories(folder, ec);
    if (ec) fail(scene_path, "cannot create the folder " + folder.string() + ": " + ec.message());
  }
  try {
    OutputSet set;
    for (const FileOut& f : files) {
      const std::string tmp = set.stage((folder / f.name).string());
      std::ofstream out(tmp, std::ios::binary);
      out.write(reinterpret_cast<const char*>(f.bytes.data()), std::streamsize(f.bytes.size()));
      out.close();
      if (!out) fail((folder / f.name).string(), "write failed");
    }
    save_scene(scene, set.stage(scene_path));
    set.commit();
  } catch (...) {
    if (!created.empty()) fs::remove_all(created, ec);
    throw;
  }
}

std::string base_name(const std::string& member) { return fs::path(member).filename().string(); }

// Import through the scene file export-ora stored: the images are its members, copied byte for byte.
void import_with_scene(OraReader& ora, const std::string& scene_path, Progress& progress) {
  const std::string source = ora.path() + ":" + kOraSceneMember;
  const std::vector<std::uint8_t> bytes = ora.member(kOraSceneMember, kMaxSceneJsonBytes);
  Scene scene = parse_scene(std::string(bytes.begin(), bytes.end()), source, fs::path(scene_path).parent_path().string());
  std::vector<FileOut> files;
  std::map<std::string, std::string> written;  // member -> file name
  std::set<std::string> names;
  for (auto& [key, path] : scene_image_refs(scene)) {
    if (!ora.has_member(*path)) fail(source, key + ": \"" + *path + "\" is not a member of the archive");
    if (!written.count(*path)) {
      progress.show("import-ora: " + *path);
      ora.image(*path);  // a PNG within the limits, or refused here
      std::string name = base_name(*path);
      for (int k = 2; names.count(name); ++k) name = fs::path(*path).stem().string() + "-" + std::to_string(k) + ".png";
      names.insert(name);
      written[*path] = name;
      files.push_back({name, ora.member(*path, 0)});
    }
    *path = written[*path];
  }
  progress.clear();
  write_import(scene_path, scene, files);
}

// Import by the naming convention: each layer placed on the canvas and written at its own depth.
struct NamedSource {
  std::vector<SourceLayerName> names;
  std::function<ImageLayer(std::size_t)> load;  ///< the layer's pixels as stored, its offset and bits
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// The settings scene's layer named `name` (case aside), or -1.
int settings_index(const Scene& settings, const std::string& name) {
  for (std::size_t i = 0; i < settings.layers.size(); ++i) {
    const std::string n = settings.layers[i].name.empty() ? "layer" + std::to_string(i) : settings.layers[i].name;
    if (lower(n) == lower(name)) return int(i);
  }
  return -1;
}

// `settings` with its image paths made to work from `folder` (relative where they can be).
Scene relocated(Scene settings, const fs::path& folder) {
  std::error_code ec;
  const fs::path to = fs::absolute(folder.empty() ? fs::path(".") : folder, ec);
  for (auto& [key, path] : scene_image_refs(settings)) {
    const fs::path abs = fs::absolute(settings.resolve(*path), ec);
    const fs::path rel = fs::relative(abs, to, ec);
    *path = ec || rel.empty() ? abs.string() : rel.string();
  }
  return settings;
}

// The imported scene with every parameter the settings scene gives for layers of the same name
// (and its lights and scene-wide keys); the images stay the layered file's where it has them.
Scene with_settings(const std::string& file, const Scene& imported, const Scene& settings, const fs::path& folder, bool warn) {
  const Scene base = relocated(settings, folder);
  Scene out = base;
  out.size = imported.size;
  out.layers.clear();
  std::vector<bool> used(base.layers.size(), false);
  for (const Layer& l : imported.layers) {
    const int i = settings_index(base, l.name);
    if (i < 0) {
      out.layers.push_back(l);
      continue;
    }
    used[std::size_t(i)] = true;
    Layer m = base.layers[std::size_t(i)];
    m.name = l.name;
    m.shape = l.shape;
    if (!l.displacement.empty()) m.displacement = l.displacement;
    if (!l.reflection.gloss_image.empty()) m.reflection.gloss_image = l.reflection.gloss_image;
    for (int k = 0; k < 2; ++k) {
      if (!l.controls.images[std::size_t(k)].is_image()) continue;
      if (m.controls.axes != 1 || m.controls.images.size() != 2)
        fail(file, "layer \"" + l.name + (k ? ".light" : ".dark") + "\": the settings' layer \"" + l.name + "\" has " +
                       std::to_string(m.controls.images.size()) + " control images, which a dark or light layer cannot replace");
      m.controls.images[std::size_t(k)] = l.controls.images[std::size_t(k)];
    }
    out.layers.push_back(m);
  }
  if (imported.background.is_image()) out.background = imported.background;
  if (imported.environment.is_image()) out.environment = imported.environment;
  if (warn)
    for (std::size_t i = 0; i < used.size(); ++i)
      if (!used[i])
        std::fprintf(stderr, "mock3d: warning: %s: the settings' layer \"%s\" has no layers in the file and was left out\n",
                     file.c_str(), base.layers[i].name.c_str());
  return out;
}

void import_by_names(const std::string& file, int width, int height, const NamedSource& source,
                     const std::string& scene_path, const std::string& settings_path, Progress& progress, bool warn) {
  const NamingPlan plan = plan_by_names(file, source.names);
  std::optional<Scene> settings;
  if (!settings_path.empty()) settings = load_scene(settings_path);
  // A layer's images keep the size of its shape map in the settings (a card's maps, which
  // export-ora writes at their own size in the canvas's top-left corner).
  auto size_for = [&](const RoleOf& r) -> std::array<int, 2> {
    if (!settings || r.layer.empty()) return {width, height};
    const int i = settings_index(*settings, r.layer);
    if (i < 0) return {width, height};
    const ImageHeader h = probe_image(settings->resolve(settings->layers[std::size_t(i)].shape));
    return {std::min(h.width, width), std::min(h.height, height)};
  };
  std::vector<FileOut> files;
  for (const RoleOf& r : plan.roles) {
    progress.show("import: " + source.names[r.source].name);
    const ImageLayer layer = source.load(r.source);
    const std::array<int, 2> size = size_for(r);
    const Image placed = place_on_canvas(layer.image, layer.x, layer.y, size[0], size[1]);
    files.push_back({r.file, encode_png(placed, layer.bits > 8 ? 16 : 8)});
  }
  progress.clear();
  Scene scene = scene_from_plan(plan, width, height);
  if (settings) scene = with_settings(file, scene, *settings, fs::path(scene_path).parent_path(), warn);
  write_import(scene_path, scene, files);
  if (warn && !plan.ignored.empty()) {
    std::string list;
    for (const std::string& n : plan.ignored) list += (list.empty() ? "\"" : ", \"") + n + "\"";
    std::fprintf(stderr, "mock3d: warning: %s: %zu layer(s) match no name of the convention and were left out: %s\n",
                 file.c_str(), plan.ignored.size(), list.c_str());
  }
}

void run_import_ora(const ImportArgs& a) {
  check_scene_output(a.output);
  Progress progress(a.quiet);
  OraReader ora(a.input);
  if (ora.has_member(kOraSceneMember) && !a.by_names && a.settings.empty()) return import_with_scene(ora, a.output, progress);
  NamedSource source;
  for (const OraLayer& l : ora.document().layers) source.names.push_back({l.name, l.group});
  source.load = [&](std::size_t i) {
    const OraLayer& l = ora.document().layers[i];
    ImageLayer out;
    out.name = l.name;
    out.x = l.x;
    out.y = l.y;
    out.image = ora.image(l.src, &out.bits);
    return out;
  };
  import_by_names(a.input, ora.document().width, ora.document().height, source, a.output, a.settings, progress, a.warn);
}

void run_import_psd(const ImportArgs& a) {
  check_scene_output(a.output);
  Progress progress(a.quiet);
  progress.show("import-psd: " + a.input);
  ImageHeader canvas;
  ReadOptions ro;
  ro.role = ImageRole::Data;
  const std::vector<ImageLayer> layers = read_image_layers(a.input, ro, &canvas);
  progress.clear();
  if (canvas.format != "psd") fail(a.input, "not a Photoshop document (OpenImageIO reads it as " + canvas.format + ")");
  if (layers.empty())
    fail(a.input, std::to_string(canvas.bits) + "-bit document: OpenImageIO gives its merged image only, no layers" +
                      (canvas.bits > 8 ? " (as for every 16- and 32-bit PSD); save it with 8 bits per channel, or as OpenRaster (.ora)"
                                       : "; save it with its layers"));
  NamedSource source;
  for (const ImageLayer& l : layers) source.names.push_back({l.name, ""});
  source.load = [&](std::size_t i) { return layers[i]; };
  import_by_names(a.input, canvas.width, canvas.height, source, a.output, a.settings, progress, a.warn);
}

// --- export ---

// "layers[2].controls.images[3]" -> (2, "control3"); "background" -> (-1, "background").
std::pair<int, std::string> split_key(const std::string& key) {
  if (key.rfind("layers[", 0) != 0) return {-1, key};
  const std::size_t close = key.find(']');
  const int index = std::stoi(key.substr(7, close - 7));
  std::string rest = key.substr(close + 2);
  if (rest == "reflection.gloss") rest = "gloss";
  if (rest.rfind("controls.images[", 0) == 0) rest = "control" + rest.substr(16, rest.size() - 17);
  return {index, rest};
}

bool is_data_role(const std::string& role) { return role == "shape" || role == "displacement" || role == "gloss"; }

// An image of the scene as PNG bytes: a PNG file of 8 or 16 bits as it is, anything else
// converted (data maps and deep images to 16 bits).
std::vector<std::uint8_t> png_of(const std::string& path, bool data) {
  const ImageHeader h = probe_image(path);
  if (h.format == "png" && h.bits <= 16) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ReadOptions ro;
  ro.role = data ? ImageRole::Data : ImageRole::Colour;
  const Image img = read_image(path, ro);
  return encode_png(img, data || h.bits > 8 ? 16 : 8);
}

Image thumbnail_of(Image img) {
  while (std::max(img.width, img.height) > 512) {  // halve by boxes first, so that the last step does not alias
    Image half(std::max(1, img.width / 2), std::max(1, img.height / 2), img.channels, 0.0f, img.encoding);
    for (int v = 0; v < half.height; ++v)
      for (int u = 0; u < half.width; ++u)
        for (int c = 0; c < img.channels; ++c) {
          const int u0 = std::min(2 * u, img.width - 1), u1 = std::min(2 * u + 1, img.width - 1);
          const int v0 = std::min(2 * v, img.height - 1), v1 = std::min(2 * v + 1, img.height - 1);
          half.at(u, v, c) = 0.25f * (img.at(u0, v0, c) + img.at(u1, v0, c) + img.at(u0, v1, c) + img.at(u1, v1, c));
        }
    img = std::move(half);
  }
  const double s = 256.0 / std::max(img.width, img.height);
  if (s >= 1.0) return img;
  return resample(img, std::max(1, int(img.width * s + 0.5)), std::max(1, int(img.height * s + 0.5)));
}

void run_export_ora(const ExportArgs& a) {
  Scene scene = load_scene(a.scene);
  Progress progress(a.quiet);
  progress.show("export-ora: loading " + a.scene);
  const SceneAssets assets = load_scene_assets(scene);

  // Unique layer names for the layers' file names.
  std::vector<std::string> layer_names;
  std::set<std::string> used;
  for (std::size_t i = 0; i < scene.layers.size(); ++i) {
    std::string n = scene.layers[i].name.empty() ? "layer" + std::to_string(i) : scene.layers[i].name;
    std::string unique = n;
    for (int k = 2; used.count(unique); ++k) unique = n + "-" + std::to_string(k);
    used.insert(unique);
    layer_names.push_back(unique);
  }

  // Top first: the front layer's images, then the ones behind; environment and background last.
  struct Item {
    int layer;
    std::string role, path;
    std::string* ref;
  };
  std::vector<Item> items;
  for (auto& [key, ref] : scene_image_refs(scene)) {
    auto [layer, role] = split_key(key);
    items.push_back({layer, role, *ref, ref});
  }
  auto rank = [](const Item& it) {
    static const char* order[] = {"light", "dark", "shape", "displacement", "gloss"};
    for (int k = 0; k < 5; ++k)
      if (it.role == order[k]) return k;
    return it.role.rfind("control", 0) == 0 ? 2 : 6;
  };
  std::stable_sort(items.begin(), items.end(), [&](const Item& x, const Item& y) {
    const int lx = x.layer < 0 ? -1 - (x.role == "background") : x.layer;
    const int ly = y.layer < 0 ? -1 - (y.role == "background") : y.layer;
    if (lx != ly) return lx > ly;
    return rank(x) < rank(y);
  });

  OraOut ora;
  ora.width = assets.width;
  ora.height = assets.height;
  for (const Item& it : items) {
    progress.show("export-ora: " + it.path);
    OraLayerOut l;
    l.name = it.layer < 0 ? it.role : layer_names[std::size_t(it.layer)] + "." + it.role;
    l.png = png_of(scene.resolve(it.path), is_data_role(it.role));
    l.visible = it.role == "dark" || it.role == "background";
    ora.layers.push_back(std::move(l));
  }
  const std::vector<std::string> members = ora_member_names(ora.layers);
  for (std::size_t i = 0; i < items.size(); ++i) *items[i].ref = members[i];

  progress.show("export-ora: rendering the merged image");
  auto context = render::create_headless_context();
  render::Renderer renderer(*context);
  renderer.set_scene(scene, assets);
  render::RenderOptions opt;
  Image merged = renderer.render(opt);
  merged.encoding = Encoding::SRGB;
  ora.merged_png = encode_png(merged, 8);
  ora.thumbnail_png = encode_png(thumbnail_of(merged), 8);
  const std::string json = scene_to_json(scene);
  ora.extra.push_back({kOraSceneMember, std::vector<std::uint8_t>(json.begin(), json.end())});
  progress.clear();

  OutputSet set;
  write_openraster(set.stage(a.output), ora);
  set.commit();
  std::printf("%s\n", a.output.c_str());
}

void add_import_options(CLI::App* cmd, ImportArgs& a, const char* what) {
  cmd->add_option("input", a.input, what)->required();
  cmd->add_option("-o,--output", a.output, "The scene file to write; its folder is created and the images are written beside it")
      ->required();
  cmd->add_flag("--quiet", a.quiet, "No progress line (there is none anyway when stderr is not a terminal)");
  cmd->add_option("--settings", a.settings,
                  "A scene file (the one exported, say) whose parameters, lights and cards the layers of the same names take; "
                  "the images come from the layered file");
}

const char* kNamingFooter =
    "\nLayers become a scene by their names (case and surrounding spaces do not matter):\n"
    "  NAME.shape         the shape map of scene layer NAME (each NAME needs one)\n"
    "  NAME.dark          its dark control image     NAME.light  its light control image\n"
    "  NAME.displacement  its displacement map       NAME.gloss  its roughness image\n"
    "  background         the scene's background     environment what mirrors reflect\n"
    "A layer in a group takes the group's name as a prefix: group \"apple\" holding \"shape\" is apple.shape.\n"
    "Scene layers go back to front in the order of their shape layers, bottom first. Layer offsets are kept;\n"
    "opacity, visibility and blend modes are not read. Every other scene parameter takes its default, or with\n"
    "--settings SCENE that scene's (its layers matched by name, its lights and cards kept).\n"
    "See docs/layered-files.md.";

}  // namespace

void import_layered_file(const std::string& input, const std::string& scene_path) {
  ImportArgs a;
  a.input = input;
  a.output = scene_path;
  a.quiet = true;
  a.warn = false;
  const std::string ext = fs::path(input).extension().string();
  if (ext == ".psd") run_import_psd(a);
  else run_import_ora(a);
}

void register_layered(CLI::App& app) {
  auto ia = std::make_shared<ImportArgs>();
  CLI::App* ora = app.add_subcommand("import-ora", "Turn an OpenRaster file (Krita, GIMP, MyPaint) into a scene and its images");
  add_import_options(ora, *ia, "The .ora file");
  ora->add_flag("--by-names", ia->by_names,
                "Read the layers by their names even when the file holds the scene export-ora stored (mock3d/scene.json)");
  ora->footer(std::string("\nA file written by export-ora holds its whole scene (mock3d/scene.json): that scene is written back\n"
                          "with its images copied byte for byte. Other files are read by the naming convention.\n") +
              kNamingFooter);
  ora->callback([ia] {
    run_import_ora(*ia);
    std::printf("%s\n", ia->output.c_str());
  });

  auto pa = std::make_shared<ImportArgs>();
  CLI::App* psd = app.add_subcommand("import-psd", "Turn a layered 8-bit Photoshop document into a scene and its images");
  add_import_options(psd, *pa, "The .psd file (8 bits per channel: OpenImageIO gives 16- and 32-bit documents' merged image only)");
  psd->footer(kNamingFooter);
  psd->callback([pa] {
    run_import_psd(*pa);
    std::printf("%s\n", pa->output.c_str());
  });

  auto ea = std::make_shared<ExportArgs>();
  CLI::App* ex = app.add_subcommand("export-ora", "Write a scene's images as the layers of an OpenRaster file, the scene inside it");
  ex->add_option("scene", ea->scene, "The scene file")->required();
  ex->add_option("output", ea->output, "The .ora file to write (replaced only when complete)")->required();
  ex->add_flag("--quiet", ea->quiet, "No progress line (there is none anyway when stderr is not a terminal)");
  ex->footer(
      "\nEach image becomes a layer named by the convention of import-ora (apple.shape, apple.dark, ..., background,\n"
      "environment); data maps and deep images as 16-bit PNG, PNG files byte for byte. The dark images and the\n"
      "background are visible, the rest hidden. mergedimage.png is the scene's render, and mock3d/scene.json the\n"
      "scene itself, so that import-ora gives it back. See docs/layered-files.md.");
  ex->callback([ea] { run_export_ora(*ea); });
}

}  // namespace mock3d::app
