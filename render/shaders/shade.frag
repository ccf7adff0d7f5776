#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/shape.glsl"
#include "mock3d/core/glsl/shading.glsl"
// Shading parameters: c_D of each light (SPEC §3), one per shading axis, remapped (SPEC §2).
// Output: t_shade = (c_0, c_1, c_2, c_3). Interface: kShadeProgram in passes.cpp.
const int kMaxLights = 4;
uniform sampler2D g_normal;
uniform vec2 u_size;
uniform int u_light_count;
uniform int u_light_type[kMaxLights];     // 0 point, 1 directional
uniform vec3 u_light_vec[kMaxLights];     // position or direction, scene space
uniform float u_light_falloff[kMaxLights];
uniform int u_axes;
uniform vec3 u_remap;                      // (c0, width, bands)
layout(location = 0) out vec4 t_shade;

void main() {
  vec2 px = gl_FragCoord.xy;
  vec3 n = texelFetch(g_normal, ivec2(px), 0).xyz;
  vec3 p = vec3(pixel_to_scene(px, u_size), 0.0);
  vec4 c = vec4(0.0);
  float sum = 0.0;
  for (int k = 0; k < kMaxLights; ++k) {
    if (k >= u_light_count) break;
    float ck = (u_light_type[k] == 0) ? diffuse_point(n, p, u_light_vec[k], u_light_falloff[k])
                                      : diffuse_directional(n, u_light_vec[k]);
    c[k] = ck;
    sum += ck;
  }
  if (u_axes == 1) c = vec4(min(sum, 1.0), 0.0, 0.0, 0.0);
  int bands = int(u_remap.z + 0.5);
  for (int k = 0; k < 4; ++k) {
    if (k < u_axes) c[k] = remap_shading(c[k], u_remap.x, u_remap.y, bands);
  }
  t_shade = c;
}
