#include "diffusion.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <mutex>
#include <thread>

#include "multigrid.h"

namespace mock3d::modeling::detail {

namespace {

// 64-bit FNV-1a over words, for problem fingerprints.
struct Hasher {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* data, std::size_t n) {
    const unsigned char* p = static_cast<const unsigned char*>(data);
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
      std::uint64_t w;
      std::memcpy(&w, p + i, 8);
      h = (h ^ w) * 1099511628211ull;
      h ^= h >> 29;
    }
    for (; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof(T));
  }
};

double dot(const Vec& a, const Vec& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

void run_parallel(int n, int threads, const std::function<void(int)>& f) {
  if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min(threads, n);
  if (threads <= 1) {
    for (int i = 0; i < n; ++i) f(i);
    return;
  }
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  std::exception_ptr error;
  std::mutex error_mutex;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (int i = next++; i < n; i = next++) {
        try {
          f(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
        }
      }
    });
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

DiffusionBuilder::DiffusionBuilder(const PixelBox& box, std::vector<std::uint8_t> domain, int channels)
    : box_(box), domain_(std::move(domain)), channels_(channels) {}

std::uint64_t DiffusionBuilder::edge_key(const EdgeCrossing& c) const {
  return (std::uint64_t(c.v - box_.v0) * std::uint64_t(box_.width()) + std::uint64_t(c.u - box_.u0)) * 2u +
         (c.vertical ? 1u : 0u);
}

void DiffusionBuilder::cut(const EdgeCrossing& c, const double* a_value, const double* b_value) {
  if (!box_.contains(c.u, c.v)) return;
  Edge& e = edges_[edge_key(c)];
  e.cut = true;
  if (c.t < e.ta) {
    e.ta = c.t;
    e.has_a = a_value != nullptr;
    if (a_value) std::copy(a_value, a_value + channels_, e.va);
  }
  if (c.t > e.tb) {
    e.tb = c.t;
    e.has_b = b_value != nullptr;
    if (b_value) std::copy(b_value, b_value + channels_, e.vb);
  }
}

void DiffusionBuilder::jump(const EdgeCrossing& c, const double* jump) {
  if (!box_.contains(c.u, c.v)) return;
  Edge& e = edges_[edge_key(c)];
  e.has_jump = true;
  for (int k = 0; k < channels_; ++k) e.jump[k] += jump[k];
}

void DiffusionBuilder::set_fallback(const double* value) { std::copy(value, value + channels_, fallback_); }

void DiffusionBuilder::pin(int u, int v, const double* value) {
  if (!in_domain(u, v)) return;
  std::array<double, kMaxChannels> a{};
  std::copy(value, value + channels_, a.begin());
  pins_.emplace_back(std::uint64_t(v - box_.v0) * std::uint64_t(box_.width()) + std::uint64_t(u - box_.u0), a);
}

DiffusionProblem DiffusionBuilder::build(bool biharmonic) const {
  DiffusionProblem p;
  p.box = box_;
  p.w = box_.width();
  p.h = box_.height();
  p.stride = p.w + 2;
  p.channels = channels_;
  p.biharmonic = biharmonic;
  std::copy(fallback_, fallback_ + kMaxChannels, p.fallback);
  const std::size_t n = p.size();
  p.domain.assign(n, 0);
  p.pinned.assign(n, 0);
  p.wx.assign(n, 0.0);
  p.wy.assign(n, 0.0);
  p.link_weight.assign(n, 0.0);
  p.pin_value.assign(std::size_t(channels_), Vec(n, 0.0));
  p.link_value.assign(std::size_t(channels_), Vec(n, 0.0));
  for (int v = box_.v0; v < box_.v1; ++v)
    for (int u = box_.u0; u < box_.u1; ++u) p.domain[p.index(u, v)] = in_domain(u, v);

  // Sorted edges, so that the fingerprint does not depend on the hash map's order.
  std::vector<std::pair<std::uint64_t, const Edge*>> sorted;
  sorted.reserve(edges_.size());
  for (const auto& [k, e] : edges_) sorted.emplace_back(k, &e);
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  auto pixels_of = [&](std::uint64_t key, std::size_t& ia, std::size_t& ib) {
    const bool vertical = key & 1u;
    const std::uint64_t cell = key >> 1;
    const int u = box_.u0 + int(cell % std::uint64_t(box_.width())), v = box_.v0 + int(cell / std::uint64_t(box_.width()));
    ia = p.index(u, v);
    ib = vertical ? ia + std::size_t(p.stride) : ia + 1;
    return vertical;
  };

  // Pins: the nearest crossing within kPinDistance (harmonic) or every constrained side (bi-harmonic).
  Vec pin_distance(n, HUGE_VAL);
  auto pin = [&](std::size_t i, double distance, const double* value) {
    if (!p.domain[i] || !(distance < pin_distance[i])) return;
    pin_distance[i] = distance;
    p.pinned[i] = 1;
    for (int k = 0; k < channels_; ++k) p.pin_value[std::size_t(k)][i] = value[k];
  };
  for (const auto& [cell, value] : pins_) {
    const int u = box_.u0 + int(cell % std::uint64_t(box_.width())), v = box_.v0 + int(cell / std::uint64_t(box_.width()));
    pin(p.index(u, v), 0.0, value.data());
  }
  for (const auto& [key, e] : sorted) {
    if (!e->cut) continue;
    std::size_t ia, ib;
    pixels_of(key, ia, ib);
    if (e->has_a && (biharmonic || e->ta < kPinDistance)) pin(ia, e->ta, e->va);
    if (e->has_b && (biharmonic || 1.0 - e->tb < kPinDistance)) pin(ib, 1.0 - e->tb, e->vb);
  }

  // Uncut edges inside the domain.
  const std::size_t s = std::size_t(p.stride);
  for (int v = 0; v < p.h; ++v)
    for (int u = 0; u < p.w; ++u) {
      const std::size_t i = std::size_t(v + 1) * s + std::size_t(u + 1);
      if (!p.domain[i]) continue;
      if (p.domain[i + 1]) p.wx[i] = 1.0;
      if (p.domain[i + s]) p.wy[i] = 1.0;
    }
  bool any_jump = false;
  for (const auto& [key, e] : sorted) any_jump = any_jump || (e->has_jump && !e->cut);
  if (any_jump) {
    p.jx.assign(std::size_t(channels_), Vec(n, 0.0));
    p.jy.assign(std::size_t(channels_), Vec(n, 0.0));
  }
  for (const auto& [key, e] : sorted) {
    std::size_t ia, ib;
    const bool vertical = pixels_of(key, ia, ib);
    Vec& weight = vertical ? p.wy : p.wx;
    if (e->cut) {
      weight[ia] = 0.0;
      if (biharmonic) continue;
      if (e->has_a && p.domain[ia] && !p.pinned[ia]) {
        p.link_weight[ia] += 1.0 / e->ta;
        for (int k = 0; k < channels_; ++k) p.link_value[std::size_t(k)][ia] += e->va[k] / e->ta;
      }
      if (e->has_b && p.domain[ib] && !p.pinned[ib]) {
        p.link_weight[ib] += 1.0 / (1.0 - e->tb);
        for (int k = 0; k < channels_; ++k) p.link_value[std::size_t(k)][ib] += e->vb[k] / (1.0 - e->tb);
      }
    } else if (e->has_jump && weight[ia] > 0) {
      for (int k = 0; k < channels_; ++k) (vertical ? p.jy : p.jx)[std::size_t(k)][ia] = e->jump[k];
    }
  }
  for (std::size_t i = 0; i < n; ++i) p.unknowns += p.domain[i] && !p.pinned[i];

  Hasher dk;
  dk.value(box_);
  dk.bytes(p.domain.data(), n);
  p.domain_key = dk.h;
  Hasher hk = dk;
  for (const auto& [cell, value] : pins_) {
    hk.value(cell);
    hk.bytes(value.data(), sizeof(double) * std::size_t(channels_));
  }
  hk.value(channels_);
  hk.value(biharmonic);
  hk.bytes(p.fallback, sizeof(p.fallback));
  for (const auto& [key, e] : sorted) {
    hk.value(key);
    hk.value(e->ta);
    hk.value(e->tb);
    hk.value(std::uint8_t(e->has_a | (e->has_b << 1) | (e->cut << 2) | (e->has_jump << 3)));
    hk.bytes(e->va, sizeof(double) * std::size_t(channels_));
    hk.bytes(e->vb, sizeof(double) * std::size_t(channels_));
    hk.bytes(e->jump, sizeof(double) * std::size_t(channels_));
  }
  p.key = hk.h;
  return p;
}

namespace {

// The system of the unknowns: edges between two unknowns, a diagonal of links and edges to
// pinned pixels, and (harmonic) each channel's right-hand side.
struct Reduced {
  Vec ax, ay, diag;
  std::vector<Vec> rhs;
  Buffer<std::uint8_t> unknown;
};

Reduced reduce(const DiffusionProblem& p, bool with_rhs) {
  const std::size_t n = p.size(), s = std::size_t(p.stride);
  Reduced r;
  r.ax.assign(n, 0.0);
  r.ay.assign(n, 0.0);
  r.diag = p.biharmonic ? Vec(n, 0.0) : p.link_weight;
  r.unknown.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) r.unknown[i] = p.domain[i] && !p.pinned[i];
  if (with_rhs) r.rhs = p.link_value;
  const bool jumps = !p.jx.empty();
  for (int v = 0; v < p.h; ++v)
    for (int u = 0; u < p.w; ++u) {
      const std::size_t i = std::size_t(v + 1) * s + std::size_t(u + 1);
      for (int dir = 0; dir < 2; ++dir) {
        const double w = dir == 0 ? p.wx[i] : p.wy[i];
        if (w == 0) continue;
        const std::size_t j = dir == 0 ? i + 1 : i + s;
        const bool ui = r.unknown[i], uj = r.unknown[j];
        if (ui && uj) (dir == 0 ? r.ax : r.ay)[i] = w;
        if (ui && !uj) r.diag[i] += w;
        if (!ui && uj) r.diag[j] += w;
        if (!with_rhs) continue;
        for (int k = 0; k < p.channels; ++k) {
          const double jump = jumps ? (dir == 0 ? p.jx : p.jy)[std::size_t(k)][i] : 0.0;
          Vec& b = r.rhs[std::size_t(k)];
          const Vec& pv = p.pin_value[std::size_t(k)];
          if (ui && uj) {
            b[i] -= w * jump;
            b[j] += w * jump;
          } else if (ui) {
            b[i] += w * (pv[j] - jump);
          } else if (uj) {
            b[j] += w * (pv[i] + jump);
          }
        }
      }
    }
  return r;
}

// Components of the unknowns (through edges between unknowns) that no constraint reaches get
// their mean set to the fallback.
void apply_fallback(const DiffusionProblem& p, const Reduced& r, std::vector<Vec>& x) {
  const std::size_t n = p.size(), s = std::size_t(p.stride);
  std::vector<int> comp(n, -1);
  std::vector<std::size_t> stack;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (!r.unknown[seed] || comp[seed] >= 0) continue;
    std::vector<std::size_t> members;
    bool constrained = false;
    comp[seed] = 1;
    stack.push_back(seed);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      members.push_back(i);
      constrained = constrained || r.diag[i] > 0;
      const std::pair<std::size_t, double> nb[4] = {{i + 1, r.ax[i]}, {i - 1, r.ax[i - 1]}, {i + s, r.ay[i]}, {i - s, r.ay[i - s]}};
      for (const auto& [j, w] : nb)
        if (w > 0 && comp[j] < 0) {
          comp[j] = 1;
          stack.push_back(j);
        }
    }
    if (constrained) continue;
    for (int k = 0; k < p.channels; ++k) {
      Vec& xk = x[std::size_t(k)];
      double mean = 0;
      for (std::size_t i : members) mean += xk[i];
      mean /= double(members.size());
      for (std::size_t i : members) xk[i] += p.fallback[k] - mean;
    }
  }
}

