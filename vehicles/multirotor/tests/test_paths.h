#pragma once
// What the trajectory and dynamic-model tests share: the limits they fly and a path builder.
#include <initializer_list>

#include "../src/trajectory.h"

namespace mavex::multirotor::testing {

/// v_max 1.5 m/s, w_max 0.75 rad/s, a_max 2 m/s^2, j_max 4 m/s^3, yaw accel 1.5 rad/s^2, 5 cm corners.
inline const DynamicLimits kLimits{1.5, 0.75, 2.0, 4.0, 1.5, 0.05};

inline Path Through(std::initializer_list<Pose> poses) {
  Path path;
  path.waypoints_W = poses;
  return path;
}

}  // namespace mavex::multirotor::testing
