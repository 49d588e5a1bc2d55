#pragma once
// Yaws for a path a goal selector flies to look at something: shared by the frontier selectors.
#include <Eigen/Core>
#include <cmath>

#include "mavex/core/path_planner.h"

namespace mavex::lattice {

/// The yaws within half_width_rad of centre_rad (half_width >= pi: every yaw).
struct YawArc {
  double centre_rad = 0.0;
  double half_width_rad = M_PI;
};

/// The yaws in both arcs (the larger piece when they meet twice). When they do not meet, the yaw
/// of `a` nearest to `b`, as an arc of width 0.
YawArc IntersectYawArcs(const YawArc& a, const YawArc& b);

/// The yaw of `arc` nearest to yaw_rad.
double NearestYawIn(const YawArc& arc, double yaw_rad);

/// Every waypoint after the first faces along the segment that reaches it (a waypoint that does
/// not move horizontally keeps the previous yaw); the last faces `look_at_W` horizontally unless
/// it is within 0.1 m. With turn_rad_per_m > 0 (w_max / v_max) a waypoint turns towards its
/// segment's direction only as far as slows no segment: its yaw is the one nearest that direction
/// within turn_rad_per_m x the segment's length of the previous waypoint's and within
/// turn_rad_per_m x the rest of the path of the last's, so the turn to the goal's yaw is spread
/// over the path (which then takes max(length / v_max, turn / w_max) where it can) instead of
/// slowing the first and the last segments.
void AssignTravelYaws(Path& path_W, const Eigen::Vector3d& look_at_W, double turn_rad_per_m = 0.0);

}  // namespace mavex::lattice
