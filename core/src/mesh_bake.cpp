#include "mock3d/core/mesh_bake.h"

#include <algorithm>
#include <cmath>

#include "mock3d/core/error.h"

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

unsigned long long estimate_bake_bytes(const BakeOptions& o, unsigned long long mesh_file_bytes) {
  const unsigned long long pixels = (unsigned long long)(o.width) * (unsigned long long)(o.height);
  return pixels * 160ull + mesh_file_bytes * 12ull + (64ull << 20);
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
  m.shape = Image(w, h, 4);
  for (std::size_t p = 0; p < nc.pixel_count(); ++p) {
    const float* sums = &nc.pixels[4 * p];
    const float* td_p = &td.pixels[4 * p];
    float* n = &m.normal.pixels[3 * p];
    float* shape = &m.shape.pixels[4 * p];
    const double count = double(sums[3]);
    n[0] = 0.0f, n[1] = 0.0f, n[2] = 1.0f;
    if (count > 0.0) {
      const double sx = double(sums[0]), sy = double(sums[1]), sz = double(sums[2]);
      const double len = std::sqrt(sx * sx + sy * sy + sz * sz);
      if (len > 1e-12) n[0] = float(sx / len), n[1] = float(sy / len), n[2] = float(sz / len);
      m.coverage.pixels[p] = float(std::min(count / acc.samples, 1.0));
      m.thickness.pixels[p] = float(std::clamp(options.thickness_scale * double(td_p[0]) / count, 0.0, 1.0));
      m.displacement.pixels[p] = float(std::clamp(double(td_p[1]) / count, 0.0, 1.0));
    }
    // The encoding of encode_shape_map (mock3d/core/shape_map.h), written in the same pass.
    const bool inside = m.coverage.pixels[p] > 0.0f;
    shape[0] = inside ? 0.5f * (n[0] + 1.0f) : 0.5f;
    shape[1] = inside ? 0.5f * (n[1] + 1.0f) : 0.5f;
    shape[2] = inside ? m.thickness.pixels[p] : 0.0f;
    shape[3] = m.coverage.pixels[p];
  }
  return m;
}

}  // namespace mock3d
