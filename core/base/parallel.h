// Minimal data-parallel loop on std::thread (no extra dependency in core/base).
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <thread>
#include <vector>

namespace camloc {

// Number of hardware threads, at least 1.
inline int HardwareThreads() {
  const unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : static_cast<int>(n);
}

// Calls fn(begin, end, worker) on `threads` contiguous chunks of [0, n). threads <= 0 means
// all hardware threads. Runs inline when one thread suffices.
inline void ParallelFor(int64_t n, int threads,
                        const std::function<void(int64_t, int64_t, int)>& fn) {
  if (n <= 0) return;
  if (threads <= 0) threads = HardwareThreads();
  threads = static_cast<int>(std::min<int64_t>(threads, n));
  if (threads == 1) {
    fn(0, n, 0);
    return;
  }
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  const int64_t chunk = (n + threads - 1) / threads;
  for (int w = 1; w < threads; ++w) {
    const int64_t b = w * chunk, e = std::min(n, b + chunk);
    if (b >= e) break;
    pool.emplace_back(fn, b, e, w);
  }
  fn(0, std::min(n, chunk), 0);
  for (auto& t : pool) t.join();
}

}  // namespace camloc
