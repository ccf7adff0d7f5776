#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/shape.glsl"
// Decodes the encoded shape map (sampled at this output pixel) into the layer's geometry:
//   g_aux = (coverage, n_z, n_x, n_y), g_geo = (G_x, G_y, T or -1 outside, Z):
// everything the shadow march reads, in one texture.
// Light-independent: cached until the shape map or its options change. Interface: decode_program().
// Specialisation constants (decode_program): K_BLUE (what blue holds: 0 thickness, 1 n2,
// 2 0.5(n2 + 1)), K_ALPHA (1: coverage from alpha), K_DISP (0 no displacement map, 1 relative,
// 2 absolute).
// Defaults: the fullest variant, which the build validates; Program defines each for real.
#ifndef K_BLUE
#define K_BLUE 2
#endif
#ifndef K_ALPHA
#define K_ALPHA 1
#endif
#ifndef K_DISP
#define K_DISP 2
#endif
uniform sampler2D t_shape;
#if K_DISP
uniform sampler2D t_displacement;  // 1 channel in .r
#endif
uniform vec2 u_size;        // output size in pixels
uniform vec2 u_flip;        // (+-1, +-1)
uniform float u_quality;
uniform float u_n2min;
uniform float u_lod;        // mip level: log2(map size / output size), 0 when magnifying
layout(location = 0) out vec4 g_aux;
layout(location = 1) out vec4 g_geo;

void main() {
  vec2 uv = gl_FragCoord.xy / u_size;
  vec4 e = textureLod(t_shape, uv, u_lod);
  float t = (K_BLUE == 2) ? 2.0 * e.b - 1.0 : e.b;
  t = clamp(t, 0.0, 1.0);
  float coverage = (K_ALPHA != 0) ? clamp(e.a, 0.0, 1.0) : (t > 0.0 ? 1.0 : 0.0);
  float z = 0.0;
#if K_DISP
  z = clamp(2.0 * textureLod(t_displacement, uv, u_lod).r - 1.0, -1.0, 1.0);
#endif
  if (coverage > 0.0) {
    vec3 n = decode_normal(e.rg, u_flip, u_quality, u_n2min);
    vec2 g = gradient_from_normal(n);
    g_aux = vec4(coverage, n.z, n.x, n.y);
    g_geo = vec4(g, t, z);
  } else {
    g_aux = vec4(0.0, 1.0, 0.0, 0.0);
    g_geo = vec4(0.0, 0.0, -1.0, (K_DISP == 2) ? -1.0 : z);
  }
}
