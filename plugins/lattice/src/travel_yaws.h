#pragma once
// Yaws for a path a goal selector flies to look at something: shared by the frontier selectors.
#include <Eigen/Core>
#include <cmath>

#include "mavex/core/path_planner.h"

namespace mavex::lattice {

/// Every waypoint after the first faces along the segment that reaches it (a waypoint that does
/// not move horizontally keeps the previous yaw); the last faces `look_at_W` horizontally unless
/// it is within 0.1 m.
inline void AssignTravelYaws(Path& path_W, const Eigen::Vector3d& look_at_W) {
  auto& w = path_W.waypoints_W;
  for (std::size_t i = 1; i < w.size(); ++i) {
    const Eigen::Vector3d d = w[i].position_W - w[i - 1].position_W;
    w[i].yaw_rad = d.head<2>().norm() > 1e-6 ? std::atan2(d.y(), d.x()) : w[i - 1].yaw_rad;
  }
  if (w.empty()) return;
  const Eigen::Vector3d d = look_at_W - w.back().position_W;
  if (d.head<2>().norm() > 0.1) w.back().yaw_rad = std::atan2(d.y(), d.x());
}

}  // namespace mavex::lattice
