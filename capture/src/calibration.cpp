// Sphere calibration (calibration.h): the disc found with OpenCV and fitted with Ceres, then the
// lights, the ambient and the camera response fitted with Ceres to the sphere's known normals.
//
// Conventions:
//  - pixel positions are continuous, the centre of pixel (u, v) at (u + 0.5, v + 0.5), y down;
//  - a sphere pixel at (x, y) has the normal n = ((x - cx) / r, -(y - cy) / r, sqrt(1 - ...)) in
//    scene axes (x right, y up, z toward the viewer);
//  - the image model of one observation (a channel of a pixel) is
//        encoded = f(ambient + I_k * max(0, n . l_k)),
//    f the inverse of the response (linear -> encoded), l_k unit, I_k and the ambient linear values
//    of a white surface; the ambient is shared by every light.
//  - the fitted response is a Response::Curve of kCurveSegments + 1 points at uniform encoded
//    values, pinned at 0 and 1, increasing by construction: the increments are exp(p_j) / sum exp(p),
//    p_0 held at 0. From a sphere alone the response is known only up to an affine change of the
//    linear axis (x -> a x + b, absorbed by the intensities and the ambient; (f^-1(e) - ambient) / I,
//    what a capture uses, does not change). A prior (CurvePrior) keeps the curve's deviation from
//    the starting response smooth, which ties that gauge to the pins; the data decide the shape
//    wherever the sphere has values.
#include "mock3d/capture/calibration.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <glm/geometric.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "mock3d/core/error.h"

