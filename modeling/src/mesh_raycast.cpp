#include "mock3d/modeling/mesh_raycast.h"

#include <algorithm>
#include <cmath>

#include "mock3d/core/glsl_math.h"

namespace mock3d::modeling {
namespace {

constexpr int kTile = 8;  // pixels per tile side

struct Triangle {
  glm::dvec3 p[3];
  glm::dvec3 n[3];
  double area2 = 0.0;  // twice the signed area of the xy projection: > 0 when the winding faces +z
};

double cross2(const glm::dvec2& a, const glm::dvec2& b) { return a.x * b.y - a.y * b.x; }

// Triangles of `mesh` binned into tiles of the W x H output by their pixel footprint.
struct TileGrid {
  int tiles_x = 0, tiles_y = 0;
  std::vector<Triangle> triangles;
  std::vector<std::vector<std::uint32_t>> bins;

  TileGrid(const Mesh& mesh, int w, int h) : tiles_x((w + kTile - 1) / kTile), tiles_y((h + kTile - 1) / kTile) {
    bins.resize(std::size_t(tiles_x) * std::size_t(tiles_y));
    const std::vector<glm::dvec3> normals = oriented_corner_normals(mesh);
    const double s = std::max(w, h);
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      Triangle t;
      for (int k = 0; k < 3; ++k) {
        t.p[k] = mesh.positions[mesh.faces[f][std::size_t(k)]];
        t.n[k] = normals[3 * f + std::size_t(k)];
      }
      t.area2 = cross2(glm::dvec2(t.p[1] - t.p[0]), glm::dvec2(t.p[2] - t.p[0]));
      if (std::abs(t.area2) < 1e-300) continue;  // edge-on: covers no sample
      double u0 = HUGE_VAL, u1 = -HUGE_VAL, v0 = HUGE_VAL, v1 = -HUGE_VAL;
      for (const glm::dvec3& p : t.p) {  // pixel footprint, one pixel of slack for sample offsets
        u0 = std::min(u0, p.x * s), u1 = std::max(u1, p.x * s);
        v0 = std::min(v0, h - p.y * s), v1 = std::max(v1, h - p.y * s);
      }
      const int tu0 = std::clamp(int(std::floor((u0 - 1) / kTile)), 0, tiles_x - 1);
      const int tu1 = std::clamp(int(std::floor((u1 + 1) / kTile)), 0, tiles_x - 1);
      const int tv0 = std::clamp(int(std::floor((v0 - 1) / kTile)), 0, tiles_y - 1);
      const int tv1 = std::clamp(int(std::floor((v1 + 1) / kTile)), 0, tiles_y - 1);
      if (u1 < -1 || v1 < -1 || u0 > w + 1 || v0 > h + 1) continue;  // outside the frame
      const auto index = std::uint32_t(triangles.size());
      triangles.push_back(t);
      for (int tv = tv0; tv <= tv1; ++tv)
        for (int tu = tu0; tu <= tu1; ++tu) bins[std::size_t(tv) * std::size_t(tiles_x) + std::size_t(tu)].push_back(index);
    }
  }
};

struct SampleResult {
  bool hit = false;
  glm::dvec3 normal{0.0, 0.0, 1.0};
  double depth = 0.0, thickness = 0.0;
};

// Casts the ray through scene point q of the frame against the triangles of one tile.
SampleResult cast(const TileGrid& grid, const std::vector<std::uint32_t>& bin, const glm::dvec2& q,
                  const BakeOptions& options, std::vector<double>& depths) {
  SampleResult r;
  depths.clear();
  double front = -HUGE_VAL;
  glm::dvec3 front_normal(0.0);
  double front_facing = 1.0;
  for (std::uint32_t i : bin) {
    const Triangle& t = grid.triangles[i];
    const glm::dvec2 a(t.p[0]), b(t.p[1]), c(t.p[2]);
    const double w0 = cross2(b - q, c - q) / t.area2, w1 = cross2(c - q, a - q) / t.area2, w2 = 1.0 - w0 - w1;
    constexpr double kEdge = -1e-12;  // inclusive edges
    if (w0 < kEdge || w1 < kEdge || w2 < kEdge) continue;
    const double z = w0 * t.p[0].z + w1 * t.p[1].z + w2 * t.p[2].z;
    depths.push_back(z);
    if (z > front) {
      front = z;
      front_normal = w0 * t.n[0] + w1 * t.n[1] + w2 * t.n[2];
      front_facing = t.area2 > 0.0 ? 1.0 : -1.0;
    }
  }
  if (depths.empty()) return r;
  double behind = -1.0;  // "no surface", as the GPU keeps it
  for (double z : depths) {
    if (z >= front - options.peel_epsilon) continue;
    if (behind < 0.0) behind = z;
    else behind = options.thickness == ThicknessMode::FirstLayer ? std::max(behind, z) : std::min(behind, z);
  }
  r.hit = true;
  r.normal = glsl::baked_front_normal(front_normal, front_facing);
  r.depth = front;
  r.thickness = glsl::baked_thickness(front, behind);
  return r;
}

}  // namespace

BakeAccumulation raycast_accumulate(const Mesh& fitted, const BakeOptions& options) {
  check_bake_options(options);
  const int w = options.width, h = options.height, K = options.supersample;
  BakeAccumulation acc;
  acc.normal_count = Image(w, h, 4);
  acc.thickness_depth = Image(w, h, 4);
  acc.samples = K * K;
  const TileGrid grid(fitted, w, h);
  const glm::dvec2 size(w, h);
  std::vector<double> depths;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const auto& bin = grid.bins[std::size_t(v / kTile) * std::size_t(grid.tiles_x) + std::size_t(u / kTile)];
      if (bin.empty()) continue;
      for (int j = 0; j < K; ++j)
        for (int i = 0; i < K; ++i) {
          const glm::dvec2 pixel(u + 0.5 + bake_sample_offset(i, K), v + 0.5 + bake_sample_offset(j, K));
          const SampleResult s = cast(grid, bin, glsl::pixel_to_scene(pixel, size), options, depths);
          if (!s.hit) continue;
          for (int c = 0; c < 3; ++c) acc.normal_count.at(u, v, c) += float(s.normal[c]);
          acc.normal_count.at(u, v, 3) += 1.0f;
          acc.thickness_depth.at(u, v, 0) += float(s.thickness);
          acc.thickness_depth.at(u, v, 1) += float(s.depth);
        }
    }
  return acc;
}

BakedMaps raycast_bake(const Mesh& fitted, const BakeOptions& options) {
  return finish_bake(raycast_accumulate(fitted, options), options);
}

}  // namespace mock3d::modeling
