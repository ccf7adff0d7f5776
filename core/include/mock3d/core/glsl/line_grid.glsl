#pragma once
// The geometry of a grid of light lines (SPEC §3, the `lines` shadow method; lines.glsl runs the
// march on it): where sample i of line j lies, the inverse, and the lines' directions. Needs
// nothing but the prelude's types, so the CPU builds grids (render/light_lines.h) with the very
// functions the shaders use.

// A grid of light lines, in output pixel coordinates (u right, v down).
//   kind 0: parallel lines; a = (origin.u, origin.v, e.u, e.v), e the unit direction toward the light
//   kind 1: a fan of lines through the foot c of a point light, leaving the domain box at most hl
//           apart across their direction (so they are at most hl apart inside it; edge_lines):
//           a = (c.u, c.v, first edge, edges), the chain of box edges walked from the
//           first (0 top, 1 right, 2 bottom, 3 left, clockwise on screen); kind 2: the same over
//           the whole boundary (c inside the box; j wraps)
//   b = (hs pixels between samples, hl pixels between lines (fans: the step of J), r0 radius of
//        sample 0 (fans), j of the chain's start (fans))
//   box = the domain box (u0, v0, u1, v1) in pixels
//   chain = fan_chain(F) (fans; built once on the CPU): column m, for the m-th edge of the chain,
//           (tau, d, asinh(tau / d), J at the edge's end)
struct LineFrame {
  int kind;
  vec4 a;
  vec4 b;
  vec4 box;
  ivec2 n;  // samples per line, lines
  mat4 chain;
};

// The box's corners clockwise on screen from the top left, and its edges' lengths.
vec2 box_corner(vec4 box, int k) {
  if (k == 0) return vec2(box.x, box.y);
  if (k == 1) return vec2(box.z, box.y);
  if (k == 2) return vec2(box.z, box.w);
  return vec2(box.x, box.w);
}
real box_edge_length(vec4 box, int k) { return (k == 0 || k == 2) ? box.z - box.x : box.w - box.y; }

// How edge k is seen from a fan's foot c: (tau, d), tau where c projects onto the edge (measured
// from the edge's first corner, clockwise) and d its distance from the edge's line (floored at a
// quarter pixel: closer feet just get denser lines).
vec2 edge_view(LineFrame F, int k) {
  vec2 c = vec2(F.a.x, F.a.y);
  if (k == 0) return vec2(c.x - F.box.x, max(c.y - F.box.y, 0.25));
  if (k == 1) return vec2(c.y - F.box.y, max(F.box.z - c.x, 0.25));
  if (k == 2) return vec2(F.box.z - c.x, max(F.box.w - c.y, 0.25));
  return vec2(F.box.w - c.y, max(c.x - F.box.x, 0.25));
}

// A fan's lines leave edge k at equal steps of J(t) = d (asinh((t - tau) / d) + asinh(tau / d)),
// t the exit point along the edge: dJ / dt = d / r is the cosine of the exit angle, so lines a
// step of J apart are that far apart across their own direction where they leave the box, and
// closer everywhere inside it. (Equal steps of t would crowd lines that graze an edge close to the
// foot.) chain_point inverts it: t = tau + d sinh(J / d - asinh(tau / d)), for any J (beyond the
// edge: along its line).
real edge_lines(vec2 tv, real t) { return tv.y * (asinh((t - tv.x) / tv.y) + asinh(tv.x / tv.y)); }

// The fan's chain of edges, for LineFrame.chain: column m = (tau, d, asinh(tau / d), J at the end
// of the chain's m-th edge); the last column in use holds the chain's whole J.
mat4 fan_chain(LineFrame F) {
  int first = int(F.a.z);
  int edges = int(F.a.w);
  mat4 c = mat4(0.0);
  real J = 0.0;
  for (int m = 0; m < 4; ++m) {
    if (m >= edges) break;
    int e = first + m - 4 * ((first + m) / 4);
    vec2 tv = edge_view(F, e);
    J = J + edge_lines(tv, box_edge_length(F.box, e));
    c[m] = vec4(tv.x, tv.y, asinh(tv.x / tv.y), J);
  }
  return c;
}

// J of the fan's whole chain of edges (kind 2: the four).
real chain_span(LineFrame F) { return F.chain[int(F.a.w) - 1].w; }

