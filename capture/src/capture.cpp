// Photographs to shape maps (capture.h): red/green, calibrated or not, and photometric stereo.
#include "mock3d/capture/capture.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include <glm/glm.hpp>
#include <opencv2/imgproc.hpp>

#include "mock3d/core/error.h"
#include "mock3d/core/image_io.h"
#include "mock3d/modeling/fill.h"

namespace mock3d::capture {

namespace {

using glm::dvec3;
using Clock = std::chrono::steady_clock;

/// n . l of a white surface below this reads as facing away from the light: ambient light and
/// inter-reflection light such a pixel a few percent of a lit one.
constexpr double kDark = 0.05;
/// Several lights: a sample below this fraction of the pixel's brightest is in shadow (lit by the
/// others' bounce light, not its own).
constexpr double kShadowOfBrightest = 0.1;
constexpr double kSaturated = 254.0 / 255.0;

/// A response's to_linear tabulated at 4096 steps and interpolated (the curve is smooth: off by
/// under 1e-7), for the millions of samples of a photo set (pow per sample is most of the time).
class LinearTable {
 public:
  explicit LinearTable(const Response& r) : t_(kSteps + 1) {
    for (int i = 0; i <= kSteps; ++i) t_[std::size_t(i)] = r.to_linear(double(i) / kSteps);
  }
  /// The table of an arbitrary function of [0, 1].
  template <class F>
  static LinearTable of(F&& f) {
    LinearTable t;
    for (int i = 0; i <= kSteps; ++i) t.t_[std::size_t(i)] = f(double(i) / kSteps);
    return t;
  }
  double operator()(double e) const {
    const double x = std::clamp(e, 0.0, 1.0) * kSteps;
    const int i = std::min(int(x), kSteps - 1);
    const double f = x - i;
    return (1 - f) * t_[std::size_t(i)] + f * t_[std::size_t(i) + 1];
  }

