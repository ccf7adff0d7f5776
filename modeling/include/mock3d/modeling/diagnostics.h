#pragma once
// Diagnostics of a painted gradient field (SPEC §7): how far it is from any height field, and
// where. They explain a render (why a shadow looks as it does); they never alter the shape map.
//
// Every function takes the field G (>= 2 channels, G = -(n_x, n_y)/n_z, scene space, y up),
// the coverage (channel 0 > 0 is D) and, where named, a height F (1 channel, scene units) as the
// solvers of poisson.h return it. The discretisation is poisson.h's: residuals live on the edges
// between 4-neighbours in D, r_e = (F_b - F_a)/h - (G(a) + G(b))/2 . (step), in slope units.
#include <cstddef>
#include <string>
#include <vector>

#include "mock3d/core/image.h"
#include "mock3d/modeling/poisson.h"

namespace mock3d::modeling {

/// |grad F - G| per pixel in slope units (dimensionless, like G): sqrt(rx^2 + ry^2) with rx, ry
/// the RMS of the residuals on the pixel's horizontal and vertical edges. 1 channel, 0 outside
/// D and on pixels with no edge.
Image residual_map(const Image& field, const Image& coverage, const Image& height);

/// A connected (8-neighbour) region of pixels whose residual exceeds the threshold.
struct ImpossibleRegion {
  int u0 = 0, v0 = 0, u1 = 0, v1 = 0;  ///< bounding box in pixels, inclusive, row 0 on top
  std::size_t pixels = 0;
  double max_residual = 0;    ///< slope units
  double energy_share = 0;    ///< its residual energy as a share of the field's energy (<= non_integrable_share)
  double circulation = 0;     ///< integral of curl G over its cells, scene units (signed; > 0 counter-clockwise)
};

struct DiagnosticsOptions {
  /// A pixel belongs to a region when its residual exceeds this times the field's RMS slope.
  double region_threshold = 0.1;
  /// Regions holding less than this share of the field's energy are dropped (specks of round-off).
  double min_region_share = 1e-3;
  std::size_t max_regions = 10;  ///< the worst ones (by residual energy) are kept
};

struct Diagnostics {
  int width = 0, height = 0;
  std::size_t domain_pixels = 0;
  int components = 0;              ///< 4-connected pieces of D (each with its own free constant)
  std::size_t isolated_pixels = 0; ///< pixels of D with no 4-neighbour in D (height 0, no residual)
  std::size_t edges = 0;           ///< edges between 4-neighbours in D
  std::size_t cells = 0;           ///< 2x2 cells wholly in D (where curl is defined)
  double rms_slope = 0;            ///< RMS over the edges of the edge-averaged |G| component (slope units)
  /// Share of the field's energy sum_e G_e^2 left in the residual sum_e r_e^2, in [0, 1] when F is
  /// the least-squares height: the part of G that no height field has (0 for a gradient field).
  double non_integrable_share = 0;
  double rms_residual = 0;         ///< over the edges, slope units
  double max_residual = 0;         ///< over the pixels of residual_map, slope units
  double total_abs_curl = 0;       ///< integral of |curl G| over D, scene units (sum of |cell circulation|)
  double net_curl = 0;             ///< integral of curl G over D, scene units
  double max_abs_curl = 0;         ///< per scene unit
  double p99_abs_curl = 0;         ///< 99th percentile of |curl| over the cells, per scene unit
  double region_threshold = 0;     ///< the residual threshold used, slope units
  std::size_t region_count = 0;    ///< regions above min_region_share (before keeping max_regions)
  std::vector<ImpossibleRegion> regions;  ///< worst first
};

/// The opaque core of a domain: `coverage` with its partially covered pixels (0 < c < 0.999, an
/// antialiased silhouette) set to 0, or `coverage` itself when no pixel is opaque (a soft-alpha
/// map). A partial pixel's normal is the mean of the shape's normals over the covered part, not a
/// sample of them, and at a silhouette (steep slopes) such means are far from any gradient field:
/// on the bundled torus they carry 97 % of its apparent curl. `left_out` counts them.
Image opaque_core(const Image& coverage, std::size_t* left_out = nullptr);

/// The summary figures for `field` on `coverage` and its height `height`. Errors as poisson.h
/// (size mismatch, empty domain, non-finite G in D) and for a height of another size.
Diagnostics diagnose_field(const Image& field, const Image& coverage, const Image& height,
                           const DiagnosticsOptions& options = {});

/// Pictures a person can read (sRGB-encoded RGBA, alpha 0 outside D):
/// curl: diverging blue (clockwise, < 0) - light grey (0) - red (counter-clockwise, > 0), full
/// colour at +-scale (per scene unit);
Image curl_preview(const Image& curl, const Image& coverage, double scale);
/// height: grey levels from the lowest (black) to the highest (white) height in D;
Image height_preview(const Image& height, const Image& coverage);
/// residual: black (0) through purple and orange to yellow at `scale` (slope units) and above.
Image residual_preview(const Image& residual, const Image& coverage, double scale);

/// The colour scale curl_preview should use for these figures, per scene unit: 0.02 rms_slope / h
/// (h = 1/S, one pixel): full colour where the loop around one 2x2 cell misses by a fiftieth of the
/// typical height step between pixels. Tied to the field, not to the curl found, so a consistent
/// map stays pale instead of having its round-off stretched to full colour.
double curl_preview_scale(const Diagnostics& d);

/// The JSON report (pretty-printed): the figures above, the solver's report, and `extra`, a
/// JSON object text merged in at the top level (input, options, outputs), or "".
std::string diagnostics_json(const Diagnostics& d, const IntegrationReport& solver, const std::string& extra = "");

}  // namespace mock3d::modeling
