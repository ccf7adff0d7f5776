#pragma once
// Synthetic capture photos (docs/capture.md): known shapes photographed by the project itself
// under known lights and a known camera, so that every capture method can be measured against
// the truth. Used by the tests, the capture benchmark and `mock3d make-examples`.
#include <array>
#include <functional>
#include <vector>

#include <glm/vec3.hpp>

#include "mock3d/core/image.h"

namespace mock3d::data {

/// What is photographed: per pixel (row 0 on top) a unit normal in scene axes (x right, y up,
/// z toward the viewer), a height above the background plane (scene units: the image's longer
/// side is 1) for cast shadows, an albedo, and the object's mask.
struct PhotoSubject {
  int width = 0, height = 0;
  Image normal;  ///< 3 channels; (0, 0, 1) outside the mask
  Image height_map;  ///< 1 channel: the height in scene units; 0 outside
  Image albedo;  ///< 3 channels, linear reflectance in [0, 1]
  Image mask;    ///< 1 channel, 1 on the object (anti-aliased at the rim)
};

/// A sphere of radius `radius` (in units of the image's longer side) centred in an n x n image.
PhotoSubject sphere_subject(int n, double radius = 0.4);
/// A torus lying in the image plane (ring radius, tube radius), centred: it shadows its own hole.
PhotoSubject torus_subject(int n, double ring = 0.28, double tube = 0.13);
/// A subject from baked maps (e.g. modeling::raycast_bake of a mesh): the decoded unit normals,
/// the front height in scene units and the coverage; albedo 1.
PhotoSubject subject_from_maps(const Image& normal, const Image& height, const Image& coverage);

struct PhotoLight {
  glm::dvec3 direction{0, 0, 1};          ///< from the object toward the light (normalised), scene axes
  std::array<double, 3> colour{1, 1, 1};  ///< linear RGB radiance reaching a surface facing it
};

struct Camera {
  /// Encoded = f(linear): sRGB (the default), or a gamma (encoded = linear^(1/gamma)) when > 0.
  double gamma = 0;
  int bits = 8;                               ///< quantisation (0: none, float)
  double noise = 0.004;                       ///< Gaussian sensor noise, standard deviation in linear units
  std::array<double, 3> white_balance{1, 1, 1};  ///< per-channel gain before encoding (an error of the camera's)
  double exposure = 1.0;                      ///< linear gain
};

struct Shot {
  std::vector<PhotoLight> lights;
  Camera camera;
  bool cast_shadows = true;   ///< a light's contribution is 0 where the height field blocks it
  double ambient = 0.01;      ///< linear light reaching every pixel
  /// One bounce of inter-reflection: each pixel also receives this fraction of the mean light
  /// leaving its neighbourhood (a 15-pixel Gaussian), in proportion to how much it faces away
  /// from the viewer, as a concave object lit by itself does.
  double interreflection = 0.05;
  std::array<double, 3> background{1.0, 1.0, 0.0};  ///< the key colour of the backdrop, encoded (the seed's yellow)
  unsigned seed = 1;          ///< of the noise: the same seed gives the same photo
};

/// The photo, sRGB-encoded RGB (Encoding::SRGB, 3 channels), the subject over the backdrop
/// (anti-aliased by its mask). Linear radiance = albedo * (ambient + sum over lights of
/// colour * max(0, n . l) * visible) + inter-reflection; then exposure, white balance, noise,
/// clamping to [0, 1], the response and the quantisation.
Image photograph(const PhotoSubject& subject, const Shot& shot);

/// The red/green set-up of the seed: a red light from the right and a green light from the top,
/// each `elevation_degrees` above the image plane (45 by default; 0 would graze the plane).
Shot red_green_shot(double elevation_degrees = 45);
/// One shot per white light: left, right, top and bottom, each `elevation_degrees` up.
std::vector<Shot> four_light_shots(double elevation_degrees = 45);

}  // namespace mock3d::data
