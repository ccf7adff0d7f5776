// Camera responses (response.h). Every kind maps encoded [0, 1] -> linear [0, 1] monotonically,
// fixes 0 and 1, and has an exact inverse; inputs outside [0, 1] are clamped.
#include "mock3d/capture/response.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "mock3d/core/error.h"

namespace mock3d::capture {
namespace {

// IEC 61966-2-1 in double precision (core's colour.h holds the float version of the same curve).
double srgb_decode(double e) {
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}
double srgb_encode(double l) {
  return l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
}

double clamp01(double x) {
  return std::isnan(x) ? 0.0 : std::clamp(x, 0.0, 1.0);
}

/// Curve: linear values at encoded i / (n - 1); linear interpolation between the points.
double curve_decode(const std::vector<double>& c, double e) {
  if (c.size() < 2) return e;
  const double s = e * double(c.size() - 1);
  const std::size_t i = std::min(std::size_t(s), c.size() - 2);
  const double t = s - double(i);
  return c[i] + t * (c[i + 1] - c[i]);
}

/// The exact inverse of curve_decode: the first segment whose range holds `l`, inverted linearly
/// (a flat segment, which the contract excludes, maps to its left end).
double curve_encode(const std::vector<double>& c, double l) {
  if (c.size() < 2) return l;
  const std::size_t n = c.size() - 1;
  if (l <= c.front()) return 0.0;
  if (l >= c.back()) return 1.0;
  const std::size_t i = std::size_t(std::upper_bound(c.begin(), c.end(), l) - c.begin()) - 1;  // c[i] <= l < c[i+1]
  const std::size_t j = std::min(i, n - 1);
  const double span = c[j + 1] - c[j];
  const double t = span > 0 ? (l - c[j]) / span : 0.0;
  return (double(j) + std::clamp(t, 0.0, 1.0)) / double(n);
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string lower_trimmed(const std::string& text) {
  std::string s;
  for (char ch : text)
    if (!std::isspace(static_cast<unsigned char>(ch))) s += char(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

}  // namespace

double Response::to_linear(double encoded) const {
  const double e = clamp01(encoded);
  switch (kind) {
    case Kind::SRGB:
      return srgb_decode(e);
    case Kind::Linear:
      return e;
    case Kind::Gamma:
      return std::pow(e, gamma);
    case Kind::Curve:
      return curve_decode(curve, e);
  }
  return e;
}

double Response::to_encoded(double linear) const {
  const double l = clamp01(linear);
  switch (kind) {
    case Kind::SRGB:
      return srgb_encode(l);
    case Kind::Linear:
      return l;
    case Kind::Gamma:
      return std::pow(l, 1.0 / gamma);
    case Kind::Curve:
      return curve_encode(curve, l);
  }
  return l;
}

std::string Response::describe() const {
  switch (kind) {
    case Kind::SRGB:
      return "srgb";
    case Kind::Linear:
      return "linear";
    case Kind::Gamma:
      return "gamma=" + number(gamma);
    case Kind::Curve: {
      std::string s = "curve(" + std::to_string(curve.size()) + " points:";
      for (std::size_t i = 0; i < curve.size(); ++i) s += (i ? ", " : " ") + number(curve[i]);
      return s + ")";
    }
  }
  return "srgb";
}

Response parse_response(const std::string& text, const std::string& where) {
  const std::string s = lower_trimmed(text);
  Response r;
  if (s == "srgb") return r;
  if (s == "linear") {
    r.kind = Response::Kind::Linear;
    return r;
  }
  if (s.rfind("gamma=", 0) == 0) {
    const char* begin = s.c_str() + 6;
    char* end = nullptr;
    const double g = std::strtod(begin, &end);
    if (end != begin && *end == '\0' && std::isfinite(g) && g >= 0.2 && g <= 5.0) {
      r.kind = Response::Kind::Gamma;
      r.gamma = g;
      return r;
    }
    fail(where, "\"" + text + "\": the gamma must be a number in [0.2, 5] (e.g. gamma=2.2)");
  }
  fail(where, "\"" + text + "\" is not a response (use srgb, linear or gamma=G with G in [0.2, 5])");
}

}  // namespace mock3d::capture
