#include "frontier_entropy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mavex::frontier_entropy {

std::vector<Candidate> SampleCandidates(const Map& map, const GoalRequest& request, const SamplingRegion& area, int n_c,
                                        int min_frontier_voxels, std::mt19937_64& rng) {
  // F~ with each block's usable voxels; FrontierBlocks() is sorted by Morton code.
  struct BlockVoxels {
    std::uint64_t block;
    std::vector<Eigen::Vector3d> voxels;
  };
  std::vector<BlockVoxels> filtered;
  for (const FrontierBlock* block : UsableFrontierBlocks(map, min_frontier_voxels, request.blacklisted_blocks)) {
    BlockVoxels usable{block->morton, {}};
    for (const Eigen::Vector3d& voxel : map.FrontierVoxels(*block)) {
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

struct ScoredCandidate {
  Candidate candidate;
  Pose pose_W;                  // position with its chosen yaw
  double entropy = 0.0;         // H(x) at that yaw, in the utility's unit
  std::vector<YawValue> views;  // the yaws it may take and their H
  double bound = 0.0;           // best H / T over the straight line: no path is shorter
  GoalCandidate report;
  Path path;
  bool planned = false;
};

UtilityResult BestYaw(Utility& utility, const Eigen::Vector3d& p, double yaw_hint, double max_turn_rad = M_PI) {
  UtilityRequest request;
  request.view_W = Pose(p, yaw_hint);
  request.optimise_yaw = true;
  request.max_turn_rad = max_turn_rad;
  return utility.Evaluate(request);
}

// The yaws a view may take: all the utility weighed when trading, else (or when it weighed none
// it reports) its best.
std::vector<YawValue> Views(const UtilityResult& r, bool trade_yaw_for_time) {
  if (trade_yaw_for_time && !r.yaw_values.empty()) return r.yaw_values;
  return {YawValue{r.yaw_rad, r.value}};
}

// A planned path shorter than this goes nowhere, m.
constexpr double kStayM = 0.05;

}  // namespace

YawRate BestYawRate(const std::vector<YawValue>& views, double start_yaw_rad, double length_m,
                    const VehicleSpecs& vehicle, double min_turn_rad) {
  YawRate best;
  bool any = false;
  for (const YawValue& view : views) {
    const double turn = YawDistance(start_yaw_rad, view.yaw_rad);
    if (turn < min_turn_rad) continue;
    const double t = std::max(length_m / vehicle.max_speed_mps, turn / vehicle.max_yaw_rate_radps);
    const double u = view.value / std::max(t, 1e-6);
    if (!any || u > best.utility) best = YawRate{view.yaw_rad, view.value, t, u};
    any = true;
  }
  return best;
}

GoalResult SelectByEntropy(const std::vector<Candidate>& candidates, const GoalRequest& request,
                           const SelectionInputs& inputs, const SelectOptions& options, const StopCondition& stop) {
  GoalResult result;
  const Pose& start = request.current_W;
  const VehicleSpecs& v = inputs.vehicle.specs();
  const bool any_frontier =
      std::any_of(candidates.begin(), candidates.end(), [](const Candidate& c) { return !c.current; });
  if (!any_frontier) {
    result.status = GoalResult::Status::kExhausted;
    result.message = "no usable frontier block";
    return result;
  }
  std::vector<ScoredCandidate> scored;
  for (const Candidate& c : candidates) {
    ScoredCandidate s;
    s.candidate = c;
    // A turn in place keeps the best yaw: one to a lesser yaw would find that yaw's entropy (say
    // beyond the sensor's range) still there when it arrives, and turn back and forth for ever.
    s.views = Views(BestYaw(inputs.utility, c.position_W, start.yaw_rad), options.trade_yaw_for_time && !c.current);
    // A turn in place (length 0) must turn far enough to be one.
    const double straight_m = (c.position_W - start.position_W).norm();
    const YawRate rate = BestYawRate(s.views, start.yaw_rad, straight_m, v, c.current ? inputs.min_turn_rad : 0.0);
    s.entropy = rate.entropy;
    s.pose_W = Pose(c.position_W, rate.yaw_rad);
    s.bound = rate.utility;
    s.report.pose_W = s.pose_W;
    s.report.gain = s.entropy;
    s.report.utility = s.bound;
    s.report.cost_s = rate.time_s;
    s.report.block = c.block;
    // "Not planned" until it is. A frontier candidate that sees nothing (its rays start inside an
    // occupied voxel), or less than the floor, is unusable as a goal: it counts against its block
    // like a blocked goal (it is never planned: its bound is 0).
    const bool blind = std::all_of(s.views.begin(), s.views.end(), [](const YawValue& y) { return y.value <= 0.0; });
    const bool poor = !c.current && rate.entropy < options.min_entropy_bits;
    if (poor) s.bound = 0.0;
    s.report.plan_status = PlanResult::Status::kStopped;
    if (!c.current && (blind || poor)) s.report.counts_against_block = true;
    scored.push_back(s);
  }
  std::vector<std::size_t> order(scored.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return scored[a].bound > scored[b].bound; });

  int best = -1;
  double best_utility = 0.0;
  std::int64_t evaluated = 0;
  for (const std::size_t k : order) {
    ScoredCandidate& s = scored[k];
    if (s.bound <= 0.0) break;  // nothing to see there, or a turn to where it already looks
    if (options.plan_only_possible_winners && best >= 0 && s.bound <= best_utility) break;
    if (stop.ShouldStop(evaluated++)) break;
    if (s.candidate.current) {
      s.path.waypoints_W = {start, s.pose_W};
      s.report.plan_status = PlanResult::Status::kFound;
    } else {
      PlanRequest plan;
      plan.start_W = start;
      plan.start_velocity_W = request.velocity_W;
      plan.goal_W = s.pose_W;
      plan.allow_partial = true;
      const PlanResult r = inputs.planner.Plan(plan, stop);
      s.report.plan_status = r.status;
      if (!r.ok() || r.path_W.empty()) continue;
      s.path = r.path_W;
      // An unsafe candidate moves to the safe end of its path (§IV-E); its view is scored there.
      const Eigen::Vector3d& end = s.path.waypoints_W.back().position_W;
      if ((end - s.pose_W.position_W).norm() > 1e-6) {
        s.views = Views(BestYaw(inputs.utility, end, s.pose_W.yaw_rad), options.trade_yaw_for_time);
        s.pose_W.position_W = end;
      }
      // T(W) = max(length / v_max, |yaw change| / w_max) (§IV-F.2), now over the path. A path
      // that ends where the vehicle is (an unsafe candidate whose safe end is the start) is a
      // turn in place and must turn as far as one: else its T is near 0 and its H, which the
      // vehicle's current view did not clear, would be worth ~1e9 and chosen again and again.
      const bool stays = s.path.LengthM() < kStayM;
      const YawRate rate = BestYawRate(s.views, start.yaw_rad, s.path.LengthM(), v, stays ? inputs.min_turn_rad : 0.0);
      if (rate.utility <= 0.0) {  // reachable, but nothing to see at the path's end
        s.report.counts_against_block = true;
        continue;
      }
      s.entropy = rate.entropy;
      s.pose_W.yaw_rad = rate.yaw_rad;
      s.report.gain = s.entropy;
      s.report.pose_W = s.pose_W;
      s.path.waypoints_W.front() = start;
      s.path.waypoints_W.back() = s.pose_W;
    }
    s.planned = true;
    // A vehicle with dynamics charges its own time for the path (speeding up, corners, stopping).
    const double t = std::isfinite(v.max_accel_mps2)
                         ? inputs.vehicle.PathTimeS(s.path, request.velocity_W)
                         : std::max(s.path.LengthM() / v.max_speed_mps,
                                    YawDistance(start.yaw_rad, s.pose_W.yaw_rad) / v.max_yaw_rate_radps);
    s.report.cost_s = t;
    s.report.utility = s.entropy / std::max(t, 1e-6);
    if (best < 0 || s.report.utility > best_utility) {
      best = static_cast<int>(k);
      best_utility = s.report.utility;
    }
  }
  for (const ScoredCandidate& s : scored) result.candidates.push_back(s.report);
  if (best < 0) {
    result.status = GoalResult::Status::kNoReachable;
    result.message = "no path to any of the " + std::to_string(scored.size() - 1) + " frontier candidates";
    return result;
  }
  ScoredCandidate& chosen = scored[best];
  if (options.optimise_path_yaws) {
    // Each waypoint's best yaw among those that slow no segment: within w_max x length / v_max of
    // the previous waypoint's yaw, and with the goal's yaw as reachable over the rest of the path.
    const double rad_per_m = v.max_yaw_rate_radps / v.max_speed_mps;
    auto& w = chosen.path.waypoints_W;
    double remaining_m = chosen.path.LengthM();
    for (std::size_t i = 1; i + 1 < w.size(); ++i) {
      const double step_m = (w[i].position_W - w[i - 1].position_W).norm();
      remaining_m -= step_m;
      const YawArc arc =
          IntersectYawArcs({w[i - 1].yaw_rad, rad_per_m * step_m}, {w.back().yaw_rad, rad_per_m * remaining_m});
      w[i].yaw_rad = BestYaw(inputs.utility, w[i].position_W, arc.centre_rad, arc.half_width_rad).yaw_rad;
    }
  }
  result.status = GoalResult::Status::kFound;
  result.goal_W = chosen.pose_W;
  result.path_W = chosen.path;
  result.utility = best_utility;
  result.target_block = chosen.candidate.block;
  int planned = 0;
  for (const ScoredCandidate& s : scored) planned += s.planned;
  result.message = "utility " + std::to_string(best_utility) + " (H " + std::to_string(chosen.entropy) + " over " +
                   std::to_string(chosen.report.cost_s) + " s); " + std::to_string(planned) + " of " +
                   std::to_string(scored.size()) + " candidates planned";
  return result;
}

}  // namespace mavex::frontier_entropy
