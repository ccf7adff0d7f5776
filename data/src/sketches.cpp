#include "mock3d/data/sketches.h"

#include <filesystem>

#include "mock3d/core/image_io.h"
#include "mock3d/core/text_file.h"
#include "mock3d/data/examples.h"

namespace fs = std::filesystem;

namespace mock3d::data {

namespace {

// The outlines, shared by the silhouette and the colour curve that runs along it.
constexpr const char* kLeaf =
    "M 256 36 C 318 92 404 170 398 268 C 394 352 330 418 256 440 C 182 418 116 352 114 268 C 110 170 194 92 256 36 Z";
constexpr const char* kStem = "M 250 420 C 252 456 244 484 230 502 L 240 508 C 258 488 266 458 264 420 Z";
constexpr const char* kMidrib = "M 256 52 C 258 160 258 300 256 432";
constexpr const char* kBottle =
    "M 240 40 L 272 40 L 272 58 L 268 62 L 270 110 C 272 140 316 150 318 200 L 318 452 C 318 466 306 472 292 472 "
    "L 220 472 C 206 472 194 466 194 452 L 194 200 C 196 150 240 140 242 110 L 244 62 L 240 58 Z";
constexpr const char* kLabel = "M 186 262 L 326 262 L 326 384 L 186 384 Z";  // clockwise: the label on the right
constexpr const char* kHead =
    "M 256 70 C 360 70 410 150 404 250 C 398 340 350 420 260 440 C 170 420 118 340 112 250 C 106 150 152 70 256 70 Z";
constexpr const char* kEar = "M 140 212 C 92 186 64 246 82 290 C 96 326 126 332 142 306 C 150 280 150 236 140 212 Z";

std::string q(const char* s) { return std::string("\"") + s + "\""; }

std::string leaf_sketch() {
  std::string veins;
  const char* paths[] = {"M 257 150 C 236 136 206 124 180 102", "M 257 230 C 226 212 186 198 140 186",
                         "M 257 310 C 226 292 182 284 136 290", "M 257 150 C 278 136 308 124 334 102",
                         "M 257 230 C 288 212 328 198 374 186", "M 257 310 C 288 292 332 284 378 290"};
  for (const char* p : paths)
    veins += "    {\"type\": \"crease\", \"kind\": \"valley\", \"angle\": 10, \"silhouette\": \"leaf\", \"path\": " + q(p) + "},\n";
  return std::string(R"({
  "format": "mock3d-sketch/1",
  "size": [512, 512],
  "curves": [
    {"type": "silhouette", "name": "stem", "thickness": 0.2, "path": )") + q(kStem) + R"(},
    {"type": "silhouette", "name": "leaf", "path": )" + q(kLeaf) + R"(},
    {"type": "crease", "kind": "valley", "angle": 18, "silhouette": "leaf", "path": )" + q(kMidrib) + "},\n" + veins +
         R"(    {"type": "diffusion", "target": "colour", "value": "#2f5e1f", "path": )" + q(kLeaf) + R"(},
    {"type": "diffusion", "target": "colour", "value": "#b9d46c", "blur": 5, "path": )" + q(kMidrib) + R"(},
    {"type": "diffusion", "target": "colour", "value": "#7fa84a", "blur": 3, "path": )" + q(paths[1]) + R"(},
    {"type": "diffusion", "target": "colour", "value": "#7fa84a", "blur": 3, "path": )" + q(paths[4]) + R"(},
    {"type": "diffusion", "target": "colour", "value": "#6d8f35", "path": )" + q(kStem) + R"(}
  ]
}
)";
}

std::string pillow_sketch() {
  std::string creases;
  const char* tufts[] = {"M 256 240 C 254 200 250 170 256 128", "M 256 272 C 258 312 262 342 256 384",
                         "M 240 256 C 200 258 170 262 128 256", "M 272 256 C 312 254 342 250 384 256"};
  for (const char* p : tufts)
    creases += "    {\"type\": \"crease\", \"kind\": \"valley\", \"angle\": 50, \"silhouette\": \"pillow\", \"path\": " + q(p) + "},\n";
  const char* corners[] = {"M 104 104 L 150 140", "M 408 104 L 362 140", "M 408 408 L 362 372", "M 104 408 L 150 372"};
  for (std::size_t i = 0; i < 4; ++i)
    creases += std::string("    {\"type\": \"crease\", \"kind\": \"valley\", \"angle\": 30, \"silhouette\": \"pillow\", \"path\": ") +
               q(corners[i]) + (i == 3 ? "}\n" : "},\n");
  return std::string(R"({
  "format": "mock3d-sketch/1",
  "size": [512, 512],
  "layer": {"dark": "#2e2240", "light": "#e3cdea"},
  "curves": [
    {"type": "silhouette", "name": "pillow",
     "path": "M 100 96 C 190 122 322 122 412 96 C 420 94 418 92 416 100 C 390 190 390 322 416 412 C 418 420 420 418 412 416 C 322 390 190 390 100 416 C 92 418 94 420 96 412 C 122 322 122 190 96 100 C 94 92 92 94 100 96 Z"},
    {"type": "silhouette", "name": "button", "rim_tilt": 35, "thickness": 0.3, "lift": 0.1,
     "path": "M 270 256 A 14 14 0 1 0 242 256 A 14 14 0 1 0 270 256 Z"},
)") + creases + "  ]\n}\n";
}

