#pragma once
// Splitting per-frame work over threads (sensors, map integration), the result the same on any
// number of them.
#include <algorithm>
#include <thread>
#include <vector>

namespace mavex {

/// The threads a `threads` setting asks for: itself, or one per core for 0.
inline int ThreadsFor(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

/// Calls work(begin, end) for `threads` bands of [0, count) (at least one item each), the first
/// on the calling thread, the others each on a thread of its own; returns when all have.
template <class Work>
void ForBands(int count, int threads, const Work& work) {
  threads = std::clamp(threads, 1, std::max(count, 1));
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t)
    workers.emplace_back([&, t] { work(count * t / threads, count * (t + 1) / threads); });
  work(0, count / threads);
  for (std::thread& worker : workers) worker.join();
}

}  // namespace mavex