namespace mock3d::capture {
namespace {

using glm::dvec3;
using Clock = std::chrono::steady_clock;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;

// Sphere finding.
constexpr double kMaxEdgeRms = 1.5;  ///< px: rounder than this, or not a sphere
constexpr double kMinVisibleFraction = 1.0 / 3.0;
constexpr double kMaxOutside = 2.0;  ///< px the fitted circle may reach beyond the frame (touching it is fine)
constexpr double kEdgeBand = 1.5;          ///< px each side of the first circle searched for sub-pixel edges

// Calibration.
constexpr double kRimMargin = 2.0;            ///< px left out next to the outline
constexpr double kSaturated = 254.5 / 255.0;  ///< 255 in 8 bits
constexpr double kMaxSaturatedFraction = 0.05;
constexpr double kMinMean = 5.0 / 255.0;
constexpr double kSampleLow = 2.0 / 255.0;     ///< samples this dark (clipped black) are left out
constexpr double kSampleHigh = 253.0 / 255.0;  ///< ... and this bright (clipped white)
constexpr double kMinLightAngle = 10.0;        ///< degrees
constexpr int kMaxSamplesPerView = 6000;       ///< a regular grid of the sphere's pixels, per channel/photo
constexpr double kHuberScale = 3.0 / 255.0;    ///< encoded units
constexpr int kCurveSegments = 16;
constexpr int kCurvePoints = kCurveSegments + 1;
constexpr double kSmoothWeight = 10.0;  ///< of the curve's deviation from the start: second differences
constexpr double kSmallWeight = 0.01;   ///< ... and its size

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string fixed(double x, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  return buf;
}

int thread_count() {
  return int(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
}

// ---------------------------------------------------------------------------------------------
// The sphere's disc.

struct Point2 {
  double x = 0, y = 0;
};

struct Circle {
  double cx = 0, cy = 0, r = 0;
};

/// The largest 8-connected component of a 0/1 mask, as a CV_8U 0/255 image.
cv::Mat largest_component(const Image& mask) {
  cv::Mat m(mask.height, mask.width, CV_8U);
  for (int v = 0; v < mask.height; ++v)
    for (int u = 0; u < mask.width; ++u) m.at<unsigned char>(v, u) = mask.at(u, v) > 0.5f ? 255 : 0;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(m, labels, stats, centroids, 8, CV_32S);
  int best = 0;
  for (int i = 1; i < n; ++i)
    if (best == 0 || stats.at<int>(i, cv::CC_STAT_AREA) > stats.at<int>(best, cv::CC_STAT_AREA)) best = i;
  cv::Mat out = labels == best;
  if (best == 0) out.setTo(0);
  return out;
}

/// Centres of the outer contour's pixels, those on the image border left out.
std::vector<Point2> outline_points(const cv::Mat& component) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(component.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  std::size_t best = 0;
  for (std::size_t i = 1; i < contours.size(); ++i)
    if (contours[i].size() > contours[best].size()) best = i;
  std::vector<Point2> out;
  if (contours.empty()) return out;
  for (const cv::Point& p : contours[best])
    if (p.x > 0 && p.y > 0 && p.x < component.cols - 1 && p.y < component.rows - 1)
      out.push_back({p.x + 0.5, p.y + 0.5});
  return out;
}

/// Kasa's algebraic fit: least squares of x^2 + y^2 + D x + E y + F over the points (centred).
Circle kasa_fit(const std::vector<Point2>& pts) {
  double mx = 0, my = 0;
  for (const Point2& p : pts) mx += p.x, my += p.y;
  mx /= double(pts.size());
  my /= double(pts.size());
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const Point2& p : pts) {
    const Eigen::Vector3d row(p.x - mx, p.y - my, 1.0);
    const double z = (p.x - mx) * (p.x - mx) + (p.y - my) * (p.y - my);
    A += row * row.transpose();
    b -= row * z;
  }
  const Eigen::Vector3d s = A.ldlt().solve(b);
  Circle c;
  c.cx = mx - 0.5 * s[0];
  c.cy = my - 0.5 * s[1];
  c.r = std::sqrt(std::max(0.0, 0.25 * (s[0] * s[0] + s[1] * s[1]) - s[2]));
  return c;
}

struct CircleDistance {
  Point2 p;
  template <typename T>
  bool operator()(const T* c, T* residual) const {
    using std::sqrt;
    const T dx = T(p.x) - c[0], dy = T(p.y) - c[1];
    residual[0] = sqrt(dx * dx + dy * dy + T(1e-12)) - c[2];
    return true;
  }
};

/// Geometric least squares of the points' distances to the circle (Huber, 1 px), from `start`.
Circle geometric_fit(const std::vector<Point2>& pts, Circle start) {
  double c[3] = {start.cx, start.cy, start.r};
  ceres::Problem problem;
  for (const Point2& p : pts)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CircleDistance, 1, 3>(new CircleDistance{p}),
                             new ceres::HuberLoss(1.0), c);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 50;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return {c[0], c[1], std::fabs(c[2])};
}

double rms_distance(const std::vector<Point2>& pts, const Circle& c) {
  double s = 0;
  for (const Point2& p : pts) {
    const double d = std::hypot(p.x - c.cx, p.y - c.cy) - c.r;
    s += d * d;
  }
  return pts.empty() ? 0.0 : std::sqrt(s / double(pts.size()));
}

/// The share of the circle's sectors that hold at least one of the points: 180 two-degree
/// sectors, fewer on a small circle so that each spans at least 2 px of outline.
double visible_fraction(const std::vector<Point2>& pts, const Circle& c) {
  const std::size_t sectors = std::size_t(std::clamp(int(kPi * c.r), 8, 180));
  std::vector<bool> seen(sectors, false);
  for (const Point2& p : pts) {
    const double a = std::atan2(p.y - c.cy, p.x - c.cx) + kPi;  // [0, 2 pi]
    seen[std::min(std::size_t(a / (2 * kPi) * double(sectors)), sectors - 1)] = true;
  }
  return double(std::count(seen.begin(), seen.end(), true)) / double(sectors);
}

double srgb_decode(double e) {
  return e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
}

std::array<double, 3> linear_rgb_at(const Image& photo, double x, double y) {
  std::array<double, 3> c{};
  for (int k = 0; k < 3; ++k) c[std::size_t(k)] = srgb_decode(double(photo.bilinear(float(x), float(y), k)));
  return c;
}

/// Where a straight edge with outward normal (nx, ny) lies from a pixel's centre, along the
/// normal, when it covers `alpha` of the pixel (the exact inverse of a half-plane's coverage of
/// the unit square: quadratic in the corners, linear in between).
double edge_offset(double alpha, double nx, double ny) {
  const double a = std::max(std::fabs(nx), std::fabs(ny)), b = std::min(std::fabs(nx), std::fabs(ny));
  const double corner = b / (2 * a);  // coverage where the corner piece ends
  if (b < 1e-9 || (alpha >= corner && alpha <= 1 - corner)) return a * alpha - 0.5 * a;
  if (alpha < corner) return std::sqrt(2 * a * b * alpha) - 0.5 * (a + b);
  return 0.5 * (a + b) - std::sqrt(2 * a * b * (1 - alpha));
}

/// Sub-pixel edge points: each pixel near the first circle (and near the object) whose colour
/// lies between the sphere's, 2.5 px inside, and the backdrop's, 2.5 px outside (the key colour
/// past the frame), gives its coverage in linear light (sRGB decoded) and so its edge position.
std::vector<Point2> subpixel_edge_points(const Image& photo, const cv::Mat& near_object,
                                         const std::array<double, 3>& key, const Circle& c) {
  std::array<double, 3> key_linear{};
  for (std::size_t k = 0; k < 3; ++k) key_linear[k] = srgb_decode(key[k]);
  std::vector<Point2> out;
  const int u0 = std::max(1, int(std::floor(c.cx - c.r - kEdgeBand - 1))),
            u1 = std::min(photo.width - 2, int(std::ceil(c.cx + c.r + kEdgeBand + 1)));
  const int v0 = std::max(1, int(std::floor(c.cy - c.r - kEdgeBand - 1))),
            v1 = std::min(photo.height - 2, int(std::ceil(c.cy + c.r + kEdgeBand + 1)));
  auto in_image = [&](double x, double y) {
    return x >= 0.5 && y >= 0.5 && x <= photo.width - 0.5 && y <= photo.height - 0.5;
  };
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      const double x = u + 0.5, y = v + 0.5, dist = std::hypot(x - c.cx, y - c.cy);
      if (std::fabs(dist - c.r) > kEdgeBand || dist < 1e-6 || !near_object.at<unsigned char>(v, u)) continue;
      const double nx = (x - c.cx) / dist, ny = (y - c.cy) / dist;
      const double xi = c.cx + nx * (c.r - 2.5), yi = c.cy + ny * (c.r - 2.5);
      const double xo = c.cx + nx * (c.r + 2.5), yo = c.cy + ny * (c.r + 2.5);
      if (!in_image(xi, yi)) continue;
      const std::array<double, 3> s = linear_rgb_at(photo, xi, yi), p = linear_rgb_at(photo, x, y);
      const std::array<double, 3> bg = in_image(xo, yo) ? linear_rgb_at(photo, xo, yo) : key_linear;
      double num = 0, den = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        num += (p[k] - bg[k]) * (s[k] - bg[k]);
        den += (s[k] - bg[k]) * (s[k] - bg[k]);
      }
      if (den < 0.05 * 0.05) continue;  // sphere and backdrop too alike here to tell coverage
      const double alpha = num / den;
      if (alpha < 0.03 || alpha > 0.97) continue;
      const double t = edge_offset(alpha, nx, ny);
      out.push_back({x + t * nx, y + t * ny});
    }
  return out;
}

