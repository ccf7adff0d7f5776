// Synthetic capture photos (photos.h). Conventions used throughout:
//  - images are mock3d::Image, row 0 on top, pixel (u, v) centred at (u + 0.5, v + 0.5);
//  - scene space: x right, y up, z toward the viewer; S = max(W, H) pixels per scene unit, so
//    the centre of pixel (u, v) is at x = (u + 0.5) / S, y = (H - v - 0.5) / S;
//  - radiance is linear light until the camera's response encodes it.
#include "mock3d/data/photos.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <random>
#include <string>

#include "mock3d/core/colour.h"
#include "mock3d/core/error.h"
#include "mock3d/data/examples.h"

namespace mock3d::data {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSupersample = 4;                 // mask samples per pixel side
constexpr double kInterreflectionSigma = 15.0;  // pixels: the "15-pixel Gaussian" of Shot::interreflection

using HeightFn = std::function<double(double, double)>;

// --- Subjects ---------------------------------------------------------------------------------

/// The sample of pixel (u, v) used for its normal and height: the centre when it is inside the
/// shape, else the inside sub-sample nearest the centre (so rim pixels with mask > 0 get one).
struct PixelSamples {
  int inside = 0;       // sub-samples inside, of kSupersample^2
  bool found = false;   // a sample for the normal and height exists
  double x = 0, y = 0;  // its position in the shape's frame (scene units, centred)
};

PixelSamples sample_pixel(const ShapeFn& shape, int u, int v, double s, double height_px, glm::dvec2 centre) {
  const auto frame_x = [&](double pu) { return pu / s - centre.x; };
  const auto frame_y = [&](double pv) { return (height_px - pv) / s - centre.y; };
  PixelSamples out;
  double best = 1e300;
  for (int j = 0; j < kSupersample; ++j)
    for (int i = 0; i < kSupersample; ++i) {
      const double du = (i + 0.5) / kSupersample - 0.5, dv = (j + 0.5) / kSupersample - 0.5;
      const double x = frame_x(u + 0.5 + du), y = frame_y(v + 0.5 + dv);
      if (!shape(x, y).inside) continue;
      ++out.inside;
      const double d2 = du * du + dv * dv;
      if (d2 < best) best = d2, out.x = x, out.y = y, out.found = true;
    }
  const double cx = frame_x(u + 0.5), cy = frame_y(v + 0.5);
  if (shape(cx, cy).inside) out.x = cx, out.y = cy, out.found = true;
  return out;
}

PhotoSubject empty_subject(int width, int height) {
  PhotoSubject s;
  s.width = width;
  s.height = height;
  s.normal = Image(width, height, 3, 0.0f);
  for (std::size_t p = 0; p < s.normal.pixel_count(); ++p) s.normal.pixels[p * 3 + 2] = 1.0f;
  s.height_map = Image(width, height, 1, 0.0f);
  s.albedo = Image(width, height, 3, 0.0f, Encoding::Linear);
  s.mask = Image(width, height, 1, 0.0f);
  return s;
}

/// Rasterises an analytic shape centred in an n x n image: mask from sub-samples, normal from
/// `shape` and the true height from `height_at` (both in the shape's frame), albedo 1 on it.
PhotoSubject rasterise_subject(int n, const ShapeFn& shape, const HeightFn& height_at) {
  PhotoSubject s = empty_subject(n, n);
  const glm::dvec2 centre{0.5, 0.5};
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      const PixelSamples px = sample_pixel(shape, u, v, n, n, centre);
      if (px.inside == 0 || !px.found) continue;
      const ShapeSample at = shape(px.x, px.y);
      s.mask.at(u, v) = float(px.inside) / float(kSupersample * kSupersample);
      s.normal.at(u, v, 0) = float(at.nx);
      s.normal.at(u, v, 1) = float(at.ny);
      s.normal.at(u, v, 2) = float(at.nz);
      s.height_map.at(u, v) = float(height_at(px.x, px.y));
      for (int c = 0; c < 3; ++c) s.albedo.at(u, v, c) = 1.0f;
    }
  return s;
}

