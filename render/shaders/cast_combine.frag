#version 330 core
// The receiving layer's c_S with the shadows cast onto it by the other layers: its own c_S
// (or 1 where it has none) times 1 / (1 + g L) per light, L the length of the rays inside other
// layers (cast_march.frag) and g the receiver's gain. Interface: cast_combine_program().
uniform sampler2D t_own;     // the layer's own c_S per light
uniform sampler2D t_length;  // L per light
uniform float u_gain;
layout(location = 0) out vec4 o_shadow;

void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec4 own = texelFetch(t_own, px, 0);
  vec4 L = texelFetch(t_length, px, 0);
  o_shadow = own / (vec4(1.0) + u_gain * max(L, vec4(0.0)));
}
