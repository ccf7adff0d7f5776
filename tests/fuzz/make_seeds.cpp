// Writes the fuzz harnesses' seed corpora and the scene harness's assets (tests/fuzz/corpus,
// tests/fuzz/assets): small valid files of each kind, made by the same generators as the
// examples, plus the malformed inputs the tests refuse. The committed corpora came from
// `mock3d-fuzz-seeds tests/fuzz`; rerun it when a format grows.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"
#include "mock3d/core/mesh.h"
#include "mock3d/core/openraster.h"
#include "mock3d/core/scene_assets.h"
#include "mock3d/core/scene_file.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/examples.h"
#include "mock3d/data/meshes.h"
#include "mock3d/data/photos.h"
#include "mock3d/data/psd_file.h"
#include "mock3d/data/sketches.h"
#include "support/mesh_files.h"

namespace fs = std::filesystem;
using namespace mock3d;

namespace {

std::string g_root;

void put(const std::string& harness, const std::string& name, const std::string& bytes) {
  const fs::path dir = fs::path(g_root) / "corpus" / harness;
  fs::create_directories(dir);
  write_text_file((dir / name).string(), bytes);
}
void put(const std::string& harness, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  put(harness, name, std::string(bytes.begin(), bytes.end()));
}
std::string file_bytes(const std::string& path) { return read_text_file(path); }

// A small test card: a gradient with a disc, RGBA.
Image card(int w, int h, int channels, Encoding e) {
  Image im(w, h, channels, 0.0f, e);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double r = std::hypot(x - w / 2.0 + 0.5, y - h / 2.0 + 0.5) / (0.4 * w);
      for (int c = 0; c < channels; ++c)
        im.at(x, y, c) = c == 3 ? float(r < 1 ? 1.0 : 0.25) : float((x + 2 * y + 5 * c) % 17) / 16.0f;
    }
  return im;
}

std::string image_file(const Image& im, const std::string& ext, SampleFormat f = SampleFormat::Auto) {
  const std::string tmp = (fs::temp_directory_path() / ("mock3d-seed" + ext)).string();
  write_image(tmp, im, {f});
  std::string b = file_bytes(tmp);
  fs::remove(tmp);
  return b;
}

void assets() {
  const std::string dir = g_root + "/assets";
  fs::create_directories(dir);
  write_image(dir + "/shape.png", data::rasterise_shape(data::sphere(0.4), 16, 16, {0.5, 0.5}, 2));
  write_image(dir + "/card.png", data::rasterise_shape(data::sphere(0.4), 8, 12, {0.5, 0.5}, 2));
  write_image(dir + "/dark.png", card(16, 16, 4, Encoding::SRGB));
  write_image(dir + "/light.png", card(16, 16, 3, Encoding::SRGB));
  write_image(dir + "/other.png", card(24, 16, 4, Encoding::SRGB));
  write_image(dir + "/displacement.png", card(16, 16, 1, Encoding::Data));
  write_image(dir + "/gloss.png", card(16, 16, 1, Encoding::Data));
  write_image(dir + "/background.png", card(20, 20, 3, Encoding::SRGB));
  write_image(dir + "/environment.exr", card(8, 4, 3, Encoding::Linear));
  write_image(dir + "/shape.tif", data::rasterise_shape(data::torus(0.3, 0.12), 16, 16, {0.5, 0.5}, 2));
}

