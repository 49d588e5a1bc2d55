#include "mavex/sim/mission/frames_ahead.h"

#include <chrono>

namespace mavex::sim {

FramesAhead::FramesAhead(Sensor& sensor, Watchdog& watchdog, bool enabled)
    : sensor_(sensor), watchdog_(watchdog), enabled_(enabled && sensor.specs().stateless) {}

FramesAhead::~FramesAhead() = default;  // ahead_'s task waits

DepthFrame FramesAhead::Take(const Pose& X_WB, double time_s) {
  if (ahead_) {
    const std::unique_ptr<Ahead> ahead = std::move(ahead_);
    if (ahead->X_WB.position_W == X_WB.position_W && ahead->X_WB.yaw_rad == X_WB.yaw_rad && ahead->time_s == time_s) {
      watchdog_.Call(&sensor_, "Render", [&] { ahead->task.Wait(); });
      ++used_;
      ms_ += ahead->ms;
      return std::move(ahead->frame);
    }
    watchdog_.Call(&sensor_, "Render", [&] {
      try {
        ahead->task.Wait();
      } catch (const std::exception&) {  // a frame of a pose never flown: rendering now says what is wrong
      }
    });
    ++dropped_;
    ms_ += ahead->ms;
  }
  return watchdog_.Call(&sensor_, "Render", [&] { return sensor_.Render(X_WB, time_s); });
}

void FramesAhead::Start(const Pose& X_WB, double time_s) {
  if (!enabled_) return;
  Drop();
  auto ahead = std::make_unique<Ahead>();
  ahead->X_WB = X_WB;
  ahead->time_s = time_s;
  Ahead* a = ahead.get();
  a->task = WorkerPool::Shared().Async([this, a] {
    const auto start = std::chrono::steady_clock::now();
    a->frame = sensor_.Render(a->X_WB, a->time_s);
    a->ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  });
  ahead_ = std::move(ahead);
}

}  // namespace mavex::sim
