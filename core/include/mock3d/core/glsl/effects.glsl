#pragma once
// Ambient occlusion and the shadow march (SPEC §3), shared by the GPU passes and the CPU reference.
//
// The includer defines, before including this file, three accessors of the decoded layer on its
// W x H grid (texel (u, v), row 0 on top, clamped to the grid by the accessor):
//   vec4 texel_geo(ivec2 t)  = (G_x, G_y, T, Z)     slope G = -(n_x, n_y)/n_z, thickness (-1 outside
//                                                   the domain), displacement
//   vec4 texel_aux(ivec2 t)  = (coverage, n_z, n_x, n_y)
//   ivec2 grid_size()
// Positions are continuous pixel coordinates (texel centres at integer + 0.5); directions and
// lengths are in scene space (y up), converted with S = max(W, H) pixels per scene unit.

// ---------------------------------------------------------------------------------------------
// Sampling with the jump rule: bilinear inside smooth regions, the nearest texel when the 2x2
// footprint straddles the silhouette (a coverage of 0), a displacement step (|dZ| > jump_z) or a
// thickness jump (|dT| > jump_t). Plain bilinear across a silhouette builds a false wall; plain
// nearest makes smooth surfaces shadow themselves.
struct Surface {
  vec2 g;      // slope G
  real t;      // thickness T
  real nz;     // normal z
  real cov;    // coverage (0: outside the domain)
  real z;      // displacement Z
};

// One texel of the march's texture: outside the domain T is -1. n_z follows from the slope
// (n_z = 1 / sqrt(1 + |G|^2) for G = -(n_x, n_y) / n_z), so one fetch holds the whole surface.
Surface surface_from(vec4 geo) {
  Surface s;
  s.g = vec2(geo.x, geo.y);
  s.t = max(geo.z, 0.0);
  s.nz = 1.0 / sqrt(1.0 + dot(s.g, s.g));
  s.cov = geo.z >= 0.0 ? 1.0 : 0.0;
  s.z = geo.w;
  return s;
}

bool in_grid(vec2 pos) {
  ivec2 n = grid_size();
  return pos.x >= 0.0 && pos.y >= 0.0 && pos.x < real(n.x) && pos.y < real(n.y);
}

ivec2 texel_of(vec2 pos) { return ivec2(int(floor(pos.x)), int(floor(pos.y))); }

// Inside the domain at the nearest texel (one fetch).
bool inside_at(vec2 pos) { return texel_geo(texel_of(pos)).z >= 0.0; }

Surface sample_surface(vec2 pos, real jump_z, real jump_t) {
  vec2 q = pos - vec2(0.5, 0.5);
  ivec2 i0 = ivec2(int(floor(q.x)), int(floor(q.y)));
  vec2 f = q - vec2(real(i0.x), real(i0.y));
  vec4 g00 = texel_geo(i0), g10 = texel_geo(i0 + ivec2(1, 0));
  vec4 g01 = texel_geo(i0 + ivec2(0, 1)), g11 = texel_geo(i0 + ivec2(1, 1));
  real tmin = min(min(g00.z, g10.z), min(g01.z, g11.z));  // < 0: the footprint leaves the domain
  real tmax = max(max(g00.z, g10.z), max(g01.z, g11.z));
  real zmin = min(min(g00.w, g10.w), min(g01.w, g11.w));
  real zmax = max(max(g00.w, g10.w), max(g01.w, g11.w));
  if (tmin < 0.0 || zmax - zmin > jump_z || tmax - tmin > jump_t) {
    return surface_from(texel_geo(texel_of(pos)));
  }
  return surface_from(mix(mix(g00, g10, f.x), mix(g01, g11, f.x), f.y));
}

// Where the segment from `inside_pos` (in the domain) to `outside_pos` (not) crosses the silhouette,
// as a fraction of the segment: where the bilinear coverage crosses 1/2 (sub-pixel for
// anti-aliased alpha, near the texel edge for hard masks). Heights restart at the silhouette, and most of
// a steep rim's height lies within a pixel of it: without this, the entry point would jitter by a
// whole step from line to line and streak the shading.
real coverage_at(vec2 pos) {
  vec2 q = pos - vec2(0.5, 0.5);
  ivec2 i0 = ivec2(int(floor(q.x)), int(floor(q.y)));
  vec2 f = q - vec2(real(i0.x), real(i0.y));
  real c00 = texel_aux(i0).x, c10 = texel_aux(i0 + ivec2(1, 0)).x;
  real c01 = texel_aux(i0 + ivec2(0, 1)).x, c11 = texel_aux(i0 + ivec2(1, 1)).x;
  return mix(mix(c00, c10, f.x), mix(c01, c11, f.x), f.y);
}