// Every bundled example scene, its images renamed to the assets by their role.
void scenes() {
  const fs::path tmp = fs::temp_directory_path() / "mock3d-seed-examples";
  fs::remove_all(tmp);
  int k = 0;
  for (const std::string& path : data::write_examples(tmp.string())) {
    if (fs::path(path).extension() != ".json") continue;
    Scene s;
    try {
      s = load_scene(path);
    } catch (const Error&) {
      continue;  // not a scene file (a calibration)
    }
    for (auto& [key, ref] : scene_image_refs(s)) {
      const std::string role = key.substr(key.rfind('.') + 1);
      if (key == "background") *ref = "background.png";
      else if (key == "environment") *ref = "environment.exr";
      else if (role == "shape") *ref = s.layers.size() > 2 && k % 2 ? "shape.tif" : "shape.png";
      else if (role == "displacement") *ref = "displacement.png";
      else if (role == "gloss") *ref = "gloss.png";
      else if (role == "dark") *ref = "dark.png";
      else *ref = "light.png";
    }
    s.size.reset();
    put("scene", "example_" + std::to_string(k++) + ".json", scene_to_json(s));
  }
  fs::remove_all(tmp);
  put("scene", "minimal.json", R"({"format": "mock3d-scene/1", "layers": [{"shape": "shape.png"}]})");
  put("scene", "card.json",
      R"({"format": "mock3d-scene/1", "size": [64, 48], "background": "#203040", "lights": [{"type": "directional", "direction": [0.3, 0.5, 0.8]}],
 "layers": [{"name": "card", "shape": "card.png", "card": {"center": [0.5, 0.5], "width": 0.4}, "dark": "dark.png", "light": "#ffeecc", "resample": true}]})");
  put("scene", "bad_unknown_key.json", R"({"format": "mock3d-scene/1", "layers": [{"shap": "shape.png"}]})");
  put("scene", "bad_duplicate_key.json", R"({"format": "mock3d-scene/1", "blend": 1, "blend": 2, "layers": [{"shape": "shape.png"}]})");
  put("scene", "bad_sizes.json", R"({"format": "mock3d-scene/1", "layers": [{"shape": "shape.png", "dark": "other.png"}]})");
  put("scene", "bad_escape.json", R"({"format": "mock3d-scene/1", "layers": [{"shape": "../../../etc/passwd"}]})");
  put("scene", "bad_number.json", R"({"format": "mock3d-scene/1", "lights": [{"position": [1e999, 0, 1]}], "layers": [{"shape": "shape.png"}]})");
}

void images() {
  put("image", "rgba8.png", image_file(card(8, 8, 4, Encoding::SRGB), ".png"));
  put("image", "gray16.png", image_file(card(8, 6, 1, Encoding::Data), ".png"));
  put("image", "shape16.png", image_file(data::rasterise_shape(data::sphere(0.4), 8, 8, {0.5, 0.5}, 2), ".png"));
  put("image", "rgb.jpg", image_file(card(8, 8, 3, Encoding::SRGB), ".jpg"));
  put("image", "rgba_half.exr", image_file(card(8, 8, 4, Encoding::Linear), ".exr"));
  put("image", "rgb_float.exr", image_file(card(6, 4, 3, Encoding::Linear), ".exr", SampleFormat::Float));
  put("image", "rgba8.tif", image_file(card(8, 8, 4, Encoding::SRGB), ".tif"));
  put("image", "gray16.tif", image_file(card(8, 8, 1, Encoding::Data), ".tif"));
  put("image", "float.tif", image_file(card(4, 4, 3, Encoding::Linear), ".tif", SampleFormat::Float));
  std::string huge = image_file(card(8, 8, 4, Encoding::SRGB), ".png");  // IHDR claims 65535 x 65535
  for (int i = 16; i < 24; ++i) huge[std::size_t(i)] = i % 4 < 2 ? '\0' : '\xff';
  put("image", "bad_huge_header.png", huge);
  put("image", "bad_truncated.png", image_file(card(8, 8, 4, Encoding::SRGB), ".png").substr(0, 40));
}

std::vector<float> rgba_of(const Image& im) {
  std::vector<float> v(im.pixel_count() * 4, 1.0f);
  for (std::size_t p = 0; p < im.pixel_count(); ++p)
    for (int c = 0; c < 4; ++c) v[p * 4 + std::size_t(c)] = c < im.channels ? im.pixels[p * std::size_t(im.channels) + std::size_t(c)] : 1.0f;
  return v;
}

std::string psd_file(int depth) {
  const Image shape = data::rasterise_shape(data::sphere(0.4), 8, 8, {0.5, 0.5}, 2);
  const Image dark = card(6, 5, 4, Encoding::SRGB);
  std::vector<data::PsdLayer> layers = {{"background", 0, 0, 12, 10, rgba_of(card(12, 10, 4, Encoding::SRGB))},
                                        {"ball.shape", 2, 1, 8, 8, rgba_of(shape)},
                                        {"ball.dark", 3, 2, 6, 5, rgba_of(dark)}};
  const std::string tmp = (fs::temp_directory_path() / "mock3d-seed.psd").string();
  data::write_psd(tmp, 12, 10, layers, rgba_of(card(12, 10, 4, Encoding::SRGB)), depth);
  std::string b = file_bytes(tmp);
  fs::remove(tmp);
  return b;
}

