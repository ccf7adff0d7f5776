#pragma once
// mock3d::ShapeMap — a decoded shape map (SPEC §1, seed §4.2): unit normals, thickness, domain,
// optional displacement, all at the resolution of the encoded image, row 0 on top.
#include <array>
#include <cstddef>
#include <string>

#include "mock3d/core/image.h"

namespace mock3d {

/// What the blue channel of the encoded image holds.
enum class BlueChannel {
  Thickness,       ///< B = thickness T in [0, 1] (a shape map proper; the default)
  NormalZ,         ///< plain normal map, B = n2 in [0, 1]; T defaults to n2
  NormalZEncoded,  ///< plain normal map, B = 0.5 (n2 + 1); T defaults to n2
};

struct ShapeMapOptions {
  double quality = 1.0;   ///< s in (0, 1]: m = s (n0, n1)
  double n2_min = 0.05;   ///< floor of n_z; bounds the slope by sqrt(1 - n2_min^2) / n2_min
  bool flip_x = false;    ///< the map was painted with the red light on the LEFT
  bool flip_y = false;    ///< the map is Y- (DirectX): green means facing image-down
  BlueChannel blue = BlueChannel::Thickness;
};

enum class DisplacementMode {
  None,
  Relative,  ///< painted discontinuities: height jumps by s1 q(Z_next - Z_this) at texel boundaries
  Absolute,  ///< a true height (e.g. a baked front depth): contributes s1 (Z(p) - Z_base)
};

struct ShapeMap {
  int width = 0, height = 0;
  Image normal;        ///< 3 channels: unit n (x right, y up, z toward the viewer); (0,0,1) outside D
  Image thickness;     ///< 1 channel: T in [0, 1]; 0 outside D
  Image coverage;      ///< 1 channel: the domain D is coverage > 0; alpha where the file had one
  Image displacement;  ///< 1 channel: Z = 2 value - 1 in [-1, 1]; empty when mode is None
  DisplacementMode displacement_mode = DisplacementMode::None;
  std::size_t nonfinite_pixels = 0;  ///< pixels with NaN/Inf samples, treated as outside D
  int first_nonfinite_u = -1, first_nonfinite_v = -1;

  bool inside(int u, int v) const { return coverage.at(u, v) > 0.0f; }
};

/// Decodes an encoded shape map (3 or 4 channels, Encoding::Data, values in [0, 1]).
/// D is alpha > 0 with 4 channels, else T > 0. Pixels with non-finite samples are outside D
/// (counted in nonfinite_pixels). Throws Error (naming `source`) for 1- or 2-channel images or
/// options out of range (quality not in (0, 1], n2_min not in (0, 1)).
ShapeMap decode_shape_map(const Image& encoded, const ShapeMapOptions& options = {},
                          const std::string& source = "shape map");

/// Attaches a displacement map (1 channel, or the first channel of more; value in [0, 1] ->
/// Z = 2 value - 1). Sizes must match the shape map: an Error naming `source` otherwise.
/// Non-finite values become Z = 0 (relative) or Z = -1 (absolute, the back of the cube).
void attach_displacement(ShapeMap& shape, const Image& displacement, DisplacementMode mode,
                         const std::string& source = "displacement map");

/// The gradient field G = -(n_x, n_y) / n_z (2 channels, scene units per scene unit, y up),
/// (0, 0) outside D. |G| is bounded by sqrt(1 - n2_min^2) / n2_min of the decode.
Image gradient_field(const ShapeMap& shape);

/// The domain's bounding box in texels, half-open: (u0, v0, u1, v1) with u0 <= u < u1 for every
/// u of a pixel inside D; (0, 0, 0, 0) when D is empty.
std::array<int, 4> domain_bounds(const ShapeMap& shape);

/// The margin, in output pixels, that domain_bounds needs around it in an output that shows the
/// map at `scale` output pixels per map texel (the larger of the two axes'), for everything the
/// renderer's decode can find inside the domain to lie within: its bilinear coverage reaches half
/// a map texel past the last texel of D, and a march's nearest-texel test half an output pixel
/// further. At least 1 (the footprints' and resampling's pixel).
double domain_box_margin(double scale);

/// Encodes unit normals + thickness (+ coverage as alpha) back into a 4-channel Data image, the
/// inverse of decode_shape_map with default options (what bakers and sketch tools write).
Image encode_shape_map(const Image& normal, const Image& thickness, const Image& coverage);

}  // namespace mock3d
