#version 330 core
#include "mock3d/core/glsl/prelude.glsl"
#include "mock3d/core/glsl/shape.glsl"
#include "mock3d/core/glsl/shading.glsl"
#include "mock3d/core/glsl/optics.glsl"
// Compositing (SPEC §2, §4): I = sum_i w_i DI_i over the K^axes control images (premultiplied),
// alpha_C = alpha_G alpha_I and
//   CI = alpha_C I + (1 - alpha_C) (f EI(R) + (1 - f) BI(T)),
// BI the composite of everything behind (refracted when the layer refracts, blurred for
// translucency), EI the environment (reflected, blurred for gloss), f the Fresnel term (0 when the
// layer does not reflect). Outside the domain: the image behind, unchanged. Interface:
// composite_program().
// Specialisation constants (composite_program): K_REFLECT, K_REFRACT (the layer's optics),
// K_GLOSS_IMAGE and K_FRESNEL_CURVES (with K_REFLECT), K_TRANSLUCENT (with K_REFRACT). A variant
// declares only the uniforms its code reads.
// Defaults: the fullest variant, which the build validates; Program defines each for real.
#ifndef K_REFLECT
#define K_REFLECT 1
#endif
#ifndef K_REFRACT
#define K_REFRACT 1
#endif
#ifndef K_GLOSS_IMAGE
#define K_GLOSS_IMAGE 1
#endif
#ifndef K_FRESNEL_CURVES
#define K_FRESNEL_CURVES 1
#endif
#ifndef K_RANKED
#define K_RANKED 1
#endif
#ifndef K_TRANSLUCENT
#define K_TRANSLUCENT 1
#endif
uniform sampler2DArray t_controls;
uniform sampler2D t_shade;
uniform sampler2D g_aux;          // (coverage, n_z, n_x, n_y)
uniform sampler2D t_behind;       // premultiplied; mipmapped when translucent
uniform vec2 u_size;
uniform int u_axes;
uniform int u_per_axis;           // K
uniform int u_images;             // K^axes
uniform float u_alpha_global;
uniform float u_lod;              // mip level of the control images
uniform vec4 u_map_rect;          // where the layer's maps lie, output pixels (map_uv)
#if K_REFLECT || K_REFRACT
uniform vec2 u_extent;            // (W/S, H/S)
uniform int u_card;               // 1: the layer is a card, whose depth scales its optics (optics_depth)
uniform vec3 u_card_centre;
uniform vec3 u_card_normal;
#endif
#if K_REFLECT
uniform sampler2D t_env;          // premultiplied; mipmapped when the layer is glossy
uniform float u_refl_offset;      // k
uniform float u_follow;           // g_L
uniform vec2 u_light_xy;
uniform float u_env_levels;       // mip levels of t_env above 0
uniform int u_env_wrap;
#if K_GLOSS_IMAGE
uniform sampler2D t_gloss;        // roughness in .r
#else
uniform float u_gloss;
#endif
#if K_FRESNEL_CURVES
uniform float u_fresnel_s;
uniform vec4 u_fresnel_minus[4];
uniform vec4 u_fresnel_plus[4];
uniform int u_fresnel_minus_n;
uniform int u_fresnel_plus_n;
#else
uniform float u_fresnel_constant; // f
#endif
#endif
#if K_REFRACT || (K_REFLECT && K_FRESNEL_CURVES)
uniform float u_a;                // log2(eta): the refraction and the Fresnel curves' blend
#endif
#if K_REFRACT
uniform sampler2D g_geo;          // (G_x, G_y, T or -1 outside, Z)
uniform float u_depth;
uniform int u_behind_wrap;
#if K_TRANSLUCENT
uniform float u_translucency;
#endif
#endif
#if K_RANKED
// A scene with cards, composited per pixel in depth order: every layer is drawn once for each
// depth rank it can take, and at a pixel only where its rank (how many layers covering the pixel
// lie behind its front surface there; ties go by layer order) is u_rank. t_depths holds each
// layer's front depth, -1 where it does not cover (layer_depth.frag).
uniform int u_rank;
uniform int u_self;
uniform int u_layer_count;
uniform sampler2DArray t_depths;
#if K_REFLECT
// From the second iteration: the last picture. The view ray reflected about the normal,
// r = v - 2 (v . n) n with v = (0, 0, -1), is marched through the cube; where it enters another
// layer's shell (between its back and its front, and at least 0.03 deep so that a flat card is
// met) the mirror shows that picture there, else the environment lookup.
uniform sampler2D t_frame;
uniform int u_frame_valid;
// What the ray can meet of each layer: the box of the pixels it covers, (x0, y0, x1, y1) in scene
// units, and its depths (least, greatest); the march runs only where the ray crosses one.
uniform vec4 u_order_box[32];
uniform vec2 u_order_depths[32];
#endif
#endif
layout(location = 0) out vec4 o_colour;

