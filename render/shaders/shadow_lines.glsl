// One light's gather of the `lines` shadow method (lines.glsl step 5), shared by its two passes:
// shadow_lines_interp.frag interpolates every pixel and marks in the depth buffer the pixels that
// need an exact march; shadow_lines_exact.frag then runs only there (the depth test culls the
// rest before shading). K_FRAME_KIND < 0 (the light has no grid) makes the exact pass march every
// pixel's own ray. o_shadow = c_S (the renderer's colour mask keeps channel k of light k),
// o_detail = (own height, L_own, L_cast, 0) (kept for light 0).
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/shape.glsl"
#include "mock3d/core/glsl/shading.glsl"
#include "effects_access.glsl"
#include "mock3d/core/glsl/effects.glsl"
// Specialisation constants: K_LIGHT_TYPE (0 point, 1 directional), K_FRAME_KIND (the grid's kind,
// -1 none: only the exact pass runs, over every pixel); defaults are what the build validates.
#ifndef K_LIGHT_TYPE
#define K_LIGHT_TYPE 0
#endif
#ifndef K_FRAME_KIND
#define K_FRAME_KIND 2
#endif
uniform vec3 u_light_vec;
uniform vec4 u_frame_a;
uniform vec4 u_frame_b;
uniform vec2 u_frame_n;           // (samples, lines)
uniform vec4 u_frame_chain[4];    // LineFrame.chain's columns
uniform sampler2D t_lines;        // the light's grid march: (L_own, L_cast, h0, valid)
vec4 line_bounds_at(ivec2 t) { return vec4(0.0); }  // the grid stages' accessors: unused here
vec2 line_block_at(int level, int block, int line) { return vec2(0.0); }
vec4 line_result_at(ivec2 t) { return texelFetch(t_lines, t, 0); }
#include "mock3d/core/glsl/line_grid.glsl"
#include "mock3d/core/glsl/lines.glsl"
uniform float u_film;
uniform float u_gain;
uniform vec4 u_box;               // the domain's bounding box in output pixels
layout(location = 0) out vec4 o_shadow;
layout(location = 1) out vec4 o_detail;

LineFrame light_frame() {
  return LineFrame(K_FRAME_KIND, u_frame_a, u_frame_b, u_box, ivec2(u_frame_n),
                   mat4(u_frame_chain[0], u_frame_chain[1], u_frame_chain[2], u_frame_chain[3]));
}

LightRay pixel_ray() { return light_ray(pixel_to_scene(gl_FragCoord.xy, vec2(grid_size())), K_LIGHT_TYPE, u_light_vec); }

void write_shadow(vec3 l) {
  o_shadow = vec4(shadow_term(l.xy, u_film, u_gain));
  o_detail = vec4(l.z, l.x, l.y, 0.0);
}
