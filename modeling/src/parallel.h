#pragma once
// Splitting per-pixel loops over the machine's cores (internal header): rows [0, n) in one chunk
// per core, each on a thread of its own; small ranges run inline. The chunks are fixed by n and
// the core count alone, and every row is computed by the same code, so results do not depend on
// the scheduling: a sum over rows must be combined per chunk in chunk order by the caller.
#include <algorithm>
#include <array>
#include <cstdlib>
#include <utility>
#include <thread>
#include <vector>

namespace mock3d::modeling::detail {

/// The threads a loop may use: MOCK3D_THREADS (1 to 64) when set, else the machine's cores (at
/// most 8).
inline unsigned max_threads() {
  static const unsigned n = [] {
    if (const char* e = std::getenv("MOCK3D_THREADS")) {
      const int v = std::atoi(e);
      if (v >= 1 && v <= 64) return unsigned(v);
    }
    return std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  }();
  return n;
}

/// The number of chunks parallel_rows uses for `n` rows of `row_cost` elements each.
inline int parallel_chunks(int n, long long row_cost) {
  const unsigned hw = max_threads();
  if (static_cast<long long>(n) * row_cost < (1 << 16)) return 1;  // not worth a thread
  return std::max(1, std::min(int(hw), n));
}

/// Calls f(chunk, begin, end) for consecutive row ranges covering [0, n), concurrently.
template <class F>
void parallel_rows(int n, long long row_cost, F&& f) {
  const int chunks = parallel_chunks(n, row_cost);
  if (chunks == 1) {
    f(0, 0, n);
    return;
  }
  std::vector<std::thread> threads;
  threads.reserve(std::size_t(chunks - 1));
  for (int c = 1; c < chunks; ++c)
    threads.emplace_back([&f, c, n, chunks] { f(c, int((long long)n * c / chunks), int((long long)n * (c + 1) / chunks)); });
  f(0, 0, int((long long)n / chunks));
  for (std::thread& t : threads) t.join();
}

/// For sums that must not depend on the machine: [0, n) in `blocks` fixed ranges (by n alone),
/// f(block, begin, end) called for each, spread over the cores. Combine the blocks' partial sums
/// in block order and the result is the same on every machine.
template <class F>
void parallel_blocks(int n, long long row_cost, int blocks, F&& f) {
  const int threads = parallel_chunks(n, row_cost);
  auto range = [&](int b) { return std::pair<int, int>(int((long long)n * b / blocks), int((long long)n * (b + 1) / blocks)); };
  if (threads == 1) {
    for (int b = 0; b < blocks; ++b) f(b, range(b).first, range(b).second);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (int b = t; b < blocks; b += threads) f(b, range(b).first, range(b).second);
    });
  for (int b = 0; b < blocks; b += threads) f(b, range(b).first, range(b).second);
  for (std::thread& th : pool) th.join();
}

/// Sums that do not depend on the machine: f(begin, end) returns the N partial sums of one block
/// of [0, n) (16 fixed blocks, spread over the cores by parallel_blocks); they are added in block
/// order.
template <int N, class F>
std::array<double, N> parallel_sum(int n, long long row_cost, F&& f) {
  constexpr int kBlocks = 16;
  std::array<std::array<double, N>, kBlocks> parts{};
  parallel_blocks(n, row_cost, kBlocks, [&](int block, int begin, int end) { parts[std::size_t(block)] = f(begin, end); });
  std::array<double, N> total{};
  for (const auto& q : parts)
    for (int k = 0; k < N; ++k) total[std::size_t(k)] += q[std::size_t(k)];
  return total;
}

}  // namespace mock3d::modeling::detail
