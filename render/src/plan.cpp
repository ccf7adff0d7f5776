#include "mock3d/render/plan.h"

#include <algorithm>

namespace mock3d::render {

bool Plan::has(const std::string& name, int layer) const {
  for (const PlannedPass& p : passes)
    if (p.name == name && (layer == -2 || p.layer == layer)) return true;
  return false;
}

bool controls_are_opaque(const LayerAssets& assets) {
  for (const Image& c : assets.controls)
    for (std::size_t p = 0; p < c.pixel_count(); ++p)
      if (c.pixels[p * 4 + 3] < 1.0f) return false;
  return true;
}

bool layer_uses_diffuse(const Layer& layer) { return !(layer.shadow.enabled && layer.shadow.film > 0.0); }

bool diffuse_at_surface(const Layer& layer, bool has_map, bool scene_has_cards) {
  const bool absolute = has_map && layer.displacement_mode == DisplacementMode::Absolute;
  return scene_has_cards || (absolute && layer.shadow.displacement_scale > 0.0);
}

Plan plan_render(const Scene& scene, const SceneAssets& assets) {
  std::vector<bool> opaque;
  for (const LayerAssets& la : assets.layers) opaque.push_back(controls_are_opaque(la));
  return plan_render(scene, opaque);
}

Plan plan_render(const Scene& scene, const std::vector<bool>& controls_opaque) {
  Plan plan;
  const bool cards = scene.has_billboards() && scene.layers.size() > 1;  // layers that shadow and hide each other
  plan.passes.push_back({-1, "background", "the background image is resampled to the output size", false});
  for (std::size_t i = 0; i < scene.layers.size(); ++i) {
    const Layer& l = scene.layers[i];
    const int li = int(i);
    const std::string tag = "layer " + std::to_string(i) + (l.name.empty() ? "" : " (" + l.name + ")");
    plan.passes.push_back({li, "decode", tag + ": shape map -> normals, thickness, slopes (light-independent, cached)", false});
    if (l.ao.enabled) {
      plan.passes.push_back({li, "ambient_occlusion",
                             tag + ": ambient occlusion, " + std::to_string((2 * l.ao.radius + 1) * (2 * l.ao.radius + 1)) +
                                 "-sample window (light-independent, cached)",
                             false});
    } else {
      plan.skipped.push_back(tag + ": no ambient occlusion pass: the layer has no \"ambient_occlusion\"");
    }
    if (l.shadow.enabled) {
      plan.passes.push_back({li, "shadow",
                             tag + (l.shadow.method == ShadowMethod::Lines
                                        ? ": two-sided shadows marched along a grid of light lines (heights by prefix scan)"
                                        : ": two-sided shadows, every pixel marching its own ray toward each light"),
                             true});
    } else {
      plan.skipped.push_back(tag + ": no shadow march: the layer has no \"shadow\"");
    }
    if (cards && l.shadow.enabled)
      plan.passes.push_back({li, "cast_shadow",
                             tag + ": shadows the other " + std::to_string(scene.layers.size() - 1) +
                                 " layer(s) cast onto it, marched through their shells toward each light",
                             true});
    else if (cards)
      plan.skipped.push_back(tag + ": receives no shadows from other layers: it has no \"shadow\" (its gain and film)");
    std::string shade = tag + ": shading parameters from ";
    std::string parts;
    if (layer_uses_diffuse(l)) parts += "c_D";
    if (l.ao.enabled) parts += std::string(parts.empty() ? "" : ", ") + "c_A";
    if (l.shadow.enabled) parts += std::string(parts.empty() ? "" : ", ") + (l.shadow.film > 0 ? "c_S (film carries the cosine)" : "c_S");
    plan.passes.push_back({li, "shade", shade + parts, true});
    const bool opaque = i < controls_opaque.size() && layer_is_opaque(l, controls_opaque[i]);
    std::string optics;
    const bool reflect = l.reflection.enabled && !opaque;
    const bool refract = l.refraction.enabled && !opaque;
    if ((l.reflection.enabled || l.refraction.enabled) && opaque)
      plan.skipped.push_back(tag + ": no environment or background lookups: alpha_C = 1 everywhere (opaque control images, alpha 1)");
    if (!l.reflection.enabled) plan.skipped.push_back(tag + ": no reflection: the layer has no \"reflection\"");
    if (!l.refraction.enabled) plan.skipped.push_back(tag + ": no refraction: the layer has no \"refraction\"");
    if (reflect) optics += ", reflection of the environment";
    if (refract) optics += ", refraction of what is behind";
    if (reflect && (l.reflection.gloss > 0 || !l.reflection.gloss_image.empty())) plan.environment_mips = true;
    if (refract && l.refraction.translucency > 0) {
      plan.behind_mips = true;
      plan.passes.push_back({li, "behind_mips", tag + ": mip chain of what is behind, for translucency", true});
    }
    plan.passes.push_back({li, "composite", tag + ": control images composited over what is behind" + optics, true});
  }
  if (cards) {
    // Every layer's geometry before any pass between layers reads it: the decodes first (the
    // order of the rest is kept), and the composites after the depth order, which runs them.
    std::stable_partition(plan.passes.begin(), plan.passes.end(),
                          [](const PlannedPass& p) { return p.layer < 0 || p.name == "decode"; });
    const auto composites = std::stable_partition(plan.passes.begin(), plan.passes.end(),
                                                  [](const PlannedPass& p) { return p.name != "composite" && p.name != "behind_mips"; });
    plan.depth_order = true;
    for (std::size_t i = 0; i < scene.layers.size(); ++i) {
      const Layer& l = scene.layers[i];
      const bool opaque = i < controls_opaque.size() && layer_is_opaque(l, controls_opaque[i]);
      // A reflective layer, a card or a backdrop (a full-image card at depth 0), sees the others.
      if (l.reflection.enabled && !opaque) plan.optics_iterations = scene.optics_iterations;
    }
    plan.passes.insert(composites, {-1, "depth_order",
                           std::to_string(scene.layers.size()) +
                               " layers with cards: each composited per pixel in depth order (nearest last), over the tiles "
                               "where it takes each depth rank (light-independent, cached)" +
                               (plan.optics_iterations > 1 ? ", " + std::to_string(plan.optics_iterations) +
                                                                 " times: reflections between cards see the last picture"
                                                           : std::string()),
                           true});
  } else if (scene.layers.size() > 1) {
    plan.skipped.push_back("no depth order between layers: no layer is a card (they are composited in the file's order)");
  }
  if (plan.environment_mips)
    plan.passes.insert(plan.passes.begin() + 1, {-1, "environment_mips", "a glossy layer reads blurred environment mips (once per scene)", false});
  else
    plan.skipped.push_back("no environment mip chain: no layer is glossy");
  return plan;
}

unsigned long long estimate_render_bytes(const Scene& scene, const Plan& plan, int w, int h, unsigned long long image_pixels) {
  const unsigned long long px = (unsigned long long)(w) * (unsigned long long)(h), target = 16ull * px;
  unsigned long long targets = 4;  // ping, pong, the background, the picture's readback
  for (const PlannedPass& p : plan.passes) {
    if (p.name == "decode") targets += 2;                    // geometry and aux
    else if (p.name == "ambient_occlusion") targets += 1;
    else if (p.name == "shadow") targets += 2 + 6 * scene.lights.size();  // c_S, detail, each light's line grid
    else if (p.name == "cast_shadow") targets += 2;
    else if (p.name == "shade") targets += 1;
  }
  if (plan.depth_order) targets += scene.layers.size() / 2 + 1 + (plan.optics_iterations > 1 ? 2 : 0);
  if (plan.behind_mips) targets += 2;
  return targets * target + 2ull * 16ull * image_pixels;
}

}  // namespace mock3d::render
