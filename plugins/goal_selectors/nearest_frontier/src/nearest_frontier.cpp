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
      if (!FacesUnknownInBounds(map, voxel, area.bounds_W)) continue;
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

using lattice::PackKey;

Wavefront::Wavefront(const Map& map, const Eigen::Vector3d& origin_W, const std::vector<Eigen::Vector3d>& targets_W,
                     const WavefrontOptions& o)
    : costs_(targets_W.size(), std::numeric_limits<double>::infinity()),
      viewpoint_cells_(targets_W.size(), Eigen::Vector3i::Zero()),
      origin_W_(origin_W),
      step_m_(o.step_m) {
  const double step_m = o.step_m;
  const Aabb& bounds_W = o.bounds_W;
  const std::size_t wanted = o.wanted;
  // Targets bucketed in cells of the reach, so a lattice point finds the ones it may view.
  auto bucket_of = [&](const Eigen::Vector3d& p) { return PackKey(((p - origin_W) / o.reach_m).array().floor().cast<int>()); };
  std::unordered_multimap<std::uint64_t, std::uint32_t> buckets;
  for (std::uint32_t t = 0; t < targets_W.size(); ++t) buckets.emplace(bucket_of(targets_W[t]), t);
  const double max_slope = std::tan(o.max_elevation_rad);
  // A viewpoint: in the band, within reach, the target no steeper above or below than allowed.
  auto view = [&](const Eigen::Vector3d& p, std::uint32_t t, double* gap) {
    const Eigen::Vector3d d = targets_W[t] - p;
    *gap = d.norm();
    if (*gap > o.reach_m) return false;
    const double horizontal = d.head<2>().norm();
    return horizontal >= o.min_view_distance_m && std::abs(d.z()) <= max_slope * horizontal;
  };
  // No occupied voxel of the map between a viewpoint and its target.
  auto in_sight = [&](const Eigen::Vector3d& p, std::uint32_t t, double gap) {
    if (gap < 1e-9) return true;
    const RaycastResult ray = map.Raycast(p, (targets_W[t] - p) / gap, gap);
    return ray.status != RaycastResult::Status::kHit;
  };
  // The origin is entered whatever its state (the vehicle is there); every other point must have
  // a free safety sphere, tested once.
  std::unordered_map<std::uint64_t, bool> valid;
  auto is_valid = [&](const Eigen::Vector3i& i) {
    const auto [it, inserted] = valid.emplace(PackKey(i), false);
    if (inserted) {
      const Eigen::Vector3d p = origin_W + step_m * i.cast<double>();
      it->second = (!bounds_W.IsValid() || bounds_W.Contains(p)) && map.IsSphereFree(p, o.radius_m, UnknownSpace::kBlocked);
    }
    return it->second;
  };
  const auto neighbours = [&](lattice::LatticeKey key, const auto& emit) {
    const Eigen::Vector3i i = lattice::KeyIndex(key);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy && !dz) continue;
          const Eigen::Vector3i j = i + Eigen::Vector3i(dx, dy, dz);
          if (is_valid(j)) emit(PackKey(j), step_m * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)));
        }
      }
    }
  };
  search_.AddStart(PackKey(Eigen::Vector3i::Zero()), 0.0);
  std::vector<std::uint32_t> touched;  // targets with a cost
  while (const auto settled = search_.Pop()) {
    const double d = settled->cost;
    const Eigen::Vector3i i = lattice::KeyIndex(settled->key);
    // Done when `wanted` targets cost no more than anything still to come (>= d).
    std::size_t done = 0;
    for (const std::uint32_t t : touched) done += costs_[t] <= d;
    if (wanted > 0 && done >= wanted) break;
    ++expanded_;
    const Eigen::Vector3d p = origin_W + step_m * i.cast<double>();
    if (p.z() >= o.min_z_m && p.z() <= o.max_z_m) {
      const Eigen::Vector3i b = ((p - origin_W) / o.reach_m).array().floor().cast<int>();
      for (int bz = -1; bz <= 1; ++bz) {
        for (int by = -1; by <= 1; ++by) {
          for (int bx = -1; bx <= 1; ++bx) {
            const auto [lo, hi] = buckets.equal_range(PackKey(b + Eigen::Vector3i(bx, by, bz)));
            for (auto it = lo; it != hi; ++it) {
              const std::uint32_t t = it->second;
              double gap = 0.0;
              if (!view(p, t, &gap) || d + gap >= costs_[t] || !in_sight(p, t, gap)) continue;
              if (!std::isfinite(costs_[t])) touched.push_back(t);
              costs_[t] = d + gap;
              viewpoint_cells_[t] = i;
            }
          }
        }
      }
    }
    search_.Expand(*settled, neighbours);
  }
}