// The point at parameter J along a fan's chain of box edges (beyond its ends: along the end edges'
// lines; kind 2 wraps).
vec2 chain_point(LineFrame F, real J) {
  int first = int(F.a.z);
  int edges = int(F.a.w);
  if (F.kind == 2) {
    real total = chain_span(F);
    J = J - total * floor(J / total);
  }
  int m = 0;
  for (int k = 0; k < 3; ++k)
    if (k < edges - 1 && J > F.chain[k].w) m = k + 1;
  real start = m > 0 ? F.chain[m - 1].w : 0.0;
  vec4 em = F.chain[m];
  int e = first + m - 4 * ((first + m) / 4);
  vec2 p0 = box_corner(F.box, e);
  vec2 p1 = box_corner(F.box, e + 1 - 4 * ((e + 1) / 4));
  real t = em.x + em.y * sinh((J - start) / em.y - em.z);
  return p0 + (p1 - p0) * (t / max(box_edge_length(F.box, e), 1.0e-9));
}

// Unit pixel-space direction from a fan's foot outward along line j.
vec2 fan_dir(LineFrame F, real j) {
  vec2 d = chain_point(F, (j - F.b.w) * F.b.y) - vec2(F.a.x, F.a.y);
  real len = length(d);
  return len > 1.0e-9 ? d / len : vec2(1.0, 0.0);
}

// Sample (i, j) in pixels. Parallel: origin + i hs e + j hl e_perp (e_perp = (-e.v, e.u)).
// Fan: c + (r0 - i hs) fan_dir(j).
vec2 line_position(LineFrame F, real i, real j) {
  if (F.kind == 0) {
    vec2 e = vec2(F.a.z, F.a.w);
    return vec2(F.a.x, F.a.y) + e * (i * F.b.x) + vec2(-e.y, e.x) * (j * F.b.y);
  }
  return vec2(F.a.x, F.a.y) + fan_dir(F, j) * (F.b.z - i * F.b.x);
}

// Radius in pixels of sample i from a point light's foot (fans).
real line_radius_px(LineFrame F, real i) { return F.b.z - i * F.b.x; }

// The unit scene-space direction (y up) toward the light along line j.
vec2 line_dir_scene(LineFrame F, real j) {
  if (F.kind == 0) return vec2(F.a.z, -F.a.w);
  vec2 d = fan_dir(F, j);
  return vec2(-d.x, d.y);  // pixel -d toward the foot, v flipped
}

// The continuous grid coordinates (i, j) of a pixel position: the inverse of line_position. For a
// fan, j follows from where the ray from the foot through the pixel leaves the box.
vec2 line_coords(LineFrame F, vec2 px) {
  if (F.kind == 0) {
    vec2 e = vec2(F.a.z, F.a.w);
    vec2 d = px - vec2(F.a.x, F.a.y);
    return vec2(dot(d, e) / F.b.x, dot(d, vec2(-e.y, e.x)) / F.b.y);
  }
  vec2 c = vec2(F.a.x, F.a.y);
  vec2 d = px - c;
  real r = length(d);
  if (r < 1.0e-9) d = vec2(1.0, 0.0);
  real tx = d.x > 0.0 ? (F.box.z - c.x) / d.x : (d.x < 0.0 ? (F.box.x - c.x) / d.x : 1.0e30);
  real ty = d.y > 0.0 ? (F.box.w - c.y) / d.y : (d.y < 0.0 ? (F.box.y - c.y) / d.y : 1.0e30);
  vec2 x = c + d * min(tx, ty);
  int e = 0;
  real along = 0.0;
  if (tx < ty) {
    e = d.x > 0.0 ? 1 : 3;
    along = d.x > 0.0 ? x.y - F.box.y : F.box.w - x.y;
  } else {
    e = d.y > 0.0 ? 2 : 0;
    along = d.y > 0.0 ? F.box.z - x.x : x.x - F.box.x;
  }
  int first = int(F.a.z);
  int k = e - first + 4 * (e < first ? 1 : 0);
  vec4 ek = F.chain[k];
  real J = (k > 0 ? F.chain[k - 1].w : 0.0) + ek.y * (asinh((along - ek.x) / ek.y) + ek.z);
  return vec2((F.b.z - r) / F.b.x, F.b.w + J / F.b.y);
}
