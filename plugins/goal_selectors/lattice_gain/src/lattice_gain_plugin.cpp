// Plugin glue and algorithm of the `lattice_gain` GoalSelector, seed 000 §II-B (Heng et al.
// 2015): candidates are the lattice states near usable frontier voxels; each is scored
// U1 = I(s) e^(-lambda l_min), I from the named utility (lattice_info_gain: Alg. 1), l_min the
// least flight time through the lattice; states are evaluated lazily in Dijkstra order from the
// current pose, and the search stops once max(I) e^(-lambda l) cannot beat the best score. The
// chosen state's path comes from the configured planner (the search's own path when it finds none).
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "mavex/core/context.h"
#include "mavex/core/errors.h"
#include "mavex/core/goal_selector.h"
#include "mavex/core/plugin.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "mavex/core/vehicle.h"
#include "state_lattice.h"

namespace mavex::lattice {
namespace {

struct LatticeGainConfig {
  LatticeConfig lattice;
  UtilityRef utility{"gain"};
  double lambda_per_s = 0.25;
  double min_gain_fraction = 0.002;
  std::optional<int> min_frontier_voxels;
  std::optional<double> frontier_reach_m;
  std::int64_t max_states = 1000000;
  int recorded_candidates = 20;
  template <class V>
  void Visit(V& v) {
    lattice.Visit(v);
    v("utility", utility, "the entry of `utilities:` giving I(s) and its bound max(I) (type lattice_info_gain)");
    v("lambda_per_s", lambda_per_s, "lambda of U1 = I exp(-lambda l), 1/s (l: flight time); chosen by the sweep in docs/results/heng2015.md").NonNegative();
    v("min_gain_fraction", min_gain_fraction, "a state seeing fewer unknown voxels than this fraction of max(I) is no candidate").Within(0.0, 1.0);
    v("min_frontier_voxels", min_frontier_voxels, "blocks with fewer frontier voxels are ignored; null: mission.min_frontier_voxels");
    v("frontier_reach_m", frontier_reach_m, "a state is on a frontier when the lattice position nearest to a usable frontier voxel (levels clamped) lies this close, m (null: planning radius + 2 spacings)").Positive();
    v("max_states", max_states, "lattice states settled per selection at most").AtLeast(1);
    v("recorded_candidates", recorded_candidates, "the best evaluated states kept in iterations.csv").Within(1, 10000);
  }
};

Utility& GainUtility(const Context& context, const std::string& name) {
  Utility& utility = context.utility(name);
  if (!std::isfinite(utility.specs().max_value)) {
    throw ConfigError(context.block + ".utility: the utility '" + name +
                      "' gives no bound max(I) for lazy evaluation; lattice_gain needs one that does (type lattice_info_gain)");
  }
  return utility;
}

class LatticeGain final : public GoalSelector {
 public:
  LatticeGain(const LatticeGainConfig& config, const Context& context)
      : config_(config),
        map_(context.map()),
        vehicle_(context.vehicle()),
        planner_(context.path_planner()),
        utility_(GainUtility(context, config.utility.name)),
        bounds_W_(context.exploration_bounds_W),
        lattice_(MakeSetup(config.lattice, context.block, context.map().specs().resolution_m, context.sensor().specs().hfov_rad,
                           context.vehicle().specs().PlanningRadiusM(context.map().specs().resolution_m), context.exploration_bounds_W,
                           context.sampling_min_z_m, context.sampling_max_z_m),
                 context.vehicle()),
        collision_(lattice_, map_) {}

 private:
  struct OnFrontier {
    double distance_m;
    std::uint64_t block;
  };

  // Lattice positions within reach of the lattice position nearest to a usable frontier voxel
  // (levels clamped: with a fixed height, frontiers at every height count), with the block of
  // the nearest such position's first voxel.
  std::unordered_map<LatticeKey, OnFrontier> FrontierStates(const GoalRequest& request) const {
    const int threshold = config_.min_frontier_voxels.value_or(request.min_frontier_voxels);
    const double h = lattice_.setup().spacing_m;
    const double reach = config_.frontier_reach_m.value_or(lattice_.setup().safety_radius_m + 2.0 * h);
    const int n = static_cast<int>(std::ceil(reach / h));
    std::unordered_map<LatticeKey, std::uint64_t> cells;  // lattice positions nearest to frontier voxels
    for (const FrontierBlock& block : map_.FrontierBlocks()) {
      if (block.frontier_voxels < threshold) continue;
      if (std::binary_search(request.blacklisted_blocks.begin(), request.blacklisted_blocks.end(), block.morton)) continue;
      for (const Eigen::Vector3d& voxel : map_.FrontierVoxels(block)) {
        if (!bounds_W_.Contains(voxel) || !FacesUnknownInBounds(map_, voxel, bounds_W_)) continue;
        const auto [it, inserted] = cells.try_emplace(PackKey(lattice_.Nearest(voxel)), block.morton);
        if (!inserted) it->second = std::min(it->second, block.morton);
      }
    }
    std::unordered_map<LatticeKey, OnFrontier> states;
    for (const auto& [key, morton] : cells) {
      const Eigen::Vector3i c = KeyIndex(key);
      for (int dz = std::max(-n, -c.z()); dz <= std::min(n, lattice_.setup().levels - 1 - c.z()); ++dz) {
        for (int dy = -n; dy <= n; ++dy) {
          for (int dx = -n; dx <= n; ++dx) {
            const double d = h * Eigen::Vector3d(dx, dy, dz).norm();
            const Eigen::Vector3i i = c + Eigen::Vector3i(dx, dy, dz);
            if (d > reach || !lattice_.InLattice(i)) continue;
            const auto [it, inserted] = states.try_emplace(PackKey(i), OnFrontier{d, morton});
            if (!inserted && (d < it->second.distance_m || (d == it->second.distance_m && morton < it->second.block))) it->second = OnFrontier{d, morton};
          }
        }
      }
    }
    return states;
  }

