#pragma once
// From the layers of a painted file (OpenRaster, PSD) to a scene, by the naming convention of
// docs/layered-files.md:
//
//   NAME.shape         the shape map of scene layer NAME (required for each NAME)
//   NAME.dark          its dark control image            NAME.light  its light control image
//   NAME.displacement  its displacement map              NAME.gloss  its roughness image
//   background         the scene's background            environment its environment
//
// Names are matched without regard to case or surrounding spaces. A layer inside groups whose own
// name matches none of these takes its groups' names as a prefix ("apple" / "shape" is
// "apple.shape"). Scene layers go back to front in the order of their shape layers, bottom first.
// Layers that match nothing are reported, not read.
#include <string>
#include <vector>

#include "mock3d/core/image.h"
#include "mock3d/core/scene.h"

namespace mock3d {

enum class LayerRole { Shape, Dark, Light, Displacement, Gloss, Background, Environment };

struct SourceLayerName {
  std::string name;   ///< as in the file
  std::string group;  ///< enclosing groups' names joined by "." ("" at the top)
};

struct RoleOf {
  std::size_t source = 0;   ///< index into the names given
  LayerRole role = LayerRole::Shape;
  std::string layer;        ///< the scene layer's name ("" for background and environment)
  std::string file;         ///< the image file to write beside the scene ("apple-shape.png")
};

struct NamingPlan {
  std::vector<std::string> scene_layers;  ///< back first
  std::vector<RoleOf> roles;              ///< the layers to read
  std::vector<std::string> ignored;       ///< names that match nothing
};

/// Assigns roles to the layers named (bottom first). Errors naming `file` and the layer: two layers
/// of one role for one name, a NAME.dark (…) without NAME.shape, no shape layer at all.
NamingPlan plan_by_names(const std::string& file, const std::vector<SourceLayerName>& names);

/// The scene the plan describes, its images under the plan's file names; every parameter but the
/// images at its default, `width` x `height` its size.
Scene scene_from_plan(const NamingPlan& plan, int width, int height);

/// `layer` (pixels as stored) put on a `width` x `height` canvas with its top-left pixel at (x, y);
/// what it does not cover is 0, and a layer without alpha that leaves some of the canvas uncovered
/// gains an alpha channel (1 where it lies, 0 elsewhere), so that a shape map is outside there.
Image place_on_canvas(const Image& layer, int x, int y, int width, int height);

}  // namespace mock3d
