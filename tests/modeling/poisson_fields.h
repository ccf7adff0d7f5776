#pragma once
// Known height fields and domains for the Poisson and curl tests: each height F(x, y) (scene
// units, y up) with its exact gradient, sampled at pixel centres into the field G = grad F that
// the solvers take.
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "mock3d/core/image.h"

namespace mock3d::test {

struct HeightField {
  std::string name;
  std::function<double(double, double)> f;                    ///< F(x, y)
  std::function<void(double, double, double&, double&)> grad;  ///< (dF/dx, dF/dy)
};

/// A cap of a sphere of radius 0.9 centred over (0.5, 0.5): slopes up to ~1.3 in the corners.
inline HeightField sphere_cap() {
  return {"sphere cap",
          [](double x, double y) { return std::sqrt(0.81 - (x - 0.5) * (x - 0.5) - (y - 0.5) * (y - 0.5)); },
          [](double x, double y, double& gx, double& gy) {
            const double z = std::sqrt(0.81 - (x - 0.5) * (x - 0.5) - (y - 0.5) * (y - 0.5));
            gx = -(x - 0.5) / z;
            gy = -(y - 0.5) / z;
          }};
}

/// Two Gaussian bumps of different widths.
inline HeightField gaussian_bumps() {
  auto bump = [](double x, double y, double cx, double cy, double a, double s2, double* gx, double* gy) {
    const double e = a * std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / s2);
    if (gx) *gx += -2.0 * (x - cx) / s2 * e;
    if (gy) *gy += -2.0 * (y - cy) / s2 * e;
    return e;
  };
  return {"gaussian bumps",
          [bump](double x, double y) {
            return bump(x, y, 0.3, 0.6, 0.1, 0.02, nullptr, nullptr) + bump(x, y, 0.7, 0.3, -0.06, 0.03, nullptr, nullptr);
          },
          [bump](double x, double y, double& gx, double& gy) {
            gx = gy = 0;
            bump(x, y, 0.3, 0.6, 0.1, 0.02, &gx, &gy);
            bump(x, y, 0.7, 0.3, -0.06, 0.03, &gx, &gy);
          }};
}

/// A tilted plane: the trapezoid rule is exact, so only the solver's tolerance is left.
inline HeightField ramp() {
  return {"ramp", [](double x, double y) { return 0.3 * x - 0.2 * y; },
          [](double, double, double& gx, double& gy) {
            gx = 0.3;
            gy = -0.2;
          }};
}

/// Scene position (y up) of pixel (u, v)'s centre in a w x h image.
inline void pixel_centre(int u, int v, int w, int h, double& x, double& y) {
  const double s = double(std::max(w, h));
  x = (u + 0.5) / s;
  y = (h - (v + 0.5)) / s;
}

/// G = grad F at every pixel centre (2 channels).
inline Image sample_gradient(const HeightField& hf, int w, int h) {
  Image g(w, h, 2);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double x, y, gx, gy;
      pixel_centre(u, v, w, h, x, y);
      hf.grad(x, y, gx, gy);
      g.at(u, v, 0) = float(gx);
      g.at(u, v, 1) = float(gy);
    }
  return g;
}

/// F at every pixel centre (1 channel).
inline Image sample_height(const HeightField& hf, int w, int h) {
  Image f(w, h, 1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double x, y;
      pixel_centre(u, v, w, h, x, y);
      f.at(u, v) = float(hf.f(x, y));
    }
  return f;
}

/// A disc of radius 0.45 about (0.5, 0.5) with two round holes (off-centre, different sizes),
/// the whole of a w x h image otherwise outside.
inline Image disc_with_holes(int w, int h) {
  Image c(w, h, 1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double x, y;
      pixel_centre(u, v, w, h, x, y);
      const bool in = std::hypot(x - 0.5, y - 0.5) < 0.45 && std::hypot(x - 0.62, y - 0.45) > 0.1 &&
                      std::hypot(x - 0.32, y - 0.35) > 0.06;
      c.at(u, v) = in ? 1.0f : 0.0f;
    }
  return c;
}

/// max |a - b - mean(a - b)| and RMS of the same over D (coverage > 0): equality up to a constant.
inline void diff_up_to_constant(const Image& a, const Image& b, const Image& coverage, double& max_err, double& rms_err) {
  double mean = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixel_count(); ++i)
    if (coverage.pixels[i] > 0) {
      mean += double(a.pixels[i]) - double(b.pixels[i]);
      ++n;
    }
  mean /= double(std::max<std::size_t>(n, 1));
  max_err = rms_err = 0;
  for (std::size_t i = 0; i < a.pixel_count(); ++i)
    if (coverage.pixels[i] > 0) {
      const double d = double(a.pixels[i]) - double(b.pixels[i]) - mean;
      max_err = std::max(max_err, std::fabs(d));
      rms_err += d * d;
    }
  rms_err = std::sqrt(rms_err / double(std::max<std::size_t>(n, 1)));
}

}  // namespace mock3d::test
