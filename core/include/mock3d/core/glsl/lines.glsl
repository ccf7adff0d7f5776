#pragma once
// Shadows along light lines (SPEC §3, the `lines` shadow method): the march of effects.glsl,
// reorganised so that one light costs O(N log N) per layer instead of O(N L).
//
// Every pixel's ray runs along a line toward the light: parallel lines for a directional light,
// lines through the light's foot point for a point light. The layer is resampled onto a grid
// whose rows are those lines (texel (i, j): sample i of line j, i growing toward the light, one
// march step apart; lines one pixel apart). On that grid
//   1. line_sample   each sample's height increment from the previous one (the trapezoid of
//                    march_shadow, restarted at the silhouette) and its surface,
//   2. scan_combine  a segmented prefix sum along each line gives every sample its own height at
//                    once (log4 of the line length passes) instead of a backward march per pixel,
//   3. line_shell    the shell (front + film, back) at each sample,
//   4. line_march    each sample's ray toward the light, reading one interval (line_interval) per
//                    step and skipping blocks a min/max pyramid of them shows it passes outside,
//   5. lines_shadow  each output pixel: h0, L_own and L_cast interpolated from the grid samples
//                    around it that lie in the domain, and its own exact march (march_shadow,
//                    march_from) where those samples disagree.
//
// Requires effects.glsl and line_grid.glsl (the grid's geometry). The includer defines, for steps
// 4 and 5,
//   vec4 line_bounds_at(ivec2 t)  = (hi, lo, front, status) of grid texel t (step 3's output)
//   vec4 line_result_at(ivec2 t)  = (L_own, L_cast, h0, valid) of grid texel t (step 4's output)
// and for step 4 line_block_at (below).
// where t is inside the grid (callers check).

// Step 1, texel (i, j). Returns (increment, head, status, absolute height) and `surf` = (T, n_z, 0, 0):
// status 1 in the domain, 0 outside it, -1 where no ray goes on (off the image, outside the
// domain's box, past the light). head = 1 where a line's height restarts (the sample is the first
// inside the domain, or outside it), the increment being then the stretch from the silhouette.
// In two parts, so that a loop along a line (the CPU's, render/src/line_sweep.h) can hand each
// sample's surface on to the next instead of sampling it twice: line_sample_pos, where the sample
// lies, and line_sample_from, the rest from its surface and the previous sample's.

// The unit step toward the light along line j, in pixels.
vec2 line_step_dir(LineFrame F, real j) { return F.kind == 0 ? vec2(F.a.z, F.a.w) : -fan_dir(F, j); }

// Where grid sample t lies (pixels), its line's step being u (line_step_dir); false where no ray
// goes on: past the light, off the image, outside the domain's box.
bool line_sample_pos(LineFrame F, ivec2 t, vec2 u, ShadowParams P, OUT(vec2) pos) {
  real i = real(t.x);
  pos = F.kind == 0 ? line_position(F, i, real(t.y)) : vec2(F.a.x, F.a.y) - u * line_radius_px(F, i);
  bool past_light = F.kind != 0 && line_radius_px(F, i) < 0.0;
  return !(past_light || !in_grid(pos) || !in_box(pos, P.box));
}

// Step 1 of a sample in the domain, at `pos` with surface `cur`, from the previous sample on its
// line at prev_pos: `prev_in` when that one lies in the domain too, its surface then `prev`.
vec4 line_sample_from(vec2 pos, vec2 u, Surface cur, bool prev_in, Surface prev, vec2 prev_pos, ShadowParams P,
                      OUT(vec4) surf) {
  vec2 dir = vec2(u.x, -u.y);  // line_dir_scene
  surf = vec4(cur.t, cur.nz, 0.0, 0.0);
  real inc = 0.0;
  real head = 0.0;
  if (prev_in) {
    inc = P.s0 * 0.5 * dot(prev.g + cur.g, dir) * P.step;
    if (P.disp_mode == 1) inc = inc + P.s1 * quantise_jump(cur.z - prev.z, P.quantum);
  } else {
    inc = P.s0 * dot(cur.g, dir) * P.step * boundary_fraction(pos, prev_pos);
    head = 1.0;
  }
  return vec4(inc, head, 1.0, absolute_height(cur.z, cur.t, P));
}

