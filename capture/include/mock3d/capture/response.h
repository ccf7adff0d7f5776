#pragma once
// Camera responses: how a photo's encoded values relate to the light that reached the sensor
// (docs/capture.md). Photos are sRGB-encoded unless said otherwise; every capture method works
// on linear values.
#include <string>
#include <vector>

namespace mock3d::capture {

struct Response {
  enum class Kind { SRGB, Linear, Gamma, Curve };
  Kind kind = Kind::SRGB;
  double gamma = 2.2;  ///< Gamma: linear = encoded^gamma
  /// Curve: linear values at encoded = i / (n - 1), i = 0 .. n - 1, increasing, from 0 to 1
  /// (a monotone piecewise-linear curve, e.g. fitted from a sphere photo).
  std::vector<double> curve;

  /// Encoded value in [0, 1] -> linear value in [0, 1] (clamped outside).
  double to_linear(double encoded) const;
  /// The inverse.
  double to_encoded(double linear) const;
  /// "srgb", "linear", "gamma=2.2", or "curve" with its points.
  std::string describe() const;
};

/// "srgb" | "linear" | "gamma=G" (G in [0.2, 5]); an Error naming `where` otherwise.
Response parse_response(const std::string& text, const std::string& where = "--response");

}  // namespace mock3d::capture
