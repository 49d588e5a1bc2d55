#include "frontier_entropy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mavex::frontier_entropy {

std::vector<Candidate> SampleCandidates(const Map& map, const GoalRequest& request, const Area& area, int n_c,
                                        int min_frontier_voxels, std::mt19937_64& rng) {
  // F~ with each block's usable voxels; FrontierBlocks() is sorted by Morton code.
  struct Usable {
    std::uint64_t block;
    std::vector<Eigen::Vector3d> voxels;
  };
  std::vector<Usable> filtered;
  for (const FrontierBlock& block : map.FrontierBlocks()) {
    if (block.frontier_voxels < min_frontier_voxels) continue;
    if (std::binary_search(request.blacklisted_blocks.begin(), request.blacklisted_blocks.end(), block.morton)) continue;
    Usable usable{block.morton, {}};
    for (const Eigen::Vector3d& voxel : map.FrontierVoxels(block)) {
      if (area.bounds_W.IsValid() && !area.bounds_W.Contains(voxel)) continue;
      if (FacesUnknownInBounds(map, voxel, area.bounds_W)) usable.voxels.push_back(voxel);
    }
    if (!usable.voxels.empty()) filtered.push_back(std::move(usable));
  }
  std::vector<Candidate> candidates;
  if (!filtered.empty()) {
    const std::size_t stride = (filtered.size() + n_c - 1) / n_c;  // ceil(N_rem / N_c)
    for (std::size_t b = 0; b < filtered.size(); b += stride) {
      const std::vector<Eigen::Vector3d>& voxels = filtered[b].voxels;
      const std::size_t pick = static_cast<std::size_t>((rng() >> 11) * 0x1.0p-53 * voxels.size());
      Candidate c;
      c.position_W = voxels[std::min(pick, voxels.size() - 1)];
      c.position_W.z() = std::clamp(c.position_W.z(), area.min_z_m, area.max_z_m);
      c.block = filtered[b].block;
      candidates.push_back(c);
    }
  }
  Candidate here;
  here.position_W = request.current_W.position_W;
  here.current = true;
  candidates.push_back(here);
  return candidates;
}

namespace {

struct Scored {
  Candidate candidate;
  Pose pose_W;          // position with its best yaw
  double entropy = 0.0; // H(x), in the utility's unit
  double bound = 0.0;   // H / straight-line time: no path is shorter
  GoalCandidate report;
  Path path;
  bool planned = false;
};

double BestYawEntropy(Utility& utility, const Eigen::Vector3d& p, double yaw_hint, double& yaw,
                      double max_turn_rad = M_PI) {
  UtilityRequest request;
  request.view_W = Pose(p, yaw_hint);
  request.optimise_yaw = true;
  request.max_turn_rad = max_turn_rad;
  const UtilityResult r = utility.Evaluate(request);
  yaw = r.yaw_rad;
  return r.value;
}

}  // namespace

YawArc IntersectYawArcs(const YawArc& a, const YawArc& b) {
  if (b.half_width_rad >= M_PI) return a;
  if (a.half_width_rad >= M_PI) return b;
  // On the line of yaws relative to a's centre, a is [-w_a, w_a] and b one of its 2 pi copies.
  const double d = WrapAngle(b.centre_rad - a.centre_rad);
  double lo = 0.0, hi = -1.0;
  for (int k = -1; k <= 1; ++k) {
    const double l = std::max(-a.half_width_rad, d + 2.0 * M_PI * k - b.half_width_rad);
    const double h = std::min(a.half_width_rad, d + 2.0 * M_PI * k + b.half_width_rad);
    if (h - l > hi - lo) lo = l, hi = h;
  }
  if (hi < lo) return {WrapAngle(a.centre_rad + std::copysign(a.half_width_rad, d)), 0.0};
  return {WrapAngle(a.centre_rad + 0.5 * (lo + hi)), 0.5 * (hi - lo)};
}

