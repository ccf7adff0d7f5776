#pragma once
// The C++ declaration of the mesh bake's programs (as passes.h does for the renderer's): Program
// checks each against GL's reflection when it links. Edit the shaders and this together.
// Vertex attributes of bake.vert: location 0 = position (vec3), 1 = oriented corner normal (vec3).
#include "program.h"

namespace mock3d::render {

inline ProgramInterface bake_front_program() {
  return {"bake_front", "bake.vert", "bake_front.frag", {{"u_size", GL_FLOAT_VEC2}, {"u_jitter", GL_FLOAT_VEC2}}, {}, 1, {}};
}

inline ProgramInterface bake_peel_program() {
  return {"bake_peel", "bake.vert", "bake_peel.frag",
          {{"u_size", GL_FLOAT_VEC2}, {"u_jitter", GL_FLOAT_VEC2}, {"u_epsilon", GL_FLOAT}},
          {{"t_front", GL_SAMPLER_2D}},
          1,
          {}};
}

inline ProgramInterface bake_resolve_program() {
  return {"bake_resolve", "fullscreen.vert", "bake_resolve.frag", {}, {{"t_front", GL_SAMPLER_2D}, {"t_behind", GL_SAMPLER_2D}}, 2, {}};
}

}  // namespace mock3d::render
