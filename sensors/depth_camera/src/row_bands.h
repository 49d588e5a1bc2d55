#pragma once
// Splitting an image's rows over threads, for both renderers.
#include <algorithm>
#include <thread>
#include <vector>

namespace mavex::depth_camera {

/// Calls render(row_begin, row_end) for `threads` bands of `rows` rows (at least one row each),
/// the first on the calling thread, the others each on a thread of its own; returns when all have.
template <class Render>
void ForRowBands(int rows, int threads, const Render& render) {
  threads = std::clamp(threads, 1, std::max(rows, 1));
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t)
    workers.emplace_back([&, t] { render(rows * t / threads, rows * (t + 1) / threads); });
  render(0, rows / threads);
  for (std::thread& worker : workers) worker.join();
}

}  // namespace mavex::depth_camera
