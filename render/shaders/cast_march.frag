#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/shape.glsl"
// Shadows cast between the layers of a billboard scene (SPEC §3), one occluding layer C at a time
// onto the receiving layer P: from P's front surface at this pixel, a ray toward each light is
// marched through the cube in steps of u_step (scene units, along the ray); every step whose
// point lies inside C's shell — on C's domain, between its back (front - s2 T) and its front —
// adds its length. The lengths of all occluders add up in the target (additive blending), one
// channel per light; cast_combine.frag turns them into c_S. Every layer keeps its own geometry,
// so an occluder hidden behind a third layer at a sample still occludes (the label patterns of
// SPEC §3 are answered from the true shapes). Light-dependent. Interface: cast_march_program().
uniform sampler2D g_geo_p;   // the receiver's (G, T or -1 off its domain, Z)
uniform sampler2D g_geo_c;   // the occluder's
uniform vec2 u_size;         // output pixels
uniform vec3 u_p_centre;     // the receiver's plane (a backdrop: depth 0)
uniform vec3 u_p_normal;
uniform int u_p_disp;
uniform float u_p_s1;
uniform vec3 u_c_centre;     // the occluder's plane, rectangle (output pixels) and shell
uniform vec3 u_c_normal;
uniform vec4 u_c_rect;
uniform vec4 u_c_box;        // the tiles where the occluder covers, within its rectangle: (x0, y0, x1, y1), output pixels
uniform vec2 u_c_depths;     // (lowest back, highest front) the occluder's shell can have over its rectangle
uniform int u_c_disp;
uniform float u_c_s1;
uniform float u_c_s2;
uniform float u_step;
uniform int u_max_steps;
uniform int u_light_count;
uniform int u_light_type[4];   // 0 point, 1 directional
uniform vec3 u_light_vec[4];   // position, or the direction toward the light
layout(location = 0) out vec4 o_length;

void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  o_length = vec4(0.0);
  vec4 gp = texelFetch(g_geo_p, px, 0);
  if (gp.z < 0.0) {  // off the receiver's domain
    return;
  }
  float S = max(u_size.x, u_size.y);
  vec2 extent = u_size / S;
  vec2 xy = pixel_to_scene(gl_FragCoord.xy, u_size);
  vec3 X = vec3(xy, layer_front(card_depth(xy, u_p_centre, u_p_normal), gp.w, u_p_disp, u_p_s1));
  for (int k = 0; k < 4; ++k) {
    if (k >= u_light_count) {
      break;
    }
    vec3 to_light = (u_light_type[k] == 0) ? u_light_vec[k] - X : u_light_vec[k];
    float reach = (u_light_type[k] == 0) ? length(to_light) : 1.0e30;
    if (length(to_light) <= 1.0e-9) {
      continue;
    }
    vec3 d = normalize(to_light);
    float inside = 0.0;
    // Only the stretch of the ray over the tiles the occluder covers, and between the depths its
    // shell can reach there, can meet the shell: march from the step where the ray enters that
    // box to the one where it leaves (the same samples as a march from the start, without the
    // ones that cannot count).
    vec3 r0 = vec3(u_c_box.x / S, (u_size.y - u_c_box.w) / S, u_c_depths.x);  // the box, scene units
    vec3 r1 = vec3(u_c_box.z / S, (u_size.y - u_c_box.y) / S, u_c_depths.y);
    vec2 span = ray_box(X, d, r0, r1);
    int m_first = max(1, int(floor(span.x / u_step)));
    int m_last = min(u_max_steps, int(ceil(span.y / u_step)));
    for (int m = m_first; m <= m_last; ++m) {
      float t = float(m) * u_step;
      if (t >= reach) {
        break;
      }
      vec3 Q = X + t * d;
      if (Q.x < 0.0 || Q.y < 0.0 || Q.x > extent.x || Q.y > extent.y || Q.z < 0.0 || Q.z > 1.0) {
        break;
      }
      vec2 qpx = vec2(Q.x * S, u_size.y - Q.y * S);  // scene -> output pixels (row 0 on top)
      if (!on_map(map_uv(qpx, u_c_rect))) {
        continue;
      }
      vec4 gc = texelFetch(g_geo_c, ivec2(floor(qpx)), 0);
      if (gc.z < 0.0) {  // off the occluder's domain, where T is -1 (decode_sample)
        continue;
      }
      float front = layer_front(card_depth(Q.xy, u_c_centre, u_c_normal), gc.w, u_c_disp, u_c_s1);
      float back = layer_back(front, gc.z, u_c_s2);
      if (Q.z <= front && Q.z >= back) {
        inside += u_step;
      }
    }
    o_length[k] = inside;
  }
}
