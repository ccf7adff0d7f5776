#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/shape.glsl"
// One layer of a billboard scene's depth description: at each pixel the depth of the layer's
// front surface (layer_front: its plane, raised by an absolute displacement), or -1 where the
// layer does not cover the pixel. The composite ranks the layers at each pixel by it (K_RANKED).
// Interface: layer_depth_program().
uniform sampler2D g_aux;
uniform sampler2D g_geo;
uniform vec2 u_size;
uniform vec3 u_centre;  // the layer's plane (a backdrop: depth 0)
uniform vec3 u_normal;
uniform int u_disp;
uniform float u_s1;
layout(location = 0) out vec4 o_depth;

void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  if (texelFetch(g_aux, px, 0).x <= 0.0) {
    o_depth = vec4(-1.0);
    return;
  }
  vec2 p = pixel_to_scene(gl_FragCoord.xy, u_size);
  o_depth = vec4(layer_front(card_depth(p, u_centre, u_normal), texelFetch(g_geo, px, 0).w, u_disp, u_s1));
}
