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

// Pixel-centre position (u + 0.5, v + 0.5) of a W x H image -> scene (x, y): x right, y up,
// the longer side of length 1.
vec2 pixel_to_scene(vec2 pixel_centre, vec2 size) {
  real s = max(size.x, size.y);
  return vec2(pixel_centre.x / s, (size.y - pixel_centre.y) / s);
}