struct ChannelResult {
  int iterations = 0;
  double residual = 0;
  bool converged = true;
};

// Bi-harmonic: minimise |L u - d|^2 over the domain's pixels with the pinned values fixed, L the
// graph Laplacian of the domain's uncut edges and d the divergence of the jumps. Normal
// equations (L^T L)_ff x = (L^T (d - L u_c))_f, by conjugate gradients preconditioned with two
// V-cycles of the unknowns' own Laplacian (an approximation of L_ff^-2).
ChannelResult solve_biharmonic_channel(const DiffusionProblem& p, const Reduced& r, Multigrid& mg, int k, Vec& x,
                                       double tol, int maxit) {
  const std::size_t n = p.size(), s = std::size_t(p.stride);
  auto apply_l = [&](const Vec& in, Vec& out) { apply_operator(p.w, p.h, p.wx, p.wy, nullptr, in, out); };
  auto restrict_f = [&](Vec& v) {
    for (std::size_t i = 0; i < n; ++i)
      if (!r.unknown[i]) v[i] = 0.0;
  };
  Vec d(n, 0.0), t1, t2;
  if (!p.jx.empty())
    for (int v = 0; v < p.h; ++v)
      for (int u = 0; u < p.w; ++u) {
        const std::size_t i = std::size_t(v + 1) * s + std::size_t(u + 1);
        const double jx = p.jx[std::size_t(k)][i] * p.wx[i], jy = p.jy[std::size_t(k)][i] * p.wy[i];
        d[i] -= jx + jy;
        d[i + 1] += jx;
        d[i + s] += jy;
      }
  Vec uc(n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    if (p.pinned[i]) uc[i] = p.pin_value[std::size_t(k)][i];
  apply_l(uc, t1);
  for (std::size_t i = 0; i < n; ++i) t1[i] = p.domain[i] ? d[i] - t1[i] : 0.0;
  Vec b;
  apply_l(t1, b);
  restrict_f(b);
  auto apply_n = [&](const Vec& in, Vec& out) {
    apply_l(in, t2);
    apply_l(t2, out);
    restrict_f(out);
  };
  auto precondition = [&](const Vec& in, Vec& out) {
    mg.vcycle(in, t2);
    mg.vcycle(t2, out);
    restrict_f(out);
  };
  restrict_f(x);
  ChannelResult res;
  const double bnorm = std::sqrt(dot(b, b));
  if (bnorm == 0.0) {
    std::fill(x.begin(), x.end(), 0.0);
    return res;
  }
  Vec ax, rr(n), z, dir;
  apply_n(x, ax);
  for (std::size_t i = 0; i < n; ++i) rr[i] = b[i] - ax[i];
  res.residual = std::sqrt(dot(rr, rr)) / bnorm;
  res.converged = res.residual <= tol;
  if (res.converged) return res;
  precondition(rr, z);
  dir = z;
  double rz = dot(rr, z);
  while (res.iterations < maxit) {
    apply_n(dir, ax);
    const double dad = dot(dir, ax);
    if (!(dad > 0.0)) break;
    const double alpha = rz / dad;
    for (std::size_t i = 0; i < n; ++i) {
      x[i] += alpha * dir[i];
      rr[i] -= alpha * ax[i];
    }
    ++res.iterations;
    res.residual = std::sqrt(dot(rr, rr)) / bnorm;
    if (res.residual <= tol) {
      res.converged = true;
      return res;
    }
    precondition(rr, z);
    const double rz_new = dot(rr, z);
    const double beta = rz_new / rz;
    rz = rz_new;
    for (std::size_t i = 0; i < n; ++i) dir[i] = z[i] + beta * dir[i];
  }
  res.converged = false;
  return res;
}

// A warm start's error lies where the constraints changed (a curve moved): it is solved there
// first, in a window around the pixels whose residual stands out, grown by a margin, with every
// unknown outside it held at its value; the global solve after it then usually has nothing or
// little left to do, and never a whole-box iteration wasted on a local change. Returns the
// window's iterations (0 when the residual is not local enough to bother).
int local_presolve(const DiffusionProblem& p, const Reduced& r, std::vector<Vec>& x, double tolerance, int max_iterations) {
  constexpr int kMargin = 24;
  const std::size_t n = p.size(), s = std::size_t(p.stride);
  const int K = p.channels;
  std::vector<double> bnorm(std::size_t(K), 0.0);
  Buffer<float> e(n, 0.0f);
  float emax = 0;
  for (int v = 0; v < p.h; ++v) {
    std::size_t i = std::size_t(v + 1) * s + 1;
    for (int u = 0; u < p.w; ++u, ++i) {
      if (!r.unknown[i]) continue;
      const double a = r.ax[i] + r.ax[i - 1] + r.ay[i] + r.ay[i - s] + r.diag[i];
      if (!(a > 0)) continue;
      double sum = 0;
      for (int k = 0; k < K; ++k) {
        const Vec& xk = x[std::size_t(k)];
        const double res = r.rhs[std::size_t(k)][i] - (a * xk[i] - r.ax[i] * xk[i + 1] - r.ax[i - 1] * xk[i - 1] -
                                                       r.ay[i] * xk[i + s] - r.ay[i - s] * xk[i - s]);
        sum += res * res / a;
        bnorm[std::size_t(k)] += r.rhs[std::size_t(k)][i] * r.rhs[std::size_t(k)][i] / a;
      }
      e[i] = float(sum);
      emax = std::max(emax, e[i]);
    }
  }
  double bmin = HUGE_VAL;
  for (double b : bnorm) bmin = std::min(bmin, std::sqrt(b));
  if (!(emax > 0) || !(bmin > 0)) return 0;
  // The window: where the residual is within 1e-4 (squared: 1e-8) of its largest, grown.
  int u0 = p.w, v0 = p.h, u1 = -1, v1 = -1;
  for (int v = 0; v < p.h; ++v)
    for (int u = 0; u < p.w; ++u)
      if (e[std::size_t(v + 1) * s + std::size_t(u + 1)] > 1e-8f * emax) {
        u0 = std::min(u0, u);
        v0 = std::min(v0, v);
        u1 = std::max(u1, u);
        v1 = std::max(v1, v);
      }
  u0 = std::max(0, u0 - kMargin);
  v0 = std::max(0, v0 - kMargin);
  u1 = std::min(p.w - 1, u1 + kMargin);
  v1 = std::min(p.h - 1, v1 + kMargin);
  const int lw = u1 - u0 + 1, lh = v1 - v0 + 1;
  if (lw <= 0 || lh <= 0 || double(lw) * lh > 0.5 * double(p.w) * p.h) return 0;
  // The window's system: edges to unknowns outside it become known values.
  const std::size_t ls = std::size_t(lw + 2), ln = ls * std::size_t(lh + 2);
  Vec ax(ln, 0.0), ay(ln, 0.0), diag(ln, 0.0);
  std::vector<Vec> b(std::size_t(K), Vec(ln, 0.0)), lx(std::size_t(K), Vec(ln, 0.0));
  auto local = [&](int u, int v) { return std::size_t(v - v0 + 1) * ls + std::size_t(u - u0 + 1); };
  auto inside = [&](int u, int v) { return u >= u0 && u <= u1 && v >= v0 && v <= v1; };
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      const std::size_t i = std::size_t(v + 1) * s + std::size_t(u + 1), li = local(u, v);
      if (!r.unknown[i]) continue;
      diag[li] = r.diag[i];
      for (int k = 0; k < K; ++k) {
        b[std::size_t(k)][li] = r.rhs[std::size_t(k)][i];
        lx[std::size_t(k)][li] = x[std::size_t(k)][i];
      }
      const struct {
        int du, dv;
        double w;
      } nb[4] = {{1, 0, r.ax[i]}, {-1, 0, r.ax[i - 1]}, {0, 1, r.ay[i]}, {0, -1, r.ay[i - s]}};
      for (const auto& q : nb) {
        if (q.w == 0) continue;
        const int uu = u + q.du, vv = v + q.dv;
        if (inside(uu, vv)) {
          if (q.du == 1) ax[li] = q.w;
          if (q.dv == 1) ay[li] = q.w;
          continue;
        }
        const std::size_t j = std::size_t(vv + 1) * s + std::size_t(uu + 1);
        diag[li] += q.w;
        for (int k = 0; k < K; ++k) b[std::size_t(k)][li] += q.w * x[std::size_t(k)][j];
      }
    }
  double blocal = HUGE_VAL;
  for (int k = 0; k < K; ++k) {
    double sum = 0;
    for (std::size_t li = 0; li < ln; ++li) {
      const double a = li >= ls && li + ls < ln ? ax[li] + ax[li - 1] + ay[li] + ay[li - ls] + diag[li] : 0.0;
      if (a > 0) sum += b[std::size_t(k)][li] * b[std::size_t(k)][li] / a;
    }
    blocal = std::min(blocal, std::sqrt(sum));
  }
  if (!(blocal > 0)) return 0;
  const double local_tolerance = std::min(0.5, 0.3 * tolerance * bmin / blocal);
  const IterativeResult res = solve_multigrid_channels(lw, lh, ax, ay, &diag, b, lx, local_tolerance, max_iterations);
  for (int v = v0; v <= v1; ++v)
    for (int u = u0; u <= u1; ++u) {
      const std::size_t i = std::size_t(v + 1) * s + std::size_t(u + 1);
      if (!r.unknown[i]) continue;
      for (int k = 0; k < K; ++k) x[std::size_t(k)][i] = lx[std::size_t(k)][local(u, v)];
    }
  return res.iterations;
}

}  // namespace

