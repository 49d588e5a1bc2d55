#include "postconditions.h"

#include <cmath>
#include <sstream>

#include "mavex/core/errors.h"

namespace mavex::postconditions {
namespace {

[[noreturn]] void Broken(const PluginObject& object, const char* call, const std::string& what) {
  throw RuntimeError((object.origin().empty() ? std::string() : object.origin() + ": ") + call +
                     ": the plugin broke its contract: " + what);
}

std::string Text(const Eigen::Vector3d& p) {
  std::ostringstream out;
  out << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

// A path of finite waypoints that starts at `start_W`; what is wrong with it, else empty.
std::string PathProblem(const Path& path, const Pose& start_W) {
  if (path.waypoints_W.empty()) return "the path is empty";
  for (const Pose& waypoint : path.waypoints_W) {
    if (!waypoint.IsFinite()) return "a waypoint is not finite: " + Text(waypoint.position_W);
  }
  const Eigen::Vector3d& first = path.waypoints_W.front().position_W;
  if ((first - start_W.position_W).norm() > kStartToleranceM) {
    return "the path starts at " + Text(first) + ", not at the start " + Text(start_W.position_W);
  }
  return {};
}

}  // namespace

void CheckPlan(const PathPlanner& planner, const char* call, const PlanResult& result, const Pose& start_W,
               const Pose* goal_W) {
  const std::string status = ToString(result.status);
  if (!result.ok()) {
    if (!result.path_W.waypoints_W.empty())
      Broken(planner, call, "a plan with status " + status + " holds a path (only found or partial plans do)");
    return;
  }
  if (const std::string problem = PathProblem(result.path_W, start_W); !problem.empty())
    Broken(planner, call, status + " plan: " + problem);
  if (!(result.cost_s >= 0.0))
    Broken(planner, call, status + " plan with cost " + std::to_string(result.cost_s) + " s (must be >= 0)");
  if (goal_W && result.status == PlanResult::Status::kFound) {
    const Eigen::Vector3d& last = result.path_W.waypoints_W.back().position_W;
    if ((last - goal_W->position_W).norm() > kStartToleranceM) {
      Broken(planner, call,
             "found plan ends at " + Text(last) + ", not at the goal " + Text(goal_W->position_W) +
                 " (a plan that stops short is partial)");
    }
  }
}

void CheckSelection(const GoalSelector& selector, const GoalResult& result, const Pose& current_W) {
  if (result.status != GoalResult::Status::kFound) return;
  const char* call = "GoalSelector::Select";
  if (!result.goal_W.IsFinite()) Broken(selector, call, "the goal is not finite: " + Text(result.goal_W.position_W));
  if (!std::isfinite(result.utility)) Broken(selector, call, "the goal's utility is not finite");
  if (const std::string problem = PathProblem(result.path_W, current_W); !problem.empty()) {
    Broken(selector, call, "found goal's path: " + problem + " (the current pose)");
  }
}

void CheckFrame(const Sensor& sensor, const DepthFrame& frame) {
  const char* call = "Sensor::Render";
  const auto pixels = static_cast<std::size_t>(frame.intrinsics.width_px) * frame.intrinsics.height_px;
  if (frame.depth_m.size() != pixels) {
    Broken(
        sensor, call,
        "the image has " + std::to_string(frame.depth_m.size()) + " depths for " + std::to_string(pixels) + " pixels");
  }
  const float max_range = static_cast<float>(frame.max_range_m);
  for (const float d : frame.depth_m) {
    if (!std::isnan(d) && !(d > 0.0f && d <= max_range * (1.0f + 1e-6f))) {
      Broken(sensor, call,
             "a depth of " + std::to_string(d) + " m (depths are NaN or in (0, max_range_m " +
                 std::to_string(frame.max_range_m) + "])");
    }
  }
}

void CheckStep(const Vehicle& vehicle, const VehicleStep& step, double dt_s) {
  const char* call = "Vehicle::Advance";
  if (!step.pose_W.IsFinite()) Broken(vehicle, call, "the pose is not finite: " + Text(step.pose_W.position_W));
  if (!(step.elapsed_s >= 0.0 && step.elapsed_s <= dt_s * (1.0 + 1e-12))) {
    Broken(vehicle, call,
           "the step covered " + std::to_string(step.elapsed_s) + " s of a dt of " + std::to_string(dt_s) + " s");
  }
  if (!(step.distance_m >= 0.0 && std::isfinite(step.distance_m)))
    Broken(vehicle, call, "the step's distance is " + std::to_string(step.distance_m) + " m");
}

void CheckTime(const Vehicle& vehicle, const char* call, double time_s) {
  if (!(time_s >= 0.0)) Broken(vehicle, call, "a time of " + std::to_string(time_s) + " s (must be >= 0)");
}

void CheckUtility(const Utility& utility, const UtilityResult& result) {
  const char* call = "Utility::Evaluate";
  if (!(std::isfinite(result.value) && result.value >= 0.0))
    Broken(utility, call, "a value of " + std::to_string(result.value) + " (must be finite and >= 0)");
  if (!std::isfinite(result.yaw_rad)) Broken(utility, call, "the yaw is not finite");
}

}  // namespace mavex::postconditions