std::string circle_text(const Circle& c) {
  return "centre " + fixed(c.cx, 1) + "," + fixed(c.cy, 1) + ", radius " + fixed(c.r, 1) + " px";
}

// ---------------------------------------------------------------------------------------------
// Observations of the sphere.

struct Sample {
  dvec3 n;
  double e = 0;  ///< encoded observation
};

struct View {
  int light = 0;
  std::vector<Sample> samples;
};

dvec3 sphere_normal(const SphereDisc& d, double x, double y) {
  const double nx = (x - d.cx) / d.r, ny = -(y - d.cy) / d.r;
  return {nx, ny, std::sqrt(std::max(0.0, 1.0 - nx * nx - ny * ny))};
}

/// Encoded observations of the sphere's pixels away from its rim: all of them (for the exposure
/// checks) and, into `view` where given, the regular grid the fit uses; `value(u, v)` reads one.
template <typename Value>
void sphere_values(const Image& photo, const SphereDisc& d, Value value, std::vector<double>& all, View* view) {
  const double inner = d.r - kRimMargin;
  const int u0 = std::max(0, int(std::floor(d.cx - inner))),
            u1 = std::min(photo.width - 1, int(std::ceil(d.cx + inner)));
  const int v0 = std::max(0, int(std::floor(d.cy - inner))),
            v1 = std::min(photo.height - 1, int(std::ceil(d.cy + inner)));
  const double area = kPi * inner * inner;
  const int stride = std::max(1, int(std::ceil(std::sqrt(area / kMaxSamplesPerView))));
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      const double x = u + 0.5, y = v + 0.5;
      if (std::hypot(x - d.cx, y - d.cy) > inner) continue;
      const double e = value(u, v);
      all.push_back(e);
      if (view && u % stride == 0 && v % stride == 0 && e > kSampleLow && e < kSampleHigh)
        view->samples.push_back({sphere_normal(d, x, y), e});
    }
}

