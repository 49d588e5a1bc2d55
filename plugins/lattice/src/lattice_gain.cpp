#include "lattice_gain.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "mavex/core/errors.h"

namespace mavex::lattice {

std::unordered_map<LatticeKey, OnFrontier> FrontierStates(const StateLattice& lattice, const Map& map,
                                                          const Aabb& bounds_W, const GoalRequest& request,
                                                          int min_frontier_voxels, double reach_m) {
  const double h = lattice.setup().spacing_m;
  const int n = static_cast<int>(std::ceil(reach_m / h));
  std::unordered_map<LatticeKey, std::uint64_t> cells;  // lattice positions nearest to frontier voxels
  for (const FrontierBlock& block : map.FrontierBlocks()) {
    if (block.frontier_voxels < min_frontier_voxels) continue;
    if (std::binary_search(request.blacklisted_blocks.begin(), request.blacklisted_blocks.end(), block.morton))
      continue;
    for (const Eigen::Vector3d& voxel : map.FrontierVoxels(block)) {
      if (!bounds_W.Contains(voxel) || !FacesUnknownInBounds(map, voxel, bounds_W)) continue;
      const auto [it, inserted] = cells.try_emplace(PackKey(lattice.Nearest(voxel)), block.morton);
      if (!inserted) it->second = std::min(it->second, block.morton);
    }
  }
  std::unordered_map<LatticeKey, OnFrontier> states;
  for (const auto& [key, morton] : cells) {
    const Eigen::Vector3i c = KeyIndex(key);
    for (int dz = std::max(-n, -c.z()); dz <= std::min(n, lattice.setup().levels - 1 - c.z()); ++dz) {
      for (int dy = -n; dy <= n; ++dy) {
        for (int dx = -n; dx <= n; ++dx) {
          const double d = h * Eigen::Vector3d(dx, dy, dz).norm();
          const Eigen::Vector3i i = c + Eigen::Vector3i(dx, dy, dz);
          if (d > reach_m || !lattice.InLattice(i)) continue;
          const auto [it, inserted] = states.try_emplace(PackKey(i), OnFrontier{d, morton});
          if (!inserted && (d < it->second.distance_m || (d == it->second.distance_m && morton < it->second.block)))
            it->second = OnFrontier{d, morton};
        }
      }
    }
  }
  return states;
}

double NarrowRadiusM(const LatticeGainConfig& config, const std::string& block, const VehicleSpecs& vehicle,
                     double resolution_m) {
  const double planning = vehicle.PlanningRadiusM(resolution_m);
  const double r = config.narrow_radius_m.value_or(SphereRadiusForClearance(vehicle.body_radius_m, resolution_m));
  if (r == 0.0) return 0.0;
  if (r >= planning) {
    if (!config.narrow_radius_m) return 0.0;  // the body's clearance is the planning radius: nothing narrower to try
    throw ConfigError(block + ".narrow_radius_m: " + FormatNumber(r) + " m is not below the planning radius " +
                      FormatNumber(planning) +
                      " m (vehicle.safety_radius_m, or the body's clearance on this map); set a smaller radius, or 0 "
                      "for no narrow search");
  }
  return r;
}

namespace {

struct ScoredState {
  GoalCandidate candidate;
  LatticeKey key;
};

// What one search over a lattice found (its search kept for the chosen state's path).
struct Pass {
  std::unique_ptr<LatticeSearch> search;
  std::vector<ScoredState> scored;
  std::string summary;
  bool stopped = false;
};

// One lazy Dijkstra over a lattice from the current pose, evaluating the frontier states it
// settles; `goal_radius_m` > 0: only states whose sphere of that radius is free are evaluated.
// `gains` keeps I by view (voxel and heading) across the passes of one selection: the map is
// the same, so a view the first pass evaluated is not evaluated again.
Pass Evaluate(const LatticeGainConfig& config, const StateLattice& lattice, LatticeCollision& collision,
              const GainTools& tools, const Map& map, const std::unordered_map<LatticeKey, OnFrontier>& frontier,
              const GoalRequest& request, const StopCondition& stop, double goal_radius_m,
              std::unordered_map<LatticeKey, double>& gains) {
  Pass pass;
  collision.Reset();
  pass.search = std::make_unique<LatticeSearch>(lattice, collision, tools.vehicle, request.current_W);
  LatticeSearch& search = *pass.search;
  if (!search.started()) return pass;
  const double max_gain = tools.utility.specs().max_value;
  const double min_gain = config.min_gain_fraction * max_gain;
  double best = 0.0;
  std::size_t evaluated = 0;
  bool bounded = false;
  while (const auto s = search.Next()) {
    if (max_gain * std::exp(-config.lambda_per_s * s->cost) < best) {
      bounded = true;  // no state still to come can beat the best (seed 000's lazy evaluation)
      break;
    }
    const auto settled = static_cast<std::int64_t>(search.search().settled());
    if (settled >= config.max_states) break;
    if ((settled & 255) == 0 && stop.ShouldStop(settled)) {
      pass.stopped = true;
      break;
    }
    const LatticeState state = LatticeState::FromKey(s->key);
    const auto it = frontier.find(PackKey(state.index));
    if (it == frontier.end()) continue;
    UtilityRequest view;
    view.view_W = collision.StatePose(state);
    // The view the camera has now: what it counts, the camera cannot observe from here.
    if ((view.view_W.position_W - request.current_W.position_W).norm() < 1e-6 &&
        YawDistance(view.view_W.yaw_rad, request.current_W.yaw_rad) < 0.1) {
      continue;
    }
    if (goal_radius_m > 0.0 && !map.IsSphereFree(view.view_W.position_W, goal_radius_m, UnknownSpace::kBlocked))
      continue;
    if (!pass.scored.empty() && static_cast<int>(evaluated) >= config.max_evaluations)
      break;  // (never before a candidate)
    const auto [known, fresh] = gains.try_emplace(PackKey(lattice.VoxelAt(view.view_W.position_W), state.heading), 0.0);
    if (fresh) known->second = tools.utility.Evaluate(view).value;
    const double gain = known->second;
    ++evaluated;
    if (gain < min_gain || gain <= 0.0) continue;
    GoalCandidate c;
    c.pose_W = view.view_W;
    c.gain = gain;
    c.cost_s = s->cost;
    c.utility = gain * std::exp(-config.lambda_per_s * s->cost);
    c.plan_status = PlanResult::Status::kFound;  // the lattice reaches it
    c.block = it->second.block;
    best = std::max(best, c.utility);
    pass.scored.push_back({c, s->key});
  }
  pass.summary = std::to_string(evaluated) + " frontier states evaluated of " +
                 std::to_string(search.search().settled()) + " settled" + (bounded ? " (stopped by the bound)" : "");
  return pass;
}

}  // namespace

GoalResult SelectByGain(const LatticeGainConfig& config, const GainTools& tools, const Map& map, const Aabb& bounds_W,
                        const GoalRequest& request, const StopCondition& stop, double* chosen_gain) {
  GoalResult result;
  tools.utility.Observed(request.current_W);  // the mission's latest frame is from here
  const std::unordered_map<LatticeKey, OnFrontier> frontier = FrontierStates(
      tools.lattice, map, bounds_W, request, config.min_frontier_voxels.value_or(request.min_frontier_voxels),
      config.frontier_reach_m.value_or(tools.lattice.setup().safety_radius_m + tools.lattice.setup().spacing_m));
  if (frontier.empty()) {
    result.status = GoalResult::Status::kExhausted;
    result.message = "no lattice state lies near a usable frontier voxel";
    return result;
  }
  std::unordered_map<LatticeKey, double> gains;
  Pass pass = Evaluate(config, tools.lattice, tools.collision, tools, map, frontier, request, stop, 0.0, gains);
  bool started = pass.search->started(), narrow = false;
  std::string summary = pass.summary;
  if (pass.scored.empty() && !pass.stopped && tools.narrow_lattice) {
    const double R = tools.lattice.setup().safety_radius_m;
    Pass second =
        Evaluate(config, *tools.narrow_lattice, *tools.narrow_collision, tools, map, frontier, request, stop, R, gains);
    started = started || second.search->started();
    summary += "; at the narrow radius " +
               FormatNumber(std::round(tools.narrow_lattice->setup().safety_radius_m * 1000.0) / 1000.0) +
               " m: " + second.summary;
    narrow = !second.scored.empty();
    if (narrow || second.stopped) pass = std::move(second);
  }
  if (!started) {
    result.status = GoalResult::Status::kNoReachable;
    result.message = "no free lattice state joins the current pose";
    return result;
  }
  std::vector<ScoredState>& scored = pass.scored;
  if (scored.empty()) {
    result.status = pass.stopped ? GoalResult::Status::kStopped : GoalResult::Status::kExhausted;
    result.message = "no reachable lattice state near a frontier sees unknown space: " + summary;
    return result;
  }
  std::stable_sort(scored.begin(), scored.end(), [](const ScoredState& a, const ScoredState& b) {
    return a.candidate.utility > b.candidate.utility;
  });
  const ScoredState& chosen = scored.front();
  for (std::size_t i = 0; i < scored.size() && static_cast<int>(i) < config.recorded_candidates; ++i)
    result.candidates.push_back(scored[i].candidate);

  PlanResult plan;
  std::string how;
  if (narrow) {  // the planner keeps the planning radius, which this way does not fit
    plan.path_W = pass.search->PathTo(chosen.key);
    plan.path_W.radius_m = tools.narrow_lattice->setup().safety_radius_m;
    how = "narrow passage, lattice path at " + FormatNumber(std::round(plan.path_W.radius_m * 1000.0) / 1000.0) + " m";
  } else {
    PlanRequest plan_request;
    plan_request.start_W = request.current_W;
    plan_request.start_velocity_W = request.velocity_W;
    plan_request.goal_W = chosen.candidate.pose_W;
    plan = tools.planner.Plan(plan_request, stop);
    how = "planned";
    if (!plan.ok()) {  // another planner may miss what the lattice found: fly the lattice's path
      how = std::string("lattice path (the planner: ") + ToString(plan.status) + ")";
      plan.path_W = pass.search->PathTo(chosen.key);
    }
  }
  result.status = GoalResult::Status::kFound;
  result.path_W = plan.path_W;
  result.goal_W = plan.path_W.waypoints_W.back();
  result.utility = chosen.candidate.utility;
  result.target_block = chosen.candidate.block;
  result.message = how + ": I " + std::to_string(static_cast<long long>(chosen.candidate.gain)) + " voxels at " +
                   FormatNumber(std::round(chosen.candidate.cost_s * 100.0) / 100.0) + " s; " + summary;
  if (chosen_gain) *chosen_gain = narrow ? 0.0 : chosen.candidate.gain;
  return result;
}

}  // namespace mavex::lattice