void layered() {
  put("psd", "layers8.psd", psd_file(8));
  put("psd", "merged16.psd", psd_file(16));
  put("image", "layers8.psd", psd_file(8));
  put("psd", "bad_signature.psd", std::string("8BPX") + psd_file(8).substr(4));
  OraOut ora;
  ora.width = 12;
  ora.height = 10;
  ora.layers = {{"ball.dark", encode_png(card(6, 5, 4, Encoding::SRGB), 8), 3, 2, true},
                {"ball.shape", encode_png(data::rasterise_shape(data::sphere(0.4), 8, 8, {0.5, 0.5}, 2), 16), 2, 1, false},
                {"background", encode_png(card(12, 10, 4, Encoding::SRGB), 8), 0, 0, true}};
  ora.merged_png = encode_png(card(12, 10, 4, Encoding::SRGB), 8);
  ora.thumbnail_png = encode_png(card(6, 5, 4, Encoding::SRGB), 8);
  const std::string tmp = (fs::temp_directory_path() / "mock3d-seed.ora").string();
  write_openraster(tmp, ora);
  put("ora", "three_layers.ora", file_bytes(tmp));
  const std::string scene = R"({"format": "mock3d-scene/1", "layers": [{"name": "ball", "shape": "data/ball.shape.png"}]})";
  ora.extra = {{kOraSceneMember, std::vector<std::uint8_t>(scene.begin(), scene.end())}};
  write_openraster(tmp, ora);
  put("ora", "with_scene.ora", file_bytes(tmp));
  fs::remove(tmp);
  // The same documents as member lists (fuzz_ora.cpp zips them), which mutations reach inside.
  const std::vector<std::string> members = ora_member_names(ora.layers);
  auto member = [](const std::string& name, const std::vector<std::uint8_t>& bytes) {
    return "--member " + name + "\n" + std::string(bytes.begin(), bytes.end()) + "\n";
  };
  std::string list = "--member mimetype\n" + std::string(kOraMimetype) + "\n--member stack.xml\n" + ora_stack_xml(ora, members) + "\n";
  for (std::size_t k = 0; k < members.size(); ++k) list += member(members[k], ora.layers[k].png);
  list += member("mergedimage.png", ora.merged_png);
  put("ora", "three_layers.members", list);
  put("ora", "with_scene.members", list + member(kOraSceneMember, ora.extra[0].second));
  put("ora", "groups.members",
      "--member mimetype\nimage/openraster\n--member stack.xml\n<?xml version='1.0'?>\n<image w=\"12\" h=\"10\"><stack>"
      "<stack name=\"ball\"><layer name=\"shape\" src=\"data/a.png\" x=\"-2\" y=\"3\" opacity=\"0.5\"/>"
      "<layer name=\"dark\" src=\"data/a.png\" visibility=\"hidden\"/></stack></stack></image>\n" +
          member("data/a.png", ora.layers[0].png));
}

void meshes() {
  const Mesh box = data::box({-1, -0.5, 0}, {2, 0.5, 0.25});
  const Mesh ball = data::icosphere(1.0, 1);
  put("mesh", "box.obj", mesh_to_obj(box));
  put("mesh", "ball.obj", mesh_to_obj(ball));
  put("mesh", "exporter.obj",
      "# exporter syntax\nmtllib box.mtl\no quad\nv 0 0 0\nv 1 0 0 1\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
      "vn 0 0 1\ng side\nusemtl red\ns 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\nf -4//1 -2//1 -1//1\nf 1/1 3/3 4/4\nl 1 2\np 3\n");
  put("mesh", "bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  put("mesh", "bad_number.obj", "v 0 0 0\nv 1 0 x\nv 0 1 0\nf 1 2 3\n");
  put("mesh", "box.ply", test::ply_ascii(box));
  put("mesh", "ball_binary.ply", test::ply_binary(ball));
  put("mesh", "box.stl", test::stl_ascii(box));
  put("mesh", "ball_binary.stl", test::stl_binary(ball));
  put("mesh", "box.gltf", test::gltf_embedded(box));
  put("mesh", "ball.glb", test::glb(ball));
}

void light_paths() {
  put("light_path", "point.json", R"({"format": "mock3d-light-path/1", "keys": [
  {"frame": 1, "light": {"type": "point", "position": [0.1, 0.8, 0.6]}},
  {"frame": 50, "light": {"type": "point", "position": [0.5, 0.9, 0.9], "falloff_distance": 2}},
  {"frame": 100, "light": {"type": "point", "position": [0.9, 0.8, 0.6]}}]})");
  put("light_path", "directional.json", R"({"format": "mock3d-light-path/1", "keys": [
  {"frame": 0, "light": {"type": "directional", "direction": [1, 0, 0.2]}},
  {"frame": 10, "light": {"type": "directional", "direction": [-1, 0, 0.2]}},
  {"frame": 11, "light": {"type": "directional", "direction": [0, 0, 1]}}]})");
  put("light_path", "lights.json", R"({"format": "mock3d-light-path/1", "keys": [
  {"frame": 5, "lights": [{"type": "point", "position": [0.2, 0.2, 0.5]}, {"type": "directional", "direction": [0, 1, 1]}]},
  {"frame": 9, "lights": [{"type": "point", "position": [0.8, 0.2, 0.5]}, {"type": "directional", "direction": [0, -1, 1]}]}]})");
  put("light_path", "one_key.json", R"({"format": "mock3d-light-path/1", "keys": [{"frame": 3, "light": {"position": [0.5, 0.5, 1]}}]})");
  put("light_path", "bad_types.json", R"({"format": "mock3d-light-path/1", "keys": [
  {"frame": 1, "light": {"type": "point"}}, {"frame": 2, "light": {"type": "directional"}}]})");
  put("light_path", "bad_order.json", R"({"format": "mock3d-light-path/1", "keys": [{"frame": 2, "light": {}}, {"frame": 2, "light": {}}]})");
}