/// Refuses a channel more than 5 % saturated or darker than 5 of 255 on average on the sphere.
void check_exposure(const std::vector<double>& values, const std::string& source, const std::string& what,
                    bool check_dark = true) {
  if (values.empty()) fail(source, "no sphere pixels inside the frame");
  double sum = 0;
  std::size_t saturated = 0;
  for (double e : values) {
    sum += e;
    saturated += e >= kSaturated;
  }
  const double share = double(saturated) / double(values.size()), mean = sum / double(values.size());
  if (share > kMaxSaturatedFraction)
    fail(source,
         what + " is " + fixed(100 * share, 1) + " % saturated (255) on the sphere, over 5 %: lower the exposure");
  if (check_dark && mean < kMinMean)
    fail(source, what + " is too dark on the sphere (mean " + fixed(255 * mean, 1) +
                     " of 255, under 5): raise the exposure or the light");
}

// ---------------------------------------------------------------------------------------------
// The model and its fits.

struct Model {
  std::vector<std::array<double, 3>> directions;  ///< unit, scene axes
  std::vector<double> intensities;
  double ambient = 0;
  std::array<double, kCurveSegments> logits{};  ///< the curve's increments exp(p_j) / sum, p_0 = 0
};

template <typename T>
T clamp01(const T& x) {
  if (x < T(0)) return T(0);
  if (x > T(1)) return T(1);
  return x;
}

/// The exact inverse of a piecewise-linear response with `points` linear values at uniform
/// encoded positions: linear `l` (in [0, 1]) -> encoded.
template <typename K, typename T>
T curve_encode(const K* g, int points, const T& l) {
  int j = 0;
  while (j < points - 2 && !(l < g[j + 1])) ++j;
  const K span = g[j + 1] - g[j];
  const T t = span > K(0) ? T((l - g[j]) / span) : T(0);  // a flat piece maps to its left end
  return (T(double(j)) + t) / T(double(points - 1));
}

/// Linear -> encoded for a response of a fixed kind, for Ceres' Jets and doubles.
template <typename T>
T encode_fixed(const Response& r, const T& x) {
  using std::pow;
  const T l = clamp01(x);
  switch (r.kind) {
    case Response::Kind::SRGB:
      return l <= T(0.0031308) ? T(12.92) * l : T(1.055) * pow(l, 1.0 / 2.4) - T(0.055);
    case Response::Kind::Linear:
      return l;
    case Response::Kind::Gamma:
      return l < T(1e-12) ? T(0) : pow(l, 1.0 / r.gamma);
    case Response::Kind::Curve:
      return r.curve.size() < 2 ? l : curve_encode(r.curve.data(), int(r.curve.size()), l);
  }
  return l;
}

template <typename T>
void curve_from_logits(const T* p, T* g) {
  using std::exp;
  g[0] = T(0);
  for (int j = 0; j < kCurveSegments; ++j) g[j + 1] = g[j] + exp(p[j]);
  const T total = g[kCurveSegments];
  for (int j = 1; j < kCurveSegments; ++j) g[j] /= total;
  g[kCurveSegments] = T(1);
}

template <typename T>
T lambert(const dvec3& n, const T* l) {
  const T d = T(n.x) * l[0] + T(n.y) * l[1] + T(n.z) * l[2];
  return d > T(0) ? d : T(0);
}

/// An observation with the response held fixed.
struct FixedResponseCost {
  Sample s;
  const Response* response;
  template <typename T>
  bool operator()(const T* l, const T* intensity, const T* ambient, T* residual) const {
    residual[0] = encode_fixed(*response, ambient[0] + intensity[0] * lambert(s.n, l)) - T(s.e);
    return true;
  }
};