vec4 line_sample(LineFrame F, ivec2 t, ShadowParams P, OUT(vec4) surf) {
  surf = vec4(0.0, 1.0, 0.0, 0.0);
  vec2 u = line_step_dir(F, real(t.y));
  vec2 pos;
  if (!line_sample_pos(F, t, u, P, pos)) return vec4(0.0, 1.0, -1.0, 0.0);
  if (!inside_at(pos)) return vec4(0.0, 1.0, 0.0, 0.0);
  real jz = jump_z(P);
  Surface cur = sample_surface(pos, jz, 0.25);
  vec2 prev_pos = pos - u * F.b.x;  // line_position(F, i - 1, j)
  bool prev_in = t.x > 0 && in_grid(prev_pos) && inside_at(prev_pos);
  Surface prev = cur;
  if (prev_in) prev = sample_surface(prev_pos, jz, 0.25);
  return line_sample_from(pos, u, cur, prev_in, prev, prev_pos, P, surf);
}

// Step 2: the segmented sum of (value, head) pairs, left before right. A head on the right
// discards everything before it.
vec2 scan_combine(vec2 left, vec2 right) {
  return right.y > 0.5 ? right : vec2(left.x + right.x, left.y);
}

// Step 3: from the summed increments (x) and step 1's (status, absolute height) and surface,
// the shell at the sample: (hi = front + film, lo = back, front, status).
// The shell packed in two channels (what the pyramid's level 0 and a march's start read): (hi, lo) in the domain,
// (-1e30, 1e30) outside it (no ray is inside), (-3e30, 1e30) where rays stop (off the image or the
// domain's box, past the light).
vec2 shell_pack(vec4 bounds) { return bounds.w < -0.5 ? vec2(-3.0e30, 1.0e30) : vec2(bounds.x, bounds.y); }
bool shell_stops(vec2 sh) { return sh.x < -2.0e30; }
bool shell_in_domain(vec2 sh) { return sh.x > -1.0e29; }
// (hi, lo, 0, status) back from shell_pack (the front is not kept).
vec4 shell_unpack(vec2 sh) { return vec4(sh.x, sh.y, 0.0, shell_stops(sh) ? -1.0 : (shell_in_domain(sh) ? 1.0 : 0.0)); }

vec4 line_shell(real summed, vec4 sample_info, vec4 surf, ShadowParams P) {
  if (sample_info.z < 0.5) return vec4(-1.0e30, 1.0e30, 0.0, sample_info.z);
  real front = summed + sample_info.w;
  real f = P.film / max(surf.y, P.n2min);
  real back = (P.back_mirror != 0) ? (-P.back_k * front - P.s2 * surf.x - f) : (front - P.s2 * surf.x - f);
  return vec4(front + f, back, front, 1.0);
}

// The ray of grid sample t toward the light (type 0 point at v, 1 directional toward v) is inside
// the shell at sample k exactly when its query value Q lies strictly inside the sample's interval
// (A_k, B_k). Directional (rise r, s_k = k step): A = lo - s_k r, B = hi - s_k r, Q = h0 - s_j r.
// Point (R_k the projected distance to the light, z_L its height; ray height z_L - R_k m with
// m = (z_L - h0) / R_j): A = (z_L - hi) / R_k, B = (z_L - lo) / R_k, Q = m. Either way the ray's
// height margins in the shell are min(Q - A, B - Q), times R_k for a point light. Samples no ray
// can be inside get an empty interval: (1e30, -1e30) outside the domain (and at the light's
// foot), (3e30, -3e30) where rays stop (off the image or the domain's box, past the light).
// Blocks of samples keep (min A, max B): a ray whose Q lies outside it passes the whole block
// outside the shell, which the march skips.
vec2 line_interval(LineFrame F, ivec2 t, vec4 bounds, int type, vec3 v, ShadowParams P) {
  if (bounds.w < -0.5) return vec2(3.0e30, -3.0e30);
  if (bounds.w < 0.5) return vec2(1.0e30, -1.0e30);
  if (type == 0) {
    real S = real(max(grid_size().x, grid_size().y));
    real r = line_radius_px(F, real(t.x)) / S;
    if (r <= 1.0e-9) return vec2(1.0e30, -1.0e30);
    return vec2((v.z - bounds.x) / r, (v.z - bounds.y) / r);
  }
  real rise = v.z / max(length(vec2(v.x, v.y)), 1.0e-30);
  real sr = P.step * real(t.x) * rise;
  return vec2(bounds.y - sr, bounds.x - sr);
}

