#pragma once
// The C++ declaration of every program's interface (uniforms and samplers with their GLSL types).
// Program checks each against GL's reflection when it links: edit the .frag and this together.
#include "program.h"

namespace mock3d::render {

constexpr int kMaxLights = 4;

inline ProgramInterface decode_program() {
  return {"decode", "fullscreen.vert", "decode.frag",
          {{"u_size", GL_FLOAT_VEC2}, {"u_flip", GL_FLOAT_VEC2}, {"u_quality", GL_FLOAT}, {"u_n2min", GL_FLOAT},
           {"u_blue", GL_INT}, {"u_has_alpha", GL_INT}, {"u_disp_mode", GL_INT}, {"u_lod", GL_FLOAT}},
          {{"t_shape", GL_SAMPLER_2D}, {"t_displacement", GL_SAMPLER_2D}},
          2};
}

inline ProgramInterface ao_program() {
  return {"ambient_occlusion", "fullscreen.vert", "ao.frag",
          {{"u_radius", GL_INT}, {"u_spacing_px", GL_FLOAT}, {"u_gaussian", GL_INT}},
          {{"g_aux", GL_SAMPLER_2D}},
          1};
}

inline ProgramInterface shadow_program() {
  return {"shadow", "fullscreen.vert", "shadow.frag",
          {{"u_light_count", GL_INT}, {"u_light_type", GL_INT, kMaxLights}, {"u_light_vec", GL_FLOAT_VEC3, kMaxLights},
           {"u_s0", GL_FLOAT}, {"u_s1", GL_FLOAT}, {"u_s2", GL_FLOAT}, {"u_film", GL_FLOAT}, {"u_n2min", GL_FLOAT},
           {"u_quantum", GL_FLOAT}, {"u_step", GL_FLOAT}, {"u_max_steps", GL_INT}, {"u_disp_mode", GL_INT},
           {"u_back_mirror", GL_INT}, {"u_back_k", GL_FLOAT}, {"u_gain", GL_FLOAT}, {"u_box", GL_FLOAT_VEC4}},
          {{"g_geo", GL_SAMPLER_2D}, {"g_aux", GL_SAMPLER_2D}},
          2};
}

// One light's `lines` gather, in two passes (shadow_lines.glsl).
inline std::vector<UniformDecl> shadow_lines_uniforms() {
  return {{"u_light_type", GL_INT}, {"u_light_vec", GL_FLOAT_VEC3}, {"u_frame_kind", GL_INT}, {"u_frame_a", GL_FLOAT_VEC4},
          {"u_frame_b", GL_FLOAT_VEC4}, {"u_frame_n", GL_FLOAT_VEC2}, {"u_frame_chain", GL_FLOAT_VEC4, 4},
          {"u_film", GL_FLOAT}, {"u_gain", GL_FLOAT}, {"u_box", GL_FLOAT_VEC4}};
}

inline ProgramInterface shadow_lines_interp_program() {
  return {"shadow_lines_interp", "fullscreen.vert", "shadow_lines_interp.frag", shadow_lines_uniforms(),
          {{"g_geo", GL_SAMPLER_2D}, {"g_aux", GL_SAMPLER_2D}, {"t_lines", GL_SAMPLER_2D}}, 2};
}

inline ProgramInterface shadow_lines_exact_program() {
  std::vector<UniformDecl> u = shadow_lines_uniforms();
  u.insert(u.end(), {{"u_s0", GL_FLOAT}, {"u_s1", GL_FLOAT}, {"u_s2", GL_FLOAT}, {"u_n2min", GL_FLOAT},
                     {"u_quantum", GL_FLOAT}, {"u_step", GL_FLOAT}, {"u_max_steps", GL_INT}, {"u_disp_mode", GL_INT},
                     {"u_back_mirror", GL_INT}, {"u_back_k", GL_FLOAT}});
  return {"shadow_lines_exact", "fullscreen.vert", "shadow_lines_exact.frag", u,
          {{"g_geo", GL_SAMPLER_2D}, {"g_aux", GL_SAMPLER_2D}, {"t_lines", GL_SAMPLER_2D}}, 2};
}

// The light-line grid stages of the `lines` shadow method (lines_*.frag, lines.glsl steps 1-4),
// drawn as texel rectangles (rects.vert), whose uniforms rect_uniforms() adds.
inline std::vector<UniformDecl> rect_uniforms(std::vector<UniformDecl> u) {
  u.push_back({"u_texel_scale", GL_FLOAT_VEC2});
  u.push_back({"u_viewport", GL_FLOAT_VEC2});
  return u;
}

inline ProgramInterface lines_sample_program() {
  return {"lines_sample", "rects.vert", "lines_sample.frag",
          rect_uniforms({{"u_kind", GL_INT}, {"u_frame_a", GL_FLOAT_VEC4}, {"u_frame_b", GL_FLOAT_VEC4}, {"u_s0", GL_FLOAT},
           {"u_s1", GL_FLOAT}, {"u_n2min", GL_FLOAT}, {"u_quantum", GL_FLOAT}, {"u_step", GL_FLOAT},
           {"u_disp_mode", GL_INT}, {"u_box", GL_FLOAT_VEC4}, {"u_frame_chain", GL_FLOAT_VEC4, 4}}),
          {{"g_geo", GL_SAMPLER_2D}, {"g_aux", GL_SAMPLER_2D}},
          2};
}

inline ProgramInterface lines_scan_program() {
  return {"lines_scan", "rects.vert", "lines_scan.frag",
          rect_uniforms({{"u_offset", GL_INT}}), {{"t_in0", GL_SAMPLER_2D}}, 1};
}

inline ProgramInterface lines_shell_program() {
  return {"lines_shell", "rects.vert", "lines_shell.frag",
          rect_uniforms({{"u_s2", GL_FLOAT}, {"u_film", GL_FLOAT}, {"u_n2min", GL_FLOAT}, {"u_back_mirror", GL_INT},
           {"u_back_k", GL_FLOAT}}),
          {{"t_in0", GL_SAMPLER_2D}, {"t_in1", GL_SAMPLER_2D}, {"t_in2", GL_SAMPLER_2D}},
          2};
}

inline ProgramInterface lines_pyramid_program() {
  return {"lines_pyramid", "rects.vert", "lines_pyramid.frag",
          rect_uniforms({{"u_level", GL_INT}, {"u_level_offset", GL_INT, 16}, {"u_frame_b", GL_FLOAT_VEC4}, {"u_frame_n", GL_FLOAT_VEC2},
           {"u_light_type", GL_INT}, {"u_light_vec", GL_FLOAT_VEC3}, {"u_step", GL_FLOAT}}),
          {{"g_aux", GL_SAMPLER_2D}, {"t_in0", GL_SAMPLER_2D}, {"t_in1", GL_SAMPLER_2D}, {"t_in2", GL_SAMPLER_2D}},
          1};
}

inline ProgramInterface lines_march_program() {
  return {"lines_march", "rects.vert", "lines_march.frag",
          rect_uniforms({{"u_levels", GL_INT}, {"u_level_offset", GL_INT, 16}, {"u_frame_b", GL_FLOAT_VEC4}, {"u_frame_n", GL_FLOAT_VEC2},
           {"u_light_type", GL_INT}, {"u_light_vec", GL_FLOAT_VEC3}, {"u_step", GL_FLOAT}, {"u_max_steps", GL_INT}}),
          {{"g_aux", GL_SAMPLER_2D}, {"t_in0", GL_SAMPLER_2D}, {"t_in1", GL_SAMPLER_2D}, {"t_in2", GL_SAMPLER_2D}, {"t_in3", GL_SAMPLER_2D}},
          1};
}

inline ProgramInterface shade_program() {
  return {"shade", "fullscreen.vert", "shade.frag",
          {{"u_size", GL_FLOAT_VEC2}, {"u_light_count", GL_INT}, {"u_light_type", GL_INT, kMaxLights},
           {"u_light_vec", GL_FLOAT_VEC3, kMaxLights}, {"u_light_falloff", GL_FLOAT, kMaxLights}, {"u_axes", GL_INT},
           {"u_remap", GL_FLOAT_VEC3}, {"u_use_ao", GL_INT}, {"u_use_shadow", GL_INT}, {"u_use_diffuse", GL_INT},
           {"u_ao_gain", GL_FLOAT}, {"u_combine", GL_INT}, {"u_weights", GL_FLOAT_VEC3}},
          {{"g_aux", GL_SAMPLER_2D}, {"t_ao", GL_SAMPLER_2D}, {"t_shadow", GL_SAMPLER_2D}},
          1};
}

inline ProgramInterface composite_program() {
  return {"composite", "fullscreen.vert", "composite.frag",
          {{"u_size", GL_FLOAT_VEC2}, {"u_extent", GL_FLOAT_VEC2}, {"u_axes", GL_INT}, {"u_per_axis", GL_INT},
           {"u_images", GL_INT}, {"u_alpha_global", GL_FLOAT}, {"u_lod", GL_FLOAT}, {"u_reflect", GL_INT},
           {"u_refract", GL_INT}, {"u_refl_offset", GL_FLOAT}, {"u_follow", GL_FLOAT}, {"u_light_xy", GL_FLOAT_VEC2},
           {"u_gloss", GL_FLOAT}, {"u_gloss_image", GL_INT}, {"u_env_levels", GL_FLOAT}, {"u_env_wrap", GL_INT},
           {"u_a", GL_FLOAT}, {"u_depth", GL_FLOAT}, {"u_translucency", GL_FLOAT}, {"u_behind_wrap", GL_INT},
           {"u_fresnel_constant", GL_FLOAT}, {"u_fresnel_s", GL_FLOAT}, {"u_fresnel_minus", GL_FLOAT_VEC4, 4},
           {"u_fresnel_plus", GL_FLOAT_VEC4, 4}, {"u_fresnel_minus_n", GL_INT}, {"u_fresnel_plus_n", GL_INT}},
          {{"t_controls", GL_SAMPLER_2D_ARRAY}, {"t_shade", GL_SAMPLER_2D}, {"g_aux", GL_SAMPLER_2D},
           {"g_geo", GL_SAMPLER_2D}, {"t_behind", GL_SAMPLER_2D}, {"t_env", GL_SAMPLER_2D}, {"t_gloss", GL_SAMPLER_2D}},
          1};
}

inline ProgramInterface blit_program() {
  return {"blit", "fullscreen.vert", "blit.frag", {{"u_size", GL_FLOAT_VEC2}, {"u_lod", GL_FLOAT}}, {{"t_source", GL_SAMPLER_2D}}, 1};
}

}  // namespace mock3d::render
