#pragma once
// Calibration from photos of a matte sphere under the capture's lights (docs/capture.md): the
// sphere's disc found with OpenCV, the light directions, their intensities and the camera's
// response fitted with Ceres to the sphere's known normals.
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "mock3d/capture/foreground.h"
#include "mock3d/capture/response.h"
#include "mock3d/core/image.h"

namespace mock3d::capture {

/// A sphere's outline in a photo, in pixels (the centre of pixel (u, v) is (u + 0.5, v + 0.5)).
struct SphereDisc {
  double cx = 0, cy = 0, r = 0;
  double rms_edge = 0;  ///< RMS distance of the edge points to the fitted circle, pixels
  int edge_points = 0;
};

/// The sphere in `photo`: the foreground (keyed as `key` says), its largest component, a circle
/// fitted to its outline's edge points (those on the image border left out, so a sphere touching
/// the frame is fine). Errors (mock3d::Error naming `source`): no sphere found (no foreground, or
/// it is not round: rms_edge over 1.5 px or less than a third of the circle seen), the fitted
/// circle more than 2 pixels beyond the frame.
SphereDisc find_sphere(const Image& photo, const KeyOptions& key, const std::string& source);

/// One fitted light: direction (unit, scene axes: x right, y up, z toward the viewer, from the
/// object toward the light) and intensity (linear value of a white surface facing it).
struct FittedLight {
  glm::dvec3 direction{0, 0, 1};
  double intensity = 1;
};

struct Calibration {
  std::vector<FittedLight> lights;  ///< one per light, in the order of the photos (red, green for red/green)
  Response response;                ///< the fitted response (a monotone curve), or the given one when not fitted
  double ambient = 0;               ///< linear value that reaches every pixel
  double rms_residual = 0;          ///< RMS of the fit's residuals, in encoded units (of 1)
  int samples = 0;                  ///< sphere pixels used
  double ms = 0;                    ///< time of the fit
};

struct CalibrationOptions {
  Response response;          ///< the response to start from (and keep when !fit_response)
  bool fit_response = true;   ///< fit a monotone response curve with the lights
  KeyOptions key;             ///< to find the sphere
};

/// Red/green: one photo of the sphere; channel R sees light 0, channel G light 1. `source` names
/// it in errors (see find_sphere; also: a channel more than 5 % saturated (255) or darker than
/// 5 of 255 on average on the sphere; the two lights nearly collinear, under 10 degrees apart).
Calibration calibrate_red_green(const Image& sphere_photo, const CalibrationOptions& options, const std::string& source);

/// Several lights: photo k of the sphere under light k alone (each white: the photo's luminance
/// is used). All photos the same size (an Error naming the odd one otherwise), one shared
/// response; the same refusals as calibrate_red_green, per photo, and lights nearly collinear
/// (all within 10 degrees of one plane through the viewer: their normals cannot be told apart).
Calibration calibrate_lights(const std::vector<Image>& sphere_photos, const CalibrationOptions& options,
                             const std::vector<std::string>& sources);

/// The calibration as JSON ("format": "mock3d-calibration/1": lights, response, ambient, RMS
/// residual, samples, time).
std::string calibration_json(const Calibration& calibration);

}  // namespace mock3d::capture
