#include "mock3d/modeling/curl.h"

#include "grid_problem.h"

namespace mock3d::modeling {

Image curl_of_field(const Image& g, const Image& cov) {
  Image out(g.width, g.height, 1);
  bool any = false;
  for (int v = 0; v < cov.height && !any; ++v)
    for (int u = 0; u < cov.width && !any; ++u) any = cov.channels > 0 && cov.at(u, v, 0) > 0.0f;
  if (!any && cov.width == g.width && cov.height == g.height && g.channels >= 2) return out;
  const detail::GridProblem p = detail::make_problem(g, cov, "curl");
  detail::Vec c;
  detail::Buffer<std::uint8_t> valid;
  detail::cell_circulation(p, c, valid);
  const double inv_area = 1.0 / (p.pixel * p.pixel);
  const std::size_t s = std::size_t(p.stride);
  for (int v = 0; v < p.h; ++v)
    for (int u = 0; u < p.w; ++u) {
      const std::size_t i = p.index(u, v);
      if (!p.inside[i]) continue;
      double sum = 0;
      int n = 0;
      for (std::size_t cell : {i, i - 1, i - s, i - s - 1})  // the cells with i as TL, TR, BL, BR corner
        if (valid[cell]) {
          sum += c[cell];
          ++n;
        }
      out.at(u, v) = n ? float(sum / n * inv_area) : 0.0f;
    }
  return out;
}

Image curl_map(const ShapeMap& shape) { return curl_of_field(gradient_field(shape), shape.coverage); }

}  // namespace mock3d::modeling
