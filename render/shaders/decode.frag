#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/shape.glsl"
// Decodes the encoded shape map (sampled at this output pixel) into unit normals and thickness
// (g_normal = (n, T)) and domain coverage (g_aux.x). Interface: kDecodeProgram in passes.cpp.
uniform sampler2D t_shape;
uniform vec2 u_size;        // output size in pixels
uniform vec2 u_flip;        // (+-1, +-1)
uniform float u_quality;
uniform float u_n2min;
uniform int u_blue;         // 0 thickness, 1 n2, 2 0.5(n2 + 1)
uniform int u_has_alpha;
uniform float u_lod;       // mip level: log2(map size / output size), 0 when magnifying
layout(location = 0) out vec4 g_normal;
layout(location = 1) out vec4 g_aux;

void main() {
  vec2 uv = gl_FragCoord.xy / u_size;
  vec4 e = textureLod(t_shape, uv, u_lod);
  float t = (u_blue == 2) ? 2.0 * e.b - 1.0 : e.b;
  t = clamp(t, 0.0, 1.0);
  float coverage = (u_has_alpha != 0) ? clamp(e.a, 0.0, 1.0) : (t > 0.0 ? 1.0 : 0.0);
  vec3 n = vec3(0.0, 0.0, 1.0);
  if (coverage > 0.0) {
    n = decode_normal(e.rg, u_flip, u_quality, u_n2min);
  }
  g_normal = vec4(n, coverage > 0.0 ? t : 0.0);
  g_aux = vec4(coverage, 0.0, 0.0, 0.0);
}
