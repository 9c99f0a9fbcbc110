// The one thread pool of the library: every parallel sweep (batch
// evaluations, servo sizing, grids) hands its index range to parallel_for.
// Work is handed out in chunks from a shared counter, so threads that draw
// cheap items (e.g. states near the design pose, whose continuation is
// short) take more: static halves left the 2-thread speed-up at 1.74x,
// dynamic chunks reach 1.9x. Each item writes its own output slot; the
// threads share nothing else.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>
#include <thread>
#include <vector>

namespace swashplate {

// The progress of a sweep, for a person waiting on it: called with the
// items done so far (over every thread) and the total. It must not throw.
using ProgressHook = std::function<void(std::size_t done, std::size_t total)>;

struct ThreadOptions {
  unsigned threads = 0;  // 0: std::thread::hardware_concurrency()
  // When set: called on the calling thread after each chunk it evaluates
  // (the other threads only count), and once more with (n, n) at the end.
  ProgressHook on_progress = nullptr;
};

inline unsigned pool_threads(const ThreadOptions& o, std::size_t n) {
  unsigned t = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
  return unsigned(std::min<std::size_t>(t, std::max<std::size_t>(n, 1)));
}

// Calls f(i, worker) for i in [0, n) over the threads; `worker` (0..threads-1)
// names the thread, so a caller can keep per-thread partial results.
template <class F>
void parallel_for_worker(std::size_t n, const ThreadOptions& o, F&& f) {
  const unsigned t = pool_threads(o, n);
  if (t <= 1) {
    for (std::size_t i = 0; i < n; ++i) {
      f(i, 0u);
      if (o.on_progress) o.on_progress(i + 1, n);
    }
    if (o.on_progress && n == 0) o.on_progress(0, 0);
    return;
  }
  // Chunks small enough to balance, large enough that the counter is cold.
  const std::size_t chunk = std::max<std::size_t>(1, std::min<std::size_t>(64, n / (8 * t)));
  std::atomic<std::size_t> next{0}, done{0};
  auto worker = [&](unsigned w) {
    for (;;) {
      const std::size_t b = next.fetch_add(chunk, std::memory_order_relaxed);
      if (b >= n) return;
      const std::size_t e = std::min(n, b + chunk);
      for (std::size_t i = b; i < e; ++i) f(i, w);
      const std::size_t now = done.fetch_add(e - b, std::memory_order_relaxed) + (e - b);
      if (w == 0 && o.on_progress) o.on_progress(now, n);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  for (unsigned k = 1; k < t; ++k) pool.emplace_back(worker, k);
  worker(0);  // the calling thread works too
  for (std::thread& th : pool) th.join();
  if (o.on_progress) o.on_progress(n, n);
}

// Calls f(i) for i in [0, n) over the threads.
template <class F>
void parallel_for(std::size_t n, const ThreadOptions& o, F&& f) {
  parallel_for_worker(n, o, [&](std::size_t i, unsigned) { f(i); });
}

}  // namespace swashplate