 private:
  LinearTable() : t_(kSteps + 1) {}
  static constexpr int kSteps = 4096;
  std::vector<double> t_;
};

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

bool inside(const Image& mask, int u, int v) { return mask.at(u, v) > 0.5f; }

/// Distance (pixels) from each object pixel's centre to the nearest background pixel's centre.
Image distance_inside(const Image& mask) {
  cv::Mat m(mask.height + 2, mask.width + 2, CV_8U, cv::Scalar(0)), d;
  for (int v = 0; v < mask.height; ++v)
    for (int u = 0; u < mask.width; ++u) m.at<std::uint8_t>(v + 1, u + 1) = inside(mask, u, v) ? 1 : 0;
  cv::distanceTransform(m, d, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  Image out(mask.width, mask.height, 1);
  for (int v = 0; v < mask.height; ++v)
    for (int u = 0; u < mask.width; ++u) out.at(u, v) = d.at<float>(v + 1, u + 1);
  return out;
}

/// The silhouette's outward normal in scene axes (n_z = 0) at an object pixel: minus the gradient
/// of the distance to the background, central differences.
dvec3 rim_normal(const Image& dist, int u, int v) {
  auto at = [&](int x, int y) {
    x = std::clamp(x, 0, dist.width - 1);
    y = std::clamp(y, 0, dist.height - 1);
    return double(dist.at(x, y));
  };
  const double gx = at(u + 1, v) - at(u - 1, v), gy = at(u, v + 1) - at(u, v - 1);  // pixel axes, y down
  const double l = std::sqrt(gx * gx + gy * gy);
  if (l < 1e-9) return {0, 0, 1};
  return {-gx / l, gy / l, 0.0};  // outward = -grad; scene y is up
}

Image thickness_map(const Image& mask, const ThicknessSpec& t, const std::string& source) {
  Image out(mask.width, mask.height, 1);
  if (t.kind == ThicknessSpec::Kind::Constant) {
    for (std::size_t i = 0; i < out.pixels.size(); ++i) out.pixels[i] = mask.pixels[i] > 0.5f ? float(t.value) : 0.0f;
    return out;
  }
  if (t.kind == ThicknessSpec::Kind::Inflate) {
    const Image d = distance_inside(mask);
    float r = 0;
    for (float x : d.pixels) r = std::max(r, x);
    const double R = std::max(double(r) - 0.5, 0.5);
    for (std::size_t i = 0; i < out.pixels.size(); ++i) {
      if (!(mask.pixels[i] > 0.5f)) continue;
      const double x = std::clamp(double(d.pixels[i]) - 0.5, 0.0, R);
      out.pixels[i] = float(t.value * std::sqrt(x * (2 * R - x)) / R);
    }
    return out;
  }
  ReadOptions ro;
  ro.role = ImageRole::Data;
  const Image img = read_image(t.image, ro);
  if (img.width != mask.width || img.height != mask.height)
    fail(t.image, "the thickness map is " + std::to_string(img.width) + "x" + std::to_string(img.height) + " but " +
                      source + " is " + std::to_string(mask.width) + "x" + std::to_string(mask.height));
  for (int v = 0; v < mask.height; ++v)
    for (int u = 0; u < mask.width; ++u)
      out.at(u, v) = inside(mask, u, v) ? std::clamp(img.at(u, v, 0), 0.0f, 1.0f) : 0.0f;
  return out;
}

Capture finish(const Image& normal, const Image& mask, const ThicknessSpec& t, const std::string& source) {
  Capture c;
  c.normal = normal;
  c.mask = mask;
  const Image thick = thickness_map(mask, t, source);
  c.shape = Image(mask.width, mask.height, 4);
  for (int v = 0; v < mask.height; ++v)
    for (int u = 0; u < mask.width; ++u) {
      const bool in = inside(mask, u, v);
      c.shape.at(u, v, 0) = in ? float(0.5 * (double(normal.at(u, v, 0)) + 1.0)) : 0.5f;
      c.shape.at(u, v, 1) = in ? float(0.5 * (double(normal.at(u, v, 1)) + 1.0)) : 0.5f;
      c.shape.at(u, v, 2) = thick.at(u, v);
      c.shape.at(u, v, 3) = in ? 1.0f : 0.0f;
    }
  return c;
}

/// The unit normals n with n . a = s and n . b = t (a, b unit, not parallel): two mirror images
/// through the plane of a and b, one where they touch (n in that plane), or the in-plane point
/// nearest the unit sphere, normalised, when the two values ask for more than a unit vector can
/// give (noise). Returns how many.
int two_light_normals(const dvec3& a, const dvec3& b, double s, double t, dvec3 out[2]) {
  const double ab = glm::dot(a, b), det = 1.0 - ab * ab;
  const double alpha = (s - t * ab) / det, beta = (t - s * ab) / det;
  const dvec3 p = alpha * a + beta * b;
  const dvec3 d = glm::normalize(glm::cross(a, b));
  const double q = 1.0 - glm::dot(p, p);
  if (q <= 1e-12) {
    out[0] = glm::length(p) > 1e-12 ? p / glm::length(p) : d;
    return 1;
  }
  out[0] = p + std::sqrt(q) * d;
  out[1] = p - std::sqrt(q) * d;
  return 2;
}

/// The candidate nearest `reference`, among those that face the viewer (n_z > -0.05).
dvec3 nearest(const dvec3* c, int n, const dvec3& reference) {
  int best = -1;
  double bd = -2;
  for (int k = 0; k < n; ++k) {
    if (c[k].z < -0.05) continue;
    const double d = glm::dot(c[k], reference);
    if (d > bd) {
      bd = d;
      best = k;
    }
  }
  if (best < 0) {  // both face away (noise at the rim): the higher one
    best = n > 1 && c[1].z > c[0].z ? 1 : 0;
  }
  return c[best];
}

/// The object's undecided pixels filled smoothly from the decided ones and the silhouette (its
/// outward normal fixed on undecided rim pixels): n_x and n_y by Laplace's equation (exact where
/// they are linear, as on a sphere), n_z from the unit length; `filled` counts them.
Image smooth_fill(const Image& mask, const Image& dist, const Image& normal, const Image& decided,
                  std::size_t* filled = nullptr) {
  Image known = decided, values(mask.width, mask.height, 2), out = normal;
  std::size_t count = 0;
  for (int v = 0; v < mask.height; ++v)
    for (int u = 0; u < mask.width; ++u) {
      values.at(u, v, 0) = normal.at(u, v, 0);
      values.at(u, v, 1) = normal.at(u, v, 1);
      if (!inside(mask, u, v) || decided.at(u, v) > 0) continue;
      ++count;
      if (dist.at(u, v) < 1.5f) {
        const dvec3 r = rim_normal(dist, u, v);
        values.at(u, v, 0) = float(r.x);
        values.at(u, v, 1) = float(r.y);
        known.at(u, v) = 1.0f;
      }
    }
  if (filled) *filled = count;
  if (count == 0) return out;
  const Image f = modeling::harmonic_fill(values, known, mask);
  for (int v = 0; v < mask.height; ++v)
    for (int u = 0; u < mask.width; ++u) {
      if (!inside(mask, u, v) || decided.at(u, v) > 0) continue;
      double x = double(f.at(u, v, 0)), y = double(f.at(u, v, 1));
      const double l = std::sqrt(x * x + y * y);
      if (l > 1.0) {
        x /= l;
        y /= l;
      }
      out.at(u, v, 0) = float(x);
      out.at(u, v, 1) = float(y);
      out.at(u, v, 2) = float(std::sqrt(std::max(0.0, 1.0 - x * x - y * y)));
    }
  return out;
}

std::size_t fill_undecided(const Image& mask, const Image& dist, Image& normal, const Image& decided) {
  std::size_t filled = 0;
  normal = smooth_fill(mask, dist, normal, decided, &filled);
  return filled;
}

/// Per pixel up to two candidate normals, c[0] = p + t d and c[1] = p - t d (d the lights' plane's
/// normal): the branch is the sign of t. A continuous normal field can change branch only where
/// the two candidates meet (the normal in the lights' plane), so within each connected region
/// where they are far apart (over 20 degrees) one branch holds throughout. Each such region takes
/// the branch its evidence favours: at the silhouette, a smooth object's normal is the outward
/// one (the mean, over its rim pixels, of c . outward for one branch against the other), and
/// lacking that the one facing the viewer more (the mean n_z of one branch against the other;
/// a flat face seen head-on, whose rim votes cancel, is decided by it). The pixels in between,
/// where the candidates are close, take the one nearest a smooth fill of the regions' choices
/// and the silhouette. Pixels with no candidate stay undecided.
void decide_branches(const Image& mask, const Image& dist, const std::vector<std::array<dvec3, 2>>& cand,
                     const std::vector<int>& count, Image& normal, Image& decided) {
  const int w = mask.width, h = mask.height;
  const double separated = std::cos(20.0 * 3.14159265358979323846 / 180.0);
  cv::Mat far(h, w, CV_8U, cv::Scalar(0)), labels;
  for (int i = 0; i < w * h; ++i)
    if (count[std::size_t(i)] == 2 && glm::dot(cand[std::size_t(i)][0], cand[std::size_t(i)][1]) < separated)
      far.at<std::uint8_t>(i / w, i % w) = 1;
  const int regions = cv::connectedComponents(far, labels, 8, CV_32S);
  std::vector<double> rim(std::size_t(regions), 0.0), front(std::size_t(regions), 0.0);
  std::vector<int> rim_n(std::size_t(regions), 0), front_n(std::size_t(regions), 0);
  for (int i = 0; i < w * h; ++i) {
    const int r = labels.at<int>(i / w, i % w);
    if (r == 0) continue;
    const auto& c = cand[std::size_t(i)];
    front[std::size_t(r)] += c[0].z - c[1].z;
    ++front_n[std::size_t(r)];
    const int u = i % w, v = i / w;
    if (dist.at(u, v) < 1.5f) {
      const dvec3 o = rim_normal(dist, u, v);
      rim[std::size_t(r)] += glm::dot(c[0], o) - glm::dot(c[1], o);
      ++rim_n[std::size_t(r)];
    }
  }
  std::vector<int> branch(std::size_t(regions), 0);
  for (int r = 1; r < regions; ++r) {
    const double vote = (rim_n[std::size_t(r)] ? rim[std::size_t(r)] / rim_n[std::size_t(r)] : 0.0) +
                        front[std::size_t(r)] / std::max(front_n[std::size_t(r)], 1);
    branch[std::size_t(r)] = vote >= 0 ? 0 : 1;
  }
  Image safe(w, h, 1, 0.0f);
  for (int i = 0; i < w * h; ++i) {
    const int n = count[std::size_t(i)];
    const int r = labels.at<int>(i / w, i % w);
    if (n == 0 || (n == 2 && r == 0)) continue;
    const dvec3 c = n == 1 ? cand[std::size_t(i)][0] : cand[std::size_t(i)][std::size_t(branch[std::size_t(r)])];
    const int u = i % w, v = i / w;
    for (int k = 0; k < 3; ++k) normal.at(u, v, k) = float(c[k]);
    safe.at(u, v) = 1.0f;
    decided.at(u, v) = 1.0f;
  }
  const Image reference = smooth_fill(mask, dist, normal, safe);
  for (int i = 0; i < w * h; ++i) {
    if (count[std::size_t(i)] != 2 || labels.at<int>(i / w, i % w) != 0) continue;
    const int u = i % w, v = i / w;
    const dvec3 ref(reference.at(u, v, 0), reference.at(u, v, 1), reference.at(u, v, 2));
    const dvec3 c = nearest(cand[std::size_t(i)].data(), 2, glm::length(ref) > 1e-9 ? glm::normalize(ref) : dvec3(0, 0, 1));
    for (int k = 0; k < 3; ++k) normal.at(u, v, k) = float(c[k]);
    decided.at(u, v) = 1.0f;
  }
}

/// The point of the circle {n . l = value, |n| = 1} nearest n (l unit, value in [0, 1]).
dvec3 onto_circle(const dvec3& n, const dvec3& l, double value) {
  const dvec3 centre = value * l;
  const dvec3 rad = n - glm::dot(n, l) * l;
  const double rl = glm::length(rad), radius = std::sqrt(std::max(0.0, 1.0 - value * value));
  return centre + (rl > 1e-9 ? rad / rl : dvec3(0, 0, 1)) * radius;
}

void check_photo(const Image& photo, const std::string& source) {
  if (photo.empty()) fail(source, "the photo is empty");
  if (photo.channels < 3) fail(source, "needs a colour (RGB) photo, not " + std::to_string(photo.channels) + " channel(s)");
}

std::size_t count_mask(const Image& mask) {
  std::size_t n = 0;
  for (float m : mask.pixels) n += m > 0.5f;
  return n;
}

std::pair<double, double> robust_range(std::vector<double> v) {
  if (v.empty()) return {0.0, 1.0};
  const std::size_t lo = v.size() / 100, hi = v.size() - 1 - v.size() / 100;
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(lo), v.end());
  const double a = v[lo];
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(hi), v.end());
  const double b = v[hi];
  return {a, b > a ? b : a + 1e-6};
}

}  // namespace