DiffusionSolution solve_diffusion(const DiffusionProblem& p, const DiffusionSolution* warm, double tolerance,
                                  int max_iterations, int threads) {
  DiffusionSolution out;
  out.box = p.box;
  out.domain = p.domain;
  const std::size_t n = p.size();
  const Reduced r = reduce(p, !p.biharmonic);
  out.x.assign(std::size_t(p.channels), Vec(n, 0.0));
  const bool use_warm = warm && int(warm->x.size()) == p.channels;
  const int old_stride = use_warm ? warm->box.width() + 2 : 0;
  for (int v = p.box.v0; v < p.box.v1; ++v)
    for (int u = p.box.u0; u < p.box.u1; ++u) {
      const std::size_t i = p.index(u, v);
      if (!r.unknown[i]) continue;
      std::size_t j = 0;
      const bool from_old = use_warm && warm->box.contains(u, v) &&
                            warm->domain[j = std::size_t(v - warm->box.v0 + 1) * std::size_t(old_stride) + std::size_t(u - warm->box.u0 + 1)];
      for (int k = 0; k < p.channels; ++k) out.x[std::size_t(k)][i] = from_old ? warm->x[std::size_t(k)][j] : p.fallback[k];
    }
  std::vector<ChannelResult> results(std::size_t(p.channels));
  if (p.unknowns > 0) {
    if (p.biharmonic) {
      run_parallel(p.channels, threads, [&](int k) {
        Multigrid mg(p.w, p.h, r.ax, r.ay, 2, 2, &r.diag);
        results[std::size_t(k)] = solve_biharmonic_channel(p, r, mg, k, out.x[std::size_t(k)], tolerance, max_iterations);
      });
    } else {
      const int local_iterations = use_warm ? local_presolve(p, r, out.x, tolerance, max_iterations) : 0;
      // The channels through one float hierarchy, reading the weights once for all of them; with
      // two threads, half the channels on each (a channel's result is the same either way).
      const int groups = threads != 1 && p.channels >= 2 ? 2 : 1;
      run_parallel(groups, groups, [&](int g) {
        const int first = g * p.channels / groups, last = (g + 1) * p.channels / groups;
        std::vector<Vec> b(r.rhs.begin() + first, r.rhs.begin() + last), x;
        for (int k = first; k < last; ++k) x.push_back(std::move(out.x[std::size_t(k)]));
        std::vector<IterativeResult> per;
        solve_multigrid_channels(p.w, p.h, r.ax, r.ay, &r.diag, b, x, tolerance, max_iterations, &per, !use_warm);
        for (int k = first; k < last; ++k) {
          out.x[std::size_t(k)] = std::move(x[std::size_t(k - first)]);
          const IterativeResult& q = per[std::size_t(k - first)];
          results[std::size_t(k)] = {q.iterations + local_iterations, q.relative_residual, q.converged};
        }
      });
    }
    apply_fallback(p, r, out.x);
  }
  for (int k = 0; k < p.channels; ++k) {
    Vec& x = out.x[std::size_t(k)];
    for (std::size_t i = 0; i < n; ++i) {
      if (p.pinned[i]) x[i] = p.pin_value[std::size_t(k)][i];
      else if (!p.domain[i]) x[i] = 0.0;
    }
    const ChannelResult& c = results[std::size_t(k)];
    out.iterations = std::max(out.iterations, c.iterations);
    out.relative_residual = std::max(out.relative_residual, c.residual);
    out.converged = out.converged && c.converged;
  }
  return out;
}

}  // namespace mock3d::modeling::detail