bool interval_stops(vec2 iv) { return iv.x > 2.0e30; }

vec2 interval_union(vec2 a, vec2 b) { return vec2(min(a.x, b.x), max(a.y, b.y)); }

// True when no ray with query value q can be inside any sample of a block with interval `iv`
// (with a relative safety margin for rounding; a missed skip only costs time).
bool block_outside(vec2 iv, real q) {
  if (iv.x > iv.y) return true;  // empty
  return q >= iv.y + 1.0e-5 * (abs(q) + abs(iv.y)) + 1.0e-7 || q <= iv.x - 1.0e-5 * (abs(q) + abs(iv.x)) - 1.0e-7;
}

// The ray's margin in the shell at sample n (interval iv, query value q): positive inside,
// -1 where the interval is empty; times R_n (the projected distance to the light) for a point light.
real line_margin(LineFrame F, int type, int n, vec2 iv, real q, real S) {
  if (iv.x > iv.y) return -1.0;
  return (type == 0 ? line_radius_px(F, real(n)) / S : 1.0) * min(q - iv.x, iv.y - q);
}

#ifdef LINES_SKIP_BOTH_WAYS
// True when a ray with query value q lies strictly inside the interval of every sample of a block
// whose intervals' intersection is (max A, min B) = `both`: each of its samples' margins is then
// positive, as line_margin computes it (a difference of doubles keeps its sign).
bool block_inside(vec2 both, real q) { return both.x < both.y && q > both.x && q < both.y; }
#endif

