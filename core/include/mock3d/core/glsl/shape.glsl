#pragma once
// Shape-map decoding shared by the CPU (core, reference) and the GPU (render shaders).
// Conventions: docs/conventions.md. Scene space is x right, y UP, z toward the viewer.

// Normal reconstruction (SPEC §1, seed §4.3.1). `rg` are the encoded red/green samples in [0, 1]
// (R = 0.5(n0 + 1), G = 0.5(n1 + 1), n1 > 0 faces image-up). `flip` is (+1 or -1, +1 or -1) per
// axis. m = quality * (n0, n1), shortened to at most sqrt(1 - n2min^2), n = (m, sqrt(1 - |m|^2)):
// always unit, n.z >= n2min, never the root of a negative number.
vec3 decode_normal(vec2 rg, vec2 flip, real quality, real n2min) {
  vec2 m = quality * (vec2(2.0 * rg.x - 1.0, 2.0 * rg.y - 1.0) * flip);
  real max_len = sqrt(max(1.0 - n2min * n2min, 0.0));
  real len = length(m);
  if (len > max_len) {
    m = m * (max_len / len);
  }
  return vec3(m.x, m.y, sqrt(max(1.0 - dot(m, m), 0.0)));
}

// The slope field G = grad F = -(n_x, n_y) / n_z of a height field z = F(x, y) with normal n
// (SPEC §1; the seed's +N is wrong). With n from decode_normal, |G| <= sqrt(1 - n2min^2) / n2min.
vec2 gradient_from_normal(vec3 n) {
  real nz = max(n.z, 1.0e-6);
  return vec2(-n.x / nz, -n.y / nz);
}

// The decode rule: the domain and thickness of one encoded sample e = (R, G, B, A) (SPEC §1).
// `blue` is what blue holds (ShapeMapOptions::blue, the decode variant's K_BLUE): 0 thickness,
// 1 n_z, 2 0.5(n_z + 1). T = B (0, 1) or 2B - 1 (2), clamped to [0, 1]. Coverage is A clamped to
// [0, 1] when the map has alpha, else 1 where T > 0 and 0 elsewhere. A sample with any non-finite
// channel is outside (coverage 0, T 0), whatever the others hold. Returns (coverage, T).
vec2 decode_domain(vec4 e, int blue, bool has_alpha) {
  if (!(is_finite(e.x) && is_finite(e.y) && is_finite(e.z) && is_finite(e.w))) {
    return vec2(0.0, 0.0);
  }
  real t = (blue == 2) ? 2.0 * e.z - 1.0 : e.z;
  t = clamp(t, 0.0, 1.0);
  real coverage = has_alpha ? clamp(e.w, 0.0, 1.0) : (t > 0.0 ? 1.0 : 0.0);
  return vec2(coverage, t);
}

// The height Z in [-1, 1] from a displacement sample `raw` in [0, 1] (Z = 2 raw - 1, clamped).
// `disp` is the layer's displacement mode: 0 none (Z = 0), 1 relative, 2 absolute. A non-finite
// sample is no height: 0, or -1 (the back of the cube) for an absolute displacement.
real decode_height(real raw, int disp) {
  if (disp == 0) {
    return 0.0;
  }
  if (!is_finite(raw)) {
    return disp == 2 ? -1.0 : 0.0;
  }
  return clamp(2.0 * raw - 1.0, -1.0, 1.0);
}

// One decoded sample as the decode pass writes it (the geometry every later pass reads):
//   aux = (coverage, n_z, n_x, n_y), geo = (G_x, G_y, T, Z) inside the domain;
//   aux = (0, 1, 0, 0), geo = (0, 0, -1, Z; -1 for an absolute displacement) outside it.
// `e` is the encoded shape sample, `raw_height` the displacement sample (decode_height).
void decode_sample(vec4 e, real raw_height, int blue, bool has_alpha, int disp, vec2 flip, real quality, real n2min,
                   OUT(vec4) aux, OUT(vec4) geo) {
  vec2 domain = decode_domain(e, blue, has_alpha);
  real z = decode_height(raw_height, disp);
  if (domain.x > 0.0) {
    vec3 n = decode_normal(vec2(e.x, e.y), flip, quality, n2min);
    vec2 g = gradient_from_normal(n);
    aux = vec4(domain.x, n.z, n.x, n.y);
    geo = vec4(g.x, g.y, domain.y, z);
  } else {
    aux = vec4(0.0, 1.0, 0.0, 0.0);
    geo = vec4(0.0, 0.0, -1.0, (disp == 2) ? -1.0 : z);
  }
}