/// An observation with the response a free monotone curve.
struct CurveCost {
  Sample s;
  template <typename T>
  bool operator()(const T* l, const T* intensity, const T* ambient, const T* logits, T* residual) const {
    T g[kCurvePoints];
    curve_from_logits(logits, g);
    residual[0] = curve_encode(g, kCurvePoints, clamp01(ambient[0] + intensity[0] * lambert(s.n, l))) - T(s.e);
    return true;
  }
};

/// The curve's prior: its deviation from the starting response, d = g - g0, kept smooth (second
/// differences at the inner points) and, much more weakly, small. The data fix the curve only up
/// to an affine change of the linear axis; a smooth deviation that must vanish at the pins
/// g(0) = 0 and g(1) = 1 carries the pins into the data range and so fixes that gauge.
struct CurvePrior {
  std::array<double, kCurvePoints> start;
  template <typename T>
  bool operator()(const T* logits, T* residual) const {
    T g[kCurvePoints];
    curve_from_logits(logits, g);
    T d[kCurvePoints];
    for (int k = 0; k < kCurvePoints; ++k) d[k] = g[k] - T(start[std::size_t(k)]);
    for (int k = 1; k < kCurveSegments; ++k)
      residual[k - 1] = T(kSmoothWeight) * (d[k - 1] - T(2.0) * d[k] + d[k + 1]) + T(kSmallWeight) * d[k];
    return true;
  }
};

/// A first guess of one light from linearised values: the least-squares Lambert fit
/// y = a + b . n over the lit pixels (first the brightest 40 %, then those with n . b > 0.1 |b|).
void lambert_guess(const View& view, const Response& response, std::array<double, 3>& direction, double& intensity,
                   double& ambient) {
  std::vector<double> y(view.samples.size());
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = response.to_linear(view.samples[i].e);
  std::vector<double> sorted = y;
  std::sort(sorted.begin(), sorted.end());
  const double threshold = sorted.empty() ? 0.0 : sorted[std::size_t(0.6 * double(sorted.size() - 1))];
  Eigen::Vector4d x(0, 0, 1, 0);
  for (int pass = 0; pass < 3; ++pass) {
    Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
    Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
    const Eigen::Vector3d b = x.head<3>();
    for (std::size_t i = 0; i < y.size(); ++i) {
      const dvec3& n = view.samples[i].n;
      const bool lit = pass == 0 ? y[i] >= threshold : Eigen::Vector3d(n.x, n.y, n.z).dot(b) > 0.1 * b.norm();
      if (!lit) continue;
      const Eigen::Vector4d row(n.x, n.y, n.z, 1.0);
      A += row * row.transpose();
      rhs += row * y[i];
    }
    if (A(3, 3) < 8) break;  // too few lit samples to refine
    x = A.ldlt().solve(rhs);
  }
  const double len = x.head<3>().norm();
  if (len > 1e-9) {
    direction = {x[0] / len, x[1] / len, x[2] / len};
    intensity = len;
  } else {
    direction = {0, 0, 1};
    intensity = 0.5;
  }
  ambient = std::max(0.0, x[3]);
}

ceres::Solver::Options solver_options() {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = 100;
  o.function_tolerance = 1e-10;
  o.gradient_tolerance = 1e-12;
  o.parameter_tolerance = 1e-8;
  o.num_threads = thread_count();
  o.logging_type = ceres::SILENT;
  return o;
}

/// Unit directions on the sphere's manifold; intensities and the ambient unbounded (the data keep
/// them positive, and bounds would turn each step into a slow projected line search).
void add_light_blocks(ceres::Problem& problem, Model& m) {
  for (std::size_t k = 0; k < m.directions.size(); ++k) {
    problem.AddParameterBlock(m.directions[k].data(), 3, new ceres::SphereManifold<3>());
    problem.AddParameterBlock(&m.intensities[k], 1);
  }
  problem.AddParameterBlock(&m.ambient, 1);
}

