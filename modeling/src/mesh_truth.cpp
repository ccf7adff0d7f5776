#include "mock3d/modeling/mesh_truth.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <thread>

#include <glm/geometric.hpp>

#include "mock3d/core/error.h"

namespace mock3d::modeling {
namespace {

constexpr std::uint32_t kLeafSize = 4;

/// Slab test of a ray against a box: whether it meets the box with t in [t0, t1].
bool meets_box(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& o, const glm::dvec3& inv, double t0, double t1) {
  for (int a = 0; a < 3; ++a) {
    double n = (lo[a] - o[a]) * inv[a], f = (hi[a] - o[a]) * inv[a];
    if (n > f) std::swap(n, f);
    t0 = std::max(t0, n);
    t1 = std::min(t1, f);
    if (t0 > t1) return false;
  }
  return true;
}

/// A well-spread point of the unit square: sample i of n (Hammersley), shifted by (s0, s1) modulo 1.
void hammersley(int i, int n, double s0, double s1, double& x, double& y) {
  std::uint32_t b = std::uint32_t(i);
  b = (b << 16) | (b >> 16);
  b = ((b & 0x55555555u) << 1) | ((b & 0xAAAAAAAAu) >> 1);
  b = ((b & 0x33333333u) << 2) | ((b & 0xCCCCCCCCu) >> 2);
  b = ((b & 0x0F0F0F0Fu) << 4) | ((b & 0xF0F0F0F0u) >> 4);
  b = ((b & 0x00FF00FFu) << 8) | ((b & 0xFF00FF00u) >> 8);
  x = std::fmod((i + 0.5) / n + s0, 1.0);
  y = std::fmod(double(b) / 4294967296.0 + s1, 1.0);
}

double hash01(std::uint32_t a, std::uint32_t b) {
  std::uint32_t h = a * 0x9E3779B1u ^ (b + 0x7F4A7C15u) * 0x85EBCA77u;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  return double(h & 0xFFFFFFu) / double(0x1000000);
}

/// An orthonormal frame (t, b) around unit n.
void frame_of(const glm::dvec3& n, glm::dvec3& t, glm::dvec3& b) {
  const glm::dvec3 a = std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
  t = glm::normalize(glm::cross(a, n));
  b = glm::cross(n, t);
}

template <class F>
void parallel_rows(int h, int threads, F&& row) {
  int n = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  n = std::clamp(n, 1, std::max(1, h));
  std::vector<std::thread> pool;
  for (int t = 0; t < n; ++t)
    pool.emplace_back([&, t] {
      for (int v = t; v < h; v += n) row(v);
    });
  for (std::thread& th : pool) th.join();
}

}  // namespace

MeshRayTracer::MeshRayTracer(const Mesh& mesh) {
  std::vector<Tri> all;
  std::vector<glm::dvec3> centroids;
  all.reserve(mesh.faces.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    const glm::dvec3 a = mesh.positions[face[0]], b = mesh.positions[face[1]], c = mesh.positions[face[2]];
    if (glm::length(glm::cross(b - a, c - a)) <= 0.0) continue;  // no area: never hit
    all.push_back({a, b - a, c - a, std::uint32_t(f)});
    centroids.push_back((a + b + c) / 3.0);
  }
  if (all.empty()) fail("mesh truth", "the mesh has no faces with an area");
  std::vector<std::uint32_t> order(all.size());
  std::iota(order.begin(), order.end(), 0u);
  nodes_.reserve(2 * all.size() / kLeafSize + 1);
  build(order, 0, std::uint32_t(order.size()), centroids, all);
  tri_.reserve(all.size());
  for (std::uint32_t i : order) tri_.push_back(all[i]);
}

std::uint32_t MeshRayTracer::build(std::vector<std::uint32_t>& order, std::uint32_t begin, std::uint32_t end,
                                   const std::vector<glm::dvec3>& centroids, const std::vector<Tri>& all) {
  const auto index = std::uint32_t(nodes_.size());
  nodes_.push_back({});
  glm::dvec3 lo(HUGE_VAL), hi(-HUGE_VAL), clo(HUGE_VAL), chi(-HUGE_VAL);
  for (std::uint32_t i = begin; i < end; ++i) {
    const Tri& t = all[order[i]];
    for (const glm::dvec3& p : {t.a, t.a + t.e1, t.a + t.e2}) lo = glm::min(lo, p), hi = glm::max(hi, p);
    clo = glm::min(clo, centroids[order[i]]);
    chi = glm::max(chi, centroids[order[i]]);
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  if (end - begin <= kLeafSize) {
    nodes_[index].first = begin;
    nodes_[index].count = end - begin;
    return index;
  }
  const glm::dvec3 ext = chi - clo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) { return centroids[a][axis] < centroids[b][axis]; });
  build(order, begin, mid, centroids, all);  // the left child is index + 1
  const std::uint32_t right = build(order, mid, end, centroids, all);
  nodes_[index].first = right;
  nodes_[index].count = 0;
  return index;
}

