#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/bake.glsl"
// Mesh bake, resolve pass: one sample per pixel added (blend ONE, ONE) into the sums of
// mock3d::BakeAccumulation: (sum n, covered count) and (sum thickness, sum front depth, 0, 0).
// Interface: bake_passes.h.
uniform sampler2D t_front;    // (n, z_front), w = -1 where nothing was hit
uniform sampler2D t_behind;   // z_behind, -1 where nothing lies behind
layout(location = 0) out vec4 o_normal_count;
layout(location = 1) out vec4 o_thickness_depth;

void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec4 front = texelFetch(t_front, px, 0);
  if (front.w < 0.0) {
    o_normal_count = vec4(0.0);
    o_thickness_depth = vec4(0.0);
    return;
  }
  float behind = texelFetch(t_behind, px, 0).x;
  o_normal_count = vec4(front.xyz, 1.0);
  o_thickness_depth = vec4(baked_thickness(front.w, behind), front.w, 0.0, 0.0);
}