void main() {
  ivec2 px = ivec2(gl_FragCoord.xy);
  vec2 uv = map_uv(gl_FragCoord.xy, u_map_rect);  // the control images (and gloss) lie on the layer's maps
  vec4 behind = texelFetch(t_behind, px, 0);
  float mine = 0.0;  // the layer's front depth here (a billboard scene)
#if K_RANKED
  {
    mine = texelFetch(t_depths, ivec3(px, u_self), 0).r;
    int rank = 0;
    for (int j = 0; j < u_layer_count; ++j) {
      float d = texelFetch(t_depths, ivec3(px, j), 0).r;
      if (j != u_self && d >= 0.0 && (d < mine || (d == mine && j < u_self))) {
        rank += 1;
      }
    }
    if (rank != u_rank) {
      o_colour = behind;
      return;
    }
  }
#endif
  vec4 aux = texelFetch(g_aux, px, 0);
  float coverage = aux.x;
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
  vec4 seen = behind;  // what shows through where alpha_C < 1
#if K_REFLECT || K_REFRACT
  vec2 n_xy = aux.zw;
  vec2 p = pixel_to_scene(gl_FragCoord.xy, u_size);
  vec4 refracted = behind;
#if K_REFRACT
  float T = texelFetch(g_geo, px, 0).z;
  float t = u_depth * T * refraction_depth_scale(p, u_card, u_card_centre, u_card_normal);  // a d t on a card
  vec2 q = refraction_position(p, n_xy, u_a, t);
#if K_TRANSLUCENT
  float S = max(u_size.x, u_size.y);
  float blur_px = u_translucency * abs(u_a) * t * length(n_xy) * S;
  refracted = textureLod(t_behind, wrap_uv(q, u_extent, u_behind_wrap), log2(1.0 + blur_px));
#else
  refracted = textureLod(t_behind, wrap_uv(q, u_extent, u_behind_wrap), 0.0);
#endif
#endif
  float f = 0.0;
  vec4 reflected = vec4(0.0);
#if K_REFLECT
  vec2 r = reflection_position(p, n_xy, optics_depth(p, u_card, u_card_centre, u_card_normal), u_refl_offset, u_follow,
                               u_light_xy, 0.5 * u_extent);
#if K_GLOSS_IMAGE
  float rough = texture(t_gloss, uv).r;
#else
  float rough = u_gloss;
#endif
  reflected = textureLod(t_env, wrap_uv(r, u_extent, u_env_wrap), clamp(rough, 0.0, 1.0) * u_env_levels);
#if K_RANKED
  if (u_frame_valid != 0) {
    vec3 n = vec3(aux.z, aux.w, aux.y);
    vec3 rd = normalize(vec3(2.0 * n.z * n.x, 2.0 * n.z * n.y, -1.0 + 2.0 * n.z * n.z));
    vec3 X = vec3(p, mine);
    float Sp = max(u_size.x, u_size.y);
    bool hit = false;
    // Steps of one output pixel along the ray (at most 2048), so that a thin part is not stepped
    // over: those of them that lie within some other layer's box (a step more each side for the
    // rounding), the only ones that can meet it.
    float step_len = 1.0 / Sp;
    float t_lo = 1.0e30, t_hi = -1.0e30;
    for (int j = 0; j < u_layer_count; ++j) {
      vec2 span = ray_box(X, rd, vec3(u_order_box[j].xy, u_order_depths[j].x), vec3(u_order_box[j].zw, u_order_depths[j].y));
      if (j != u_self && span.x <= span.y) {
        t_lo = min(t_lo, span.x);
        t_hi = max(t_hi, span.y);
      }
    }
    // The march stops at the first step outside the cube; the cube being convex, the steps
    // inside from the first one on are a run, and starting later within it changes nothing
    // (where the first step is already outside, nothing is marched).
    vec3 Q1 = X + step_len * rd;
    bool starts_inside = !(Q1.x < 0.0 || Q1.y < 0.0 || Q1.x > u_extent.x || Q1.y > u_extent.y || Q1.z < 0.0 || Q1.z > 1.0);
    bool crosses = starts_inside && t_lo <= t_hi;
    int m_first = crosses ? max(1, int(floor(min(t_lo / step_len, 4096.0))) - 1) : 2049;
    int m_last = crosses ? min(2048, int(ceil(min(t_hi / step_len, 4096.0))) + 1) : 0;
    for (int m = m_first; m <= m_last && !hit; ++m) {
      vec3 Q = X + float(m) * step_len * rd;
      if (Q.x < 0.0 || Q.y < 0.0 || Q.x > u_extent.x || Q.y > u_extent.y || Q.z < 0.0 || Q.z > 1.0) {
        break;
      }
      ivec2 q = ivec2(floor(vec2(Q.x * Sp, u_size.y - Q.y * Sp)));
      for (int j = 0; j < u_layer_count; ++j) {
        vec2 fb = texelFetch(t_depths, ivec3(q, j), 0).rg;  // (front, back), -1 off the layer
        if (j != u_self && fb.x >= 0.0 && Q.z <= fb.x && Q.z >= min(fb.y, fb.x - 0.03)) {
          hit = true;
        }
      }
      if (hit) {  // blurred as the environment is by the roughness (level 0, the texel itself, for a mirror)
        reflected = textureLod(t_frame, (vec2(q) + 0.5) / u_size, clamp(rough, 0.0, 1.0) * log2(Sp));
      }
    }
  }
#endif
#if K_FRESNEL_CURVES
  float tf = fresnel_t(n_xy, u_fresnel_s);
  float fm = piecewise_linear(u_fresnel_minus[0], u_fresnel_minus[1], u_fresnel_minus[2], u_fresnel_minus[3],
                              u_fresnel_minus_n, tf);
  float fp = piecewise_linear(u_fresnel_plus[0], u_fresnel_plus[1], u_fresnel_plus[2], u_fresnel_plus[3],
                              u_fresnel_plus_n, tf);
  f = clamp(fresnel_blend(fm, fp, u_a), 0.0, 1.0);
#else
  f = u_fresnel_constant;
#endif
#endif
  seen = f * reflected + (1.0 - f) * refracted;
#endif
  vec4 layer = u_alpha_global * I + (1.0 - u_alpha_global * I.a) * seen;
  o_colour = coverage * layer + (1.0 - coverage) * behind;
}