// Step 4: the ray of grid sample t toward the light: (L_own, L_cast, h0, valid) as march_from
// measures them, one sample per step. The includer defines
//   vec2 line_block_at(int level, int block, int line) = the interval (line_interval) of sample
//   `block` of the line at level 0, the union over samples [block 2^level, (block + 1) 2^level)
//   at level >= 1,
// and with `levels` > 0 stretches where the ray runs outside the shell are skipped a block at a
// time (exact: no skipped sample could have contributed). levels = 0 marches every sample (the
// reference). Every iteration reads one interval, a block's or a sample's: a SIMD lane pays for
// every branch of the loop, so the loop has no other fetch.
// With LINES_SKIP_BOTH_WAYS defined (the CPU's sweep, render/src/line_sweep.cpp, where a fetch
// costs little against an iteration), stretches where the ray runs inside the shell are skipped a
// block at a time too, each of the block's steps adding a whole `seg` to the stretch the ray is
// in (add_step): at a grazing light the own film's stretches are most of a march's steps. A skip
// then reads its block's last sample as well, for the margin there, instead of landing on it with
// a step; and a ray outside the shell stops where the union of the intervals of every sample left
// on its line shows it stays outside to the line's end. The includer defines for it
//   vec4 line_block_both_at(int level, int block, int line) = (min A, max B, max A, min B) over
//   the block's samples at level >= 1: the union of their intervals and their intersection;
//   vec2 line_rest_at(int sample, int line) = the union of the intervals of samples from `sample`
//   to the line's end.
vec4 line_march(LineFrame F, ivec2 t, int type, vec3 v, ShadowParams P, int levels) {
  vec4 b0 = line_bounds_at(t);
  if (b0.w < 0.5) return vec4(0.0);
  real h0 = b0.z;
  real dist = 1.0e30;
  real rise = 0.0;
  real q = 0.0;
  real S = real(max(grid_size().x, grid_size().y));
  if (type == 0) {
    dist = line_radius_px(F, real(t.x)) / S;
    if (dist < 1.0e-9) return vec4(0.0, 0.0, h0, 1.0);  // the light straight above: no cast shadow
    rise = (v.z - h0) / dist;
    q = rise;
  } else {
    real len = length(vec2(v.x, v.y));
    if (len < 1.0e-9 * max(abs(v.z), 1.0e-30)) return vec4(0.0, 0.0, h0, 1.0);
    rise = v.z / len;
    q = h0 - P.step * real(t.x) * rise;
  }
  real seg = P.step * sqrt(1.0 + rise * rise);
  real l_own = 0.0;
  real l_cast = 0.0;
  real margin_prev = min(b0.x - h0, h0 - b0.y);
  bool own = margin_prev > 0.0;
  int last = min(t.x + P.max_steps, F.n.x - 1);
  int k = t.x;        // the last sample taken into account
  int want = 1;       // the block level to try next while outside: one up after a skip, one down after a miss
  int land_want = 0;  // > 0: the next step lands on a skipped block's last sample, then tries this level
  for (int it = 0; it < P.max_steps * (levels + 3) + 64; ++it) {
    int next = k + 1;
    if (next > last) break;
    int l = 0;
#ifdef LINES_SKIP_BOTH_WAYS
    if (levels > 0 && want > 0 && margin_prev <= 0.0 && block_outside(line_rest_at(next, t.y), q)) break;
    if (levels > 0 && want > 0) l = min(min(want, levels), next == 0 ? levels : lowest_set_bit(next));
    if (l > 0) {
      int end = next + (1 << l) - 1;
      vec4 both = line_block_both_at(l, next >> l, t.y);
      if (margin_prev <= 0.0 && block_outside(vec2(both.x, both.y), q)) {  // outside (so not in the own film)
        if (end >= last) break;  // as above
        vec2 e = line_block_at(0, end, t.y);
        if (P.step * real(end - t.x) > dist || interval_stops(e)) break;  // as a step onto `end` would
        margin_prev = line_margin(F, type, end, e, q, S);
        k = end;
        want = l + 1;
      } else if (margin_prev > 0.0 && end <= last && P.step * real(end - t.x) <= dist && block_inside(vec2(both.z, both.w), q)) {
        real run = real(1 << l) * seg;
        if (own) {
          l_own = l_own + run;
        } else {
          l_cast = l_cast + run;
        }
        margin_prev = line_margin(F, type, end, line_block_at(0, end, t.y), q, S);
        k = end;
        want = l + 1;
      } else {
        want = l - 1;
      }
      continue;
    }
    vec2 iv = line_block_at(0, next, t.y);
#else
    if (levels > 0 && land_want == 0 && !own && margin_prev <= 0.0 && want > 0)
      l = min(min(want, levels), next == 0 ? levels : lowest_set_bit(next));  // next's alignment
    vec2 iv = line_block_at(l, next >> l, t.y);
    if (l > 0) {
      if (block_outside(iv, q)) {
        // The block's interval covers every sample up to `last` in it, so one reaching past
        // `last` ends the march exactly as marching its samples would.
        int end = next + (1 << l) - 1;
        if (end >= last) break;
        k = end - 1;  // its last sample next, as a step: where the ray re-enters, that margin places the crossing
        land_want = l + 1;
      } else {
        want = l - 1;  // a smaller block at the same place, or (0) a step
      }
      continue;
    }
#endif
    real s = P.step * real(next - t.x);
    if (s > dist) break;  // past the light
    if (interval_stops(iv)) {
      // Off the image or the domain's box: the step leaves the domain, as onto any sample outside
      // it (margin -1; march_from's stop at the box), and none after it adds anything.
      add_step(margin_prev, -1.0, seg, own, l_own, l_cast);
      break;
    }
    real margin = line_margin(F, type, next, iv, q, S);
    add_step(margin_prev, margin, seg, own, l_own, l_cast);
    margin_prev = margin;
    k = next;
    want = land_want > 0 ? land_want : 1;
    land_want = 0;
  }
  return vec4(l_own, l_cast, h0, 1.0);
}

// Step 5: (L_own, L_cast, h0) of the output pixel at `pos`, from the grid samples around it that
// lie in the domain: the four around it, bilinearly (renormalised), or where none of those is in
// the domain (at the silhouette) the sixteen around it with tent weights. Where those samples
// disagree, interpolation would blur or saw-tooth what lies between them, so the pixel computes
// that part itself: if their cast-shadow terms 1 / (1 + g L_cast) differ by more than `edge` (a
// shadow edge or a painted displacement step) it marches its whole ray (march_shadow); if only
// their film terms clamp(tf / L_own) do (fine shading detail, a crease) it marches its own film
// stretch from the interpolated height. Where no sample is near (a feature thinner than the grid's
// spacing) it marches its ray too.
const real kLinesEdge = 0.05;  // the `edge` the renderer and the reference pass

