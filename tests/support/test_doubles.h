#pragma once
// Stand-ins for the Vehicle and PathPlanner roles in goal selector tests.
#include <cmath>
#include <functional>

#include "mavex/core/path_planner.h"
#include "mavex/core/vehicle.h"

namespace mavex::testing {

/// A vehicle at 1 m/s and 1 rad/s that never moves: segment time max(distance, turn).
class PointVehicle final : public Vehicle {
 public:
  PointVehicle() : Vehicle(VehicleSpecs{1.0, 1.0, 0.5, 0.2}) {}

 private:
  void DoReset(const Pose& p) override { pose_ = p; }
  void DoFollow(const Path&) override {}
  VehicleStep DoAdvance(double) override { return {}; }
  const Pose& DoPose() const override { return pose_; }
  bool DoIdle() const override { return true; }
  std::size_t DoNextWaypoint() const override { return 0; }
  double DoSegmentTimeS(const Pose& a, const Pose& b) const override {
    return std::max((b.position_W - a.position_W).norm(), YawDistance(a.yaw_rad, b.yaw_rad));
  }
  Pose pose_;
};

/// Answers with a path through `via(goal)` (a detour) or fails where `blocked(goal)`; `ends`
/// (if set) moves the path's end, as a planner does for an unsafe goal (kPartial).
class ScriptedPlanner final : public PathPlanner {
 public:
  std::function<Eigen::Vector3d(const Eigen::Vector3d&)> via = [](const Eigen::Vector3d& g) { return g; };
  std::function<bool(const Eigen::Vector3d&)> blocked = [](const Eigen::Vector3d&) { return false; };
  std::function<Eigen::Vector3d(const Eigen::Vector3d&)> ends;
  int calls = 0;
  ScriptedPlanner() : PathPlanner(PlannerSpecs{}) {}

 private:
  PlanResult DoPlan(const PlanRequest& request, const StopCondition&) override {
    ++calls;
    PlanResult result;
    if (blocked(request.goal_W.position_W)) return result;
    result.status = PlanResult::Status::kFound;
    Pose end = request.goal_W;
    if (ends && request.allow_partial) {
      end.position_W = ends(request.goal_W.position_W);
      if ((end.position_W - request.goal_W.position_W).norm() > 1e-9) result.status = PlanResult::Status::kPartial;
    }
    result.path_W.waypoints_W = {request.start_W, Pose(via(request.goal_W.position_W), 0.0), end};
    return result;
  }
};

}  // namespace mavex::testing