/// Lights and ambient with the response held at `response`.
void fit_fixed_response(const std::vector<View>& views, const Response& response, Model& m) {
  ceres::Problem problem;
  add_light_blocks(problem, m);
  for (const View& view : views) {
    const std::size_t k = std::size_t(view.light);
    for (const Sample& s : view.samples)
      problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<FixedResponseCost, 1, 3, 1, 1>(new FixedResponseCost{s, &response}),
          new ceres::HuberLoss(kHuberScale), m.directions[k].data(), &m.intensities[k], &m.ambient);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(), &problem, &summary);
}

std::array<double, kCurvePoints> sampled(const Response& r) {
  std::array<double, kCurvePoints> g{};
  for (int k = 0; k < kCurvePoints; ++k) g[std::size_t(k)] = r.to_linear(double(k) / kCurveSegments);
  g[0] = 0;
  g[kCurveSegments] = 1;
  return g;
}

/// Logits whose curve is `g` (increments floored so every one stays positive).
std::array<double, kCurveSegments> logits_of(const std::array<double, kCurvePoints>& g) {
  std::array<double, kCurveSegments> p{};
  const double first = std::max(g[1] - g[0], 1e-9);
  for (std::size_t j = 0; j < p.size(); ++j) p[j] = std::log(std::max(g[j + 1] - g[j], 1e-9) / first);
  return p;
}

/// Lights, ambient and the response curve together, from the current model.
void fit_with_curve(const std::vector<View>& views, const Response& start, Model& m) {
  const std::array<double, kCurvePoints> g0 = sampled(start);
  m.logits = logits_of(g0);
  ceres::Problem problem;
  add_light_blocks(problem, m);
  problem.AddParameterBlock(m.logits.data(), kCurveSegments, new ceres::SubsetManifold(kCurveSegments, {0}));
  for (const View& view : views) {
    const std::size_t k = std::size_t(view.light);
    for (const Sample& s : view.samples)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<CurveCost, 1, 3, 1, 1, kCurveSegments>(new CurveCost{s}),
                               new ceres::HuberLoss(kHuberScale), m.directions[k].data(), &m.intensities[k], &m.ambient,
                               m.logits.data());
  }
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<CurvePrior, kCurveSegments - 1, kCurveSegments>(new CurvePrior{g0}), nullptr,
      m.logits.data());
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(), &problem, &summary);
}

Response curve_response(const Model& m) {
  double g[kCurvePoints];
  curve_from_logits(m.logits.data(), g);
  Response r;
  r.kind = Response::Kind::Curve;
  r.curve.assign(g, g + kCurvePoints);
  return r;
}

double rms_residual(const std::vector<View>& views, const Model& m, const Response& response, int& samples) {
  double sum = 0;
  samples = 0;
  for (const View& view : views) {
    const std::size_t k = std::size_t(view.light);
    for (const Sample& s : view.samples) {
      const double x = m.ambient + m.intensities[k] * lambert(s.n, m.directions[k].data());
      const double r = response.to_encoded(x) - s.e;
      sum += r * r;
      ++samples;
    }
  }
  return samples ? std::sqrt(sum / samples) : 0.0;
}

double angle_degrees(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  return std::acos(std::clamp(d, -1.0, 1.0)) / kDegree;
}

/// The largest angle (degrees) by which some light leaves the best plane through the viewing
/// axis (normal (cos t, sin t, 0)): under 10 degrees every light is nearly in one such plane.
double spread_from_viewer_planes(const std::vector<std::array<double, 3>>& dirs) {
  double best = 90.0;
  for (int step = 0; step < 3600; ++step) {
    const double t = step * kPi / 3600.0, c = std::cos(t), s = std::sin(t);
    double worst = 0.0;
    for (const auto& l : dirs)
      worst = std::max(worst, std::asin(std::min(1.0, std::fabs(c * l[0] + s * l[1]))) / kDegree);
    best = std::min(best, worst);
  }
  return best;
}

