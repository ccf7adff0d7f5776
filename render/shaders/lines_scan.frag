#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/shape.glsl"
#include "mock3d/core/glsl/shading.glsl"
#include "effects_access.glsl"
#include "mock3d/core/glsl/effects.glsl"
// Step 2 of the lines shadow method: one pass of a radix-4 Hillis-Steele segmented prefix sum
// along the grid's rows: o = in[i - 3 u_offset] + in[i - 2 u_offset] + in[i - u_offset] + in[i]
// combined left to right by scan_combine (terms before the row's start left out), u_offset = 1, 4,
// 16, ... Interface: lines_scan_program().
uniform int u_offset;
uniform sampler2D t_in0;
layout(location = 0) out vec4 o0;
vec4 line_bounds_at(ivec2 t) { return vec4(0.0); }
vec4 line_result_at(ivec2 t) { return vec4(0.0); }
vec2 line_block_at(int level, int block, int line) { return vec2(0.0); }
#include "mock3d/core/glsl/line_grid.glsl"
#include "mock3d/core/glsl/lines.glsl"

void main() {
  ivec2 t = ivec2(gl_FragCoord.xy);
  vec2 sum = vec2(0.0, 0.0);  // the empty prefix: no value, no head
  for (int m = 3; m >= 1; --m)
    if (t.x >= m * u_offset) sum = scan_combine(sum, texelFetch(t_in0, t - ivec2(m * u_offset, 0), 0).xy);
  o0 = vec4(scan_combine(sum, texelFetch(t_in0, t, 0).xy), 0.0, 0.0);
}