void check_size(const char* where, int n) {
  if (n < 1 || n > 16384) fail(where, "size " + std::to_string(n) + " must be 1 to 16384 pixels");
}

bool finite_pixel(const Image& image, int u, int v, int channels) {
  for (int c = 0; c < channels; ++c)
    if (!std::isfinite(image.at(u, v, c))) return false;
  return true;
}

// --- Light and shadow -------------------------------------------------------------------------

/// A march along one light's direction over the height field: the image-plane step (half a
/// pixel, in pixels, v down), the rise per step and the acne offset (scene units).
struct March {
  double du = 0, dv = 0;  // pixels per step
  double dz = 0;          // scene units per step
  double epsilon = 0;     // half a pixel, in scene units
  double top = 0;         // highest point of the field: a rising ray above it is free
  bool overhead = false;  // no horizontal component: a height field cannot block it
};

March make_march(const glm::dvec3& l, const Image& height, double s) {
  March m;
  const double horizontal = std::hypot(l.x, l.y);
  m.epsilon = 0.5 / s;
  m.top = double(*std::max_element(height.pixels.begin(), height.pixels.end()));
  if (horizontal < 1e-9) {
    m.overhead = true;
    return m;
  }
  m.du = 0.5 * l.x / horizontal;
  m.dv = -0.5 * l.y / horizontal;  // y up is v down
  m.dz = 0.5 / s * l.z / horizontal;
  return m;
}

/// Whether the light reaches the surface point of pixel (u, v): the ray starts one step out and
/// is blocked where the bilinear height minus the offset rises above it.
bool light_reaches(const Image& height, int u, int v, const March& m) {
  if (m.overhead) return true;
  const double h0 = double(height.at(u, v));
  for (int k = 1;; ++k) {
    const double pu = u + 0.5 + k * m.du, pv = v + 0.5 + k * m.dv;
    if (pu < 0 || pv < 0 || pu > height.width || pv > height.height) return true;
    const double z = h0 + k * m.dz;
    if (m.dz >= 0 && z > m.top) return true;
    if (double(height.bilinear(float(pu), float(pv), 0)) - m.epsilon > z) return false;
  }
}

glm::dvec3 normal_at(const PhotoSubject& s, int u, int v) {
  return {s.normal.at(u, v, 0), s.normal.at(u, v, 1), s.normal.at(u, v, 2)};
}

/// Adds one light's irradiance colour * max(0, n . l) * visible to `irradiance` (3 channels).
void add_light(const PhotoSubject& s, const PhotoLight& light, bool shadows, Image& irradiance) {
  const glm::dvec3 l = glm::normalize(light.direction);
  const March march = make_march(l, s.height_map, std::max(s.width, s.height));
  for (int v = 0; v < s.height; ++v)
    for (int u = 0; u < s.width; ++u) {
      if (s.mask.at(u, v) <= 0) continue;
      const double cosine = glm::dot(normal_at(s, u, v), l);
      if (cosine <= 0) continue;
      if (shadows && !light_reaches(s.height_map, u, v, march)) continue;
      for (int c = 0; c < 3; ++c) irradiance.at(u, v, c) += float(light.colour[std::size_t(c)] * cosine);
    }
}

/// Light leaving each pixel of the subject: albedo * (ambient + sum of the lights), 0 off it.
Image direct_radiance(const PhotoSubject& s, const Shot& shot) {
  Image irradiance(s.width, s.height, 3, float(shot.ambient), Encoding::Linear);
  for (const PhotoLight& light : shot.lights) add_light(s, light, shot.cast_shadows, irradiance);
  for (std::size_t p = 0; p < irradiance.pixel_count(); ++p)
    for (std::size_t c = 0; c < 3; ++c) {
      const bool on = s.mask.pixels[p] > 0;
      irradiance.pixels[p * 3 + c] = on ? s.albedo.pixels[p * 3 + c] * irradiance.pixels[p * 3 + c] : 0.0f;
    }
  return irradiance;
}

