#pragma once
// The mission's frames (mission.overlap): each rendered when the loop asks for it, or ahead, on a
// worker of the process's pool while the loop integrates the frame before, for the pose the
// vehicle's next step reaches (Vehicle::PoseAfter). A frame rendered ahead is used only for
// that pose and time, so the run is the one made without it; only a stateless sensor
// (SensorSpecs::stateless) renders ahead, as a dropped frame must change nothing.
#include <memory>

#include "mavex/core/parallel.h"
#include "mavex/core/sensor.h"
#include "mavex/core/types.h"
#include "mavex/sim/mission/watchdog.h"

namespace mavex::sim {

class FramesAhead {
 public:
  /// `enabled` false (or a sensor that is not stateless): every frame is rendered when asked.
  FramesAhead(Sensor& sensor, Watchdog& watchdog, bool enabled);
  ~FramesAhead();  // waits for a frame still being rendered
  FramesAhead(const FramesAhead&) = delete;
  FramesAhead& operator=(const FramesAhead&) = delete;

  bool enabled() const { return enabled_; }
  /// The frame of the body pose at t: the one rendered ahead if it was for them (waited for;
  /// its render's error rethrown), else rendered now. Waits and renders are Render calls to the
  /// watchdog; the counts change outside them (its last words read them).
  DepthFrame Take(const Pose& X_WB, double time_s);
  /// Starts rendering the frame of the body pose at t beside the caller (nothing when not enabled).
  void Start(const Pose& X_WB, double time_s);
  /// Waits for a frame still being rendered, and forgets it.
  void Drop() { ahead_.reset(); }

  int used() const { return used_; }
  int dropped() const { return dropped_; }  // rendered for a pose never flown (a new path came)
  double ms() const { return ms_; }         // the renders' wall time on the worker

 private:
  struct Ahead {
    Pose X_WB;
    double time_s = 0.0;
    DepthFrame frame;
    double ms = 0.0;
    WorkerPool::Task task;  // last: destroyed first, waiting for the render that writes `frame`
  };
  Sensor& sensor_;
  Watchdog& watchdog_;
  bool enabled_;
  std::unique_ptr<Ahead> ahead_;
  int used_ = 0, dropped_ = 0;
  double ms_ = 0.0;
};

}  // namespace mavex::sim