ThicknessSpec parse_thickness(const std::string& text, const std::string& where) {
  ThicknessSpec t;
  if (text == "inflate") {
    t.kind = ThicknessSpec::Kind::Inflate;
    t.value = 1.0;
    return t;
  }
  try {
    std::size_t used = 0;
    const double x = std::stod(text, &used);
    if (used == text.size()) {
      if (!(x >= 0 && x <= 1)) fail(where, text + " is out of range [0, 1]");
      t.value = x;
      return t;
    }
  } catch (const std::invalid_argument&) {
  } catch (const std::out_of_range&) {
    fail(where, "\"" + text + "\" is not a thickness in [0, 1]");
  }
  std::error_code ec;
  if (!std::filesystem::exists(text, ec))
    fail(where, "\"" + text + "\" is neither a thickness in [0, 1], \"inflate\", nor an image file");
  t.kind = ThicknessSpec::Kind::Image;
  t.image = text;
  return t;
}

Capture capture_red_green(const Image& photo, const CaptureOptions& o, const Calibration* cal, const std::string& source) {
  const auto t0 = Clock::now();
  check_photo(photo, source);
  const Foreground fg = find_foreground(photo, o.key, source);
  const Image& mask = fg.mask;
  const int w = photo.width, h = photo.height;
  Image normal(w, h, 3, 0.0f);
  for (std::size_t i = 0; i < photo.pixel_count(); ++i) normal.pixels[3 * i + 2] = 1.0f;
  CaptureReport rep;
  rep.object_pixels = count_mask(mask);
  if (!cal) {
    // The seed: each channel normalised over the object (robust 1 % ends) is n0, n1.
    std::vector<double> reds, greens;
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u)
        if (inside(mask, u, v)) {
          reds.push_back(double(photo.at(u, v, 0)));
          greens.push_back(double(photo.at(u, v, 1)));
        }
    const auto [r0, r1] = robust_range(reds);
    const auto [g0, g1] = robust_range(greens);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        if (!inside(mask, u, v)) continue;
        double n0 = std::clamp(2.0 * (double(photo.at(u, v, 0)) - r0) / (r1 - r0) - 1.0, -1.0, 1.0);
        double n1 = std::clamp(2.0 * (double(photo.at(u, v, 1)) - g0) / (g1 - g0) - 1.0, -1.0, 1.0);
        if (o.red_from_left) n0 = -n0;
        if (o.green_from_bottom) n1 = -n1;
        const double l = std::sqrt(n0 * n0 + n1 * n1);
        if (l > 1.0) {
          n0 /= l;
          n1 /= l;
        }
        normal.at(u, v, 0) = float(n0);
        normal.at(u, v, 1) = float(n1);
        normal.at(u, v, 2) = float(std::sqrt(std::max(0.0, 1.0 - n0 * n0 - n1 * n1)));
      }
    rep.mode = "red-green (uncalibrated)";
  } else {
    if (cal->lights.size() != 2) fail(source, "a red/green calibration has two lights");
    const dvec3 lr = glm::normalize(cal->lights[0].direction), lg = glm::normalize(cal->lights[1].direction);
    const double ir = std::max(cal->lights[0].intensity, 1e-9), ig = std::max(cal->lights[1].intensity, 1e-9);
    const LinearTable to_linear(cal->response);
    std::vector<std::array<dvec3, 2>> cand(std::size_t(w) * std::size_t(h));
    std::vector<int> count(cand.size(), 0);
    std::vector<std::array<double, 2>> lit(cand.size());
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        if (!inside(mask, u, v)) continue;
        const std::size_t i = std::size_t(v) * std::size_t(w) + std::size_t(u);
        const double a = (to_linear(double(photo.at(u, v, 0))) - cal->ambient) / ir;
        const double b = (to_linear(double(photo.at(u, v, 1))) - cal->ambient) / ig;
        lit[i] = {a, b};
        if (a < kDark || b < kDark) continue;  // faces away from a light: decided by the fill below
        count[i] = two_light_normals(lr, lg, std::min(a, 1.0), std::min(b, 1.0), cand[i].data());
      }
    Image decided(w, h, 1, 0.0f);
    const Image dist = distance_inside(mask);
    decide_branches(mask, dist, cand, count, normal, decided);
    rep.filled_pixels = fill_undecided(mask, dist, normal, decided);
    // A filled pixel lit by one light keeps that light's value: the point of the circle
    // {n . l = value, |n| = 1} nearest the fill. (Its dark channel does not say n . l <= 0: a cast
    // shadow darkens a channel as well as facing away does, and there the fill is right.)
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        const std::size_t i = std::size_t(v) * std::size_t(w) + std::size_t(u);
        if (!inside(mask, u, v) || decided.at(u, v) > 0) continue;
        const auto [a, b] = lit[i];
        if ((a < kDark) == (b < kDark)) continue;  // dark in both: the fill stands
        const dvec3 l_lit = a >= kDark ? lr : lg;
        const double value = std::min(a >= kDark ? a : b, 1.0);
        const dvec3 n = onto_circle(dvec3(normal.at(u, v, 0), normal.at(u, v, 1), normal.at(u, v, 2)), l_lit, value);
        for (int k = 0; k < 3; ++k) normal.at(u, v, k) = float(n[k]);
      }
    rep.mode = "red-green (calibrated)";
  }
  Capture c = finish(normal, mask, o.thickness, source);
  rep.ms = ms_since(t0);
  c.report = rep;
  return c;
}