// --- Inter-reflection -------------------------------------------------------------------------

std::vector<double> gaussian_kernel(double sigma) {
  const int radius = int(std::ceil(3 * sigma));
  std::vector<double> k(std::size_t(2 * radius + 1));
  for (int i = -radius; i <= radius; ++i) k[std::size_t(i + radius)] = std::exp(-0.5 * i * i / (sigma * sigma));
  return k;
}

/// Gaussian-weighted mean along rows (horizontal) or columns, over the taps inside the image
/// (normalised per pass, which for a separable kernel is the 2D mean over the image).
Image blur_pass(const Image& in, const std::vector<double>& kernel, bool horizontal) {
  Image out(in.width, in.height, in.channels, 0.0f, in.encoding);
  const int radius = int(kernel.size() / 2);
  const int length = horizontal ? in.width : in.height;
  for (int v = 0; v < in.height; ++v)
    for (int u = 0; u < in.width; ++u) {
      const int at = horizontal ? u : v;
      const int lo = std::max(-radius, -at), hi = std::min(radius, length - 1 - at);
      for (int c = 0; c < in.channels; ++c) {
        double sum = 0, weight = 0;
        for (int i = lo; i <= hi; ++i) {
          const double w = kernel[std::size_t(i + radius)];
          sum += w * double(horizontal ? in.at(u + i, v, c) : in.at(u, v + i, c));
          weight += w;
        }
        out.at(u, v, c) = float(sum / weight);
      }
    }
  return out;
}

/// One bounce: each subject pixel receives `fraction` of the Gaussian mean of the light leaving
/// its neighbourhood, times (1 - n_z) (how much it faces away from the viewer), and reflects it
/// by its albedo.
void add_interreflection(const PhotoSubject& s, double fraction, Image& radiance) {
  if (fraction <= 0) return;
  const std::vector<double> kernel = gaussian_kernel(kInterreflectionSigma);
  Image leaving = radiance;  // weighted by coverage: a rim pixel sends out its share
  for (std::size_t p = 0; p < leaving.pixel_count(); ++p)
    for (std::size_t c = 0; c < 3; ++c) leaving.pixels[p * 3 + c] *= std::min(s.mask.pixels[p], 1.0f);
  const Image mean = blur_pass(blur_pass(leaving, kernel, true), kernel, false);
  for (int v = 0; v < s.height; ++v)
    for (int u = 0; u < s.width; ++u) {
      if (s.mask.at(u, v) <= 0) continue;
      const double away = 1.0 - std::clamp(double(s.normal.at(u, v, 2)), -1.0, 1.0);
      for (int c = 0; c < 3; ++c)
        radiance.at(u, v, c) += float(double(s.albedo.at(u, v, c)) * fraction * away * double(mean.at(u, v, c)));
    }
}

// --- Camera -----------------------------------------------------------------------------------

/// Standard normal numbers from std::mt19937 by Box-Muller (std::normal_distribution differs
/// between standard libraries; this sequence is the same everywhere for a seed).
class GaussianNoise {
 public:
  explicit GaussianNoise(unsigned seed) : rng_(seed) {}
  double next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = (double(rng_()) + 0.5) / 4294967296.0, u2 = (double(rng_()) + 0.5) / 4294967296.0;
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2 * kPi * u2);
  }

 private:
  std::mt19937 rng_;
  bool has_spare_ = false;
  double spare_ = 0;
};

/// The response: linear in [0, 1] -> encoded, sRGB (IEC 61966-2-1) or linear^(1/gamma).
float encode(const Camera& camera, float linear) {
  return camera.gamma > 0 ? float(std::pow(double(linear), 1.0 / camera.gamma)) : linear_to_srgb(linear);
}
float decode(const Camera& camera, float encoded) {
  return camera.gamma > 0 ? float(std::pow(double(encoded), camera.gamma)) : srgb_to_linear(encoded);
}

