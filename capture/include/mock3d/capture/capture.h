#pragma once
// Photographs to shape maps (SPEC §8, seed §4.3.4, docs/capture.md): one photo under a red light
// and a green light, or three or more photos each under one white light (photometric stereo),
// with or without a calibration from a sphere photographed the same way.
//
// Conventions (docs/conventions.md): photos are sRGB-encoded unless a Response says otherwise;
// normals in scene axes (x right, y up, z toward the viewer); light directions point from the
// object toward the light. The red light from the right maps to +n0, the green light from the
// top to +n1 (the seed's red light "from the left" is our `red_from_left`).
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "mock3d/capture/calibration.h"
#include "mock3d/capture/foreground.h"
#include "mock3d/capture/response.h"
#include "mock3d/core/image.h"

namespace mock3d::capture {

/// The thickness written into the shape map's blue channel, inside the object (0 outside, so the
/// background does not refract).
struct ThicknessSpec {
  enum class Kind { Constant, Inflate, Image };
  Kind kind = Kind::Constant;
  double value = 0.5;    ///< Constant: T; Inflate: T at the point farthest from the silhouette
  std::string image;     ///< Image: a 1-channel (or first-channel) map of the photo's size
};

/// "0.5" (a number in [0, 1]), "inflate", or an image path; an Error naming `where` otherwise.
ThicknessSpec parse_thickness(const std::string& text, const std::string& where = "--thickness");

struct CaptureOptions {
  KeyOptions key;
  Response response;  ///< of the photos (ignored where a calibration gives its fitted one)
  ThicknessSpec thickness;
  bool red_from_left = false;     ///< red/green: the red light stood on the left (flips n0)
  bool green_from_bottom = false; ///< red/green: the green light stood below (flips n1)
};

/// What a capture did, for the report and the tests.
struct CaptureReport {
  std::string mode;             ///< "red-green (uncalibrated)", "red-green (calibrated)", "lights (4)"
  std::size_t object_pixels = 0;
  std::size_t filled_pixels = 0;     ///< decided by a smooth fill from their neighbours
  std::size_t two_light_pixels = 0;  ///< solved from two usable lights and the unit length
  std::size_t dropped_samples = 0;   ///< lights: samples in shadow or saturated left out
  double ms = 0;                     ///< the capture, calibration excluded
};

struct Capture {
  Image shape;    ///< 4 channels, Data: R, G = 0.5 (n + 1), B = thickness, A = the foreground mask
  Image normal;   ///< 3 channels: unit normals, (0, 0, 1) outside the object
  Image albedo;   ///< lights: 4 channels, SRGB, the object's colour (alpha = mask); red/green: empty
  Image mask;     ///< 1 channel
  CaptureReport report;
};

/// The seed's red/green capture. Uncalibrated (`calibration` null): each channel normalised over
/// the object, its darkest and brightest 1 % mapped to -1 and +1, taken as n0 and n1 (exact only
/// for lights in the image plane; the baseline). Calibrated: each pixel's two linear channels
/// (the calibration's response, ambient subtracted, divided by the light's intensity) are n . l_r
/// and n . l_g of a white surface; with |n| = 1 that leaves two normals, mirror images through
/// the plane of the two lights. Each connected region where the two stay more than 20 degrees
/// apart keeps one branch throughout (a continuous field changes branch only where they meet):
/// the one its silhouette pixels favour (outward), else the one facing the viewer more; pixels
/// where they are close take the one nearest a smooth fill of the regions' choices. A pixel
/// dark in a channel faces away from that light or lies in a cast shadow (the photo cannot tell):
/// its normal is filled smoothly from its neighbours, then made to satisfy its other channel. `source` names the
/// photo in errors (fewer than 3 channels, no object).
Capture capture_red_green(const Image& photo, const CaptureOptions& options, const Calibration* calibration,
                          const std::string& source);

/// Photometric stereo (Woodham 1980): photo k under light k alone (direction, intensity), at
/// least three, all of one size. Per pixel the least-squares normal x albedo of the usable
/// samples: with four or more lights a sample in shadow (below 2 % of its light) or saturated
/// (at 254 of 255 or more) or below a tenth of the pixel's brightest sample, lit only by bounce
/// light) is left out; a pixel left with two usable lights gets the unit normal in the plane their
/// ratio defines (y1 / y2 = n . L1 / n . L2, free of the albedo) nearest a smooth fill of its
/// neighbours and the silhouette, one with fewer is filled smoothly. Colour albedo per channel. `lights`: directions (normalised here) and
/// intensities (linear value of a white surface facing the light; 1 when not calibrated).
Capture capture_lights(const std::vector<Image>& photos, const std::vector<FittedLight>& lights,
                       const CaptureOptions& options, const std::vector<std::string>& sources,
                       const Response* fitted_response = nullptr, double ambient = 0);

}  // namespace mock3d::capture
