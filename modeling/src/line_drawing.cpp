// Raster line drawings to closed regions (line_drawing.h).
//
// Pipeline:
//  1. paper-ness Y per pixel (Rec. 709 luminance of the sRGB-encoded values; alpha < 0.5 is
//     paper, Y = 1); ink is Y < ink_threshold;
//  2. a closing of the ink (dilate, then erode with the reflected kernel, on a paper-padded
//     copy): an elliptic kernel of diameter close_gaps + 1 closes gaps up to close_gaps pixels;
//  3. 4-connected components of paper: those touching the image border are the outside,
//     those under min_area are specks (they become ink), the rest are regions;
//  4. edge samples: every paper pixel next to ink carries the local normal of the ink's edge
//     and the sub-pixel point where the edge crosses it, from the anti-aliased grey levels;
//  5. an exact Euclidean feature transform to the edge samples splits the ink between the
//     paper components it separates (each ink pixel goes to the component whose edge is
//     nearest: a Voronoi partition, the "territory" of each component);
//  6. per region R, phi = d_other - d_R (distances to the sub-pixel edges) at pixel centres is
//     traced at 0 by marching squares: the middle of every ink line around R, to sub-pixel
//     accuracy; the outer loop is smoothed along its arclength and resampled at ~1 px;
//  7. nesting from the territories: R's parent is the smallest region whose filled territory
//     covers R;
//  8. ink width: the median distance between the two opposite edges of the ink, measured at
//     the ridge of the feature transform (neighbouring pixels whose nearest edges face each
//     other).
//
// Orientation: every outline is counter-clockwise AS SEEN ON SCREEN (y down): the region lies
// to the left of the direction of travel on screen, the outward normal of a tangent t is
// (-t.y, t.x), and the shoelace sum over the y-down coordinates is negative.
#include "mock3d/modeling/line_drawing.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <glm/geometric.hpp>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <unordered_map>

#include "mock3d/core/colour.h"
#include "mock3d/core/error.h"

