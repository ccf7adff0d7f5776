#version 330 core
// Texel rectangles of a light-line grid: the lines_*.frag stages draw only the texels the light's
// lines use (render/light_lines.h LineGrid::rects). a_texel is a corner in grid texels; x is scaled
// by u_texel_scale.x (2^-level for a pyramid level) and the result mapped onto the viewport of
// u_viewport texels.
layout(location = 0) in vec2 a_texel;
uniform vec2 u_texel_scale;
uniform vec2 u_viewport;

void main() {
  vec2 p = a_texel * u_texel_scale / u_viewport;
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
