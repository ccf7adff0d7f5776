#pragma once
// The C++ declaration of every program's interface (uniforms and samplers with their GLSL types).
// Program checks each against GL's reflection when it links: edit the .frag and this together.
#include "program.h"

namespace mock3d::render {

constexpr int kMaxLights = 4;

/// decode.frag's variant: blue channel 0 thickness, 1 n2, 2 0.5(n2 + 1); coverage from alpha;
/// displacement 0 none, 1 relative, 2 absolute.
struct DecodeVariant {
  int blue = 0;
  bool alpha = false;
  int displacement = 0;
};

inline ProgramInterface decode_program(const DecodeVariant& v = {}) {
  ProgramInterface p{"decode", "fullscreen.vert", "decode.frag",
                     {{"u_flip", GL_FLOAT_VEC2}, {"u_quality", GL_FLOAT}, {"u_n2min", GL_FLOAT},
                      {"u_lod", GL_FLOAT}, {"u_map_rect", GL_FLOAT_VEC4}, {"u_card_x", GL_FLOAT_VEC3},
                      {"u_card_y", GL_FLOAT_VEC3}, {"u_card_n", GL_FLOAT_VEC3}},
                     {{"t_shape", GL_SAMPLER_2D}},
                     2,
                     {{"K_BLUE", v.blue}, {"K_ALPHA", v.alpha}, {"K_DISP", v.displacement}}};
  if (v.displacement != 0) p.samplers.push_back({"t_displacement", GL_SAMPLER_2D});
  return p;
}

inline std::vector<ProgramInterface> decode_programs() {
  std::vector<ProgramInterface> out;
  for (int blue = 0; blue < 3; ++blue)
    for (int alpha = 0; alpha < 2; ++alpha)
      for (int disp = 0; disp < 3; ++disp) out.push_back(decode_program({blue, bool(alpha), disp}));
  return out;
}

inline ProgramInterface ao_program() {
  return {"ambient_occlusion", "fullscreen.vert", "ao.frag",
          {{"u_radius", GL_INT}, {"u_spacing_px", GL_FLOAT}, {"u_gaussian", GL_INT}},
          {{"g_aux", GL_SAMPLER_2D}},
          1,
          {}};
}

inline ProgramInterface ao_heights_program() {
  return {"ambient_occlusion_heights", "fullscreen.vert", "ao_heights.frag",
          {{"u_reach", GL_FLOAT}, {"u_scale", GL_FLOAT}, {"u_disp", GL_INT}, {"u_s1", GL_FLOAT}},
          {{"g_aux", GL_SAMPLER_2D}, {"g_geo", GL_SAMPLER_2D}},
          1,
          {}};
}

inline ProgramInterface shadow_program() {
  return {"shadow", "fullscreen.vert", "shadow.frag",
          {{"u_light_count", GL_INT}, {"u_light_type", GL_INT, kMaxLights}, {"u_light_vec", GL_FLOAT_VEC3, kMaxLights},
           {"u_s0", GL_FLOAT}, {"u_s1", GL_FLOAT}, {"u_s2", GL_FLOAT}, {"u_s3", GL_FLOAT}, {"u_film", GL_FLOAT}, {"u_n2min", GL_FLOAT},
           {"u_quantum", GL_FLOAT}, {"u_step", GL_FLOAT}, {"u_max_steps", GL_INT}, {"u_disp_mode", GL_INT},
           {"u_back_mirror", GL_INT}, {"u_back_k", GL_FLOAT}, {"u_gain", GL_FLOAT}, {"u_box", GL_FLOAT_VEC4}},
          {{"g_geo", GL_SAMPLER_2D}, {"g_aux", GL_SAMPLER_2D}},
          2,
          {}};
}

// One light's `lines` gather, in two passes (shadow_lines.glsl), specialised for the light's
// type (0 point, 1 directional) and its grid's kind (-1 none, 0 parallel, 1 fan, 2 wrapped fan).
inline std::vector<UniformDecl> shadow_lines_uniforms(int kind) {
  std::vector<UniformDecl> u = {{"u_light_vec", GL_FLOAT_VEC3}, {"u_film", GL_FLOAT}, {"u_gain", GL_FLOAT}};
  if (kind >= 0) u.insert(u.end(), {{"u_frame_a", GL_FLOAT_VEC4}, {"u_frame_b", GL_FLOAT_VEC4}, {"u_frame_n", GL_FLOAT_VEC2}});
  if (kind >= 1) u.insert(u.end(), {{"u_frame_chain", GL_FLOAT_VEC4, 4}, {"u_box", GL_FLOAT_VEC4}});  // the fan's edges
  return u;
}

inline ProgramInterface shadow_lines_interp_program(int light_type = 0, int kind = 1) {
  return {"shadow_lines_interp", "fullscreen.vert", "shadow_lines_interp.frag", shadow_lines_uniforms(kind),
          {{"g_geo", GL_SAMPLER_2D}, {"g_aux", GL_SAMPLER_2D}, {"t_lines", GL_SAMPLER_2D}}, 2,
          {{"K_LIGHT_TYPE", light_type}, {"K_FRAME_KIND", kind}}};
}

/// Also the layer's displacement (0 none, 1 relative, 2 absolute) and back side (mirrored or not).
inline ProgramInterface shadow_lines_exact_program(int light_type = 0, int kind = 1, int disp = 0, bool mirror = false) {
  std::vector<UniformDecl> u = shadow_lines_uniforms(kind);
  u.insert(u.end(), {{"u_s0", GL_FLOAT}, {"u_s2", GL_FLOAT}, {"u_s3", GL_FLOAT}, {"u_n2min", GL_FLOAT}, {"u_step", GL_FLOAT},
                     {"u_max_steps", GL_INT}});
  if (kind < 1) u.push_back({"u_box", GL_FLOAT_VEC4});  // the march's own box
  if (disp != 0) u.push_back({"u_s1", GL_FLOAT});
  if (disp == 1) u.push_back({"u_quantum", GL_FLOAT});
  if (mirror) u.push_back({"u_back_k", GL_FLOAT});
  std::vector<SamplerDecl> t = {{"g_geo", GL_SAMPLER_2D}, {"g_aux", GL_SAMPLER_2D}};
  if (kind >= 0) t.push_back({"t_lines", GL_SAMPLER_2D});
  return {"shadow_lines_exact", "fullscreen.vert", "shadow_lines_exact.frag", u, t, 2,
          {{"K_LIGHT_TYPE", light_type}, {"K_FRAME_KIND", kind}, {"K_DISP", disp}, {"K_BACK_MIRROR", mirror}}};
}

// The light-line grid stages of the `lines` shadow method (lines_*.frag, lines.glsl steps 1-4),
// drawn as texel rectangles (rects.vert), whose uniforms rect_uniforms() adds.
inline std::vector<UniformDecl> rect_uniforms(std::vector<UniformDecl> u) {
  u.push_back({"u_texel_scale", GL_FLOAT_VEC2});
  u.push_back({"u_viewport", GL_FLOAT_VEC2});
  return u;
}

inline ProgramInterface lines_sample_program(int kind = 1, int disp = 0) {
  std::vector<UniformDecl> u = {{"u_frame_a", GL_FLOAT_VEC4}, {"u_frame_b", GL_FLOAT_VEC4}, {"u_s0", GL_FLOAT},
                                {"u_s3", GL_FLOAT}, {"u_step", GL_FLOAT}, {"u_box", GL_FLOAT_VEC4}};
  if (kind >= 1) u.push_back({"u_frame_chain", GL_FLOAT_VEC4, 4});
  if (disp == 2) u.push_back({"u_n2min", GL_FLOAT});
  if (disp != 0) u.push_back({"u_s1", GL_FLOAT});
  if (disp == 1) u.push_back({"u_quantum", GL_FLOAT});
  return {"lines_sample", "rects.vert", "lines_sample.frag", rect_uniforms(u),
          {{"g_geo", GL_SAMPLER_2D}, {"g_aux", GL_SAMPLER_2D}}, 2, {{"K_FRAME_KIND", kind}, {"K_DISP", disp}}};
}

inline ProgramInterface lines_scan_program() {
  return {"lines_scan", "rects.vert", "lines_scan.frag",
          rect_uniforms({{"u_offset", GL_INT}}), {{"t_in0", GL_SAMPLER_2D}}, 1, {}};
}

inline ProgramInterface lines_shell_program(bool mirror = false) {
  std::vector<UniformDecl> u = {{"u_s2", GL_FLOAT}, {"u_film", GL_FLOAT}, {"u_n2min", GL_FLOAT}};
  if (mirror) u.push_back({"u_back_k", GL_FLOAT});
  return {"lines_shell", "rects.vert", "lines_shell.frag", rect_uniforms(u),
          {{"t_in0", GL_SAMPLER_2D}, {"t_in1", GL_SAMPLER_2D}, {"t_in2", GL_SAMPLER_2D}}, 2, {{"K_BACK_MIRROR", mirror}}};
}

// Light type 0 (point) or 1 (directional): K_LIGHT_TYPE. A directional light's rays rise at one
// rate everywhere, so its variant reads nothing of the fan's geometry.
inline ProgramInterface lines_pyramid_program(int light_type = 0) {
  std::vector<UniformDecl> u = {{"u_level", GL_INT}, {"u_level_offset", GL_INT, 16}, {"u_light_vec", GL_FLOAT_VEC3},
                                {"u_frame_n", GL_FLOAT_VEC2}};
  if (light_type == 0) u.push_back({"u_frame_b", GL_FLOAT_VEC4});
  else u.push_back({"u_step", GL_FLOAT});
  std::vector<SamplerDecl> t = {{"t_in0", GL_SAMPLER_2D}, {"t_in1", GL_SAMPLER_2D}, {"t_in2", GL_SAMPLER_2D}};
  if (light_type == 0) t.push_back({"g_aux", GL_SAMPLER_2D});
  return {"lines_pyramid", "rects.vert", "lines_pyramid.frag", rect_uniforms(u), t, 1, {{"K_LIGHT_TYPE", light_type}}};
}

inline ProgramInterface lines_march_program(int light_type = 0) {
  std::vector<UniformDecl> u = {{"u_levels", GL_INT}, {"u_level_offset", GL_INT, 16}, {"u_frame_n", GL_FLOAT_VEC2},
                                {"u_light_vec", GL_FLOAT_VEC3}, {"u_step", GL_FLOAT}, {"u_max_steps", GL_INT}};
  std::vector<SamplerDecl> t = {{"t_in0", GL_SAMPLER_2D}, {"t_in2", GL_SAMPLER_2D}, {"t_in3", GL_SAMPLER_2D}};
  if (light_type == 0) {
    u.push_back({"u_frame_b", GL_FLOAT_VEC4});
    t.push_back({"g_aux", GL_SAMPLER_2D});
  }
  return {"lines_march", "rects.vert", "lines_march.frag", rect_uniforms(u), t, 1, {{"K_LIGHT_TYPE", light_type}}};
}

/// Every variant of the `lines` shadow programs (for the interface test).
inline std::vector<ProgramInterface> shadow_lines_programs() {
  std::vector<ProgramInterface> out;
  for (int type = 0; type < 2; ++type) {
    out.insert(out.end(), {lines_pyramid_program(type), lines_march_program(type)});
    for (int kind : type == 0 ? std::vector<int>{-1, 1, 2} : std::vector<int>{-1, 0}) {
      if (kind >= 0) out.push_back(shadow_lines_interp_program(type, kind));
      for (int disp = 0; disp < 3; ++disp) {
        if (kind >= 0) out.push_back(lines_sample_program(kind, disp));
        for (int mirror = 0; mirror < 2; ++mirror) out.push_back(shadow_lines_exact_program(type, kind, disp, mirror));
      }
    }
  }
  out.insert(out.end(), {lines_shell_program(false), lines_shell_program(true)});
  return out;
}

/// shade.frag's variant: the light count (1-4), which terms the layer has, the combination mode
/// (0 product, 1 mean, 2 geometric).
struct ShadeVariant {
  int lights = 1;
  bool diffuse = true, ao = false, shadow = false;
  int combine = 0;
};

inline ProgramInterface shade_program(const ShadeVariant& v = {}) {
  ProgramInterface p{"shade", "rects.vert", "shade.frag",
                     rect_uniforms({{"u_axes", GL_INT}, {"u_remap", GL_FLOAT_VEC3}}),
                     {},
                     1,
                     {{"K_LIGHTS", v.lights}, {"K_DIFFUSE", v.diffuse}, {"K_AO", v.ao}, {"K_SHADOW", v.shadow},
                      {"K_COMBINE", v.combine}}};
  if (v.diffuse) {
    p.samplers.insert(p.samplers.end(), {{"g_aux", GL_SAMPLER_2D}, {"g_geo", GL_SAMPLER_2D}});
    p.uniforms.insert(p.uniforms.end(), {{"u_size", GL_FLOAT_VEC2}, {"u_light_type", GL_INT, v.lights},
                                         {"u_light_vec", GL_FLOAT_VEC3, v.lights}, {"u_light_falloff", GL_FLOAT, v.lights},
                                         {"u_at_surface", GL_INT}, {"u_p_centre", GL_FLOAT_VEC3}, {"u_p_normal", GL_FLOAT_VEC3},
                                         {"u_p_disp", GL_INT}, {"u_p_s1", GL_FLOAT}});
  }
  if (v.ao) {
    p.samplers.push_back({"t_ao", GL_SAMPLER_2D});
    p.uniforms.push_back({"u_ao_gain", GL_FLOAT});
  }
  if (v.shadow) p.samplers.push_back({"t_shadow", GL_SAMPLER_2D});
  if (v.combine != 0 && (v.diffuse || v.ao || v.shadow)) p.uniforms.push_back({"u_weights", GL_FLOAT_VEC3});
  return p;
}

inline std::vector<ProgramInterface> shade_programs() {
  std::vector<ProgramInterface> out;
  for (int lights = 1; lights <= kMaxLights; ++lights)
    for (int m = 0; m < 8; ++m)
      for (int combine = 0; combine < 3; ++combine)
        out.push_back(shade_program({lights, bool(m & 1), bool(m & 2), bool(m & 4), combine}));
  return out;
}

/// The composite's variant: which of the optics the layer uses (composite.frag's constants).
struct CompositeVariant {
  bool reflect = false, refract = false;
  bool gloss_image = false;     ///< roughness from an image (with reflect)
  bool fresnel_curves = false;  ///< the two artist curves, not a constant (with reflect)
  bool translucent = false;     ///< blur by translucency (with refract)
  bool ranked = false;          ///< a billboard scene: drawn where the layer's depth rank is u_rank
};

/// The most layers a billboard scene composites in depth order (composite.frag's u_order_* arrays).
constexpr int kMaxOrderedLayers = 32;

// The composite is drawn as rectangles of the output (rects.vert): the tiles the layer covers, or
// the whole output (pass_composite.cpp).
inline ProgramInterface composite_program(const CompositeVariant& v = {}) {
  const bool r = v.reflect, t = v.refract, gi = r && v.gloss_image, fc = r && v.fresnel_curves, tl = t && v.translucent;
  ProgramInterface p{"composite", "rects.vert", "composite.frag",
                     rect_uniforms({{"u_axes", GL_INT}, {"u_per_axis", GL_INT}, {"u_images", GL_INT},
                                    {"u_alpha_global", GL_FLOAT}, {"u_lod", GL_FLOAT}, {"u_map_rect", GL_FLOAT_VEC4}}),
                     {{"t_controls", GL_SAMPLER_2D_ARRAY}, {"t_shade", GL_SAMPLER_2D}, {"g_aux", GL_SAMPLER_2D},
                      {"t_behind", GL_SAMPLER_2D}},
                     1,
                     {{"K_REFLECT", r}, {"K_REFRACT", t}, {"K_GLOSS_IMAGE", gi}, {"K_FRESNEL_CURVES", fc},
                      {"K_TRANSLUCENT", tl}, {"K_RANKED", v.ranked}}};
  auto& u = p.uniforms;
  if (r || t) u.push_back({"u_size", GL_FLOAT_VEC2});  // the optics' scene positions
  if (r || t) u.insert(u.end(), {{"u_extent", GL_FLOAT_VEC2}, {"u_card", GL_INT}, {"u_card_centre", GL_FLOAT_VEC3}, {"u_card_normal", GL_FLOAT_VEC3}});
  if (v.ranked) {
    u.insert(u.end(), {{"u_rank", GL_INT}, {"u_self", GL_INT}, {"u_layer_count", GL_INT}});
    p.samplers.push_back({"t_depths", GL_SAMPLER_2D_ARRAY});
    if (r) {
      p.samplers.push_back({"t_frame", GL_SAMPLER_2D});
      u.insert(u.end(), {{"u_frame_valid", GL_INT}, {"u_order_box", GL_FLOAT_VEC4, kMaxOrderedLayers},
                         {"u_order_depths", GL_FLOAT_VEC2, kMaxOrderedLayers}});
    }
  }
  if (r) {
    p.samplers.push_back({"t_env", GL_SAMPLER_2D});
    u.insert(u.end(), {{"u_refl_offset", GL_FLOAT}, {"u_follow", GL_FLOAT}, {"u_light_xy", GL_FLOAT_VEC2},
                       {"u_env_levels", GL_FLOAT}, {"u_env_wrap", GL_INT}});
    if (gi) p.samplers.push_back({"t_gloss", GL_SAMPLER_2D});
    else u.push_back({"u_gloss", GL_FLOAT});
    if (fc)
      u.insert(u.end(), {{"u_fresnel_s", GL_FLOAT}, {"u_fresnel_minus", GL_FLOAT_VEC4, 4}, {"u_fresnel_plus", GL_FLOAT_VEC4, 4},
                         {"u_fresnel_minus_n", GL_INT}, {"u_fresnel_plus_n", GL_INT}});
    else
      u.push_back({"u_fresnel_constant", GL_FLOAT});
  }
  if (t || fc) u.push_back({"u_a", GL_FLOAT});
  if (t) {
    p.samplers.push_back({"g_geo", GL_SAMPLER_2D});
    u.insert(u.end(), {{"u_depth", GL_FLOAT}, {"u_behind_wrap", GL_INT}});
    if (tl) u.push_back({"u_translucency", GL_FLOAT});
  }
  return p;
}

/// Every composite variant (for the interface test).
inline std::vector<ProgramInterface> composite_programs() {
  std::vector<ProgramInterface> out;
  for (int m = 0; m < 64; ++m) {
    const CompositeVariant v{bool(m & 1), bool(m & 2), bool(m & 4), bool(m & 8), bool(m & 16), bool(m & 32)};
    if ((!v.reflect && (v.gloss_image || v.fresnel_curves)) || (!v.refract && v.translucent)) continue;  // same as another
    out.push_back(composite_program(v));
  }
  return out;
}

// Shadows cast between the layers of a billboard scene: one occluder's ray lengths (cast_march.frag,
// drawn over the tiles the receiver covers, rects.vert), then the receiver's c_S with them
// (cast_combine.frag).
inline ProgramInterface cast_march_program() {
  return {"cast_march", "rects.vert", "cast_march.frag",
          rect_uniforms({{"u_size", GL_FLOAT_VEC2}, {"u_p_centre", GL_FLOAT_VEC3}, {"u_p_normal", GL_FLOAT_VEC3}, {"u_p_disp", GL_INT},
           {"u_p_s1", GL_FLOAT}, {"u_c_centre", GL_FLOAT_VEC3}, {"u_c_normal", GL_FLOAT_VEC3}, {"u_c_rect", GL_FLOAT_VEC4}, {"u_c_box", GL_FLOAT_VEC4},
           {"u_c_depths", GL_FLOAT_VEC2},
           {"u_c_disp", GL_INT}, {"u_c_s1", GL_FLOAT}, {"u_c_s2", GL_FLOAT}, {"u_step", GL_FLOAT}, {"u_max_steps", GL_INT},
           {"u_light_count", GL_INT}, {"u_light_type", GL_INT, kMaxLights}, {"u_light_vec", GL_FLOAT_VEC3, kMaxLights}}),
          {{"g_geo_p", GL_SAMPLER_2D}, {"g_geo_c", GL_SAMPLER_2D}},
          1,
          {}};
}

// How far each tile of a layer's shell reaches above and below its plane (cast_lifts.frag), read back for the cast bounds.
inline ProgramInterface cast_lifts_program() {
  return {"cast_lifts", "fullscreen.vert", "cast_lifts.frag",
          {{"u_tile", GL_INT}, {"u_disp", GL_INT}, {"u_s1", GL_FLOAT}, {"u_s2", GL_FLOAT}},
          {{"g_geo", GL_SAMPLER_2D}},
          1,
          {}};
}

inline ProgramInterface cast_combine_program() {
  return {"cast_combine", "rects.vert", "cast_combine.frag",
          rect_uniforms({{"u_gain", GL_FLOAT}}),
          {{"t_own", GL_SAMPLER_2D}, {"t_length", GL_SAMPLER_2D}},
          1,
          {}};
}

// Which tiles of the output a decoded layer covers (cover_tiles.frag), for the composite.
inline ProgramInterface cover_tiles_program() {
  return {"cover_tiles", "fullscreen.vert", "cover_tiles.frag", {{"u_tile", GL_INT}}, {{"g_aux", GL_SAMPLER_2D}}, 1, {}};
}

inline ProgramInterface layer_depth_program() {
  return {"layer_depth", "fullscreen.vert", "layer_depth.frag",
          {{"u_size", GL_FLOAT_VEC2}, {"u_centre", GL_FLOAT_VEC3}, {"u_normal", GL_FLOAT_VEC3}, {"u_disp", GL_INT}, {"u_s1", GL_FLOAT},
           {"u_s2", GL_FLOAT}},
          {{"g_aux", GL_SAMPLER_2D}, {"g_geo", GL_SAMPLER_2D}},
          1,
          {}};
}

inline ProgramInterface blit_program() {
  return {"blit", "fullscreen.vert", "blit.frag", {{"u_size", GL_FLOAT_VEC2}, {"u_lod", GL_FLOAT}}, {{"t_source", GL_SAMPLER_2D}}, 1, {}};
}

}  // namespace mock3d::render