  GoalResult DoSelect(const GoalRequest& request, const StopCondition& stop) override {
    GoalResult result;
    const std::unordered_map<LatticeKey, OnFrontier> frontier = FrontierStates(request);
    if (frontier.empty()) {
      result.status = GoalResult::Status::kExhausted;
      result.message = "no lattice state lies near a usable frontier voxel";
      return result;
    }
    collision_.Reset();
    LatticeSearch search(lattice_, collision_, vehicle_, request.current_W);
    if (!search.started()) {
      result.status = GoalResult::Status::kNoReachable;
      result.message = "no free lattice state joins the current pose";
      return result;
    }
    const double max_gain = utility_.specs().max_value;
    const double min_gain = config_.min_gain_fraction * max_gain;
    struct Scored {
      double utility;
      GoalCandidate candidate;
      LatticeKey key;
    };
    std::vector<Scored> scored;
    double best = 0.0;
    std::size_t evaluated = 0;
    bool stopped = false, bounded = false;
    while (const auto s = search.Next()) {
      if (max_gain * std::exp(-config_.lambda_per_s * s->cost) < best) {
        bounded = true;  // no state still to come can beat the best (seed 000's lazy evaluation)
        break;
      }
      const auto settled = static_cast<std::int64_t>(search.search().settled());
      if (settled >= config_.max_states) break;
      if ((settled & 255) == 0 && stop.ShouldStop(settled)) {
        stopped = true;
        break;
      }
      const LatticeState state = LatticeState::FromKey(s->key);
      const auto it = frontier.find(PackKey(state.index));
      if (it == frontier.end()) continue;
      UtilityRequest view;
      view.view_W = lattice_.StatePose(state);
      // The view the camera has now: what it counts, the camera cannot observe from here.
      if ((view.view_W.position_W - request.current_W.position_W).norm() < 1e-6 &&
          YawDistance(view.view_W.yaw_rad, request.current_W.yaw_rad) < 0.1) {
        continue;
      }
      const double gain = utility_.Evaluate(view).value;
      ++evaluated;
      if (gain < min_gain || gain <= 0.0) continue;
      GoalCandidate c;
      c.pose_W = view.view_W;
      c.gain = gain;
      c.cost_s = s->cost;
      c.utility = gain * std::exp(-config_.lambda_per_s * s->cost);
      c.plan_status = PlanResult::Status::kFound;  // the lattice reaches it
      c.block = it->second.block;
      best = std::max(best, c.utility);
      scored.push_back({c.utility, c, s->key});
    }
    const std::string summary = std::to_string(evaluated) + " frontier states evaluated of " + std::to_string(search.search().settled()) +
                                " settled" + (bounded ? " (stopped by the bound)" : "");
    if (scored.empty()) {
      result.status = stopped ? GoalResult::Status::kStopped : GoalResult::Status::kExhausted;
      result.message = "no reachable lattice state near a frontier sees unknown space: " + summary;
      return result;
    }
    std::stable_sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) { return a.utility > b.utility; });
    const Scored& chosen = scored.front();
    for (std::size_t i = 0; i < scored.size() && static_cast<int>(i) < config_.recorded_candidates; ++i) result.candidates.push_back(scored[i].candidate);

    PlanRequest plan_request;
    plan_request.start_W = request.current_W;
    plan_request.goal_W = chosen.candidate.pose_W;
    PlanResult plan = planner_.Plan(plan_request, stop);
    std::string how = "planned";
    if (!plan.ok()) {  // another planner may miss what the lattice found: fly the lattice's path
      how = std::string("lattice path (the planner: ") + ToString(plan.status) + ")";
      plan.path_W = search.PathTo(chosen.key);
    }
    result.status = GoalResult::Status::kFound;
    result.path_W = plan.path_W;
    result.goal_W = plan.path_W.waypoints_W.back();
    result.utility = chosen.utility;
    result.target_block = chosen.candidate.block;
    result.message = how + ": I " + std::to_string(static_cast<long long>(chosen.candidate.gain)) + " voxels at " +
                     FormatNumber(std::round(chosen.candidate.cost_s * 100.0) / 100.0) + " s; " + summary;
    last_goal_ = result.goal_W;
    last_gain_ = chosen.candidate.gain;
    return result;
  }

  // U1 of the goal with its gain as it is now (the mission replans when it drops).
  double DoCurrentUtility(const GoalResult& goal) override {
    if (last_gain_ <= 0.0 || (goal.goal_W.position_W - last_goal_.position_W).norm() > 1e-9) return goal.utility;
    UtilityRequest view;
    view.view_W = goal.goal_W;
    return goal.utility * utility_.Evaluate(view).value / last_gain_;
  }
  void DoReset() override { last_gain_ = 0.0; }

  LatticeGainConfig config_;
  const Map& map_;
  const Vehicle& vehicle_;
  PathPlanner& planner_;
  Utility& utility_;
  Aabb bounds_W_;
  StateLattice lattice_;
  LatticeCollision collision_;
  Pose last_goal_;
  double last_gain_ = 0.0;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddGoalSelector<LatticeGain, LatticeGainConfig>(
      "lattice_gain", "Heng et al. 2015: lattice states on frontiers, U1 = I exp(-lambda l), lazily in Dijkstra order");
}

}  // namespace
}  // namespace mavex::lattice

MAVEX_PLUGIN_LIBRARY(mavex::lattice::RegisterPlugins)
