#include "nearest_frontier.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mavex::nearest_frontier {

std::vector<FrontierTarget> FrontierTargets(const Map& map, const GoalRequest& request, const Area& area) {
  const Eigen::Vector3d& p = request.current_W.position_W;
  std::vector<FrontierTarget> targets;
  for (const FrontierBlock& block : map.FrontierBlocks()) {
    if (block.frontier_voxels < request.min_frontier_voxels) continue;
    if (std::binary_search(request.blacklisted_blocks.begin(), request.blacklisted_blocks.end(), block.morton)) continue;
    FrontierTarget target;
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& voxel : map.FrontierVoxels(block)) {
      if (area.bounds_W.IsValid() && !area.bounds_W.Contains(voxel)) continue;
      const double d = (voxel - p).squaredNorm();
      if (d < best) {
        best = d;
        target.voxel_W = voxel;
      }
    }
    if (!std::isfinite(best)) continue;
    target.block = block.morton;
    target.frontier_voxels = block.frontier_voxels;
    target.goal_W = target.voxel_W;
    target.goal_W.z() = std::clamp(target.goal_W.z(), area.min_z_m, area.max_z_m);
    target.distance_m = (target.goal_W - p).norm();
    targets.push_back(target);
  }
  std::stable_sort(targets.begin(), targets.end(), [](const FrontierTarget& a, const FrontierTarget& b) {
    return a.distance_m < b.distance_m || (a.distance_m == b.distance_m && a.block < b.block);
  });
  return targets;
}

void AssignTravelYaws(Path& path_W, const Eigen::Vector3d& look_at_W) {
  auto& w = path_W.waypoints_W;
  for (std::size_t i = 1; i < w.size(); ++i) {
    const Eigen::Vector3d d = w[i].position_W - w[i - 1].position_W;
    w[i].yaw_rad = d.head<2>().norm() > 1e-6 ? std::atan2(d.y(), d.x()) : w[i - 1].yaw_rad;
  }
  if (w.empty()) return;
  const Eigen::Vector3d d = look_at_W - w.back().position_W;
  if (d.head<2>().norm() > 0.1) w.back().yaw_rad = std::atan2(d.y(), d.x());
}

GoalResult SelectNearest(const std::vector<FrontierTarget>& targets, const GoalRequest& request, PathPlanner& planner,
                         const Vehicle& vehicle, int max_plans, const StopCondition& stop) {
  GoalResult result;
  if (targets.empty()) {
    result.status = GoalResult::Status::kExhausted;
    result.message = "no usable frontier";
    return result;
  }
  const double v_max = vehicle.specs().max_speed_mps;
  const FrontierTarget* best = nullptr;
  PlanResult best_plan;
  int plans = 0;
  for (const FrontierTarget& target : targets) {
    if (plans >= max_plans || stop.ShouldStop(plans)) break;
    if (best && target.distance_m / v_max >= best_plan.cost_s) break;  // no later target can be sooner
    PlanRequest plan_request;
    plan_request.start_W = request.current_W;
    plan_request.goal_W = Pose(target.goal_W, request.current_W.yaw_rad);
    plan_request.allow_partial = true;
    PlanResult plan = planner.Plan(plan_request, stop);
    ++plans;
    GoalCandidate candidate;
    candidate.pose_W = plan_request.goal_W;
    candidate.plan_status = plan.status;
    candidate.block = target.block;
    candidate.gain = target.frontier_voxels;
    if (plan.ok()) {
      AssignTravelYaws(plan.path_W, target.voxel_W);
      plan.cost_s = vehicle.PathTimeS(plan.path_W);
      candidate.pose_W = plan.path_W.waypoints_W.back();
      candidate.cost_s = plan.cost_s;
      candidate.utility = 1.0 / (1.0 + plan.cost_s);
      if (!best || plan.cost_s < best_plan.cost_s) {
        best = &target;
        best_plan = plan;
      }
    }
    result.candidates.push_back(candidate);
  }
  if (!best) {
    result.status = stop.ShouldStop(plans) ? GoalResult::Status::kStopped : GoalResult::Status::kNoReachable;
    result.message = "no path to any of the " + std::to_string(plans) + " nearest frontiers";
    return result;
  }
  result.status = GoalResult::Status::kFound;
  result.path_W = best_plan.path_W;
  result.goal_W = best_plan.path_W.waypoints_W.back();
  result.utility = 1.0 / (1.0 + best_plan.cost_s);
  result.target_block = best->block;
  result.message = std::string(ToString(best_plan.status)) + " path to the frontier block " + std::to_string(best->block);
  return result;
}

}  // namespace mavex::nearest_frontier
