#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/shading.glsl"
// Compositing (SPEC §2): I = sum_i w_i DI_i over the K^axes control images (premultiplied RGBA),
// alpha_C = alpha_G alpha_I, CI = alpha_C I + (1 - alpha_C) behind, and outside the domain
// (coverage 0) the image behind unchanged. Interface: kCompositeProgram in passes.cpp.
uniform sampler2DArray t_controls;
uniform sampler2D t_shade;
uniform sampler2D g_aux;
uniform sampler2D t_behind;
uniform vec2 u_size;
uniform int u_axes;
uniform int u_per_axis;     // K
uniform int u_images;       // K^axes
uniform float u_alpha_global;
uniform float u_lod;        // mip level of the control images
layout(location = 0) out vec4 o_colour;

void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec2 uv = gl_FragCoord.xy / u_size;
  vec4 behind = texelFetch(t_behind, px, 0);
  float coverage = texelFetch(g_aux, px, 0).x;
  if (coverage <= 0.0) {
    o_colour = behind;
    return;
  }
  vec4 c = texelFetch(t_shade, px, 0);
  vec4 I = vec4(0.0);  // premultiplied: rgb carries alpha_I already
  for (int i = 0; i < u_images; ++i) {
    float w = control_weight(i, c, u_axes, u_per_axis);
    I += w * textureLod(t_controls, vec3(uv, float(i)), u_lod);
  }
  vec4 layer = u_alpha_global * I + (1.0 - u_alpha_global * I.a) * behind;
  o_colour = coverage * layer + (1.0 - coverage) * behind;
}
