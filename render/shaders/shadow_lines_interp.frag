#version 330 core
// The first pass of one light's `lines` gather (shadow_lines.glsl): interpolation everywhere;
// depth 0 where the pixel needs an exact march, 1 where it does not. Interface:
// shadow_lines_interp_program(type, kind).
#include "shadow_lines.glsl"

void main() {
  vec3 l;
  ShadowParams P = ShadowParams(0.0, 0.0, 0.0, u_film, 0.0, 0.0, 0.0, 0, 0, 0, 0.0, u_box, 0.0);
  int path = lines_interpolate(gl_FragCoord.xy, light_frame(), pixel_ray().above, P, u_gain, kLinesEdge, l);
  write_shadow(l);
  gl_FragDepth = path == 0 ? 1.0 : 0.0;
}
