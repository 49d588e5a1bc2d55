#include "mavex/core/stop_condition.h"

#include <cmath>

#include "mavex/core/errors.h"

namespace mavex {

StopCondition StopCondition::AfterIterations(std::int64_t max_iterations) {
  return StopCondition().WithIterations(max_iterations);
}

StopCondition StopCondition::AfterWallTime(double budget_s) { return StopCondition().WithWallTime(budget_s); }

StopCondition& StopCondition::WithIterations(std::int64_t max_iterations) {
  if (max_iterations < 0) throw UsageError("StopCondition: negative iteration cap " + std::to_string(max_iterations));
  max_iterations_ = max_iterations;
  return *this;
}

StopCondition& StopCondition::WithWallTime(double budget_s) {
  if (!(budget_s >= 0.0) || !std::isfinite(budget_s)) {
    throw UsageError("StopCondition: wall-time budget must be finite and >= 0, got " + std::to_string(budget_s));
  }
  has_deadline_ = true;
  deadline_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(budget_s));
  return *this;
}

StopCondition& StopCondition::WithCancelFlag(const std::atomic<bool>* cancel) {
  cancel_ = cancel;
  return *this;
}

bool StopCondition::ShouldStop(std::int64_t iterations_done) const {
  if (iterations_done >= max_iterations_) return true;
  if (cancel_ && cancel_->load(std::memory_order_relaxed)) return true;
  return has_deadline_ && Clock::now() >= deadline_;
}

}  // namespace mavex
