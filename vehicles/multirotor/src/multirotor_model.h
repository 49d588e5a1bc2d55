#pragma once
#include "mavex/core/types.h"
#include "mavex/core/vehicle.h"

namespace mavex::multirotor {

/// Constant-rate polyline follower: on each segment, position and yaw move linearly in time and
/// arrive together after SegmentTime(). Pure value semantics; no I/O, no loader.
class MultirotorModel {
 public:
  explicit MultirotorModel(const VehicleSpecs& specs);

  /// T = max(distance / v_max, |dyaw| / w_max), s.
  double SegmentTime(const Pose& a_W, const Pose& b_W) const;

  void Reset(const Pose& start_W);
  /// Flies the waypoints in order from the current pose.
  void Follow(const Path& path_W);
  /// Moves along the path for dt_s seconds of simulated time (possibly past several waypoints).
  VehicleStep Advance(double dt_s);

  const Pose& pose() const { return pose_; }
  bool idle() const { return next_ >= path_.waypoints_W.size(); }
  std::size_t next_waypoint() const { return next_; }

 private:
  VehicleSpecs specs_;
  Pose pose_;
  Path path_;
  std::size_t next_ = 0;  // index of the waypoint being flown to
  Pose segment_start_;    // where the current segment began
  double segment_elapsed_s_ = 0.0;
};

}  // namespace mavex::multirotor
