#pragma once
// Splitting per-pixel loops over the machine's cores (internal header): rows [0, n) in one chunk
// per core, each on a worker of a pool kept for the process; small ranges run inline. The chunks
// are fixed by n and the core count alone, and every row is computed by the same code, so results
// do not depend on the scheduling: a sum over rows must be combined per chunk in chunk order by
// the caller.
#include <algorithm>
#include <array>
#include <condition_variable>
#include <cstdlib>
#include <exception>
#include <functional>
#include <mutex>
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

/// Runs task(1) .. task(n - 1) on worker threads and task(0) on the caller, and returns when all
/// are done. The workers are started once and kept (a solve calls this a few hundred times, and a
/// thread's start costs about as much as relaxing a 256 x 256 level). A call from a worker, or
/// while another thread's call holds the pool, gets threads of its own.
class WorkerPool {
 public:
  static WorkerPool& shared() {
    static WorkerPool pool;
    return pool;
  }
  void run(int n, const std::function<void(int)>& task) {
    if (n <= 1) {
      if (n == 1) task(0);
      return;
    }
    std::unique_lock<std::mutex> busy(call_, std::try_to_lock);
    if (in_worker() || !busy.owns_lock()) return run_on_new_threads(n, task);
    {
      std::lock_guard<std::mutex> lock(m_);
      while (int(workers_.size()) < n - 1) {
        const int id = int(workers_.size()) + 1;
        workers_.emplace_back([this, id] { work(id); });
      }
      task_ = &task;
      tasks_ = n;
      pending_ = n - 1;
      ++generation_;
    }
    wake_.notify_all();
    std::exception_ptr failed;
    try {
      task(0);
    } catch (...) {
      failed = std::current_exception();  // the workers still hold `task`: wait for them first
    }
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [this] { return pending_ == 0; });
    task_ = nullptr;
    if (failed) std::rethrow_exception(failed);
  }
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
  }

 private:
  static bool& in_worker() {
    static thread_local bool flag = false;
    return flag;
  }
  static void run_on_new_threads(int n, const std::function<void(int)>& task) {
    std::vector<std::thread> threads;
    threads.reserve(std::size_t(n - 1));
    for (int c = 1; c < n; ++c) threads.emplace_back([&task, c] { task(c); });
    task(0);
    for (std::thread& t : threads) t.join();
  }
  void work(int id) {
    in_worker() = true;
    unsigned long long seen = 0;
    for (;;) {
      const std::function<void(int)>* task = nullptr;
      {
        std::unique_lock<std::mutex> lock(m_);
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
        if (id >= tasks_) continue;  // a call with fewer tasks than workers
        task = task_;
      }
      (*task)(id);
      std::lock_guard<std::mutex> lock(m_);
      if (--pending_ == 0) done_.notify_one();
    }
  }
  std::mutex call_;  ///< held for the whole of a call that uses the workers
  std::mutex m_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  const std::function<void(int)>* task_ = nullptr;
  int tasks_ = 0, pending_ = 0;
  unsigned long long generation_ = 0;
  bool stop_ = false;
};

/// Calls f(chunk, begin, end) for consecutive row ranges covering [0, n), concurrently.
template <class F>
void parallel_rows(int n, long long row_cost, F&& f) {
  const int chunks = parallel_chunks(n, row_cost);
  if (chunks == 1) {
    f(0, 0, n);
    return;
  }
  WorkerPool::shared().run(chunks, [&](int c) {
    f(c, int((long long)n * c / chunks), int((long long)n * (c + 1) / chunks));
  });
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
  WorkerPool::shared().run(threads, [&](int t) {
    for (int b = t; b < blocks; b += threads) f(b, range(b).first, range(b).second);
  });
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
