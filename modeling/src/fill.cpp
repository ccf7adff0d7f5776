#include "mock3d/modeling/fill.h"

#include <algorithm>

#include "diffusion.h"
#include "mock3d/core/error.h"

namespace mock3d::modeling {

Image harmonic_fill(const Image& values, const Image& known, const Image& domain, double tolerance) {
  if (values.channels < 1 || values.channels > detail::kMaxChannels)
    fail("harmonic_fill", "values need 1 to 4 channels, not " + std::to_string(values.channels));
  if (known.width != values.width || known.height != values.height || domain.width != values.width ||
      domain.height != values.height)
    fail("harmonic_fill", "values, known and domain must have one size");
  const int w = values.width, h = values.height, k = values.channels;
  // The domain's bounding box.
  detail::PixelBox box{w, h, 0, 0};
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if (domain.at(u, v) > 0) {
        box.u0 = std::min(box.u0, u);
        box.v0 = std::min(box.v0, v);
        box.u1 = std::max(box.u1, u + 1);
        box.v1 = std::max(box.v1, v + 1);
      }
  Image out = values;
  if (box.empty()) return out;
  std::vector<std::uint8_t> in(std::size_t(box.width()) * std::size_t(box.height()));
  for (int v = box.v0; v < box.v1; ++v)
    for (int u = box.u0; u < box.u1; ++u)
      in[std::size_t(v - box.v0) * std::size_t(box.width()) + std::size_t(u - box.u0)] = domain.at(u, v) > 0;
  detail::DiffusionBuilder b(box, std::move(in), k);
  double mean[detail::kMaxChannels] = {};
  std::size_t count = 0;
  for (int v = box.v0; v < box.v1; ++v)
    for (int u = box.u0; u < box.u1; ++u) {
      if (!(known.at(u, v) > 0) || !(domain.at(u, v) > 0)) continue;
      double value[detail::kMaxChannels] = {};
      for (int c = 0; c < k; ++c) {
        value[c] = double(values.at(u, v, c));
        mean[c] += value[c];
      }
      b.pin(u, v, value);
      ++count;
    }
  if (count > 0)
    for (int c = 0; c < k; ++c) mean[c] /= double(count);
  b.set_fallback(mean);
  const detail::DiffusionProblem p = b.build(false);
  const detail::DiffusionSolution s = detail::solve_diffusion(p, nullptr, tolerance, 500, 1);
  for (int v = box.v0; v < box.v1; ++v)
    for (int u = box.u0; u < box.u1; ++u) {
      if (!(domain.at(u, v) > 0)) continue;
      const std::size_t i = p.index(u, v);
      for (int c = 0; c < k; ++c) out.at(u, v, c) = float(s.x[std::size_t(c)][i]);
    }
  return out;
}

}  // namespace mock3d::modeling
