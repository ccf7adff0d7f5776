#include "mock3d/core/mesh_bake.h"

#include <algorithm>
#include <cmath>

#include "mock3d/core/error.h"
#include "mock3d/core/shape_map.h"

namespace mock3d {

void check_bake_options(const BakeOptions& o) {
  if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384)
    fail("bake size", std::to_string(o.width) + "x" + std::to_string(o.height) + " is outside 1 to 16384 pixels per side");
  if (o.supersample < 1 || o.supersample > 16)
    fail("bake supersample", std::to_string(o.supersample) + " is outside 1 to 16 (samples per pixel per axis)");
  if (!(o.thickness_scale > 0.0) || !std::isfinite(o.thickness_scale))
    fail("bake thickness scale", "must be a positive number");
  if (!(o.peel_epsilon >= 0.0 && o.peel_epsilon <= 0.01)) fail("bake peel epsilon", "must be in [0, 0.01] scene units");
}

double bake_sample_offset(int i, int K) { return (i + 0.5) / K - 0.5; }

BakedMaps finish_bake(const BakeAccumulation& acc, const BakeOptions& options) {
  const Image& nc = acc.normal_count;
  const Image& td = acc.thickness_depth;
  if (nc.channels != 4 || td.channels != 4 || nc.width != td.width || nc.height != td.height || acc.samples < 1)
    fail("finish_bake", "accumulation images must be 4-channel and of one size, with samples >= 1");
  const int w = nc.width, h = nc.height;
  BakedMaps m;
  m.normal = Image(w, h, 3);
  m.thickness = Image(w, h, 1);
  m.coverage = Image(w, h, 1);
  m.displacement = Image(w, h, 1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const double count = double(nc.at(u, v, 3));
      double n[3] = {0.0, 0.0, 1.0};
      if (count > 0.0) {
        const double sx = double(nc.at(u, v, 0)), sy = double(nc.at(u, v, 1)), sz = double(nc.at(u, v, 2));
        const double len = std::sqrt(sx * sx + sy * sy + sz * sz);
        if (len > 1e-12) n[0] = sx / len, n[1] = sy / len, n[2] = sz / len;
        m.coverage.at(u, v) = float(std::min(count / acc.samples, 1.0));
        m.thickness.at(u, v) = float(std::clamp(options.thickness_scale * double(td.at(u, v, 0)) / count, 0.0, 1.0));
        m.displacement.at(u, v) = float(std::clamp(double(td.at(u, v, 1)) / count, 0.0, 1.0));
      }
      for (int c = 0; c < 3; ++c) m.normal.at(u, v, c) = float(n[c]);
    }
  m.shape = encode_shape_map(m.normal, m.thickness, m.coverage);
  return m;
}

}  // namespace mock3d