GoalResult SelectByEntropy(const std::vector<Candidate>& candidates, const GoalRequest& request, const Tools& tools,
                           bool plan_only_possible_winners, bool optimise_path_yaws, const StopCondition& stop) {
  GoalResult result;
  const Pose& start = request.current_W;
  const bool any_frontier = std::any_of(candidates.begin(), candidates.end(), [](const Candidate& c) { return !c.current; });
  if (!any_frontier) {
    result.status = GoalResult::Status::kExhausted;
    result.message = "no usable frontier block";
    return result;
  }
  std::vector<Scored> scored;
  for (const Candidate& c : candidates) {
    Scored s;
    s.candidate = c;
    double yaw = start.yaw_rad;
    s.entropy = BestYawEntropy(tools.utility, c.position_W, start.yaw_rad, yaw);
    s.pose_W = Pose(c.position_W, yaw);
    const double t = tools.vehicle.SegmentTimeS(start, s.pose_W);
    const bool no_turn = c.current && YawDistance(start.yaw_rad, yaw) < tools.min_turn_rad;
    s.bound = no_turn || s.entropy <= 0.0 ? 0.0 : s.entropy / std::max(t, 1e-6);
    s.report.pose_W = s.pose_W;
    s.report.gain = s.entropy;
    s.report.utility = s.bound;
    s.report.cost_s = t;
    s.report.block = c.block;
    // "Not planned" until it is. A frontier candidate that sees nothing (its rays start inside an
    // occupied voxel) is unusable as a goal: it counts against its block like a blocked goal.
    s.report.plan_status = !c.current && s.entropy <= 0.0 ? PlanResult::Status::kGoalBlocked : PlanResult::Status::kStopped;
    scored.push_back(s);
  }
  std::vector<std::size_t> order(scored.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scored[a].bound > scored[b].bound; });

  int best = -1;
  double best_utility = 0.0;
  std::int64_t evaluated = 0;
  for (const std::size_t k : order) {
    Scored& s = scored[k];
    if (s.bound <= 0.0) break;  // nothing to see there, or a turn to where it already looks
    if (plan_only_possible_winners && best >= 0 && s.bound <= best_utility) break;
    if (stop.ShouldStop(evaluated++)) break;
    if (s.candidate.current) {
      s.path.waypoints_W = {start, s.pose_W};
      s.report.plan_status = PlanResult::Status::kFound;
    } else {
      PlanRequest plan;
      plan.start_W = start;
      plan.goal_W = s.pose_W;
      plan.allow_partial = true;
      const PlanResult r = tools.planner.Plan(plan, stop);
      s.report.plan_status = r.status;
      if (!r.ok() || r.path_W.empty()) continue;
      s.path = r.path_W;
      // An unsafe candidate moves to the safe end of its path (§IV-E); its view is scored there.
      if ((s.path.waypoints_W.back().position_W - s.pose_W.position_W).norm() > 1e-6) {
        double yaw = s.pose_W.yaw_rad;
        s.entropy = BestYawEntropy(tools.utility, s.path.waypoints_W.back().position_W, s.pose_W.yaw_rad, yaw);
        s.pose_W = Pose(s.path.waypoints_W.back().position_W, yaw);
        s.report.gain = s.entropy;
        s.report.pose_W = s.pose_W;
      }
      s.path.waypoints_W.front() = start;
      s.path.waypoints_W.back() = s.pose_W;
    }
    s.planned = true;
    // T(W) = max(length / v_max, |yaw change| / w_max) (§IV-F.2).
    const VehicleSpecs& v = tools.vehicle.specs();
    const double t = std::max(s.path.LengthM() / v.max_speed_mps, YawDistance(start.yaw_rad, s.pose_W.yaw_rad) / v.max_yaw_rate_radps);
    s.report.cost_s = t;
    s.report.utility = s.entropy / std::max(t, 1e-6);
    if (best < 0 || s.report.utility > best_utility) {
      best = static_cast<int>(k);
      best_utility = s.report.utility;
    }
  }
  for (const Scored& s : scored) result.candidates.push_back(s.report);
  if (best < 0) {
    result.status = GoalResult::Status::kNoReachable;
    result.message = "no path to any of the " + std::to_string(scored.size() - 1) + " frontier candidates";
    return result;
  }
  Scored& chosen = scored[best];
  if (optimise_path_yaws) {
    // Each waypoint's best yaw among those that slow no segment: within w_max x length / v_max of
    // the previous waypoint's yaw, and with the goal's yaw as reachable over the rest of the path.
    const VehicleSpecs& v = tools.vehicle.specs();
    const double rad_per_m = v.max_yaw_rate_radps / v.max_speed_mps;
    auto& w = chosen.path.waypoints_W;
    double remaining_m = chosen.path.LengthM();
    for (std::size_t i = 1; i + 1 < w.size(); ++i) {
      const double step_m = (w[i].position_W - w[i - 1].position_W).norm();
      remaining_m -= step_m;
      const YawArc arc = IntersectYawArcs({w[i - 1].yaw_rad, rad_per_m * step_m}, {w.back().yaw_rad, rad_per_m * remaining_m});
      double yaw = arc.centre_rad;
      BestYawEntropy(tools.utility, w[i].position_W, yaw, yaw, arc.half_width_rad);
      w[i].yaw_rad = yaw;
    }
  }
  result.status = GoalResult::Status::kFound;
  result.goal_W = chosen.pose_W;
  result.path_W = chosen.path;
  result.utility = best_utility;
  result.target_block = chosen.candidate.block;
  int planned = 0;
  for (const Scored& s : scored) planned += s.planned;
  result.message = "utility " + std::to_string(best_utility) + " (H " + std::to_string(chosen.entropy) + " over " +
                   std::to_string(chosen.report.cost_s) + " s); " + std::to_string(planned) + " of " +
                   std::to_string(scored.size()) + " candidates planned";
  return result;
}

}  // namespace mavex::frontier_entropy