real boundary_fraction(vec2 inside_pos, vec2 outside_pos) {
  // Coverage is bilinear between texel centres, so along the segment it is close to linear: one
  // interpolation step (no loop: on SIMD GPUs a loop here stalls the whole march).
  real c_in = coverage_at(inside_pos);
  real c_out = coverage_at(outside_pos);
  return (c_in - c_out > 1.0e-6) ? clamp((c_in - 0.5) / (c_in - c_out), 0.0, 1.0) : 0.5;
}

// ---------------------------------------------------------------------------------------------
// Ambient occlusion: A = sum_w w (n_xy(p + o) - n_xy(p)) . o_hat / sum_w w over the samples of a
// (2M + 1)^2 window with spacing `spacing_px` pixels that fall inside the domain. Flat: 0; convex
// (a dome): > 0; concave: < 0. Weights: uniform, or Gaussian with sigma = M / 2 samples.
// (coverage, n_x, n_y) at a continuous position: bilinear when the 2x2 footprint is inside the
// domain, else the nearest texel (so normals never mix with the outside). Four fetches.
vec3 sample_normal_xy(vec2 pos) {
  vec2 q = pos - vec2(0.5, 0.5);
  ivec2 i0 = ivec2(int(floor(q.x)), int(floor(q.y)));
  vec2 f = q - vec2(real(i0.x), real(i0.y));
  vec4 a00 = texel_aux(i0), a10 = texel_aux(i0 + ivec2(1, 0));
  vec4 a01 = texel_aux(i0 + ivec2(0, 1)), a11 = texel_aux(i0 + ivec2(1, 1));
  if (min(min(a00.x, a10.x), min(a01.x, a11.x)) <= 0.0) {
    vec4 a = texel_aux(texel_of(pos));
    return vec3(a.x, a.z, a.w);
  }
  vec4 a = mix(mix(a00, a10, f.x), mix(a01, a11, f.x), f.y);
  return vec3(a.x, a.z, a.w);
}

real ao_mean(vec2 pos, int M, real spacing_px, bool gaussian) {
  vec4 centre = texel_aux(texel_of(pos));
  if (centre.x <= 0.0) return 0.0;
  vec2 np = vec2(centre.z, centre.w);
  real sum = 0.0;
  real wsum = 0.0;
  real sigma = max(real(M) * 0.5, 0.5);
  for (int j = -M; j <= M; ++j) {
    for (int i = -M; i <= M; ++i) {
      if (i == 0 && j == 0) continue;
      vec2 q = pos + vec2(real(i), real(j)) * spacing_px;
      if (!in_grid(q)) continue;
      vec3 s = sample_normal_xy(q);
      if (s.x <= 0.0) continue;
      vec2 o = normalize(vec2(real(i), real(-j)));  // pixel offset (i, j) is scene (i, -j)
      real w = gaussian ? exp(-real(i * i + j * j) / (2.0 * sigma * sigma)) : 1.0;
      sum = sum + w * dot(vec2(s.y, s.z) - np, o);
      wsum = wsum + w;
    }
  }
  return wsum > 0.0 ? sum / wsum : 0.0;
}

// ---------------------------------------------------------------------------------------------
// Ambient occlusion over the heights (ambient_occlusion.method "heights"): the open sky above the
// layer's heights H, card-local as the own shadow march has them (s1 (Z + 1) for an absolute
// displacement, s1 Z for a relative one), within `reach` scene units. In each of 8 directions of
// the image plane (turned by `turn` eighths of a step, a 4 x 4 pattern over the pixels), at 16
// distances r = reach f^1.5, f = (j + 0.5) / 16, the horizon is the highest texel above the tangent plane, sin e = (v . n) / |v| for the vector v to
// a sample of the domain no farther than `reach`; a cosine-weighted sky loses sin^2 e of each
// such slice (the integral of sin e cos e from 0 to e, over its value to pi/2), so the open
// fraction is 1 - mean sin^2 e. Returned as A = open - 1 in [-1, 0]: the product form's
// c_A = clamp(1 + g A) is the open fraction itself for g = 1. Outside the domain, 0.

// The height of a texel's displacement Z above its plane (disp 2 absolute, 1 relative, 0 none).
real height_of_z(real z, int disp, real s1) {
  return disp == 2 ? s1 * (z + 1.0) : (disp == 1 ? s1 * z : 0.0);
}

