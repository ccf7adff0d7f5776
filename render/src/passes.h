#pragma once
// The C++ declaration of every program's interface (uniforms and samplers with their GLSL types).
// Program checks each against GL's reflection when it links: edit the .frag and this together.
#include "program.h"

namespace mock3d::render {

constexpr int kMaxLights = 4;

inline ProgramInterface decode_program() {
  return {"decode", "fullscreen.vert", "decode.frag",
          {{"u_size", GL_FLOAT_VEC2}, {"u_flip", GL_FLOAT_VEC2}, {"u_quality", GL_FLOAT}, {"u_n2min", GL_FLOAT},
           {"u_blue", GL_INT}, {"u_has_alpha", GL_INT}, {"u_lod", GL_FLOAT}},
          {{"t_shape", GL_SAMPLER_2D}},
          2};
}

inline ProgramInterface shade_program() {
  return {"shade", "fullscreen.vert", "shade.frag",
          {{"u_size", GL_FLOAT_VEC2}, {"u_light_count", GL_INT}, {"u_light_type", GL_INT, kMaxLights},
           {"u_light_vec", GL_FLOAT_VEC3, kMaxLights}, {"u_light_falloff", GL_FLOAT, kMaxLights}, {"u_axes", GL_INT},
           {"u_remap", GL_FLOAT_VEC3}},
          {{"g_normal", GL_SAMPLER_2D}},
          1};
}

inline ProgramInterface composite_program() {
  return {"composite", "fullscreen.vert", "composite.frag",
          {{"u_size", GL_FLOAT_VEC2}, {"u_axes", GL_INT}, {"u_per_axis", GL_INT}, {"u_images", GL_INT},
           {"u_alpha_global", GL_FLOAT}, {"u_lod", GL_FLOAT}},
          {{"t_controls", GL_SAMPLER_2D_ARRAY}, {"t_shade", GL_SAMPLER_2D}, {"g_aux", GL_SAMPLER_2D},
           {"t_behind", GL_SAMPLER_2D}},
          1};
}

inline ProgramInterface blit_program() {
  return {"blit", "fullscreen.vert", "blit.frag", {{"u_size", GL_FLOAT_VEC2}, {"u_lod", GL_FLOAT}}, {{"t_source", GL_SAMPLER_2D}}, 1};
}

}  // namespace mock3d::render
