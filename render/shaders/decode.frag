#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/shape.glsl"
// Decodes the encoded shape map (sampled at this output pixel) into the layer's geometry:
//   g_aux = (coverage, n_z, n_x, n_y), g_geo = (G_x, G_y, T or -1 outside, Z):
// everything the shadow march reads, in one texture.
// Light-independent: cached until the shape map or its options change. Interface: decode_program().
uniform sampler2D t_shape;
uniform sampler2D t_displacement;  // 1 channel in .r; a 1x1 dummy when u_disp_mode == 0
uniform vec2 u_size;        // output size in pixels
uniform vec2 u_flip;        // (+-1, +-1)
uniform float u_quality;
uniform float u_n2min;
uniform int u_blue;         // 0 thickness, 1 n2, 2 0.5(n2 + 1)
uniform int u_has_alpha;
uniform int u_disp_mode;    // 0 none, 1 relative, 2 absolute
uniform float u_lod;        // mip level: log2(map size / output size), 0 when magnifying
layout(location = 0) out vec4 g_aux;
layout(location = 1) out vec4 g_geo;

void main() {
  vec2 uv = gl_FragCoord.xy / u_size;
  vec4 e = textureLod(t_shape, uv, u_lod);
  float t = (u_blue == 2) ? 2.0 * e.b - 1.0 : e.b;
  t = clamp(t, 0.0, 1.0);
  float coverage = (u_has_alpha != 0) ? clamp(e.a, 0.0, 1.0) : (t > 0.0 ? 1.0 : 0.0);
  float z = 0.0;
  if (u_disp_mode != 0) z = clamp(2.0 * textureLod(t_displacement, uv, u_lod).r - 1.0, -1.0, 1.0);
  if (coverage > 0.0) {
    vec3 n = decode_normal(e.rg, u_flip, u_quality, u_n2min);
    vec2 g = gradient_from_normal(n);
    g_aux = vec4(coverage, n.z, n.x, n.y);
    g_geo = vec4(g, t, z);
  } else {
    g_aux = vec4(0.0, 1.0, 0.0, 0.0);
    g_geo = vec4(0.0, 0.0, -1.0, (u_disp_mode == 2) ? -1.0 : z);
  }
}