// The 4 x 4 ordered-dither value of a texel, in [0, 1): turns the directions from pixel to pixel.
real dither4(ivec2 t) {
  int x = t.x - 4 * (t.x / 4), y = t.y - 4 * (t.y / 4);
  int b = ((x ^ y) & 1) * 8 + (y & 1) * 4 + (((x ^ y) >> 1) & 1) * 2 + ((y >> 1) & 1);
  return (real(b) + 0.5) / 16.0;
}

real ao_heights(vec2 pos, real reach, real S, int disp, real s1, real turn) {
  vec4 g0 = texel_geo(texel_of(pos));
  if (g0.z < 0.0) return 0.0;
  vec4 a0 = texel_aux(texel_of(pos));
  vec3 n = vec3(a0.z, a0.w, a0.y);
  real h0 = height_of_z(g0.w, disp, s1);
  real blocked = 0.0;
  for (int k = 0; k < 8; ++k) {
    real phi = (real(k) + turn) * 0.78539816339744831;  // 2 pi / 8
    vec2 d = vec2(cos(phi), sin(phi));                    // scene space (y up)
    real best = 0.0;
    for (int j = 0; j < 16; ++j) {
      real f = (real(j) + 0.5) / 16.0;
      real r = reach * f * sqrt(f);                       // denser near: a near wall decides most
      vec2 q = pos + vec2(d.x, -d.y) * (r * S);           // pixel rows grow downward
      if (!in_grid(q)) break;
      ivec2 t = texel_of(q);
      vec4 g = texel_geo(t);
      if (g.z < 0.0) continue;
      // The vector to the texel's centre, whose height the texel holds (not to q: near a steep
      // rim half a pixel of slope would read as a wall).
      vec2 off = (vec2(real(t.x), real(t.y)) + vec2(0.5, 0.5) - pos) / S;
      vec3 v = vec3(off.x, -off.y, height_of_z(g.w, disp, s1) - h0);
      real len = length(v);
      if (len <= 0.0 || len > reach) continue;
      best = max(best, dot(v, n) / len);
    }
    blocked = blocked + best * best;
  }
  return -blocked / 8.0;
}

// ---------------------------------------------------------------------------------------------
// The shadow march.
struct ShadowParams {
  real s0;          // normal-field scale
  real s1;          // displacement scale
  real s2;          // thickness scale (scene units per unit T)
  real film;        // tf, scene units along the normal
  real n2min;       // floor of n_z for the film offset
  real quantum;     // delta_z of displacement jumps (0: none)
  real step;        // delta_s, scene units
  int max_steps;
  int disp_mode;    // 0 none, 1 relative, 2 absolute
  int back_mirror;  // 0 parallel back, 1 mirrored flattened back
  real back_k;
  vec4 box;         // the domain's bounding box in pixels (u0, v0, u1, v1): nothing outside it occludes
  real s3;          // thickness lift: heights rise by s3 T (shadow.thickness_lift; 0: the seed's heights)
};

bool in_box(vec2 q, vec4 box) { return q.x >= box.x && q.y >= box.y && q.x <= box.z && q.y <= box.w; }

// The light as seen from one pixel: the projected direction, how far along it the light is, and
// how fast the ray rises (height per scene unit along the projected line).
struct LightRay {
  vec2 dir;         // unit, scene space; (0, 0) when the light is straight above
  real dist;        // projected distance to the light; 1e30 for a directional light
  real rise;        // directional: dH/ds of the ray; point: unused (see ray_rise)
  real z_light;     // point: the light's height
  bool point;
  bool above;       // the light is (numerically) straight above the pixel
};

// Height gained per scene unit along the projected line by the ray that starts at height h0:
// a point light at height z_L and projected distance d gives (z_L - h0) / d.
real ray_rise(LightRay r, real h0) { return r.point ? (r.z_light - h0) / r.dist : r.rise; }

// What counts as a displacement step for the sampling rule: in a relative map any change is a
// painted discontinuity; an absolute map (a baked depth) is a smooth surface except where its
// height changes between neighbouring texels faster than any normal can slope
// (sqrt(1 - n2min^2) / n2min, the decode's bound): s1 dZ S > bound.
real jump_z(ShadowParams P) {
  if (P.disp_mode == 1) return 1.0e-4;
  if (P.disp_mode != 2) return 1.0e9;
  real S = real(max(grid_size().x, grid_size().y));
  real bound = sqrt(max(1.0 - P.n2min * P.n2min, 0.0)) / P.n2min;
  return bound / max(P.s1 * S, 1.0e-12);
}

