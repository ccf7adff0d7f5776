#version 330 core
// Which tiles of the output a decoded layer covers: texel (i, j) holds the largest coverage
// (g_aux.x) over output pixels [i T, (i + 1) T) x [j T, (j + 1) T), T = u_tile. Where it is 0 the
// composite is what is behind the layer, and the composite shades only the other tiles
// (pass_decode.cpp reads them back, pass_composite.cpp draws them). Interface: cover_tiles_program().
uniform sampler2D g_aux;  // (coverage, n_z, n_x, n_y)
uniform int u_tile;
layout(location = 0) out vec4 o_cover;

void main() {
  ivec2 size = textureSize(g_aux, 0);
  ivec2 p0 = ivec2(gl_FragCoord.xy) * u_tile;
  float m = 0.0;
  for (int y = 0; y < u_tile; ++y) {
    for (int x = 0; x < u_tile; ++x) {
      ivec2 p = p0 + ivec2(x, y);
      if (p.x < size.x && p.y < size.y) m = max(m, texelFetch(g_aux, p, 0).x);
    }
  }
  o_cover = vec4(m, 0.0, 0.0, 0.0);
}
