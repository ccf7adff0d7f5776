#pragma once
// What `mock3d sketch` writes beside a solved sketch: the file names of its maps and the scene
// that renders them (docs/sketch-format.md, "Outputs").
#include <string>

#include "mock3d/core/scene.h"
#include "mock3d/modeling/sketch.h"

namespace mock3d::modeling {

/// The files of one sketch run, named after the shape map's stem: -o out/leaf.png gives
/// out/leaf-displacement.png, out/leaf-colour.png (with out/leaf-dark.png), out/leaf-gloss.png and
/// out/leaf-scene.json.
/// A map the sketch does not have is "" (SketchMaps leaves it empty).
struct SketchOutputs {
  std::string shape, displacement, colour, gloss, scene;
  std::string dark;  ///< with a colour map: its shadow colours (shadow_colours()), the dark control image
};

/// The output names for a shape map path and the maps a solve produced.
SketchOutputs sketch_outputs(const std::string& shape_path, const SketchMaps& maps);

/// The dark control image that goes with a colour map: its colours in shadow (a cool, dark shade of
/// each), with the colour map's alpha, so that transparent parts stay transparent in the dark too.
Image shadow_colours(const Image& colour);

/// The scene that renders the maps: one layer with the shape map, its displacement as a relative
/// displacement ("displacement_mode": "relative"), the colour map as its light control image (and
/// shadow_colours() of it as the dark one) or two default colours, shadows (thickness_scale =
/// maps.thickness_unit, so a circle's back is a hemisphere's) and ambient occlusion on; the gloss
/// map as the reflection's roughness where the colours are transparent (reflection, refraction and
/// Fresnel then on). Paths relative to the scene file's folder. Then the sketch's own "scene" and
/// "layer" keys are laid over it, and the result is checked as a scene file is: an Error naming
/// the sketch file when a key is wrong.
Scene sketch_scene(const Sketch& sketch, const SketchMaps& maps, const SketchOutputs& outputs);

}  // namespace mock3d::modeling
