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
uniform vec2 u_flip;        // (+-1, +-1)
uniform float u_quality;
uniform float u_n2min;
uniform float u_lod;        // mip level: log2(map size / output size), 0 when magnifying
uniform vec4 u_map_rect;    // where the maps lie, output pixels (map_uv)
uniform vec3 u_card_x;      // the card's frame (card_to_scene); identity for a simple layer
uniform vec3 u_card_y;
uniform vec3 u_card_n;
layout(location = 0) out vec4 g_aux;
layout(location = 1) out vec4 g_geo;

void main() {
  // The decode rule is decode_sample (shape.glsl), shared with the CPU decode and the reference.
  vec2 uv = map_uv(gl_FragCoord.xy, u_map_rect);
  vec4 e = textureLod(t_shape, uv, u_lod);
  if (!on_map(uv)) {
    e = vec4(0.5, 0.5, 0.0, 0.0);  // off the card: outside the domain
  }
  float raw_height = 0.5;
#if K_DISP
  raw_height = textureLod(t_displacement, uv, u_lod).r;
#endif
  vec4 aux, geo;
  decode_sample(e, raw_height, K_BLUE, K_ALPHA != 0 || !on_map(uv), K_DISP, u_flip, u_quality, u_n2min, aux, geo);
  decoded_on_card(aux, u_card_x, u_card_y, u_card_n);
  g_aux = aux;
  g_geo = geo;
}
