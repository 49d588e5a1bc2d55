#pragma once
// The checks of the interfaces' non-virtual public calls on their inputs (interfaces.cpp,
// vehicle.cpp): each throws UsageError naming the call and the value.
#include <cmath>
#include <sstream>
#include <string>

#include "mavex/core/errors.h"
#include "mavex/core/types.h"

namespace mavex::input_checks {

inline std::string Text(const Eigen::Vector3d& p) {
  std::ostringstream out;
  out << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

inline void RequireFinite(const Eigen::Vector3d& p, const char* call, const char* what) {
  if (!p.allFinite()) throw UsageError(std::string(call) + ": " + what + " is not finite: " + Text(p));
}

inline void RequireFinite(const Pose& pose, const char* call, const char* what) {
  if (!pose.IsFinite()) {
    throw UsageError(std::string(call) + ": " + what + " is not finite: " + Text(pose.position_W) + ", yaw " +
                     std::to_string(pose.yaw_rad));
  }
}

inline void RequireRadius(double radius_m, const char* call) {
  if (!std::isfinite(radius_m) || radius_m < 0.0) {
    throw UsageError(std::string(call) + ": radius must be finite and >= 0, got " + std::to_string(radius_m));
  }
}

}  // namespace mavex::input_checks
