// Vehicle's out-of-line destructor and the checks of its non-virtual public calls (as
// interfaces.cpp for the other interfaces).
#include <algorithm>
#include <cmath>

#include "input_checks.h"
#include "mavex/core/errors.h"
#include "mavex/core/map.h"
#include "mavex/core/vehicle.h"
#include "postconditions.h"

namespace mavex {
namespace {

using input_checks::RequireFinite;
using input_checks::RequireRadius;

void RequireStep(const char* call, double dt_s) {
  if (!std::isfinite(dt_s) || dt_s <= 0.0)
    throw UsageError(std::string(call) + ": dt must be finite and > 0, got " + std::to_string(dt_s));
}

}  // namespace

Vehicle::~Vehicle() = default;

void Vehicle::Reset(const Pose& start_W) {
  RequireFinite(start_W, "Vehicle::Reset", "start pose");
  Guarded([&] { DoReset(start_W); });
}

void Vehicle::Follow(const Path& path_W) {
  for (const Pose& waypoint : path_W.waypoints_W) RequireFinite(waypoint, "Vehicle::Follow", "waypoint");
  RequireRadius(path_W.radius_m, "Vehicle::Follow (the path's radius_m)");
  Guarded([&] { DoFollow(path_W); });
}

VehicleStep Vehicle::Advance(double dt_s) {
  RequireStep("Vehicle::Advance", dt_s);
  const VehicleStep step = Guarded([&] { return DoAdvance(dt_s); });
  postconditions::CheckStep(*this, step, dt_s);
  return step;
}

std::optional<Pose> Vehicle::PoseAfter(double dt_s) const {
  RequireStep("Vehicle::PoseAfter", dt_s);
  const std::optional<Pose> pose = Guarded([&] { return DoPoseAfter(dt_s); });
  if (pose && !pose->IsFinite()) return std::nullopt;  // a guess the mission could not render; Advance will say
  return pose;
}

double VehicleSpecs::PlanningRadiusM(double resolution_m) const {
  return std::max(safety_radius_m, SphereRadiusForClearance(body_radius_m, resolution_m));
}

double Vehicle::SegmentTimeS(const Pose& a_W, const Pose& b_W) const {
  RequireFinite(a_W, "Vehicle::SegmentTimeS", "start");
  RequireFinite(b_W, "Vehicle::SegmentTimeS", "end");
  const double time_s = Guarded([&] { return DoSegmentTimeS(a_W, b_W); });
  postconditions::CheckTime(*this, "Vehicle::SegmentTimeS", time_s);
  return time_s;
}

double Vehicle::PathTimeS(const Path& path_W, const Eigen::Vector3d& start_velocity_W) const {
  for (const Pose& waypoint : path_W.waypoints_W) RequireFinite(waypoint, "Vehicle::PathTimeS", "waypoint");
  RequireFinite(start_velocity_W, "Vehicle::PathTimeS", "start velocity");
  const double time_s = Guarded([&] { return DoPathTimeS(path_W, start_velocity_W); });
  postconditions::CheckTime(*this, "Vehicle::PathTimeS", time_s);
  return time_s;
}

double Vehicle::DoPathTimeS(const Path& path_W, const Eigen::Vector3d& /*start_velocity_W*/) const {
  double time_s = 0.0;
  for (std::size_t i = 1; i < path_W.waypoints_W.size(); ++i) {
    time_s += SegmentTimeS(path_W.waypoints_W[i - 1], path_W.waypoints_W[i]);
  }
  return time_s;
}

}  // namespace mavex
