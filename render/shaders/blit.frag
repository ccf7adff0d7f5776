#version 330 core
// Resamples an image (premultiplied RGBA) to the output size, bilinear. Interface: kBlitProgram.
uniform sampler2D t_source;
uniform vec2 u_size;
uniform float u_lod;
layout(location = 0) out vec4 o_colour;
void main() {
  o_colour = textureLod(t_source, gl_FragCoord.xy / u_size, u_lod);
}
