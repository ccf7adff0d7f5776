#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
// Mesh bake, peel pass: only surfaces more than u_epsilon behind this pixel's front surface pass;
// with depth test LESS the nearest of them wins (first-layer thickness), with GREATER the
// farthest. Output (z_behind, 0, 0, 1); the target is cleared to -1, "no surface behind".
// Interface: bake_passes.h.
uniform sampler2D t_front;   // (n, z_front) of the front pass, -1 in w where nothing was hit
uniform float u_epsilon;     // scene units
in float v_depth;
layout(location = 0) out vec4 o_behind;

void main() {
  vec4 front = texelFetch(t_front, ivec2(gl_FragCoord.xy), 0);
  if (front.w < 0.0 || v_depth >= front.w - u_epsilon) {
    discard;
  }
  o_behind = vec4(v_depth, 0.0, 0.0, 1.0);
}
