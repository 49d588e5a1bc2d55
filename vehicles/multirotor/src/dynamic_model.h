#pragma once
// A multirotor with dynamics: the path becomes a reference trajectory within the vehicle's
// limits (trajectory.h), and the flown state follows it through a tracking controller,
//
//   a = sat(a_ref + w^2 (p_ref - p) + 2 zeta w (v_ref - v)) + a_gust,   w = 2 pi f,
//
// a second-order closed loop (natural frequency f, damping zeta) with the reference's
// acceleration fed forward, its command capped at tracking_max_accel_mps2, under a seeded gust
// acceleration (a first-order Gauss-Markov process per axis: standard deviation
// gust_accel_mps2, correlation time gust_time_s). The flown speed is capped at v_max. Yaw follows
// its reference exactly (the attitude loop is far faster than the position loop). Integrated
// with RK4 in substeps of at most 5 ms. Pure value semantics: a copy flies the same way.
#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "mavex/core/types.h"
#include "mavex/core/vehicle.h"
#include "trajectory.h"

namespace mavex::multirotor {

struct TrackingParams {
  double frequency_hz = 1.0;
  double damping = 1.0;
  double max_accel_mps2 = 4.0;
  double gust_accel_mps2 = 0.0;
  double gust_time_s = 2.0;
};

class DynamicModel {
 public:
  DynamicModel(const DynamicLimits& limits, const TrackingParams& tracking, std::uint64_t seed);

  /// The reference's time from a at rest to b at rest, s.
  double SegmentTime(const Pose& a_W, const Pose& b_W) const;
  /// The reference's time through the path from its first waypoint, starting at that velocity, s.
  double PathTime(const Path& path_W, const Eigen::Vector3d& start_velocity_W) const;

  void Reset(const Pose& start_W);
  /// A reference from the flown pose and velocity through the waypoints.
  void Follow(const Path& path_W);
  /// Flies dt_s; path_done once the reference has reached its end (the vehicle then holds there).
  VehicleStep Advance(double dt_s);

  const Pose& pose() const { return pose_; }
  const Eigen::Vector3d& velocity() const { return velocity_W_; }
  bool idle() const { return !following_; }
  /// Distance from the flown position to the reference's at this instant, m.
  double tracking_error_m() const { return (reference_.At(t_s_).position_W - pose_.position_W).norm(); }
  std::size_t next_waypoint() const { return following_ ? reference_.WaypointAt(t_s_) : path_size_; }

 private:
  /// The flown acceleration at p, v against the reference state r (the loop of the comment above).
  Eigen::Vector3d Accel(const ReferenceState& r, const Eigen::Vector3d& p, const Eigen::Vector3d& v) const;
  void StepGust(double h_s);

  DynamicLimits limits_;
  TrackingParams tracking_;
  double kp_, kd_;
  Trajectory reference_;
  double t_s_ = 0.0;  // time on the reference
  bool following_ = false;
  std::size_t path_size_ = 0;
  Pose pose_;
  Eigen::Vector3d velocity_W_ = Eigen::Vector3d::Zero(), gust_W_ = Eigen::Vector3d::Zero();
  std::mt19937_64 rng_;
};

}  // namespace mavex::multirotor
