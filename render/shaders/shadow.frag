#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/shape.glsl"
#include "mock3d/core/glsl/shading.glsl"
#include "effects_access.glsl"
#include "mock3d/core/glsl/effects.glsl"
// Two-sided shadows (SPEC §3): for each light the march toward it; o_shadow = c_S per light,
// o_detail = (own height, L_own, L_cast, 0) of light 0 for inspection. Interface: shadow_program().
// u_method 0 (`rays`): every pixel marches its own ray. 1 (`lines`): light k's rays come from its
// line grid (t_lines<k>, frame u_frame_*[k], built by shadow_lines.frag); a frame kind < 0 means
// that light has no grid and its pixels march their own rays.
const int kMaxLights = 4;
uniform int u_method;
uniform int u_frame_kind[kMaxLights];
uniform vec4 u_frame_a[kMaxLights];
uniform vec4 u_frame_b[kMaxLights];
uniform vec4 u_frame_n[kMaxLights];  // (samples, lines, 0, 0)
uniform vec4 u_frame_chain[4 * kMaxLights];  // light k's LineFrame.chain: columns 4k .. 4k + 3
uniform sampler2D t_lines0;
uniform sampler2D t_lines1;
uniform sampler2D t_lines2;
uniform sampler2D t_lines3;
int g_slot = 0;
vec4 line_bounds_at(ivec2 t) { return vec4(0.0); }  // the grid stages' accessors: unused here
vec2 line_block_at(int level, int block, int line) { return vec2(0.0); }
vec4 line_result_at(ivec2 t) {
  if (g_slot == 0) return texelFetch(t_lines0, t, 0);
  if (g_slot == 1) return texelFetch(t_lines1, t, 0);
  if (g_slot == 2) return texelFetch(t_lines2, t, 0);
  return texelFetch(t_lines3, t, 0);
}
#include "mock3d/core/glsl/lines.glsl"
uniform int u_light_count;
uniform int u_light_type[kMaxLights];
uniform vec3 u_light_vec[kMaxLights];
uniform float u_s0;
uniform float u_s1;
uniform float u_s2;
uniform float u_film;
uniform float u_n2min;
uniform float u_quantum;
uniform float u_step;
uniform int u_max_steps;
uniform int u_disp_mode;
uniform int u_back_mirror;
uniform float u_back_k;
uniform float u_gain;
uniform vec4 u_box;           // the domain's bounding box in output pixels
layout(location = 0) out vec4 o_shadow;
layout(location = 1) out vec4 o_detail;

void main() {
  vec2 px = gl_FragCoord.xy;
  vec2 p = pixel_to_scene(px, vec2(grid_size()));
  ShadowParams P = ShadowParams(u_s0, u_s1, u_s2, u_film, u_n2min, u_quantum, u_step, u_max_steps, u_disp_mode,
                                u_back_mirror, u_back_k, u_box);
  vec4 cs = vec4(1.0);
  o_detail = vec4(0.0);
  for (int k = 0; k < kMaxLights; ++k) {
    if (k >= u_light_count) break;
    LightRay ray = light_ray(p, u_light_type[k], u_light_vec[k]);
    vec3 l;
    if (u_method == 1 && u_frame_kind[k] >= 0) {
      g_slot = k;
      LineFrame F = LineFrame(u_frame_kind[k], u_frame_a[k], u_frame_b[k], u_box, ivec2(u_frame_n[k].xy),
                              mat4(u_frame_chain[4 * k], u_frame_chain[4 * k + 1], u_frame_chain[4 * k + 2],
                                   u_frame_chain[4 * k + 3]));
      l = lines_shadow(px, F, ray, P, u_gain, kLinesEdge);
    } else {
      l = march_shadow(px, ray, P);
    }
    cs[k] = shadow_term(l.xy, u_film, u_gain);
    if (k == 0) o_detail = vec4(l.z, l.x, l.y, 0.0);
  }
  o_shadow = cs;
}