std::vector<Eigen::Vector3d> Wavefront::PathTo(std::size_t target) const {
  std::vector<Eigen::Vector3d> path;
  for (const lattice::LatticeKey k : search_.PathTo(PackKey(viewpoint_cells_[target]))) {
    path.push_back(origin_W_ + step_m_ * lattice::KeyIndex(k).cast<double>());
  }
  return path;
}

GoalResult SelectNearest(const std::vector<FrontierTarget>& targets, const Wavefront& wavefront, const GoalRequest& request,
                         PathPlanner& planner, const Vehicle& vehicle, int max_plans, const StopCondition& stop,
                         const std::function<std::vector<Eigen::Vector3d>(std::size_t target)>& fallback) {
  GoalResult result;
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    if (!std::isfinite(wavefront.costs()[t])) continue;
    // Flight time as the vehicle model counts it, from the lattice path and the final turn to
    // face the voxel: max(length / v_max, |yaw change| / w_max).
    const Eigen::Vector3d look = targets[t].voxel_W - wavefront.Viewpoint(t);
    const double yaw = look.head<2>().norm() > 1e-6 ? std::atan2(look.y(), look.x()) : request.current_W.yaw_rad;
    const double time_s = std::max(wavefront.costs()[t] / vehicle.specs().max_speed_mps,
                                   YawDistance(request.current_W.yaw_rad, yaw) / vehicle.specs().max_yaw_rate_radps);
    ranked.emplace_back(time_s, t);
  }
  if (ranked.empty()) {  // what is left cannot be reached through known free space
    result.status = GoalResult::Status::kExhausted;
    result.message = "none of the " + std::to_string(targets.size()) + " frontier targets is reachable through known free space";
    return result;
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  int plans = 0;
  for (const auto& [cost, t] : ranked) {
    if (plans >= max_plans || stop.ShouldStop(plans)) break;
    const FrontierTarget* target = &targets[t];
    PlanRequest plan_request;
    plan_request.start_W = request.current_W;
    plan_request.goal_W = Pose(wavefront.Viewpoint(t), request.current_W.yaw_rad);
    plan_request.allow_partial = true;
    PlanResult plan = planner.Plan(plan_request, stop);
    ++plans;
    GoalCandidate candidate;
    candidate.pose_W = plan_request.goal_W;
    candidate.plan_status = plan.status;
    candidate.block = target->block;
    candidate.gain = target->frontier_voxels;
    if (!plan.ok() && fallback) {
      const std::vector<Eigen::Vector3d> points = fallback(t);
      if (points.size() >= 2) {
        plan.message = std::string("wavefront path (the planner: ") + ToString(plan.status) + ")";
        plan.status = PlanResult::Status::kFound;
        plan.path_W.waypoints_W.clear();
        for (const Eigen::Vector3d& p : points) plan.path_W.waypoints_W.emplace_back(p, request.current_W.yaw_rad);
        candidate.plan_status = plan.status;
      }
    }
    if (!plan.ok()) {
      result.candidates.push_back(candidate);
      continue;
    }
    lattice::AssignTravelYaws(plan.path_W, target->voxel_W);
    plan.cost_s = vehicle.PathTimeS(plan.path_W);
    candidate.pose_W = plan.path_W.waypoints_W.back();
    candidate.cost_s = plan.cost_s;
    candidate.utility = 1.0 / (1.0 + plan.cost_s);
    result.candidates.push_back(candidate);
    result.status = GoalResult::Status::kFound;
    result.path_W = plan.path_W;
    result.goal_W = plan.path_W.waypoints_W.back();
    result.utility = candidate.utility;
    result.target_block = target->block;
    result.message = (plan.message.rfind("wavefront", 0) == 0 ? plan.message : std::string(ToString(plan.status))) + " path to frontier block " + std::to_string(target->block) +
                     " (wavefront " + std::to_string(cost) + " s)";
    return result;
  }
  result.status = stop.ShouldStop(plans) ? GoalResult::Status::kStopped : GoalResult::Status::kNoReachable;
  result.message = "no path to the " + std::to_string(plans) + " nearest frontier targets";
  return result;
}

}  // namespace mavex::nearest_frontier