// The interpolating half of step 5: `l` = (L_own, L_cast, h0) from the samples around `pos`, and
// which exact march the pixel needs on top: 0 none, 1 its whole ray (march_shadow; `l` is then
// meaningless), 2 its own film stretch from the interpolated height (l.x is then meaningless).
// `above`: the light is straight above the pixel (light_above). The terms compared are monotone
// in the lengths (gain >= 0), so their extremes are the terms of the lengths' extremes.
int lines_interpolate(vec2 pos, LineFrame F, bool above, ShadowParams P, real gain, real edge, OUT(vec3) l) {
  l = vec3(0.0);
  if (!inside_at(pos)) return 0;
  vec2 c = line_coords(F, pos);
  real fi = floor(c.x);
  real fj = floor(c.y);
  vec2 w = c - vec2(fi, fj);
  real wsum = 0.0;
  real h0 = 0.0;
  real l_cast = 0.0;
  real l_own = 0.0;
  real cast_lo = 1.0e30;  // the samples' smallest and largest L_cast and L_own
  real cast_hi = -1.0e30;
  real own_lo = 1.0e30;
  real own_hi = -1.0e30;
  int j0 = int(fj);
  if (F.kind == 2) j0 = j0 - F.n.y * int(floor(fj / real(F.n.y)));  // the fan wraps round
  for (int ring = 0; ring <= 1; ++ring) {
    if (wsum > 0.0) break;
    int lo = ring == 0 ? 0 : -1;
    int hi = ring == 0 ? 1 : 2;
    for (int dj = lo; dj <= hi; ++dj) {
      for (int di = lo; di <= hi; ++di) {
        int ii = int(fi) + di;
        int jj = j0 + dj;
        if (F.kind == 2) jj = jj < 0 ? jj + F.n.y : (jj >= F.n.y ? jj - F.n.y : jj);
        if (ii < 0 || jj < 0 || ii >= F.n.x || jj >= F.n.y) continue;
        vec4 r = line_result_at(ivec2(ii, jj));
        if (r.w < 0.5) continue;
        // bilinear in the inner ring; tent weights of half-width 2 in the outer one
        real wi = ring == 0 ? (di == 1 ? w.x : 1.0 - w.x) : max(1.0 - abs(real(di) - w.x) * 0.5, 0.0);
        real wj = ring == 0 ? (dj == 1 ? w.y : 1.0 - w.y) : max(1.0 - abs(real(dj) - w.y) * 0.5, 0.0);
        real wk = wi * wj + 1.0e-6;
        wsum = wsum + wk;
        h0 = h0 + wk * r.z;
        l_cast = l_cast + wk * r.y;
        l_own = l_own + wk * r.x;
        cast_lo = min(cast_lo, r.y);
        cast_hi = max(cast_hi, r.y);
        own_lo = min(own_lo, r.x);
        own_hi = max(own_hi, r.x);
      }
    }
  }
  if (wsum <= 0.0) return 1;
  // 1 / (1 + g L_cast) and the film term clamp(tf / L_own) fall as their lengths grow.
  real cmax = 1.0 / (1.0 + gain * max(cast_lo, 0.0));
  real cmin = 1.0 / (1.0 + gain * max(cast_hi, 0.0));
  if (cmax - cmin > edge) return 1;
  l = vec3(l_own / wsum, l_cast / wsum, h0 / wsum);
  real fmax = shadow_term(vec2(own_lo, 0.0), P.film, 0.0);
  real fmin = shadow_term(vec2(own_hi, 0.0), P.film, 0.0);
  return (fmax - fmin > edge || above) ? 2 : 0;
}

// Step 5: (L_own, L_cast, h0) of the output pixel at `pos`: lines_interpolate, and the exact march
// it asks for. (The GPU runs the two halves as two passes, the second only where it is needed.)
vec3 lines_shadow(vec2 pos, LineFrame F, LightRay ray, ShadowParams P, real gain, real edge) {
  vec3 l;
  int path = lines_interpolate(pos, F, ray.above, P, gain, edge, l);
  if (path == 1) return march_shadow(pos, ray, P);
  if (path == 2) return vec3(march_from(pos, ray, P, l.z, true).x, l.y, l.z);
  return l;
}
