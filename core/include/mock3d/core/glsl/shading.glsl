#pragma once
// Shading terms shared by the CPU reference and the GPU passes (SPEC §2, §3).

// Diffuse term for a point light at L (scene space) seen from surface point p with unit normal n:
// clamp(n . (L - p) / |L - p|, 0, 1). A light at p itself (zero distance) lights nothing: 0.
// With `falloff_distance` > 0 the term is also scaled by min(1, (falloff_distance / |L - p|)^2),
// an inverse-square falloff that is 1 up to that distance (SPEC §3: off by default).
real diffuse_point(vec3 n, vec3 p, vec3 L, real falloff_distance) {
  vec3 d = L - p;
  real dist = length(d);
  if (dist <= 1.0e-12) {
    return 0.0;
  }
  real c = clamp(dot(n, d) / dist, 0.0, 1.0);
  if (falloff_distance > 0.0) {
    real r = falloff_distance / dist;
    c = c * min(1.0, r * r);
  }
  return c;
}

// Diffuse term for a directional light; `l` points from the scene toward the light (any length
// but zero; zero lights nothing).
real diffuse_directional(vec3 n, vec3 l) {
  real len = length(l);
  if (len <= 1.0e-12) {
    return 0.0;
  }
  return clamp(dot(n, l) / len, 0.0, 1.0);
}

// Cartoon / smooth remap (SPEC §2, seed eq. 5.4 with the missing + 0.5):
// c <- clamp((c - 0.5 - c0) / width + 0.5). width = 1, c0 = 0 is the identity; width <= 0 is a hard
// step at 0.5 + c0 (no division). bands >= 2 then quantises into that many equal bands
// (0, 1/(bands-1), ..., 1); bands < 2 leaves c continuous.
real remap_shading(real c, real c0, real width, int bands) {
  real r;
  if (width <= 0.0) {
    r = (c >= 0.5 + c0) ? 1.0 : 0.0;
  } else {
    r = clamp((c - 0.5 - c0) / width + 0.5, 0.0, 1.0);
  }
  if (bands >= 2) {
    real k = real(bands);
    r = min(floor(r * k), k - 1.0) / (k - 1.0);
  }
  return r;
}

// Bernstein basis B^n_i(t) = C(n, i) t^i (1 - t)^(n - i) for 0 <= i <= n, by repeated products
// (GLSL's pow(0, 0) is undefined; this returns exact 1 and 0 at the ends).
real bernstein(int n, int i, real t) {
  real b = 1.0;
  for (int k = 1; k <= i; ++k) {
    b = b * real(n - i + k) / real(k) * t;
  }
  for (int k = 0; k < n - i; ++k) {
    b = b * (1.0 - t);
  }
  return b;
}

// Weight of control image `index` in the tensor-product Bezier of SPEC §2:
// prod_k B^{K-1}_{i_k}(c_k), where index = sum_k i_k K^(axes-1-k) (axis 0 varies slowest) and
// c holds the shading parameter of axis k in component k. The weights of all K^axes images sum
// to 1 and are >= 0 (the convex-hull property).
real control_weight(int index, vec4 c, int axes, int K) {
  real w = 1.0;
  int rest = index;
  for (int k = axes - 1; k >= 0; --k) {
    int ik = rest - (rest / K) * K;
    rest = rest / K;
    w = w * bernstein(K - 1, ik, clamp(c[k], 0.0, 1.0));
  }
  return w;
}

// Combining the terms (SPEC §3): mode 0 product c_D c_A c_S (c <= min of its parts), 1 weighted
// mean, 2 weighted geometric mean (both within [min, max]). Weights w = (w_D, w_A, w_S); a term
// that is not in use has weight 0 (and is 1 in the product).
real combine_terms(real cd, real ca, real cs, int mode, vec3 w) {
  if (mode == 0) return cd * ca * cs;
  real wsum = w.x + w.y + w.z;
  if (wsum <= 0.0) return cd;
  if (mode == 1) return (w.x * cd + w.y * ca + w.z * cs) / wsum;
  real lg = w.x * log(max(cd, 1.0e-6)) + w.y * log(max(ca, 1.0e-6)) + w.z * log(max(cs, 1.0e-6));
  return clamp(exp(lg / wsum), 0.0, 1.0);
}

// c_A from A: the mean form (flat = 0.5, convex brighter) or the product form (flat = 1, only
// concavity darkens), SPEC §3.
real ao_term(real A, real gain, bool product_form) {
  return product_form ? clamp(1.0 + gain * A, 0.0, 1.0) : clamp(0.5 + 0.5 * gain * A, 0.0, 1.0);
}

// c_S from the lengths: film * 1 / (1 + g L_cast), film = clamp(tf / L_own) (1 when tf = 0 or
// L_own = 0). Never a division by zero.
real shadow_term(vec2 lengths, real film, real gain) {
  real film_term = (film > 0.0 && lengths.x > 1.0e-12) ? clamp(film / lengths.x, 0.0, 1.0) : 1.0;
  return film_term / (1.0 + gain * max(lengths.y, 0.0));
}