Capture capture_lights(const std::vector<Image>& photos, const std::vector<FittedLight>& lights, const CaptureOptions& o,
                       const std::vector<std::string>& sources, const Response* fitted_response, double ambient) {
  const auto t0 = Clock::now();
  const std::size_t m = photos.size();
  if (m < 3) fail(sources.empty() ? "capture lights" : sources[0], "photometric stereo needs three or more photos, not " + std::to_string(m));
  if (m > 64) fail(sources[0], std::to_string(m) + " photos: photometric stereo here takes at most 64");
  if (lights.size() != m)
    fail(sources[0], std::to_string(m) + " photos but " + std::to_string(lights.size()) + " light direction(s): give one per photo");
  for (std::size_t k = 0; k < m; ++k) {
    check_photo(photos[k], sources[k]);
    if (photos[k].width != photos[0].width || photos[k].height != photos[0].height)
      fail(sources[k], "is " + std::to_string(photos[k].width) + "x" + std::to_string(photos[k].height) + " but " + sources[0] +
                           " is " + std::to_string(photos[0].width) + "x" + std::to_string(photos[0].height) +
                           ": the photos must be taken from one place, of one size");
  }
  const int w = photos[0].width, h = photos[0].height;
  const LinearTable to_linear(fitted_response ? *fitted_response : o.response);
  // The object: in any photo (a pixel in shadow in one is still the object in the others).
  Image mask(w, h, 1, 0.0f);
  for (std::size_t k = 0; k < m; ++k) {
    const Foreground fg = find_foreground(photos[k], o.key, sources[k]);
    for (std::size_t i = 0; i < mask.pixels.size(); ++i) mask.pixels[i] = std::max(mask.pixels[i], fg.mask.pixels[i]);
  }
  std::vector<dvec3> L(m);
  for (std::size_t k = 0; k < m; ++k) L[k] = glm::normalize(lights[k].direction) * std::max(lights[k].intensity, 1e-9);
  CaptureReport rep;
  rep.object_pixels = count_mask(mask);
  Image normal(w, h, 3, 0.0f), albedo_y(w, h, 1, 0.0f), decided(w, h, 1, 0.0f);
  for (std::size_t i = 0; i < normal.pixel_count(); ++i) normal.pixels[3 * i + 2] = 1.0f;
  std::vector<std::uint8_t> usable(std::size_t(w) * std::size_t(h) * m, 0);
  std::vector<float> lum(usable.size(), 0.0f);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (!inside(mask, u, v)) continue;
      const std::size_t p = std::size_t(v) * std::size_t(w) + std::size_t(u);
      int n_usable = 0;
      double y_max = 0;
      std::uint64_t saturated = 0;
      for (std::size_t k = 0; k < m; ++k) {
        double y = 0;
        for (int c = 0; c < 3; ++c) {
          const double e = double(photos[k].at(u, v, c));
          if (e >= kSaturated) saturated |= std::uint64_t(1) << k;
          y += (c == 0 ? 0.2126 : c == 1 ? 0.7152 : 0.0722) * to_linear(e);
        }
        y -= ambient;
        lum[p * m + k] = float(y);
        y_max = std::max(y_max, y);
      }
      for (std::size_t k = 0; k < m; ++k) {
        const double y = double(lum[p * m + k]);
        const bool ok = m < 4 || (!(saturated >> k & 1u) && y >= kDark * glm::length(L[k]) && y >= kShadowOfBrightest * y_max);
        usable[p * m + k] = ok;
        n_usable += ok;
        if (!ok) ++rep.dropped_samples;
      }
      if (n_usable < 3) continue;
      // Least squares: (sum L L^T) g = sum y L, g = albedo * n.
      glm::dmat3 A(0.0);
      dvec3 b(0.0);
      for (std::size_t k = 0; k < m; ++k) {
        if (!usable[p * m + k]) continue;
        A += glm::outerProduct(L[k], L[k]);
        b += double(lum[p * m + k]) * L[k];
      }
      if (std::fabs(glm::determinant(A)) < 1e-9) continue;
      const dvec3 g = glm::inverse(A) * b;
      const double rho = glm::length(g);
      if (!(rho > 1e-6)) continue;
      dvec3 n = g / rho;
      n.z = std::max(n.z, 0.0);
      n = glm::normalize(n);
      for (int c = 0; c < 3; ++c) normal.at(u, v, c) = float(n[c]);
      albedo_y.at(u, v) = float(rho);
      decided.at(u, v) = 1.0f;
    }
  // Pixels with two usable lights: the ratio of their values, y1 / y2 = (n . L1) / (n . L2), does
  // not depend on the albedo and puts n in the plane through the viewer with normal
  // y2 L1 - y1 L2; the unit normal of that plane nearest the neighbours' (filled) normals is kept.
  // (Dividing by an albedo taken from the neighbours instead is fragile at a rim, where the
  // neighbours' own estimates are worst.)
  const Image dist = distance_inside(mask);
  const Image n_fill = smooth_fill(mask, dist, normal, decided);
  Image two(w, h, 1, 0.0f);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (!inside(mask, u, v) || decided.at(u, v) > 0) continue;
      const std::size_t p = std::size_t(v) * std::size_t(w) + std::size_t(u);
      std::size_t k1 = m, k2 = m;
      for (std::size_t k = 0; k < m; ++k)
        if (usable[p * m + k]) (k1 == m ? k1 : k2) = k;
      if (k2 == m) continue;
      const dvec3 plane = double(lum[p * m + k2]) * L[k1] - double(lum[p * m + k1]) * L[k2];
      if (glm::length(plane) < 1e-12) continue;
      const dvec3 pn = glm::normalize(plane);
      dvec3 ref(n_fill.at(u, v, 0), n_fill.at(u, v, 1), n_fill.at(u, v, 2));
      if (glm::length(ref) < 1e-9) ref = dvec3(0, 0, 1);
      dvec3 n = ref - glm::dot(ref, pn) * pn;
      if (glm::length(n) < 1e-9) continue;
      n = glm::normalize(n);
      // Both lights must see it: n . L > 0 (else the other end of the circle's arc).
      if (glm::dot(n, L[k1]) <= 0 || glm::dot(n, L[k2]) <= 0) continue;
      for (int k = 0; k < 3; ++k) normal.at(u, v, k) = float(n[k]);
      two.at(u, v) = 1.0f;
      ++rep.two_light_pixels;
    }
  for (std::size_t i = 0; i < two.pixels.size(); ++i) decided.pixels[i] = std::max(decided.pixels[i], two.pixels[i]);
  rep.filled_pixels = fill_undecided(mask, dist, normal, decided);
  // Colour albedo: per channel, the least-squares reflectance given the normal (a pixel no usable
  // light faces gets the object's mean).
  double mean_albedo = 0, albedo_count = 0;
  for (std::size_t i = 0; i < albedo_y.pixels.size(); ++i)
    if (albedo_y.pixels[i] > 0) {
      mean_albedo += double(albedo_y.pixels[i]);
      albedo_count += 1;
    }
  mean_albedo = albedo_count > 0 ? mean_albedo / albedo_count : 0.5;
  const LinearTable to_srgb = LinearTable::of([](double x) { return Response{}.to_encoded(x); });
  Capture out = finish(normal, mask, o.thickness, sources[0]);
  out.albedo = Image(w, h, 4, 0.0f, Encoding::SRGB);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (!inside(mask, u, v)) continue;
      const std::size_t p = std::size_t(v) * std::size_t(w) + std::size_t(u);
      const dvec3 n(normal.at(u, v, 0), normal.at(u, v, 1), normal.at(u, v, 2));
      for (int c = 0; c < 3; ++c) {
        double num = 0, den = 0;
        for (std::size_t k = 0; k < m; ++k) {
          const double s = glm::dot(n, L[k]);
          if (!usable[p * m + k] || s <= 0) continue;
          num += (to_linear(double(photos[k].at(u, v, c))) - ambient) * s;
          den += s * s;
        }
        const double rho = den > 0 ? num / den : mean_albedo;
        out.albedo.at(u, v, c) = float(to_srgb(rho));
      }
      out.albedo.at(u, v, 3) = 1.0f;
    }
  rep.mode = "lights (" + std::to_string(m) + ")";
  rep.ms = ms_since(t0);
  out.report = rep;
  return out;
}

}  // namespace mock3d::capture