/// The initial guess, the fit with the given response, then (when asked) with a free curve.
Calibration fit_calibration(const std::vector<View>& views, int lights, const CalibrationOptions& options,
                            const std::string& source, bool two_lights, Clock::time_point t0) {
  Model m;
  m.directions.resize(std::size_t(lights));
  m.intensities.resize(std::size_t(lights));
  double ambient_sum = 0;
  for (const View& view : views) {
    double a = 0;
    lambert_guess(view, options.response, m.directions[std::size_t(view.light)], m.intensities[std::size_t(view.light)],
                  a);
    ambient_sum += a;
  }
  m.ambient = ambient_sum / double(views.size());
  fit_fixed_response(views, options.response, m);
  if (two_lights) {
    const double angle = angle_degrees(m.directions[0], m.directions[1]);
    if (angle < kMinLightAngle)
      fail(source, "lights nearly collinear: the red and green lights are only " + fixed(angle, 1) +
                       " degrees apart (under 10), so their channels cannot tell normals apart; move them apart");
  } else {
    const double spread = spread_from_viewer_planes(m.directions);
    if (spread < kMinLightAngle)
      fail(source, "lights nearly collinear: all " + std::to_string(lights) + " lie within " + fixed(spread, 1) +
                       " degrees of one plane through the viewer (under 10), so the normals cannot be told apart; "
                       "spread the lights (e.g. left, right, top, bottom)");
  }
  Calibration cal;
  cal.response = options.response;
  if (options.fit_response) {
    fit_with_curve(views, options.response, m);
    cal.response = curve_response(m);
  }
  for (std::size_t k = 0; k < m.directions.size(); ++k)
    cal.lights.push_back(
        {glm::normalize(dvec3(m.directions[k][0], m.directions[k][1], m.directions[k][2])), m.intensities[k]});
  cal.ambient = m.ambient;
  cal.rms_residual = rms_residual(views, m, cal.response, cal.samples);
  cal.ms = ms_since(t0);
  return cal;
}

double luma(const Image& photo, int u, int v) {
  return 0.2126 * double(photo.at(u, v, 0)) + 0.7152 * double(photo.at(u, v, 1)) + 0.0722 * double(photo.at(u, v, 2));
}

std::string size_text(const Image& im) {
  return std::to_string(im.width) + "x" + std::to_string(im.height);
}

std::string json_number(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", std::isfinite(x) ? x : 0.0);
  return buf;
}

}  // namespace

SphereDisc find_sphere(const Image& photo, const KeyOptions& key, const std::string& source) {
  const Foreground fg = [&] {
    try {
      return find_foreground(photo, key, source);
    } catch (const Error& e) {
      const std::string what = e.what(), prefix = source + ": ";
      fail(source, "no sphere found: " + (what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what));
    }
  }();
  const cv::Mat component = largest_component(fg.mask);
  const std::vector<Point2> outline = outline_points(component);
  if (outline.size() < 8) fail(source, "no sphere found: the object's outline lies on the image border");
  Circle c = geometric_fit(outline, kasa_fit(outline));
  const double outline_rms = rms_distance(outline, c);
  if (outline_rms > kMaxEdgeRms)
    fail(source, "no sphere found: the object is not round (its outline lies " + fixed(outline_rms, 1) +
                     " px RMS from the best circle, over 1.5)");
  const double seen = visible_fraction(outline, c);
  if (seen < kMinVisibleFraction)
    fail(source, "no sphere found: only " + fixed(100 * seen, 0) + " % of its outline is in the frame (needs a third)");
  cv::Mat near_object;
  cv::dilate(component, near_object, cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7}));
  std::vector<Point2> edges = outline;
  double rms = outline_rms;
  for (int pass = 0; pass < 2; ++pass) {  // the second pass with the better normals
    const std::vector<Point2> sub = subpixel_edge_points(photo, near_object, fg.key, c);
    if (sub.size() < outline.size() / 2) break;  // colours too close to the key: keep the pixel outline
    const Circle refined = geometric_fit(sub, c);
    edges = sub;
    c = refined;
    rms = rms_distance(sub, c);
  }
  const double outside =
      std::max({c.r - c.cx, c.cx + c.r - photo.width, c.r - c.cy, c.cy + c.r - photo.height});
  if (outside > kMaxOutside)
    fail(source, "the sphere reaches " + fixed(outside, 1) + " px beyond the frame (" + circle_text(c) +
                     "; at most 2): frame the whole sphere, it may touch the edge");
  SphereDisc d;
  d.cx = c.cx;
  d.cy = c.cy;
  d.r = c.r;
  d.rms_edge = rms;
  d.edge_points = int(edges.size());
  return d;
}