template <bool AnyHit>
std::optional<MeshRayTracer::Hit> MeshRayTracer::trace(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max) const {
  const glm::dvec3 inv(1.0 / d.x, 1.0 / d.y, 1.0 / d.z);
  std::optional<Hit> best;
  double t_best = t_max;
  std::uint32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!meets_box(n.lo, n.hi, o, inv, t_min, t_best)) continue;
    if (n.count == 0) {
      const std::uint32_t self = std::uint32_t(&n - nodes_.data());
      stack[top++] = n.first;
      stack[top++] = self + 1;
      continue;
    }
    for (std::uint32_t i = n.first; i < n.first + n.count; ++i) {
      const Tri& t = tri_[i];
      const glm::dvec3 p = glm::cross(d, t.e2);
      const double det = glm::dot(t.e1, p);
      if (std::abs(det) < 1e-300) continue;  // the ray runs in the triangle's plane
      const double inv_det = 1.0 / det;
      const glm::dvec3 s = o - t.a;
      const double b1 = glm::dot(s, p) * inv_det;
      if (b1 < 0.0 || b1 > 1.0) continue;
      const glm::dvec3 q = glm::cross(s, t.e1);
      const double b2 = glm::dot(d, q) * inv_det;
      if (b2 < 0.0 || b1 + b2 > 1.0) continue;
      const double tt = glm::dot(t.e2, q) * inv_det;
      if (tt <= t_min || tt >= t_best) continue;
      best = Hit{tt, t.face, b1, b2};
      if (AnyHit) return best;
      t_best = tt;
    }
  }
  return best;
}

std::optional<MeshRayTracer::Hit> MeshRayTracer::nearest(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max) const {
  return trace<false>(o, d, t_min, t_max);
}

bool MeshRayTracer::occluded(const glm::dvec3& o, const glm::dvec3& d, double t_min, double t_max) const {
  return trace<true>(o, d, t_min, t_max).has_value();
}

MeshTruth mesh_truth(const Mesh& fitted, const std::vector<Light>& lights, const TruthOptions& options) {
  const int w = options.width, h = options.height, L = int(lights.size());
  if (w < 1 || h < 1 || w > 16384 || h > 16384) fail("mesh truth", "sizes are 1 to 16384 pixels per side");
  if (L < 1 || L > 4) fail("mesh truth", "1 to 4 lights");
  if (options.ao_rays < 1 || options.ao_rays > 4096) fail("mesh truth", "ao_rays must be 1 to 4096");
  const MeshRayTracer tracer(fitted);
  const std::vector<glm::dvec3> corner = oriented_corner_normals(fitted);
  MeshTruth out;
  out.coverage = Image(w, h, 1, 0.0f, Encoding::Data);
  out.position = Image(w, h, 3, 0.0f, Encoding::Data);
  out.normal = Image(w, h, 3, 0.0f, Encoding::Data);
  out.lambert = Image(w, h, L, 0.0f, Encoding::Data);
  out.visible = Image(w, h, L, 1.0f, Encoding::Data);
  out.ao = Image(w, h, 1, 1.0f, Encoding::Data);
  const double S = std::max(w, h);
  const glm::dvec3 view(0.0, 0.0, -1.0);
  const double near = options.near_pixels / S;
  parallel_rows(h, options.threads, [&](int v) {
    for (int u = 0; u < w; ++u) {
      const glm::dvec3 o((u + 0.5) / S, (h - v - 0.5) / S, 4.0);
      const auto hit = tracer.nearest(o, view, 0.0, HUGE_VAL);
      if (!hit) continue;
      const auto& face = fitted.faces[hit->face];
      const glm::dvec3 a = fitted.positions[face[0]], b = fitted.positions[face[1]], c = fitted.positions[face[2]];
      const glm::dvec3 X = o + hit->t * view;
      glm::dvec3 ng = glm::normalize(glm::cross(b - a, c - a));
      if (ng.z < 0.0) ng = -ng;  // the side the viewer sees
      const double b0 = 1.0 - hit->b1 - hit->b2;
      glm::dvec3 n = b0 * corner[3 * hit->face] + hit->b1 * corner[3 * hit->face + 1] + hit->b2 * corner[3 * hit->face + 2];
      n = glm::length(n) > 0.0 ? glm::normalize(n) : ng;
      if (glm::dot(n, ng) < 0.0) n = -n;
      out.coverage.at(u, v) = 1.0f;
      for (int k = 0; k < 3; ++k) out.position.at(u, v, k) = float(X[k]), out.normal.at(u, v, k) = float(n[k]);
      const glm::dvec3 start = X + options.bias * ng;
      for (int k = 0; k < L; ++k) {
        const Light& l = lights[std::size_t(k)];
        glm::dvec3 to = l.type == LightType::Point ? l.position - X : l.direction;
        const double r = glm::length(to);
        if (!(r > 0.0)) continue;
        to /= r;
        const double cosine = std::max(0.0, glm::dot(n, to));
        out.lambert.at(u, v, k) = float(l.type == LightType::Point ? cosine / (r * r) : cosine);
        const double reach = l.type == LightType::Point ? r : double(INFINITY);
        // Occluders nearer than `near` along the ray do not count: a polyhedron grazed near its
        // terminator would otherwise shadow itself on its neighbouring facets.
        const bool lit = cosine > 0.0 && !tracer.occluded(start, to, near, reach);
        out.visible.at(u, v, k) = lit ? 1.0f : 0.0f;
      }
      glm::dvec3 t, bt;
      frame_of(n, t, bt);
      const double s0 = hash01(std::uint32_t(u), std::uint32_t(v)), s1 = hash01(std::uint32_t(v) + 7919u, std::uint32_t(u));
      int open = 0;
      for (int i = 0; i < options.ao_rays; ++i) {
        double x, y;
        hammersley(i, options.ao_rays, s0, s1, x, y);
        const double rr = std::sqrt(x), phi = 2.0 * M_PI * y;  // cosine-weighted (Malley)
        const glm::dvec3 dir = rr * std::cos(phi) * t + rr * std::sin(phi) * bt + std::sqrt(std::max(0.0, 1.0 - x)) * n;
        // A ray into the face (by its true normal: the shading normal can lean past it) is blocked by the face itself.
        if (glm::dot(dir, ng) > 0.0 && !tracer.occluded(start, dir, near, options.ao_distance)) ++open;
      }
      out.ao.at(u, v) = float(double(open) / options.ao_rays);
    }
  });
  return out;
}

}  // namespace mock3d::modeling
