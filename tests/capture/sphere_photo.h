#pragma once
// Analytic photos of a matte white sphere for capture's tests: a disc of known centre and radius
// (pixels, the centre of pixel (u, v) at (u + 0.5, v + 0.5)), Lambert shading
// ambient + I * max(0, n . l) per channel in linear light, anti-aliased by 16 x 16 supersampling of
// the pixels the outline crosses (mixed with the backdrop in linear light, as a lens does), then
// encoded with a known response, a little Gaussian noise and 8-bit quantisation.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <initializer_list>
#include <random>
#include <string>

#include "mock3d/capture/response.h"
#include "mock3d/core/error.h"
#include "mock3d/core/image.h"

namespace mock3d::test {

struct ChannelLight {
  glm::dvec3 direction{0, 0, 1};  ///< toward the light, scene axes (y up); normalised when used
  double intensity = 0;           ///< linear value of a white surface facing it
};

struct SpherePhoto {
  int width = 200, height = 200;
  double cx = 100, cy = 100, r = 70;
  std::array<ChannelLight, 3> lights{};           ///< the light each of R, G, B sees
  double ambient = 0.03;                          ///< linear, every channel
  std::array<double, 3> backdrop{1.0, 1.0, 0.0};  ///< encoded (the yellow of the seed)
  capture::Response response;                     ///< the camera's (truth)
  double noise = 0.5 / 255.0;                     ///< Gaussian, encoded units, before quantisation
  unsigned seed = 7;
};

inline glm::dvec3 sphere_normal_at(const SpherePhoto& s, double x, double y) {
  const double nx = (x - s.cx) / s.r, ny = -(y - s.cy) / s.r;
  return {nx, ny, std::sqrt(std::max(0.0, 1.0 - nx * nx - ny * ny))};
}

inline double sphere_radiance(const SpherePhoto& s, const glm::dvec3& n, int c) {
  const ChannelLight& l = s.lights[std::size_t(c)];
  if (l.intensity <= 0) return s.ambient;
  return s.ambient + l.intensity * std::max(0.0, glm::dot(n, glm::normalize(l.direction)));
}

/// The photo, sRGB-encoded (Encoding::SRGB), 3 channels.
inline Image render_sphere(const SpherePhoto& s) {
  Image im(s.width, s.height, 3, 0.0f, Encoding::SRGB);
  std::mt19937 rng(s.seed);
  std::normal_distribution<double> noise(0.0, s.noise);
  std::array<double, 3> back{};
  for (std::size_t c = 0; c < 3; ++c) back[c] = s.response.to_linear(s.backdrop[c]);
  const int ss = 16;
  for (int v = 0; v < s.height; ++v)
    for (int u = 0; u < s.width; ++u) {
      const double x = u + 0.5, y = v + 0.5, d = std::hypot(x - s.cx, y - s.cy);
      std::array<double, 3> lin{};
      if (d < s.r - 1.0) {
        for (int c = 0; c < 3; ++c) lin[std::size_t(c)] = sphere_radiance(s, sphere_normal_at(s, x, y), c);
      } else if (d > s.r + 1.0) {
        lin = back;
      } else {
        for (int j = 0; j < ss; ++j)
          for (int i = 0; i < ss; ++i) {
            const double xs = u + (i + 0.5) / ss, ys = v + (j + 0.5) / ss;
            const bool in = std::hypot(xs - s.cx, ys - s.cy) < s.r;
            for (int c = 0; c < 3; ++c)
              lin[std::size_t(c)] += in ? sphere_radiance(s, sphere_normal_at(s, xs, ys), c) : back[std::size_t(c)];
          }
        for (double& l : lin) l /= ss * ss;
      }
      for (int c = 0; c < 3; ++c) {
        const double e = s.response.to_encoded(std::min(1.0, lin[std::size_t(c)])) + noise(rng);
        im.at(u, v, c) = float(std::round(std::clamp(e, 0.0, 1.0) * 255.0) / 255.0);
      }
    }
  return im;
}

/// Runs `f`, expects a mock3d::Error of one line holding every part; returns its message.
template <typename F>
std::string expect_one_line_error(F&& f, std::initializer_list<std::string> parts) {
  std::string message;
  try {
    f();
    ADD_FAILURE() << "expected a mock3d::Error, nothing was thrown";
    return {};
  } catch (const Error& e) {
    message = e.what();
  }
  EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
  for (const std::string& p : parts)
    EXPECT_NE(message.find(p), std::string::npos) << "\"" << p << "\" missing in: " << message;
  return message;
}

}  // namespace mock3d::test
