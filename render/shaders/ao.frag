#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "effects_access.glsl"
#include "mock3d/core/glsl/effects.glsl"
// Ambient occlusion (SPEC §3): A, the radial-vector mean over the window, inside D only.
// Light-independent: cached. Interface: ao_program().
uniform int u_radius;        // M
uniform float u_spacing_px;  // delta in pixels
uniform int u_gaussian;
layout(location = 0) out vec4 o_ao;

void main() {
  o_ao = vec4(ao_mean(gl_FragCoord.xy, u_radius, u_spacing_px, u_gaussian != 0), 0.0, 0.0, 0.0);
}
