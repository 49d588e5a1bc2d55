#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <optional>

#include "mavex/core/errors.h"
#include "mavex/core/export.h"
#include "mavex/core/types.h"

namespace mavex {

/// Fixed properties of a vehicle, set at construction.
struct VehicleSpecs {
  double max_speed_mps = 1.5;
  double max_yaw_rate_radps = 0.75;
  // Planners keep the voxels a sphere of this radius covers free (Map::SphereState), or of
  // PlanningRadiusM() where the map's voxels are too coarse for it.
  double safety_radius_m = 0.5;
  double body_radius_m = 0.2;  // the judge counts a collision below this distance to the mesh
  // The acceleration limit of the vehicle's flights, m/s^2; infinite for a kinematic model, whose
  // segments start and stop at full speed. Finite: PathTimeS charges what speeding up, slowing
  // for corners and stopping cost (selectors that estimate times themselves should ask it).
  double max_accel_mps2 = std::numeric_limits<double>::infinity();

  /// The radius planners keep free on a map of voxels resolution_m wide: safety_radius_m, grown
  /// where it must be for the body to clear the corners of every occupied and unknown voxel,
  /// max(safety_radius_m, body_radius_m + (sqrt(3) / 2) resolution_m) (SphereRadiusForClearance).
  MAVEX_API double PlanningRadiusM(double resolution_m) const;
};

/// What one Advance() did.
struct VehicleStep {
  Pose pose_W;              // pose at the end of the step
  double distance_m = 0.0;  // flown during the step
  double elapsed_s = 0.0;   // simulated time the step covered (the dt asked for, less when idle)
  bool path_done = false;   // the last waypoint is reached (also true when idle)
};

/// A kinematic vehicle model advanced by the simulated clock.
/// Not thread-safe. Throws UsageError on non-finite poses or a non-positive dt.
class MAVEX_API Vehicle : public PluginObject {
 public:
  virtual ~Vehicle();
  Vehicle(const Vehicle&) = delete;
  Vehicle& operator=(const Vehicle&) = delete;

  /// Places the vehicle at a pose, at rest, with no path.
  void Reset(const Pose& start_W);
  /// Starts flying a path from the current pose; replaces any path being flown. The first
  /// waypoint is flown to like any other (pass the current pose first to make it explicit).
  void Follow(const Path& path_W);
  /// Advances simulated time by dt_s along the path.
  VehicleStep Advance(double dt_s);
  /// The pose Advance(dt_s) would reach from the present state, bit for bit, where the model can
  /// tell without moving (the mission renders that pose's frame ahead, beside the map's update);
  /// nullopt where it cannot (the default). Changes nothing. Throws UsageError as Advance does.
  std::optional<Pose> PoseAfter(double dt_s) const;
  const Pose& pose() const { return DoPose(); }
  /// The flown velocity, m/s in W; zero for a model that has none (the kinematic multirotor).
  Eigen::Vector3d velocity_W() const { return DoVelocity(); }
  /// How far the flown position is from where the vehicle's reference (its plan for this instant)
  /// has it, m: 0 for a model that flies its path exactly (the default, the kinematic multirotor).
  /// The mission checks the path ahead within the planned corridor less this.
  double tracking_error_m() const { return DoTrackingErrorM(); }
  bool idle() const { return DoIdle(); }
  /// Index, in the path being followed, of the waypoint flown to (the path's size when idle).
  std::size_t next_waypoint() const { return DoNextWaypoint(); }

  /// Time to fly from a to b, s; at least max(|b-a| / v_max, |yaw_b - yaw_a| / w_max) (seed 001 §IV-F).
  double SegmentTimeS(const Pose& a_W, const Pose& b_W) const;
  /// Time to fly a whole path from its first waypoint, s, arriving at rest, when the flight starts
  /// at start_velocity_W (m/s in W: the request's velocity, for a path from the vehicle). The
  /// default sums SegmentTimeS; a model with dynamics passes corners without stopping.
  double PathTimeS(const Path& path_W, const Eigen::Vector3d& start_velocity_W = Eigen::Vector3d::Zero()) const;

  const VehicleSpecs& specs() const { return specs_; }

 protected:
  explicit Vehicle(VehicleSpecs specs) : specs_(specs) {}
  /// The default sums SegmentTimeS over the segments (an override may call it).
  virtual double DoPathTimeS(const Path& path_W, const Eigen::Vector3d& start_velocity_W) const;

 private:
  virtual void DoReset(const Pose& start_W) = 0;
  virtual void DoFollow(const Path& path_W) = 0;
  virtual VehicleStep DoAdvance(double dt_s) = 0;
  virtual std::optional<Pose> DoPoseAfter(double /*dt_s*/) const { return std::nullopt; }
  virtual const Pose& DoPose() const = 0;
  virtual Eigen::Vector3d DoVelocity() const { return Eigen::Vector3d::Zero(); }
  virtual double DoTrackingErrorM() const { return 0.0; }
  virtual bool DoIdle() const = 0;
  virtual std::size_t DoNextWaypoint() const = 0;
  virtual double DoSegmentTimeS(const Pose& a_W, const Pose& b_W) const = 0;

  VehicleSpecs specs_;
};

}  // namespace mavex