// Displacement jump q(x) = delta_z floor(x / delta_z + 0.5), identity when delta_z = 0 (SPEC §3;
// floor, not GLSL's round(), whose ties are implementation-defined).
real quantise_jump(real x, real dz) {
  return dz > 0.0 ? dz * floor(x / dz + 0.5) : x;
}

// The heights a texel carries by itself, not by integration: an absolute displacement's
// s1 (Z - Z_base), Z_base = -1 the back of the cube, and the thickness lift s3 T — the front of a
// body of thickness T resting on a flat back, the silhouette step that normals alone lose.
real absolute_height(real z, real t, ShadowParams P) {
  return (P.disp_mode == 2 ? P.s1 * (z + 1.0) : 0.0) + P.s3 * t;
}

// The pixel's own height on the line toward the light: the integral of G . dir taken from where
// the line last entered the domain behind the pixel (plus displacement), SPEC §3.
real own_height(vec2 pos, LightRay ray, ShadowParams P) {
  real S = real(max(grid_size().x, grid_size().y));
  Surface here = sample_surface(pos, jump_z(P), 0.25);
  if (here.cov <= 0.0) return 0.0;
  if (ray.above) return absolute_height(here.z, here.t, P);
  vec2 step_px = vec2(ray.dir.x, -ray.dir.y) * (P.step * S);  // scene (x, y) -> pixel (u, v)
  real integral = 0.0;
  real jumps = 0.0;
  Surface cur = here;
  for (int i = 1; i <= P.max_steps; ++i) {
    vec2 q = pos - step_px * real(i);
    vec2 q_cur = pos - step_px * real(i - 1);
    if (!in_grid(q)) {
      integral = integral + dot(cur.g, ray.dir) * P.step * boundary_fraction(q_cur, q);
      break;
    }
    Surface prev = surface_from(vec4(0.0, 0.0, -1.0, 0.0));
    if (inside_at(q)) prev = sample_surface(q, jump_z(P), 0.25);
    if (prev.cov <= 0.0) {
      // The line entered the domain between q and q_cur: integrate from the silhouette.
      integral = integral + dot(cur.g, ray.dir) * P.step * boundary_fraction(q_cur, q);
      break;
    }
    // Forward increment from prev to cur: trapezoid of G . dir over one step.
    integral = integral + 0.5 * dot(prev.g + cur.g, ray.dir) * P.step;
    if (P.disp_mode == 1) jumps = jumps + quantise_jump(cur.z - prev.z, P.quantum);
    cur = prev;
  }
  return P.s0 * integral + P.s1 * jumps + absolute_height(here.z, here.t, P);
}

// Signed margin of the ray inside the shell at a sample: > 0 inside (between back and front).
real shell_margin(real front, real t, real nz, real ray_h, ShadowParams P) {
  real f = P.film / max(nz, P.n2min);
  real back = (P.back_mirror != 0) ? (-P.back_k * front - P.s2 * t - f) : (front - P.s2 * t - f);
  return min(front + f - ray_h, ray_h - back);
}

// Adds one step of a march, between samples where the ray's shell margins are a (previous) and b
// (this one), to its lengths: the part inside the shell (crossings placed by linear interpolation
// of the margin) goes to L_own while the ray is still in the pixel's own film, else to L_cast;
// `own` ends where the ray first leaves the shell.
void add_step(real a, real b, real seg, INOUT(bool) own, INOUT(real) l_own, INOUT(real) l_cast) {
  bool in_a = a > 0.0;
  bool in_b = b > 0.0;
  real frac = 0.0;
  if (in_a && in_b) frac = 1.0;
  else if (in_a != in_b) {
    real x = (abs(a - b) > 1.0e-30) ? clamp(a / (a - b), 0.0, 1.0) : 0.5;
    frac = in_a ? x : 1.0 - x;
  }
  if (own) {
    l_own = l_own + frac * seg;
    if (!in_b) own = false;  // the ray has left the pixel's own film
  } else {
    l_cast = l_cast + frac * seg;
  }
}