/// Rounds to 2^bits - 1 levels (bits 0: unchanged).
float quantise(int bits, float encoded) {
  if (bits == 0) return encoded;
  const double levels = double((std::uint32_t(1) << bits) - 1);
  return float(std::round(double(encoded) * levels) / levels);
}

/// Exposure, white balance, noise and clipping of the subject's radiance, the mask's blend over
/// the backdrop (in linear light, so that mask 0 gives the key colour), response, quantisation.
Image develop(const PhotoSubject& s, const Image& radiance, const Shot& shot) {
  const Camera& cam = shot.camera;
  Image photo(s.width, s.height, 3, 0.0f, Encoding::SRGB);
  GaussianNoise noise(shot.seed);
  for (std::size_t p = 0; p < photo.pixel_count(); ++p) {
    const float m = std::min(s.mask.pixels[p], 1.0f);
    for (std::size_t c = 0; c < 3; ++c) {
      const float key = float(shot.background[c]);
      if (m <= 0) {
        photo.pixels[p * 3 + c] = quantise(cam.bits, key);
        continue;
      }
      double x = double(radiance.pixels[p * 3 + c]) * cam.exposure * cam.white_balance[c];
      if (cam.noise > 0) x += cam.noise * noise.next();
      const float lit = float(std::clamp(x, 0.0, 1.0));
      const float mixed = m >= 1 ? lit : m * lit + (1 - m) * decode(cam, key);
      photo.pixels[p * 3 + c] = quantise(cam.bits, std::clamp(encode(cam, mixed), 0.0f, 1.0f));
    }
  }
  return photo;
}

// --- Checks -----------------------------------------------------------------------------------

void check_image(const Image& image, const PhotoSubject& s, int channels, const char* name) {
  if (image.width != s.width || image.height != s.height || image.channels != channels)
    fail("photograph", std::string("subject.") + name + ": " + std::to_string(image.width) + "x" +
                           std::to_string(image.height) + "x" + std::to_string(image.channels) + ", expected " +
                           std::to_string(s.width) + "x" + std::to_string(s.height) + "x" + std::to_string(channels));
}

void check_subject(const PhotoSubject& s) {
  if (s.width < 1 || s.height < 1) fail("photograph", "subject: empty (width and height must be > 0)");
  check_image(s.normal, s, 3, "normal");
  check_image(s.height_map, s, 1, "height_map");
  check_image(s.albedo, s, 3, "albedo");
  check_image(s.mask, s, 1, "mask");
}

void check_non_negative(const std::string& name, double value) {
  if (!(value >= 0) || !std::isfinite(value))
    fail("photograph", name + " = " + std::to_string(value) + ": must be finite and >= 0");
}

void check_shot(const Shot& shot) {
  const Camera& cam = shot.camera;
  if (cam.bits < 0 || cam.bits > 24)
    fail("photograph", "camera.bits = " + std::to_string(cam.bits) + ": must be 0 (float) to 24");
  check_non_negative("camera.gamma", cam.gamma);
  check_non_negative("camera.noise", cam.noise);
  check_non_negative("camera.exposure", cam.exposure);
  for (double g : cam.white_balance) check_non_negative("camera.white_balance", g);
  check_non_negative("ambient", shot.ambient);
  check_non_negative("interreflection", shot.interreflection);
  for (double b : shot.background)
    if (!(b >= 0 && b <= 1)) fail("photograph", "background: each channel must be in [0, 1]");
  for (std::size_t i = 0; i < shot.lights.size(); ++i) {
    const glm::dvec3 d = shot.lights[i].direction;
    const double len = glm::length(d);
    if (!std::isfinite(len) || len < 1e-12)
      fail("photograph", "lights[" + std::to_string(i) + "].direction: must be finite and non-zero");
    for (double c : shot.lights[i].colour) check_non_negative("lights[" + std::to_string(i) + "].colour", c);
  }
}

/// The intensity of the set-ups' lights: a white surface facing one reaches 0.85 linear.
double setup_intensity(const Shot& shot) {
  return 0.85 - shot.ambient;
}