namespace mock3d::modeling {
namespace {

using glm::dvec2;

constexpr int kOutside = -1;           // owner of paper connected to the image border
constexpr int kSpeck = -2;             // owner of paper components under min_area (treated as ink)
constexpr double kFar = 3.0;           // |phi| is clamped to this (pixels); only its zero set matters
constexpr double kFineSpacing = 0.25;  // arclength step (pixels) of the loop that is smoothed
constexpr double kOutSpacing = 1.0;    // arclength step (pixels) of the output outline

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

dvec2 pixel_centre(int u, int v) {
  return {u + 0.5, v + 0.5};
}

// ---- 1. Paper-ness and ink ------------------------------------------------------------------

// Y in [0, 1] per pixel (CV_32F): the luminance of the encoded values (linear images are
// encoded to sRGB first); pixels with alpha < 0.5 (or non-finite samples) are paper, Y = 1.
cv::Mat paper_value(const Image& drawing) {
  cv::Mat y(drawing.height, drawing.width, CV_32F);
  const int c = drawing.channels;
  const bool linear = drawing.encoding == Encoding::Linear;
  const auto encoded = [linear](float s) { return linear ? linear_to_srgb(s) : s; };
  for (int v = 0; v < drawing.height; ++v) {
    const float* p = drawing.row(v);
    float* out = y.ptr<float>(v);
    for (int u = 0; u < drawing.width; ++u, p += c) {
      const float alpha = c == 2 ? p[1] : c >= 4 ? p[3] : 1.0f;
      float value =
          c >= 3 ? 0.2126f * encoded(p[0]) + 0.7152f * encoded(p[1]) + 0.0722f * encoded(p[2]) : encoded(p[0]);
      if (!(alpha >= 0.5f) || !std::isfinite(value)) value = 1.0f;
      out[u] = value;
    }
  }
  return y;
}

// Morphological closing of `ink` (CV_8U, 255 = ink) that closes gaps up to `gap` pixels wide.
// The erosion uses the reflected kernel so that even kernel sizes neither shift nor lose ink,
// and the image is padded with paper so that the border neither creates nor keeps ink.
cv::Mat close_gaps(const cv::Mat& ink, int gap) {
  if (gap <= 0) return ink.clone();
  const int d = gap + 1;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(d, d));
  cv::Mat reflected;
  cv::flip(kernel, reflected, -1);
  const cv::Point anchor(d / 2, d / 2), reflected_anchor(d - 1 - d / 2, d - 1 - d / 2);
  cv::Mat padded;
  cv::copyMakeBorder(ink, padded, d, d, d, d, cv::BORDER_CONSTANT, cv::Scalar(0));
  cv::dilate(padded, padded, kernel, anchor);
  cv::erode(padded, padded, reflected, reflected_anchor);
  return padded(cv::Rect(d, d, ink.cols, ink.rows)).clone();
}

// ---- 3. Paper components --------------------------------------------------------------------

struct RegionSeed {
  int component = 0;
  double area = 0;
  cv::Point first;  // its first pixel in raster order
};

struct Components {
  cv::Mat labels;                 // CV_32S: component of every paper pixel, 0 on ink
  std::vector<int> owner;         // per component: region index, kOutside or kSpeck
  std::vector<RegionSeed> seeds;  // per region
};

bool touches_border(const cv::Mat& stats, int label, int width, int height) {
  const int x = stats.at<int>(label, cv::CC_STAT_LEFT), y = stats.at<int>(label, cv::CC_STAT_TOP);
  return x == 0 || y == 0 || x + stats.at<int>(label, cv::CC_STAT_WIDTH) == width ||
         y + stats.at<int>(label, cv::CC_STAT_HEIGHT) == height;
}

Components paper_components(const cv::Mat& ink, int min_area) {
  Components c;
  cv::Mat stats, centroids;
  const int n = cv::connectedComponentsWithStats(ink == 0, c.labels, stats, centroids, 4, CV_32S);
  c.owner.assign(std::size_t(n), kSpeck);
  for (int label = 1; label < n; ++label) {
    const int area = stats.at<int>(label, cv::CC_STAT_AREA);
    if (touches_border(stats, label, ink.cols, ink.rows)) {
      c.owner[std::size_t(label)] = kOutside;
    } else if (area >= min_area) {
      c.owner[std::size_t(label)] = int(c.seeds.size());
      c.seeds.push_back({label, double(area), cv::Point(-1, -1)});
    }
  }
  for (int v = 0; v < c.labels.rows; ++v)
    for (int u = 0; u < c.labels.cols; ++u) {
      const int owner = c.owner[std::size_t(c.labels.at<int>(v, u))];
      if (c.labels.at<int>(v, u) > 0 && owner >= 0 && c.seeds[std::size_t(owner)].first.x < 0)
        c.seeds[std::size_t(owner)].first = cv::Point(u, v);
    }
  return c;
}

// ---- 4. Sub-pixel edge samples --------------------------------------------------------------

// A paper pixel next to ink: the ink's edge near it is the short segment (1 px long) through
// `point`, perpendicular to `normal` (unit, pointing from the paper into the ink).
struct EdgeSample {
  dvec2 point{0.0};
  dvec2 normal{0.0};
  int owner = kOutside;  // region index or kOutside
};

// The edge sample of paper pixel (u, v), given `toward_ink` (the sum of unit steps to its ink
// 4-neighbours). The normal is the Sobel gradient of Y (falling back to `toward_ink` where the
// gradient is flat or points the wrong way). The edge's position comes from the area under Y
// along the pixel row or column (the axis to an ink neighbour best aligned with the normal):
// with Y normalised to the local paper (the brighter of the pixel and the one behind it) and
// ink (the darkest reached descending into the ink) levels, the pixels from -1 on cover the
// row up to the edge, so the edge crosses the row at -1.5 + their sum. For an anti-aliased
// (box-filtered) straight edge this is exact at every angle (the sum along a row integrates the
// edge's coverage), where interpolating where Y crosses the threshold is off by up to 0.08 px,
// and it holds for grey ink and tinted paper. A pixel behind that is darker than this one (a
// paper channel one pixel wide) counts as paper; the descent stops where Y rises again (the far
// side of a thin line).
EdgeSample edge_sample(const cv::Mat& y, int u, int v, dvec2 toward_ink) {
  const auto at = [&](int du, int dv) {
    return double(y.at<float>(std::clamp(v + dv, 0, y.rows - 1), std::clamp(u + du, 0, y.cols - 1)));
  };
  const dvec2 gradient{(at(1, -1) - at(-1, -1)) + 2 * (at(1, 0) - at(-1, 0)) + (at(1, 1) - at(-1, 1)),
                       (at(-1, 1) - at(-1, -1)) + 2 * (at(0, 1) - at(0, -1)) + (at(1, 1) - at(1, -1))};
  dvec2 normal = glm::normalize(toward_ink);
  if (glm::length(gradient) > 1e-6 && glm::dot(-gradient, toward_ink) > 0) normal = -glm::normalize(gradient);
  // The axis: a unit step toward an ink 4-neighbour, the one closest to the normal.
  const bool along_x = toward_ink.x != 0 && (toward_ink.y == 0 || std::abs(normal.x) >= std::abs(normal.y));
  const int ax = along_x ? (toward_ink.x > 0 ? 1 : -1) : 0, ay = along_x ? 0 : (toward_ink.y > 0 ? 1 : -1);
  double line[5];  // Y at steps -1 .. 3 along the axis
  for (int k = -1; k <= 3; ++k) line[k + 1] = at(k * ax, k * ay);
  int core = 1;  // the step where the descent into the ink ends
  while (core < 3 && line[core + 2] <= line[core + 1]) ++core;
  const double paper = std::max(line[0], line[1]), ink = line[core + 1];
  double along = 0.5;  // a step between full paper and full ink
  if (paper - ink > 0.05) {
    const auto cover = [&](double value) { return std::clamp((value - ink) / (paper - ink), 0.0, 1.0); };
    along = -1.5 + (line[0] < line[1] ? 1.0 : cover(line[0]));
    for (int k = 0; k < core; ++k) along += cover(line[k + 1]);
  }
  // The edge crosses the axis at c + along * axis; keep the foot of the perpendicular from c.
  const dvec2 c = pixel_centre(u, v);
  return {c + along * glm::dot(dvec2(ax, ay), normal) * normal, normal, kOutside};
}

// Signed distance from x to the sample's edge segment: positive on the ink side.
double edge_distance(const EdgeSample& s, dvec2 x) {
  const dvec2 d = x - s.point;
  const double along = glm::dot(d, s.normal);
  const double beyond = std::max(0.0, std::abs(d.x * s.normal.y - d.y * s.normal.x) - 0.5);
  if (beyond == 0) return along;
  return std::copysign(std::sqrt(along * along + beyond * beyond), along);
}

// ---- 5. Feature transform and territories ---------------------------------------------------

// For every pixel, the index v * width + u of the nearest site (exact Euclidean distance
// between pixel centres; Felzenszwalb & Huttenlocher's lower envelope, columns then rows),
// -1 when there is no site at all.
std::vector<int> nearest_sites(const std::vector<std::uint8_t>& is_site, int width, int height) {
  const std::size_t w = std::size_t(width);
  std::vector<int> column_site(is_site.size(), -1);  // nearest site row in the same column
  for (int u = 0; u < width; ++u) {
    int last = -1;
    for (int v = 0; v < height; ++v) {
      if (is_site[std::size_t(v) * w + std::size_t(u)]) last = v;
      column_site[std::size_t(v) * w + std::size_t(u)] = last;
    }
    last = -1;
    for (int v = height - 1; v >= 0; --v) {
      const std::size_t i = std::size_t(v) * w + std::size_t(u);
      if (is_site[i]) last = v;
      if (last >= 0 && (column_site[i] < 0 || last - v < v - column_site[i])) column_site[i] = last;
    }
  }
  std::vector<int> nearest(is_site.size(), -1);
  std::vector<int> hull(w);
  std::vector<double> f(w), z(w + 1);
  for (int v = 0; v < height; ++v) {
    const int* row = column_site.data() + std::size_t(v) * w;
    int k = -1;
    for (int q = 0; q < width; ++q) {
      if (row[q] < 0) continue;
      f[std::size_t(q)] = double(row[q] - v) * double(row[q] - v) + double(q) * double(q);
      if (k < 0) {
        k = 0;
        hull[0] = q;
        z[0] = -std::numeric_limits<double>::infinity();
        z[1] = std::numeric_limits<double>::infinity();
        continue;
      }
      // Where the parabola of q drops below that of h; z[0] = -inf ends the loop at k = 0.
      const auto meet = [&](int h) { return (f[std::size_t(q)] - f[std::size_t(h)]) / (2.0 * (q - h)); };
      double s = meet(hull[std::size_t(k)]);
      while (s <= z[std::size_t(k)]) s = meet(hull[std::size_t(--k)]);
      ++k;
      hull[std::size_t(k)] = q;
      z[std::size_t(k)] = s;
      z[std::size_t(k) + 1] = std::numeric_limits<double>::infinity();
    }
    if (k < 0) continue;
    int j = 0;
    for (int u = 0; u < width; ++u) {
      while (z[std::size_t(j) + 1] < u) ++j;
      const int q = hull[std::size_t(j)];
      nearest[std::size_t(v) * w + std::size_t(u)] = row[q] * width + q;
    }
  }
  return nearest;
}

// Everything the tracing needs, per pixel (index v * width + u).
struct Field {
  int width = 0, height = 0;
  std::vector<EdgeSample> samples;
  std::vector<int> site;  // edge sample giving the pixel's distance to its own paper; -1 deep in paper
  std::vector<std::uint8_t> paper;
  cv::Mat territory;            // CV_32S: region index or kOutside; every pixel belongs to one
  std::vector<cv::Rect> boxes;  // per region: bounding box of its territory
};

// The sum of unit steps from paper pixel (u, v) to its ink 4-neighbours; with ink on opposite
// sides only (a paper channel 1 px wide), the step to the first of them; 0 with no ink around.
dvec2 toward_ink(const Field& f, int u, int v) {
  const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
  dvec2 sum{0.0}, first{0.0};
  for (int k = 0; k < 4; ++k) {
    const int uu = u + du[k], vv = v + dv[k];
    if (uu < 0 || vv < 0 || uu >= f.width || vv >= f.height) continue;
    if (f.paper[std::size_t(vv) * std::size_t(f.width) + std::size_t(uu)]) continue;
    sum += dvec2(du[k], dv[k]);
    if (first == dvec2(0.0)) first = dvec2(du[k], dv[k]);
  }
  return sum == dvec2(0.0) ? first : sum;
}

// Every pixel's site and territory (the owner of the paper whose edge is nearest), and each
// region's bounding box.
void assign_territories(Field& f, const Components& comps, const std::vector<int>& sample_of,
                        const std::vector<int>& nearest) {
  f.site.assign(sample_of.size(), -1);
  f.territory = cv::Mat(f.height, f.width, CV_32S);
  std::vector<cv::Point> lo(comps.seeds.size(), {f.width, f.height}), hi(comps.seeds.size(), {-1, -1});
  for (int v = 0; v < f.height; ++v)
    for (int u = 0; u < f.width; ++u) {
      const std::size_t i = std::size_t(v) * std::size_t(f.width) + std::size_t(u);
      int owner = kOutside;
      if (f.paper[i]) {
        f.site[i] = sample_of[i];
        owner = comps.owner[std::size_t(comps.labels.at<int>(v, u))];
      } else if (nearest[i] >= 0) {
        f.site[i] = sample_of[std::size_t(nearest[i])];
        owner = f.samples[std::size_t(f.site[i])].owner;
      }
      f.territory.at<int>(v, u) = owner;
      if (owner < 0) continue;
      cv::Point& l = lo[std::size_t(owner)];
      cv::Point& h = hi[std::size_t(owner)];
      l = {std::min(l.x, u), std::min(l.y, v)};
      h = {std::max(h.x, u), std::max(h.y, v)};
    }
  f.boxes.resize(comps.seeds.size());
  for (std::size_t r = 0; r < f.boxes.size(); ++r) f.boxes[r] = cv::Rect(lo[r], hi[r] + cv::Point(1, 1));
}

Field build_field(const cv::Mat& y, const cv::Mat& ink, const Components& comps, double threshold) {
  Field f;
  f.width = ink.cols;
  f.height = ink.rows;
  const std::size_t n = std::size_t(f.width) * std::size_t(f.height);
  f.paper.assign(n, 0);
  cv::Mat y_ink = y.clone();  // Y as the edges see it: ink made by the closing or from specks is ink
  for (int v = 0; v < f.height; ++v)
    for (int u = 0; u < f.width; ++u) {
      const int label = comps.labels.at<int>(v, u);
      const bool paper = label > 0 && comps.owner[std::size_t(label)] != kSpeck;
      f.paper[std::size_t(v) * std::size_t(f.width) + std::size_t(u)] = paper;
      if (!paper && double(y_ink.at<float>(v, u)) >= threshold) y_ink.at<float>(v, u) = 0.0f;
    }
  std::vector<std::uint8_t> is_site(n, 0);
  std::vector<int> sample_of(n, -1);
  for (int v = 0; v < f.height; ++v)
    for (int u = 0; u < f.width; ++u) {
      const std::size_t i = std::size_t(v) * std::size_t(f.width) + std::size_t(u);
      const dvec2 direction = f.paper[i] ? toward_ink(f, u, v) : dvec2(0.0);
      if (direction == dvec2(0.0)) continue;
      EdgeSample s = edge_sample(y_ink, u, v, direction);
      s.owner = comps.owner[std::size_t(comps.labels.at<int>(v, u))];
      sample_of[i] = int(f.samples.size());
      f.samples.push_back(s);
      is_site[i] = 1;
    }
  assign_territories(f, comps, sample_of, nearest_sites(is_site, f.width, f.height));
  return f;
}

// ---- 6. The middle of the ink: phi and marching squares -------------------------------------

// phi = d_other - d_R at the centre of pixel (u, v), clamped to [-kFar, kFar]: positive on R's
// side of the middle of the ink. The pixel's own distance comes from its own site, the
// distance to the other side from the sites of its 8 neighbours across the territory border
// (the standard neighbour estimate of a Voronoi boundary).
double phi_at(const Field& f, int region, int u, int v) {
  if (u < 0 || v < 0 || u >= f.width || v >= f.height) return -kFar;
  const std::size_t i = std::size_t(v) * std::size_t(f.width) + std::size_t(u);
  const bool inside = f.territory.at<int>(v, u) == region;
  const dvec2 c = pixel_centre(u, v);
  const double own = f.site[i] >= 0 ? edge_distance(f.samples[std::size_t(f.site[i])], c) : -kFar;
  double across = std::numeric_limits<double>::infinity();
  for (int dv = -1; dv <= 1; ++dv)
    for (int du = -1; du <= 1; ++du) {
      const int uu = u + du, vv = v + dv;
      if ((du == 0 && dv == 0) || uu < 0 || vv < 0 || uu >= f.width || vv >= f.height) continue;
      const std::size_t j = std::size_t(vv) * std::size_t(f.width) + std::size_t(uu);
      if ((f.territory.at<int>(vv, uu) == region) == inside || f.site[j] < 0) continue;
      across = std::min(across, edge_distance(f.samples[std::size_t(f.site[j])], c));
    }
  if (!std::isfinite(across)) return inside ? kFar : -kFar;
  return std::clamp(inside ? across - own : own - across, -kFar, kFar);
}

// Closed loops of the zero set of `phi` (samples at (origin + (i, j)) + 0.5, row-major, gw x gh;
// the outer ring of samples must be negative). Each loop keeps the positive side on its left as
// seen on screen (counter-clockwise around positive areas, clockwise around holes).
std::vector<std::vector<dvec2>> marching_squares(const std::vector<double>& phi, int gw, int gh, cv::Point origin) {
  // Edge ids: 2 (j gw + i) for the edge from sample (i, j) to (i + 1, j), + 1 for (i, j) to (i, j + 1).
  const auto horizontal = [gw](int i, int j) { return 2 * (std::int64_t(j) * gw + i); };
  const auto vertical = [gw](int i, int j) { return 2 * (std::int64_t(j) * gw + i) + 1; };
  const auto value = [&](int i, int j) { return phi[std::size_t(j) * std::size_t(gw) + std::size_t(i)]; };
  std::unordered_map<std::int64_t, std::int64_t> next;
  std::unordered_map<std::int64_t, dvec2> where;
  for (int j = 0; j + 1 < gh; ++j)
    for (int i = 0; i + 1 < gw; ++i) {
      // Corners clockwise on screen: top-left, top-right, bottom-right, bottom-left; edge k joins
      // corner k to corner k + 1.
      const int ci[4] = {i, i + 1, i + 1, i}, cj[4] = {j, j, j + 1, j + 1};
      const std::int64_t edge[4] = {horizontal(i, j), vertical(i + 1, j), horizontal(i, j + 1), vertical(i, j)};
      double p[4];
      bool in[4];
      for (int k = 0; k < 4; ++k) {
        p[k] = value(ci[k], cj[k]);
        in[k] = p[k] > 0;
      }
      int entering[2], leaving[2], ne = 0, nl = 0;
      for (int k = 0; k < 4; ++k) {
        const int k1 = (k + 1) % 4;
        if (in[k] == in[k1]) continue;
        (in[k1] ? entering[ne++] : leaving[nl++]) = k;
        const double t = p[k] / (p[k] - p[k1]);
        const dvec2 a = dvec2(origin.x + ci[k] + 0.5, origin.y + cj[k] + 0.5);
        const dvec2 b = dvec2(origin.x + ci[k1] + 0.5, origin.y + cj[k1] + 0.5);
        where[edge[k]] = a + t * (b - a);
      }
      if (ne == 0) continue;
      // Each run of inside corners (clockwise) starts at an entering edge and ends at a leaving
      // one; the segment runs from the entering to the leaving edge. A saddle whose centre is
      // inside joins each entering edge to the leaving edge before it instead.
      const bool joined = ne == 2 && (p[0] + p[1] + p[2] + p[3]) > 0;
      const auto steps = [joined](int from, int to) { return joined ? (from - to + 4) % 4 : (to - from + 4) % 4; };
      for (int e = 0; e < ne; ++e) {
        int best = 0;
        for (int l = 1; l < nl; ++l)
          if (steps(entering[e], leaving[l]) < steps(entering[e], leaving[best])) best = l;
        next[edge[entering[e]]] = edge[leaving[best]];
      }
    }
  std::vector<std::vector<dvec2>> loops;
  std::unordered_map<std::int64_t, bool> used;
  for (const auto& [start, unused] : next) {
    if (used[start]) continue;
    std::vector<dvec2> loop;
    for (std::int64_t e = start; !used[e];) {
      used[e] = true;
      loop.push_back(where[e]);
      const auto it = next.find(e);
      if (it == next.end()) break;
      e = it->second;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

// Shoelace sum over y-down coordinates: negative for a loop counter-clockwise on screen.
double signed_area(const std::vector<dvec2>& loop) {
  double sum = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const dvec2 a = loop[i], b = loop[(i + 1) % loop.size()];
    sum += a.x * b.y - b.x * a.y;
  }
  return 0.5 * sum;
}

// The outer loop (counter-clockwise on screen, largest) of the zero set of phi around `region`.
std::vector<dvec2> outer_middle_loop(const Field& f, int region) {
  const cv::Rect box = f.boxes[std::size_t(region)];
  const cv::Point origin(box.x - 2, box.y - 2);
  const int gw = box.width + 4, gh = box.height + 4;
  std::vector<double> phi(std::size_t(gw) * std::size_t(gh), -kFar);
  for (int j = 1; j + 1 < gh; ++j)
    for (int i = 1; i + 1 < gw; ++i)
      phi[std::size_t(j) * std::size_t(gw) + std::size_t(i)] = phi_at(f, region, origin.x + i, origin.y + j);
  std::vector<dvec2> best;
  double best_area = 0;
  for (auto& loop : marching_squares(phi, gw, gh, origin)) {
    const double area = signed_area(loop);
    if (area < best_area) {
      best_area = area;
      best = std::move(loop);
    }
  }
  return best;
}

// ---- Smoothing and resampling of closed curves ----------------------------------------------

// n points evenly spaced along the arclength of the closed polygon `loop`, starting at loop[0].
std::vector<dvec2> resample_closed(const std::vector<dvec2>& loop, int n) {
  std::vector<double> at(loop.size() + 1, 0.0);
  for (std::size_t i = 0; i < loop.size(); ++i) at[i + 1] = at[i] + glm::length(loop[(i + 1) % loop.size()] - loop[i]);
  const double total = at.back();
  std::vector<dvec2> out;
  out.reserve(std::size_t(n));
  std::size_t seg = 0;
  for (int k = 0; k < n; ++k) {
    const double s = total * k / n;
    while (seg + 1 < loop.size() && at[seg + 1] <= s) ++seg;
    const double len = at[seg + 1] - at[seg];
    const double t = len > 0 ? (s - at[seg]) / len : 0.0;
    out.push_back(loop[seg] + t * (loop[(seg + 1) % loop.size()] - loop[seg]));
  }
  return out;
}

double closed_length(const std::vector<dvec2>& loop) {
  double total = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) total += glm::length(loop[(i + 1) % loop.size()] - loop[i]);
  return total;
}

// Circular convolution of evenly spaced points with a Gaussian of `sigma` samples.
std::vector<dvec2> gaussian_closed(const std::vector<dvec2>& points, double sigma) {
  if (sigma <= 0 || points.size() < 3) return points;
  const int n = int(points.size());
  const int radius = int(std::ceil(3 * sigma));
  std::vector<double> weight(std::size_t(2 * radius + 1));
  double sum = 0;
  for (int k = -radius; k <= radius; ++k) {
    weight[std::size_t(k + radius)] = std::exp(-0.5 * k * k / (sigma * sigma));
    sum += weight[std::size_t(k + radius)];
  }
  std::vector<dvec2> out(points.size(), dvec2(0.0));
  for (int i = 0; i < n; ++i) {
    dvec2 acc(0.0);
    for (int k = -radius; k <= radius; ++k)
      acc += weight[std::size_t(k + radius)] * points[std::size_t(((i + k) % n + n) % n)];
    out[std::size_t(i)] = acc / sum;
  }
  return out;
}

// The outline: the loop smoothed with a Gaussian of `sigma` pixels of arclength, resampled at
// ~1 px, with the unit tangents of the smoothed curve (central differences) at every point, so
// neighbouring segments share their tangent at the point they share.
Polyline smooth_outline(const std::vector<dvec2>& loop, double sigma) {
  Polyline out;
  out.closed = true;
  const double length = closed_length(loop);
  if (loop.size() < 3 || !(length > 0)) return out;
  const int fine_n = std::max(24, int(std::lround(length / kFineSpacing)));
  const std::vector<dvec2> fine = gaussian_closed(resample_closed(loop, fine_n), sigma * fine_n / length);
  const int n = std::max(8, int(std::lround(closed_length(fine) / kOutSpacing)));
  out.points = resample_closed(fine, n);
  std::vector<dvec2> tangent(std::size_t(n), dvec2(0.0));
  for (int i = 0; i < n; ++i) {
    const dvec2 d = out.points[std::size_t((i + 1) % n)] - out.points[std::size_t((i + n - 1) % n)];
    tangent[std::size_t(i)] = glm::length(d) > 0 ? glm::normalize(d) : dvec2(1.0, 0.0);
  }
  out.tangents.resize(std::size_t(n));
  for (int i = 0; i < n; ++i)
    out.tangents[std::size_t(i)] = {tangent[std::size_t(i)], tangent[std::size_t((i + 1) % n)]};
  return out;
}

// ---- 7. Nesting -----------------------------------------------------------------------------

// parent[r]: the smallest region whose territory, holes filled, covers region r's first pixel.
std::vector<int> region_parents(const Field& f, const Components& comps) {
  const std::size_t n = comps.seeds.size();
  std::vector<int> parent(n, -1);
  std::vector<double> parent_area(n, std::numeric_limits<double>::infinity());
  for (std::size_t r = 0; r < n; ++r) {
    const cv::Rect box = f.boxes[r];
    cv::Mat mine;  // padded with one pixel of "not mine" so that contours may touch the box
    cv::copyMakeBorder(f.territory(box) == int(r), mine, 1, 1, 1, 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mine, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, cv::Point(-1, -1));
    cv::Mat filled = cv::Mat::zeros(box.size(), CV_8U);
    cv::drawContours(filled, contours, -1, cv::Scalar(255), cv::FILLED);
    const double area = cv::countNonZero(filled);
    for (std::size_t c = 0; c < n; ++c) {
      const cv::Point p = comps.seeds[c].first;
      if (c == r || !box.contains(p) || !filled.at<std::uint8_t>(p - box.tl())) continue;
      if (area < parent_area[c]) {
        parent_area[c] = area;
        parent[c] = int(r);
      }
    }
  }
  return parent;
}

// ---- 8. Ink width ---------------------------------------------------------------------------

// Median over neighbouring pixel pairs whose nearest edges face each other (the ridge of the
// ink) of the distance between those two edges.
double median_ink_width(const Field& f) {
  std::vector<double> widths;
  const auto pair_width = [&](std::size_t i, std::size_t j) {
    if ((f.paper[i] && f.paper[j]) || f.site[i] < 0 || f.site[j] < 0 || f.site[i] == f.site[j]) return;
    const EdgeSample& a = f.samples[std::size_t(f.site[i])];
    const EdgeSample& b = f.samples[std::size_t(f.site[j])];
    if (glm::dot(a.normal, b.normal) > -0.5) return;
    const double w = 0.5 * (glm::dot(b.point - a.point, a.normal) + glm::dot(a.point - b.point, b.normal));
    if (w > 0) widths.push_back(w);
  };
  const std::size_t w = std::size_t(f.width);
  for (int v = 0; v < f.height; ++v)
    for (int u = 0; u < f.width; ++u) {
      const std::size_t i = std::size_t(v) * w + std::size_t(u);
      if (u + 1 < f.width) pair_width(i, i + 1);
      if (v + 1 < f.height) pair_width(i, i + w);
    }
  if (widths.empty()) return 0;
  const auto mid = widths.begin() + std::ptrdiff_t(widths.size() / 2);
  std::nth_element(widths.begin(), mid, widths.end());
  return *mid;
}

}  // namespace

LineDrawing trace_line_drawing(const Image& drawing, const LineDrawingOptions& options, const std::string& source) {
  if (drawing.empty() || drawing.pixels.size() < drawing.pixel_count() * std::size_t(drawing.channels))
    fail(source,
         "the drawing is empty (" + std::to_string(drawing.width) + "x" + std::to_string(drawing.height) + " pixels)");
  const double threshold = options.ink_threshold;
  const cv::Mat y = paper_value(drawing);
  cv::Mat ink = y < threshold;
  if (cv::countNonZero(ink) == 0)
    fail(source, "no ink below the threshold " + number(threshold) +
                     ": is this a line drawing (dark lines on light paper)? try --ink-threshold");
  ink = close_gaps(ink, std::max(0, options.close_gaps));
  const Components comps = paper_components(ink, std::max(1, options.min_area));
  if (comps.seeds.empty())
    fail(source, "no closed region: draw closed outlines; gaps wider than " +
                     std::to_string(std::max(0, options.close_gaps)) + " pixels leave a region open");
  const Field field = build_field(y, ink, comps, threshold);
  const std::vector<int> parent = region_parents(field, comps);

  // Depths, then parents before children (stable: otherwise in raster order of first pixels).
  const std::size_t n = comps.seeds.size();
  std::vector<int> depth(n, 0);
  for (std::size_t r = 0; r < n; ++r)
    for (int p = parent[r]; p >= 0 && depth[r] <= int(n); p = parent[std::size_t(p)]) ++depth[r];
  std::vector<int> order(n);
  for (std::size_t r = 0; r < n; ++r) order[r] = int(r);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return depth[std::size_t(a)] < depth[std::size_t(b)]; });
  std::vector<int> index_of(n);
  for (std::size_t k = 0; k < n; ++k) index_of[std::size_t(order[k])] = int(k);

  LineDrawing out;
  out.width = drawing.width;
  out.height = drawing.height;
  out.ink_width = median_ink_width(field);
  const double sigma = std::isfinite(options.smoothing) ? std::max(0.0, options.smoothing) : 0.0;
  for (const int r : order) {
    DrawingRegion region;
    region.outline = smooth_outline(outer_middle_loop(field, r), sigma);
    region.depth = depth[std::size_t(r)];
    region.parent = parent[std::size_t(r)] >= 0 ? index_of[std::size_t(parent[std::size_t(r)])] : -1;
    region.area = comps.seeds[std::size_t(r)].area;
    out.regions.push_back(std::move(region));
  }
  return out;
}

}  // namespace mock3d::modeling