std::string bottle_sketch() {
  return std::string(R"({
  "format": "mock3d-sketch/1",
  "size": [512, 512],
  "scene": {"background": "background.png", "environment": "environment.png"},
  "curves": [
    {"type": "silhouette", "name": "bottle", "path": )") + q(kBottle) + R"(},
    {"type": "diffusion", "target": "displacement", "left": 0.0, "right": 0.25, "path": )" + q(kLabel) + R"(},
    {"type": "diffusion", "target": "colour", "value": [0.18, 0.40, 0.28, 0.40], "path": )" + q(kBottle) + R"(},
    {"type": "diffusion", "target": "colour", "left": [0.24, 0.48, 0.34, 0.35], "right": "#efe3c2", "path": )" + q(kLabel) + R"(},
    {"type": "diffusion", "target": "colour", "left": "#efe3c2", "right": "#9b2d20", "blur": 2,
     "path": "M 200 300 L 312 300 L 312 346 L 200 346 Z"},
    {"type": "diffusion", "target": "gloss", "left": 0.05, "right": 0.7, "path": )" + q(kLabel) + R"(}
  ]
}
)";
}

std::string head_sketch() {
  return std::string(R"({
  "format": "mock3d-sketch/1",
  "size": [512, 512],
  "layer": {"dark": "#4a2b2b"},
  "curves": [
    {"type": "silhouette", "name": "head", "path": )") + q(kHead) + R"(},
    {"type": "silhouette", "name": "ear", "path": )" + q(kEar) + R"(},
    {"type": "crease", "kind": "valley", "angle": 40, "silhouette": "ear", "path": "M 122 232 C 100 250 100 280 118 296"},
    {"type": "silhouette", "name": "nose", "rim_tilt": 55, "path": "M 256 238 C 284 262 292 298 268 312 C 258 318 244 316 242 304 C 246 280 250 260 256 238 Z"},
    {"type": "crease", "kind": "ridge", "angle": 30, "silhouette": "head", "path": "M 176 200 C 196 186 222 186 238 196"},
    {"type": "crease", "kind": "ridge", "angle": 30, "silhouette": "head", "path": "M 274 196 C 290 186 316 186 336 200"},
    {"type": "crease", "kind": "valley", "angle": 35, "silhouette": "head", "path": "M 214 362 C 236 374 276 374 298 362"},
    {"type": "diffusion", "target": "colour", "value": "#e9b896", "path": )" + q(kHead) + R"(},
    {"type": "diffusion", "target": "colour", "value": "#ee9f88", "blur": 24, "path": "M 196 318 A 8 8 0 1 0 180 318 A 8 8 0 1 0 196 318 Z"},
    {"type": "diffusion", "target": "colour", "value": "#ee9f88", "blur": 24, "path": "M 332 318 A 8 8 0 1 0 316 318 A 8 8 0 1 0 332 318 Z"},
    {"type": "diffusion", "target": "colour", "value": "#b5604e", "blur": 2, "path": "M 220 366 C 240 376 272 376 292 366"}
  ]
}
)";
}

}  // namespace

const std::vector<SketchExample>& sketch_examples() {
  static const std::vector<SketchExample> examples = {
      {"leaf", "a leaf: an outline, a midrib and veins as valley creases, colours diffused from them", leaf_sketch()},
      {"pillow", "a tufted pillow: valley creases to a button in front, pinched corners", pillow_sketch()},
      {"bottle", "a glass bottle with a paper label raised by a displacement step, glossy glass, a matte label", bottle_sketch()},
      {"head", "a character head with an ear and a nose in front of it (layering: they cast shadows on it)", head_sketch()},
  };
  return examples;
}

std::vector<std::string> write_sketch_examples(const std::string& dir) {
  std::vector<std::string> out;
  for (const SketchExample& e : sketch_examples()) {
    const fs::path d = fs::path(dir) / ("sketch_" + e.name);
    fs::create_directories(d);
    write_image((d / "background.png").string(), background_image(512, 512));
    write_image((d / "environment.png").string(), environment_image(512, 512));
    const std::string path = (d / (e.name + ".json")).string();
    write_text_file(path, e.json);
    out.push_back(path);
  }
  return out;
}

}  // namespace mock3d::data
