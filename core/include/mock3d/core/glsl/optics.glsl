#pragma once
// Reflection, refraction and Fresnel lookups (SPEC §4), shared by the GPU composite pass and the
// CPU reference. Positions are scene space (x right, y up); `extent` is the image's scene size
// (W/S, H/S).

// Scene position -> texture coordinate (u right, v down, [0, 1] across the image), with the
// border rule: 0 clamp, 1 mirror, 2 repeat. Lookups never leave the image.
vec2 wrap_uv(vec2 p, vec2 extent, int mode) {
  vec2 uv = vec2(p.x / extent.x, 1.0 - p.y / extent.y);
  if (mode == 2) {
    uv = uv - floor(uv);
  } else if (mode == 1) {
    vec2 m = uv - 2.0 * floor(uv * 0.5);  // [0, 2)
    uv = vec2(m.x > 1.0 ? 2.0 - m.x : m.x, m.y > 1.0 ? 2.0 - m.y : m.y);
  }
  return clamp(uv, vec2(0.0, 0.0), vec2(1.0, 1.0));
}

// Reflection (SPEC §4): the environment at p - k (1 - d) n_xy + g_L (L_xy - c); c the scene centre,
// L_xy the light's projected position (a directional light's l_xy), d the billboard depth (0).
vec2 reflection_position(vec2 p, vec2 n_xy, real d, real k, real follow, vec2 light_xy, vec2 centre) {
  return p - k * (1.0 - d) * n_xy + follow * (light_xy - centre);
}

// The depth that scales a layer's optics in a billboard scene (SPEC §4, "Billboards"): its card's
// depth at p (reflection offsets shrink by 1 - d, refraction scales by d); a simple layer has none
// (reflection by the full offset, refraction by a t unscaled). `card` is 0 or 1.
real optics_depth(vec2 p, int card, vec3 centre, vec3 normal) {
  return (card != 0) ? card_depth(p, centre, normal) : 0.0;
}
real refraction_depth_scale(vec2 p, int card, vec3 centre, vec3 normal) {
  return (card != 0) ? card_depth(p, centre, normal) : 1.0;
}

// a = log2(eta), eta clamped to [1/2, 2], so a in [-1, 1].
real refraction_a(real eta) { return log2(clamp(eta, 0.5, 2.0)); }

// Refraction (SPEC §4): what is behind, at p - a t n_xy.
vec2 refraction_position(vec2 p, vec2 n_xy, real a, real t) { return p - a * t * n_xy; }

// A piecewise-linear curve of up to 8 points (t_i, f_i) packed two per vec4 (t0, f0, t1, f1), `n`
// of them used, t increasing; constant beyond the ends.
real curve_point_t(vec4 c0, vec4 c1, vec4 c2, vec4 c3, int i) {
  vec4 c = (i < 2) ? c0 : ((i < 4) ? c1 : ((i < 6) ? c2 : c3));
  return (i - (i / 2) * 2 == 0) ? c.x : c.z;
}
real curve_point_f(vec4 c0, vec4 c1, vec4 c2, vec4 c3, int i) {
  vec4 c = (i < 2) ? c0 : ((i < 4) ? c1 : ((i < 6) ? c2 : c3));
  return (i - (i / 2) * 2 == 0) ? c.y : c.w;
}
real piecewise_linear(vec4 c0, vec4 c1, vec4 c2, vec4 c3, int n, real t) {
  if (t <= curve_point_t(c0, c1, c2, c3, 0)) return curve_point_f(c0, c1, c2, c3, 0);
  for (int i = 1; i < n; ++i) {
    real t1 = curve_point_t(c0, c1, c2, c3, i);
    if (t <= t1) {
      real t0 = curve_point_t(c0, c1, c2, c3, i - 1);
      real f0 = curve_point_f(c0, c1, c2, c3, i - 1);
      real f1 = curve_point_f(c0, c1, c2, c3, i);
      return (t1 > t0) ? mix(f0, f1, (t - t0) / (t1 - t0)) : f1;
    }
  }
  return curve_point_f(c0, c1, c2, c3, n - 1);
}

// The Fresnel blend of SPEC §4: f = (1 - a)/2 f(t, -1) + (1 + a)/2 f(t, +1) (the printed eq. 6.7
// weights both by a).
real fresnel_blend(real f_minus, real f_plus, real a) { return 0.5 * (1.0 - a) * f_minus + 0.5 * (1.0 + a) * f_plus; }

// t_F = min(1, s |(n0, n1)|), the sine of the incidence angle.
real fresnel_t(vec2 n_xy, real sensitivity) { return min(1.0, sensitivity * length(n_xy)); }
