#pragma once
// Time-parameterised reference trajectories through a path's waypoints, within speed,
// acceleration, jerk, yaw-rate and yaw-acceleration limits. Pure functions and values; no I/O.
//
// Translation: each straight segment ("leg") is flown with jerk-limited speed changes (a
// symmetric acceleration pulse: jerk ramps of j_max, a plateau of at most a_max) from its entry
// speed up to a peak, a cruise, and down to its exit speed. A corner is passed at the speed whose
// centripetal acceleration on a circular arc of deviation `corner_deviation_m` from the corner is
// a_max (CornerSpeed); a turn in place or the path's end is passed at rest. Yaw passes each
// waypoint's yaw at the waypoint, its rate continuous: the rate through a waypoint between two
// legs that turn the same way is the smaller of their mean rates (0 where the turn reverses, at
// the start and at the end); each leg's yaw goes from rate to rate with a trapezoid of the yaw
// acceleration stretched to the leg's time. A leg whose yaw change needs longer than its
// translation at v_max is flown slower, so both arrive together.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "mavex/core/types.h"

namespace mavex::multirotor {

struct DynamicLimits {
  double max_speed_mps = 1.5;
  double max_yaw_rate_radps = 0.75;
  double max_accel_mps2 = 2.0;
  double max_jerk_mps3 = 4.0;
  double max_yaw_accel_radps2 = 1.5;
  double corner_deviation_m = 0.05;
};

/// A jerk-limited change of speed from v0 to v1 (m/s) along a line: jerk +-j for t_jerk, a
/// plateau at a_peak for t_plateau, jerk -+j for t_jerk. Its distance is (v0 + v1) / 2 * duration.
struct SpeedRamp {
  double v0 = 0.0, v1 = 0.0;
  double a_peak = 0.0, t_jerk = 0.0, t_plateau = 0.0, jerk = 0.0;

  SpeedRamp() = default;
  SpeedRamp(double from_mps, double to_mps, double max_accel_mps2, double max_jerk_mps3);
  double DurationS() const { return 2.0 * t_jerk + t_plateau; }
  double DistanceM() const { return 0.5 * (v0 + v1) * DurationS(); }
  /// Distance (m), speed (m/s) and acceleration (m/s^2) at tau in [0, DurationS()] from its start.
  Eigen::Vector3d At(double tau_s) const;
};

/// The highest speed reachable (or, by symmetry, left from) within distance_m of speed v0_mps,
/// capped at cap_mps (>= v0_mps).
double ReachableSpeed(double v0_mps, double distance_m, double cap_mps, const DynamicLimits& limits);

/// Speed at a corner turning by turn_rad (0: straight on, pi: back) so that the arc of the
/// corner's deviation is flown at a_max: sqrt(a_max * r), r = dev * c / (1 - c), c = cos(turn / 2).
double CornerSpeed(double turn_rad, const DynamicLimits& limits);

/// Shortest time to turn by |dyaw_rad| from rest to rest: a trapezoid of w_max and yaw accel.
double YawTurnTimeS(double dyaw_rad, const DynamicLimits& limits);
/// The same from yaw rate `from_radps` to `to_radps` (both in the turn's sense, >= 0 and at most
/// w_max), which the turn must leave room for: (from^2 + to^2) / (2 alpha) <= |dyaw_rad|.
double YawTurnTimeS(double dyaw_rad, double from_radps, double to_radps, const DynamicLimits& limits);

/// Shortest time to fly a straight leg from rest to rest, s: the closed form of a Trajectory of
/// one leg that does not turn (selectors ask it for every pair of places: no search).
double RestToRestTimeS(double length_m, const DynamicLimits& limits);

/// Reference state at one instant.
struct ReferenceState {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
};

/// The reference through a path, from a start position and velocity.
class Trajectory {
 public:
  /// At rest at `hold` (duration 0).
  explicit Trajectory(const Pose& hold_W = Pose());
  /// From start_W moving at start_velocity_W through the waypoints of path_W in order, ending at
  /// rest on the last. The start velocity's part along the first leg is kept up to its corner
  /// speed (the start is a corner between the motion and the leg); the rest is left to the
  /// vehicle's controller.
  Trajectory(const Pose& start_W, const Eigen::Vector3d& start_velocity_W, const Path& path_W,
             const DynamicLimits& limits);

  double DurationS() const { return duration_s_; }
  /// The state at t_s from the start, clamped to [0, DurationS()].
  ReferenceState At(double t_s) const;
  /// Index in path_W of the waypoint the leg at t_s flies to (path size past the end).
  std::size_t WaypointAt(double t_s) const;
  /// Entry speed of each leg, m/s (tests).
  std::vector<double> EntrySpeeds() const;

 private:
  struct Leg {
    Eigen::Vector3d start_W, direction_W;  // direction zero for a turn in place
    double length_m = 0.0, start_s = 0.0, duration_s = 0.0;
    SpeedRamp up, down;  // v_in -> v_peak, v_peak -> v_out
    double cruise_s = 0.0;
    // Yaw: turned by |dyaw| from rate yaw_in to yaw_out through yaw_peak (all in the turn's
    // sense, rad/s), at +-yaw_accel between them.
    double yaw0_rad = 0.0, dyaw_rad = 0.0, yaw_in_radps = 0.0, yaw_out_radps = 0.0, yaw_peak_radps = 0.0;
    double yaw_accel_radps2 = 0.0;
    std::size_t end_index = 0;
  };
  // Times every leg (speeds, ramps, durations) with the yaw's rates through the waypoints.
  void TimeLegs(const Eigen::Vector3d& start_velocity_W, const std::vector<double>& yaw_rates,
                const DynamicLimits& limits);
  const Leg* LegAt(double t_s) const;
  static ReferenceState Sample(const Leg& leg, double tau_s);

  std::vector<Leg> legs_;
  Pose end_W_;
  std::size_t path_size_ = 0;
  double duration_s_ = 0.0;
};

}  // namespace mavex::multirotor