void sketches() {
  for (const data::SketchExample& e : data::sketch_examples()) put("sketch", e.name + ".json", e.json);
  put("sketch", "bad_curve.json", R"({"format": "mock3d-sketch/1", "size": [32, 32], "curves": [{"kind": "silhouette", "path": "M 1 1 K"}]})");
  Image drawing(32, 32, 3, 1.0f, Encoding::SRGB);  // an inked ring on paper
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x) {
      const double r = std::hypot(x - 15.5, y - 15.5);
      if (std::abs(r - 11) < 1.2)
        for (int c = 0; c < 3; ++c) drawing.at(x, y, c) = 0.05f;
    }
  put("sketch", "ring_drawing.png", encode_png(drawing, 8));
}

void svgs() {
  put("svg", "shapes.svg", R"svg(<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 64 48" width="64" height="48">
  <g transform="translate(2 3) rotate(5)">
    <path id="body" d="M 10 10 C 20 0 40 0 50 10 S 60 40 30 40 Q 10 40 10 25 T 10 10 Z" fill="#c08040"/>
    <circle cx="30" cy="20" r="6" stroke="black" fill="none"/>
    <ellipse cx="40" cy="30" rx="5" ry="3" transform="scale(1.1) skewX(10)"/>
    <rect x="4" y="4" width="10" height="8" rx="2"/>
    <polyline points="1,1 5,5 9,1" stroke="#00f"/><polygon points="20,40 25,45 30,40"/><line x1="0" y1="47" x2="63" y2="47"/>
  </g>
</svg>)svg");
  put("svg", "mm.svg", R"svg(<?xml version="1.0"?><svg xmlns="http://www.w3.org/2000/svg" width="20mm" height="1in"><path d="m1 1h5v5h-5z"/></svg>)svg");
  put("svg", "bad_command.svg", R"svg(<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"><path d="M 0 0 K 1 1"/></svg>)svg");
  put("svg", "bad_size.svg", R"svg(<svg xmlns="http://www.w3.org/2000/svg" width="50%"><path d="M0 0L1 1"/></svg>)svg");
  put("svg", "arcs.d", "M 10 10 A 5 8 30 1 0 20 20 a1 1 0 014 4 L 0 0 l 1e-3 .5.5 H 3 h -1 V 9 v -2 Z m 5 5 z");
  put("svg", "curves.d", "M0,0 C1,1 2,2 3,3 S 5,5 6,6 Q 7 7 8 8 T 9 9 10 10 c 1 1 2 2 3 3 s 1 1 2 2 q 1 1 2 2 t 1 1");
  put("svg", "bad_flag.d", "M 0 0 A 1 1 0 2 0 3 3");
}

void photos() {
  for (int n : {32, 48}) {
    const data::PhotoSubject s = data::sphere_subject(n, 0.38);
    put("capture", "red_green_" + std::to_string(n) + ".png", encode_png(data::photograph(s, data::red_green_shot()), 8));
  }
  put("capture", "torus_red_green.png", encode_png(data::photograph(data::torus_subject(40), data::red_green_shot()), 8));
  put("capture", "bad_no_object.png", encode_png(Image(16, 16, 3, 0.5f, Encoding::SRGB), 8));
  put("capture", "bad_gray.png", encode_png(card(16, 16, 1, Encoding::SRGB), 8));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: mock3d-fuzz-seeds DIR (writes DIR/corpus/<harness>/ and DIR/assets/)\n");
    return 2;
  }
  g_root = argv[1];
  try {
    assets();
    scenes();
    images();
    layered();
    meshes();
    light_paths();
    sketches();
    svgs();
    photos();
  } catch (const Error& e) {
    std::fprintf(stderr, "mock3d-fuzz-seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