// Where a layer's maps lie in the output: `rect` = (x0, y0, width, height) in output pixels, y
// down from the top row (the whole output for a simple layer; a card's projected rectangle in a
// billboard scene). Returns the maps' texture coordinate at fragment `frag`: [0, 1]^2 on the maps.
vec2 map_uv(vec2 frag, vec4 rect) {
  return vec2((frag.x - rect.x) / rect.z, (frag.y - rect.y) / rect.w);
}

bool on_map(vec2 uv) {
  return uv.x >= 0.0 && uv.x <= 1.0 && uv.y >= 0.0 && uv.y <= 1.0;
}

// A card-local normal in scene space: (ex, ey, en) is the card's frame (en its plane normal,
// ex and ey unit and in its plane, ex over the image's x; Billboard::frame). A simple layer's
// frame is the identity.
vec3 card_to_scene(vec3 n, vec3 ex, vec3 ey, vec3 en) {
  return n.x * ex + n.y * ey + n.z * en;
}

// The stretch (t_in, t_out) of the ray o + t d, t >= 0, inside the box [lo, hi] (slabs; a
// component of d under 1e-9 counts as parallel to its slab); empty where t_in > t_out. The cast
// march and a mirror's march through the cube start and stop where a ray crosses a layer's box.
vec2 ray_box(vec3 o, vec3 d, vec3 lo, vec3 hi) {
  real t_in = 0.0;
  real t_out = 1.0e30;
  for (int a = 0; a < 3; ++a) {
    if (abs(d[a]) < 1.0e-9) {
      if (o[a] < lo[a] || o[a] > hi[a]) t_out = -1.0;
    } else {
      real t0 = (lo[a] - o[a]) / d[a];
      real t1 = (hi[a] - o[a]) / d[a];
      t_in = max(t_in, min(t0, t1));
      t_out = min(t_out, max(t0, t1));
    }
  }
  return vec2(t_in, t_out);
}

// The depth over a card's plane at scene point p (SPEC §2): d = c.z - (n.x (p.x - c.x) + n.y (p.y - c.y)) / n.z,
// for the card's centre c and unit normal n (n.z >= 0.05). A backdrop is the plane z = 0.
real card_depth(vec2 p, vec3 c, vec3 n) {
  return c.z - (n.x * (p.x - c.x) + n.y * (p.y - c.y)) / n.z;
}

// The depth of a layer's front surface at a pixel of a billboard scene: its plane's depth there,
// raised by an absolute displacement Z (disp 2: s1 (Z + 1), the baked front above the back of
// the cube's Z = -1); other layers are their plane. Its back lies s2 T deeper.
real layer_front(real plane_depth, real z, int disp, real s1) {
  return plane_depth + ((disp == 2) ? s1 * (z + 1.0) : 0.0);
}

// The point a light's direction and falloff are measured from (SPEC §3, diffuse): the seed's
// (x, y, 0) for a painted layer (`at_surface` 0), or the layer's front surface (x, y, front) —
// its plane's depth raised by an absolute displacement — when its heights are true depths
// (`at_surface` 1: an absolute displacement with s1 > 0, or any layer of a billboard scene).
vec3 diffuse_point_position(vec2 xy, int at_surface, vec3 centre, vec3 normal, real z, int disp, real s1) {
  if (at_surface == 0) {
    return vec3(xy, 0.0);
  }
  return vec3(xy, layer_front(card_depth(xy, centre, normal), z, disp, s1));
}

// The back of a layer's shell at a pixel of its domain: its front less s2 T (T the decoded
// thickness, geo.z; none outside the domain). The volume between back and front is what casts
// shadows onto other layers and what a mirror's reflected ray meets.
real layer_back(real front, real thickness, real s2) {
  return front - s2 * max(thickness, 0.0);
}

// decode_sample's aux with the normal turned from card-local into scene space, for shading.
// The slopes in geo stay card-local: a card's own shadow march runs over its heights above the
// card's plane, so that the plane casts no shadow on itself (outside the domain nothing changes).
void decoded_on_card(INOUT(vec4) aux, vec3 ex, vec3 ey, vec3 en) {
  if (aux.x <= 0.0) {
    return;
  }
  vec3 n = card_to_scene(vec3(aux.z, aux.w, aux.y), ex, ey, en);
  aux = vec4(aux.x, n.z, n.x, n.y);
}

// Pixel-centre position (u + 0.5, v + 0.5) of a W x H image -> scene (x, y): x right, y up,
// the longer side of length 1.
vec2 pixel_to_scene(vec2 pixel_centre, vec2 size) {
  real s = max(size.x, size.y);
  return vec2(pixel_centre.x / s, (size.y - pixel_centre.y) / s);
}