glm::dvec3 elevated(double elevation_degrees, double ax, double ay) {
  if (!(elevation_degrees > 0 && elevation_degrees <= 90))
    fail("photo set-up", "elevation " + std::to_string(elevation_degrees) + " degrees: must be in (0, 90]");
  const double e = elevation_degrees * kPi / 180.0;
  return {std::cos(e) * ax, std::cos(e) * ay, std::sin(e)};
}

}  // namespace

PhotoSubject sphere_subject(int n, double radius) {
  check_size("sphere_subject", n);
  if (!(radius > 0)) fail("sphere_subject", "radius must be > 0");
  const auto height = [radius](double x, double y) {
    return std::sqrt(std::max(0.0, radius * radius - x * x - y * y));
  };
  return rasterise_subject(n, sphere(radius), height);
}

PhotoSubject torus_subject(int n, double ring, double tube) {
  check_size("torus_subject", n);
  if (!(tube > 0 && ring > tube)) fail("torus_subject", "need ring > tube > 0");
  const auto height = [ring, tube](double x, double y) {
    const double d = std::hypot(x, y) - ring;
    return std::sqrt(std::max(0.0, tube * tube - d * d));
  };
  return rasterise_subject(n, torus(ring, tube), height);
}

PhotoSubject subject_from_maps(const Image& normal, const Image& height, const Image& coverage) {
  const int w = normal.width, h = normal.height;
  if (normal.channels < 3 || height.channels < 1 || coverage.channels < 1)
    fail("subject_from_maps", "normal needs 3 channels, height and coverage 1");
  if (height.width != w || height.height != h || coverage.width != w || coverage.height != h || w < 1 || h < 1)
    fail("subject_from_maps", "normal, height and coverage must have one non-empty size");
  PhotoSubject s = empty_subject(w, h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      // A non-finite sample or a zero normal leaves the pixel off the subject.
      if (!finite_pixel(normal, u, v, 3) || !std::isfinite(height.at(u, v)) || !std::isfinite(coverage.at(u, v)))
        continue;
      const glm::dvec3 n{normal.at(u, v, 0), normal.at(u, v, 1), normal.at(u, v, 2)};
      const float m = std::clamp(coverage.at(u, v), 0.0f, 1.0f);
      if (m <= 0 || glm::length(n) < 1e-12) continue;
      const glm::dvec3 unit = glm::normalize(n);
      s.mask.at(u, v) = m;
      for (int c = 0; c < 3; ++c) {
        s.normal.at(u, v, c) = float(unit[c]);
        s.albedo.at(u, v, c) = 1.0f;
      }
      s.height_map.at(u, v) = height.at(u, v);
    }
  return s;
}

Image photograph(const PhotoSubject& subject, const Shot& shot) {
  check_subject(subject);
  check_shot(shot);
  Image radiance = direct_radiance(subject, shot);
  add_interreflection(subject, shot.interreflection, radiance);
  return develop(subject, radiance, shot);
}

Shot red_green_shot(double elevation_degrees) {
  Shot shot;
  const double k = setup_intensity(shot);
  shot.lights = {{elevated(elevation_degrees, 1, 0), {k, 0, 0}}, {elevated(elevation_degrees, 0, 1), {0, k, 0}}};
  return shot;
}

std::vector<Shot> four_light_shots(double elevation_degrees) {
  // Left, right, top, bottom; each shot its own seed, so the four noises are independent.
  const double axes[4][2] = {{-1, 0}, {1, 0}, {0, 1}, {0, -1}};
  std::vector<Shot> shots(4);
  for (std::size_t i = 0; i < 4; ++i) {
    const double k = setup_intensity(shots[i]);
    shots[i].lights = {{elevated(elevation_degrees, axes[i][0], axes[i][1]), {k, k, k}}};
    shots[i].seed = unsigned(i + 1);
  }
  return shots;
}

}  // namespace mock3d::data