// Marches from the pixel, whose own height is h0, toward the light and returns (L_own, L_cast, h0):
// the ray length inside the pixel's own film (the first stretch), inside the shell after
// re-entering it (SPEC §3), and h0. Crossings between samples are placed by linear interpolation
// of the margin. With `own_only` the march ends where the ray leaves the pixel's own film.
vec3 march_from(vec2 pos, LightRay ray, ShadowParams P, real h0, bool own_only) {
  real S = real(max(grid_size().x, grid_size().y));
  Surface here = sample_surface(pos, jump_z(P), 0.25);
  if (here.cov <= 0.0) return vec3(0.0, 0.0, 0.0);
  if (ray.above) {
    // Closed form: the ray leaves straight up through the film (length f), casts nothing.
    real f = P.film / max(here.nz, P.n2min);
    return vec3(f, 0.0, h0);
  }
  real rise = ray_rise(ray, h0);
  real seg = P.step * sqrt(1.0 + rise * rise);  // 3D length of one step
  vec2 step_px = vec2(ray.dir.x, -ray.dir.y) * (P.step * S);
  real l_own = 0.0;
  real l_cast = 0.0;
  bool own = true;
  real front = h0;   // front surface height at the previous sample
  real integral_part = h0 - absolute_height(here.z, here.t, P);  // what integration and jumps contributed
  real margin_prev = shell_margin(front, here.t, here.nz, h0, P);
  own = margin_prev > 0.0;  // with no film (tf = 0) every stretch inside is cast shadow
  Surface prev = here;
  bool prev_in = true;
  for (int i = 1; i <= P.max_steps; ++i) {
    if (own_only && !own) break;
    real s = P.step * real(i);
    if (s > ray.dist) break;
    vec2 q = pos + step_px * real(i);
    if (!in_grid(q) || !in_box(q, P.box)) {
      // Beyond the domain's box nothing can occlude: the step onto q leaves the domain, as onto
      // any sample outside it (margin -1), and none after it adds anything.
      add_step(margin_prev, -1.0, seg, own, l_own, l_cast);
      break;
    }
    real ray_h = h0 + s * rise;
    // Outside the domain (the nearest texel uncovered) one fetch decides: sample_surface would
    // fall back to that same texel and find coverage 0.
    Surface cur = surface_from(vec4(0.0, 0.0, -1.0, 0.0));
    if (inside_at(q)) cur = sample_surface(q, jump_z(P), 0.25);
    real margin = -1.0;
    if (cur.cov > 0.0) {
      if (!prev_in) {
        // The line enters the domain: heights restart at 0 at the silhouette.
        real t = boundary_fraction(q, pos + step_px * real(i - 1));
        integral_part = P.s0 * dot(cur.g, ray.dir) * P.step * t;
      } else {
        integral_part = integral_part + P.s0 * 0.5 * dot(prev.g + cur.g, ray.dir) * P.step;
        if (P.disp_mode == 1) integral_part = integral_part + P.s1 * quantise_jump(cur.z - prev.z, P.quantum);
      }
      front = integral_part + absolute_height(cur.z, cur.t, P);
      margin = shell_margin(front, cur.t, cur.nz, ray_h, P);
    }
    add_step(margin_prev, margin, seg, own, l_own, l_cast);
    margin_prev = margin;
    prev = cur;
    prev_in = cur.cov > 0.0;
  }
  return vec3(l_own, l_cast, h0);
}

// The `rays` shadow method: every pixel integrates its own height backward and marches forward.
vec3 march_shadow(vec2 pos, LightRay ray, ShadowParams P) {
  return march_from(pos, ray, P, own_height(pos, ray, P), false);  // both 0 outside the domain
}

// The light ray of a pixel at scene position p: type 0 a point light at v, 1 a directional light
// toward v. A light exactly above the pixel (zero projected length) is flagged `above`: the march
// takes its closed form instead of a zero-length direction.
// light_above: that flag alone.
bool light_above(vec2 p, int type, vec3 v) {
  if (type == 0) return length(vec2(v.x, v.y) - p) < 1.0e-9;
  return length(vec2(v.x, v.y)) < 1.0e-9 * max(abs(v.z), 1.0e-30);
}

LightRay light_ray(vec2 p, int type, vec3 v) {
  LightRay r;
  r.point = type == 0;
  r.z_light = v.z;
  r.above = light_above(p, type, v);
  if (type == 0) {
    vec2 d = vec2(v.x, v.y) - p;
    real len = length(d);
    r.dir = r.above ? vec2(0.0, 0.0) : d / len;
    r.dist = len;
    r.rise = r.above ? 0.0 : v.z / len;
  } else {
    real len = length(vec2(v.x, v.y));
    r.dir = r.above ? vec2(0.0, 0.0) : vec2(v.x, v.y) / len;
    r.dist = 1.0e30;
    r.rise = r.above ? 0.0 : v.z / len;
  }
  return r;
}
