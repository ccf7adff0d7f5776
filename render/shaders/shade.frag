#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/shape.glsl"
#include "mock3d/core/glsl/shading.glsl"
// Shading parameters (SPEC §2, §3): per light c_D, with AO and shadows when the layer has them,
// combined, one per shading axis, then remapped. Output t_shade = (c_0, c_1, c_2, c_3).
// Interface: shade_program().
const int kMaxLights = 4;
uniform sampler2D g_aux;  // (coverage, n_z, n_x, n_y)
uniform sampler2D t_ao;          // A in .r (a dummy when u_use_ao == 0)
uniform sampler2D t_shadow;      // c_S per light (a dummy when u_use_shadow == 0)
uniform vec2 u_size;
uniform int u_light_count;
uniform int u_light_type[kMaxLights];     // 0 point, 1 directional
uniform vec3 u_light_vec[kMaxLights];     // position or direction, scene space
uniform float u_light_falloff[kMaxLights];
uniform int u_axes;
uniform vec3 u_remap;                      // (c0, width, bands)
uniform int u_use_ao;
uniform int u_use_shadow;
uniform int u_use_diffuse;                 // 0 when the film term already carries the cosine
uniform float u_ao_gain;
uniform int u_combine;                     // 0 product, 1 mean, 2 geometric
uniform vec3 u_weights;                    // (w_D, w_A, w_S)
layout(location = 0) out vec4 t_shade;

void main() {
  ivec2 ipx = ivec2(gl_FragCoord.xy);
  vec2 px = gl_FragCoord.xy;
  vec4 aux = texelFetch(g_aux, ipx, 0);
  vec3 n = vec3(aux.z, aux.w, aux.y);
  vec3 p = vec3(pixel_to_scene(px, u_size), 0.0);
  bool product = u_combine == 0;
  float ca = (u_use_ao != 0) ? ao_term(texelFetch(t_ao, ipx, 0).r, u_ao_gain, product) : 1.0;
  vec4 cs = (u_use_shadow != 0) ? texelFetch(t_shadow, ipx, 0) : vec4(1.0);
  vec3 w = vec3((u_use_diffuse != 0) ? u_weights.x : 0.0, (u_use_ao != 0) ? u_weights.y : 0.0,
                (u_use_shadow != 0) ? u_weights.z : 0.0);
  vec4 c = vec4(0.0);
  float sum = 0.0;
  for (int k = 0; k < kMaxLights; ++k) {
    if (k >= u_light_count) break;
    float cd = 1.0;
    if (u_use_diffuse != 0) {
      cd = (u_light_type[k] == 0) ? diffuse_point(n, p, u_light_vec[k], u_light_falloff[k])
                                  : diffuse_directional(n, u_light_vec[k]);
    }
    float ck = combine_terms(cd, ca, cs[k], u_combine, w);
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
