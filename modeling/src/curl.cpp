#include "mock3d/modeling/curl.h"

#include <algorithm>

#include "mock3d/core/error.h"

namespace mock3d::modeling {
namespace {

// Derivative of channel c of `f` along u (du = 1) or v (du = 0) at (u, v), per pixel, using
// only samples inside the domain.
double derivative(const Image& f, const Image& cov, int u, int v, int c, bool along_u) {
  const int du = along_u ? 1 : 0, dv = along_u ? 0 : 1;
  const int u0 = u - du, v0 = v - dv, u1 = u + du, v1 = v + dv;
  auto inside = [&](int x, int y) { return x >= 0 && y >= 0 && x < f.width && y < f.height && cov.at(x, y) > 0.0f; };
  const bool has0 = inside(u0, v0), has1 = inside(u1, v1);
  if (has0 && has1) return 0.5 * (double(f.at(u1, v1, c)) - double(f.at(u0, v0, c)));
  if (has1) return double(f.at(u1, v1, c)) - double(f.at(u, v, c));
  if (has0) return double(f.at(u, v, c)) - double(f.at(u0, v0, c));
  return 0.0;
}

}  // namespace

Image curl_of_field(const Image& g, const Image& cov) {
  if (g.channels < 2) fail("curl", "the field needs 2 channels (G_x, G_y)");
  if (cov.width != g.width || cov.height != g.height) fail("curl", "field and coverage differ in size");
  Image out(g.width, g.height, 1);
  const double s = double(std::max(g.width, g.height));  // pixels per scene unit
  for (int v = 0; v < g.height; ++v)
    for (int u = 0; u < g.width; ++u) {
      if (cov.at(u, v) <= 0.0f) continue;
      const double dgy_dx = derivative(g, cov, u, v, 1, true) * s;
      const double dgx_dy = -derivative(g, cov, u, v, 0, false) * s;  // y up, v down
      out.at(u, v) = float(dgy_dx - dgx_dy);
    }
  return out;
}

Image curl_map(const ShapeMap& shape) { return curl_of_field(gradient_field(shape), shape.coverage); }

}  // namespace mock3d::modeling
