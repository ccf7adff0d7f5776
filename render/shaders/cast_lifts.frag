#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/shape.glsl"
// How far a layer's shell reaches above and below its plane, tile by tile, for the cast shadows'
// bounds (pass_cast.cpp reads them back, takes their extremes and adds its plane's depths):
// texel (i, j) holds (lowest back, highest front, lowest front, 1) above the plane over the
// layer's domain among output pixels [i T, (i + 1) T) x [j T, (j + 1) T), T = u_tile, computed
// as the cast march computes them (layer_front, layer_back over a plane at depth 0); 0 where the
// tile holds none of the domain. Light-independent. Interface: cast_lifts_program().
uniform sampler2D g_geo;     // the layer's (G, T or -1 off its domain, Z)
uniform int u_tile;
uniform int u_disp;
uniform float u_s1;
uniform float u_s2;
layout(location = 0) out vec4 o_lifts;

void main() {
  ivec2 size = textureSize(g_geo, 0);
  ivec2 p0 = ivec2(gl_FragCoord.xy) * u_tile;
  vec4 r = vec4(1.0e30, -1.0e30, 1.0e30, 0.0);
  for (int y = 0; y < u_tile; ++y) {
    for (int x = 0; x < u_tile; ++x) {
      ivec2 p = p0 + ivec2(x, y);
      if (p.x >= size.x || p.y >= size.y) {
        continue;
      }
      vec4 g = texelFetch(g_geo, p, 0);
      if (g.z < 0.0) {
        continue;
      }
      float front = layer_front(0.0, g.w, u_disp, u_s1);
      r = vec4(min(r.x, layer_back(front, g.z, u_s2)), max(r.y, front), min(r.z, front), 1.0);
    }
  }
  o_lifts = r.w > 0.0 ? r : vec4(0.0);
}