Calibration calibrate_red_green(const Image& sphere_photo, const CalibrationOptions& options,
                                const std::string& source) {
  const Clock::time_point t0 = Clock::now();
  const SphereDisc disc = find_sphere(sphere_photo, options.key, source);
  std::vector<View> views(2);
  const char* names[2] = {"the red channel", "the green channel"};
  for (int c = 0; c < 2; ++c) {
    views[std::size_t(c)].light = c;
    std::vector<double> all;
    sphere_values(
        sphere_photo, disc, [&](int u, int v) { return double(sphere_photo.at(u, v, c)); }, all,
        &views[std::size_t(c)]);
    check_exposure(all, source, names[c]);
  }
  return fit_calibration(views, 2, options, source, true, t0);
}

Calibration calibrate_lights(const std::vector<Image>& sphere_photos, const CalibrationOptions& options,
                             const std::vector<std::string>& sources) {
  const Clock::time_point t0 = Clock::now();
  if (sources.size() != sphere_photos.size())
    fail("calibrate_lights",
         std::to_string(sphere_photos.size()) + " photos but " + std::to_string(sources.size()) + " names");
  if (sphere_photos.size() < 2)
    fail(sources.empty() ? "calibrate_lights" : sources[0],
         "needs sphere photos under at least 2 lights, got " + std::to_string(sphere_photos.size()));
  for (std::size_t k = 1; k < sphere_photos.size(); ++k)
    if (sphere_photos[k].width != sphere_photos[0].width || sphere_photos[k].height != sphere_photos[0].height)
      fail(sources[k], "is " + size_text(sphere_photos[k]) + " but " + sources[0] + " is " +
                           size_text(sphere_photos[0]) + ": the photos must be of one size");
  std::vector<View> views(sphere_photos.size());
  std::string all_sources;
  for (std::size_t k = 0; k < sphere_photos.size(); ++k) {
    const Image& photo = sphere_photos[k];
    const SphereDisc disc = find_sphere(photo, options.key, sources[k]);
    views[k].light = int(k);
    std::vector<double> lumas;
    sphere_values(
        photo, disc, [&](int u, int v) { return luma(photo, u, v); }, lumas, &views[k]);
    const char* names[3] = {"the red channel", "the green channel", "the blue channel"};
    for (int c = 0; c < 3; ++c) {
      std::vector<double> channel;
      sphere_values(
          photo, disc, [&](int u, int v) { return double(photo.at(u, v, c)); }, channel, nullptr);
      check_exposure(channel, sources[k], names[c], false);
    }
    check_exposure(lumas, sources[k], "the photo");
    all_sources += (k ? ", " : "") + sources[k];
  }
  return fit_calibration(views, int(sphere_photos.size()), options, all_sources, false, t0);
}

std::string calibration_json(const Calibration& cal) {
  std::string s = "{\n  \"format\": \"mock3d-calibration/1\",\n  \"lights\": [";
  for (std::size_t k = 0; k < cal.lights.size(); ++k) {
    const FittedLight& l = cal.lights[k];
    s += std::string(k ? "," : "") + "\n    {\"direction\": [" + json_number(l.direction.x) + ", " +
         json_number(l.direction.y) + ", " + json_number(l.direction.z) +
         "], \"intensity\": " + json_number(l.intensity) + "}";
  }
  s += "\n  ],\n  \"response\": {\"kind\": ";
  const Response& r = cal.response;
  switch (r.kind) {
    case Response::Kind::SRGB:
      s += "\"srgb\"}";
      break;
    case Response::Kind::Linear:
      s += "\"linear\"}";
      break;
    case Response::Kind::Gamma:
      s += "\"gamma\", \"gamma\": " + json_number(r.gamma) + "}";
      break;
    case Response::Kind::Curve: {
      s += "\"curve\", \"linear_at_uniform_encoded\": [";
      for (std::size_t i = 0; i < r.curve.size(); ++i) s += (i ? ", " : "") + json_number(r.curve[i]);
      s += "]}";
      break;
    }
  }
  s += ",\n  \"ambient\": " + json_number(cal.ambient) + ",\n  \"rms_residual\": " + json_number(cal.rms_residual) +
       ",\n  \"samples\": " + std::to_string(cal.samples) + ",\n  \"ms\": " + json_number(cal.ms) + "\n}\n";
  return s;
}

}  // namespace mock3d::capture
