#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>

#include "mavex/core/export.h"

namespace mavex {

/// When an anytime computation (planning, goal selection) must return its best result so far.
/// Three independent limits; the first reached stops: an iteration cap (deterministic, what tests
/// and reproducible runs use), a wall-clock budget (for real-time budgets such as seed 000's 3 s;
/// results then depend on the machine), and an external cancel flag.
/// Callees poll ShouldStop(iterations_done) at least once per iteration of their main loop.
/// Copyable; thread-safe to poll from several threads.
class MAVEX_API StopCondition {
 public:
  using Clock = std::chrono::steady_clock;

  /// No limit at all: the callee runs to completion.
  static StopCondition Never() { return StopCondition(); }
  static StopCondition AfterIterations(std::int64_t max_iterations);
  /// Starts the clock now.
  static StopCondition AfterWallTime(double budget_s);

  StopCondition& WithIterations(std::int64_t max_iterations);
  StopCondition& WithWallTime(double budget_s);  // from now
  /// The flag must outlive every copy of this condition.
  StopCondition& WithCancelFlag(const std::atomic<bool>* cancel);

  bool ShouldStop(std::int64_t iterations_done) const;
  std::int64_t max_iterations() const { return max_iterations_; }
  bool has_deadline() const { return has_deadline_; }

 private:
  std::int64_t max_iterations_ = std::numeric_limits<std::int64_t>::max();
  bool has_deadline_ = false;
  Clock::time_point deadline_{};
  const std::atomic<bool>* cancel_ = nullptr;
};

}  // namespace mavex
