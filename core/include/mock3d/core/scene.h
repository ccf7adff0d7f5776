#pragma once
// The scene model (SPEC §2): layers of shape maps with their control images, lights, a background
// behind and an environment in front. Plain data, no I/O: scene_file.h reads and writes it as
// JSON ("mock3d-scene/1", docs/scene-format.md), scene_assets.h loads its images.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "mock3d/core/shape_map.h"

namespace mock3d {

enum class LightType { Point, Directional };

struct Light {
  LightType type = LightType::Point;
  glm::dvec3 position{0.85, 0.85, 0.9};  ///< point light, scene space (x right, y up, z to viewer)
  glm::dvec3 direction{0.5, 0.5, 0.7};   ///< directional: from the scene toward the light
  double falloff_distance = 0.0;          ///< > 0: inverse-square falloff beyond this distance
};

/// An image file or a constant colour (sRGB-encoded RGBA in [0, 1]).
struct ColourSource {
  std::string path;                      ///< absolute or relative to the scene file; empty: constant
  glm::dvec4 constant{0.0, 0.0, 0.0, 1.0};
  bool is_image() const { return !path.empty(); }
};

/// Cartoon / smooth remap of a shading parameter (SPEC §2): identity by default.
struct Remap {
  double center = 0.0;  ///< c0
  double width = 1.0;   ///< delta_c; 0 is a hard step at 0.5 + c0
  int bands = 0;        ///< >= 2 quantises into that many bands
};

/// The control images of a layer: K^m images for m shading axes, K >= 2 per axis, in row-major
/// order of their indices (axis 0 slowest). Axis k is driven by light k (with one axis and several
/// lights, by their saturated sum). The common case: m = 1, K = 2, images = {dark, light}.
struct Controls {
  int axes = 1;
  std::vector<ColourSource> images;
  int per_axis() const;  ///< K, derived from images.size() and axes (0 if inconsistent)
};

struct Layer {
  std::string name;
  std::string shape;                 ///< encoded shape map (required)
  ShapeMapOptions shape_options;
  std::string displacement;          ///< optional displacement map
  DisplacementMode displacement_mode = DisplacementMode::Relative;
  Controls controls;
  Remap remap;
  double alpha = 1.0;                ///< alpha_G, the layer's global opacity
  bool resample = false;             ///< resample maps of other sizes instead of refusing them
};

enum class BlendSpace { Encoded, Linear };

struct Scene {
  std::string source_path;           ///< the file it came from ("" if built in memory)
  std::string base_dir;              ///< relative paths resolve against this
  std::optional<std::array<int, 2>> size;  ///< output size; default: the first layer's shape map
  ColourSource background{"", {1.0, 1.0, 1.0, 1.0}};
  ColourSource environment{"", {0.5, 0.5, 0.5, 1.0}};
  BlendSpace blend = BlendSpace::Encoded;
  std::vector<Light> lights{Light{}};
  std::vector<Layer> layers;

  /// `path` resolved against base_dir (absolute paths unchanged).
  std::string resolve(const std::string& path) const;
};

}  // namespace mock3d
