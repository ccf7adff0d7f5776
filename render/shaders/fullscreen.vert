#version 330 core
// One triangle that covers the viewport; no vertex buffers. Fragment shaders work in pixel
// coordinates (gl_FragCoord) whose row 0 is image row 0 (the top): textures are uploaded with
// row 0 first and read back the same way, so no pass flips anything.
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
