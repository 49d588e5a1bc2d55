// Plugin glue: the `lattice_shortest` PathPlanner, the least flight time through seed 000's state
// lattice (A* to one goal, one Dijkstra for PlanMany), swaths checked against the Context's map
// with unknown space blocked, in the exploration bounds at the vehicle's planning radius.
// Waypoints carry the lattice headings (plans_yaw).
#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "mavex/core/context.h"
#include "mavex/core/errors.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/plugin.h"
#include "mavex/core/sensor.h"
#include "mavex/core/vehicle.h"
#include "state_lattice.h"

namespace mavex::lattice {
namespace {

struct LatticeShortestConfig {
  LatticeConfig lattice;
  std::int64_t max_states = 1000000;
  double partial_max_gap_m = 1.5;
  template <class V>
  void Visit(V& v) {
    lattice.Visit(v);
    v("max_states", max_states, "lattice states settled per search at most (then no path)").AtLeast(1);
    v("partial_max_gap_m", partial_max_gap_m,
      "with allow_partial, an unsafe goal is replaced by the nearest free lattice position this close, m")
        .Positive();
  }
};

class LatticeShortestPlanner final : public PathPlanner {
 public:
  LatticeShortestPlanner(const LatticeShortestConfig& config, const Context& context)
      : PathPlanner(PlannerSpecs{true, false, true}),
        config_(config),
        vehicle_(context.vehicle()),
        map_(context.map()),
        lattice_(MakeSetup(config.lattice, context), context.vehicle()),
        collision_(lattice_, map_) {}

 private:
  using Status = PlanResult::Status;

  // The lattice state a goal pose asks for (the one sitting there, else the nearest lattice
  // position's), or the nearest free one within the gap (partial).
  std::optional<LatticeState> GoalState(const Pose& goal_W, bool allow_partial, bool* partial) {
    const int heading = NearestHeading(goal_W.yaw_rad);
    *partial = false;
    if (const std::optional<Eigen::Vector3i> at = collision_.FreeStateAt(goal_W.position_W))
      return LatticeState{*at, heading};
    const LatticeState exact{lattice_.Nearest(goal_W.position_W), heading};
    if (!allow_partial) return std::nullopt;
    const int n = static_cast<int>(std::ceil(config_.partial_max_gap_m / lattice_.setup().spacing_m));
    std::vector<std::pair<double, Eigen::Vector3i>> near;
    for (int dz = -n; dz <= n; ++dz) {
      for (int dy = -n; dy <= n; ++dy) {
        for (int dx = -n; dx <= n; ++dx) {
          const Eigen::Vector3i i = exact.index + Eigen::Vector3i(dx, dy, dz);
          const double d = (lattice_.Position(i) - goal_W.position_W).norm();
          if (d <= config_.partial_max_gap_m && lattice_.InLattice(i)) near.emplace_back(d, i);
        }
      }
    }
    std::stable_sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [d, i] : near) {
      if (collision_.IsStateFree(i)) {
        *partial = true;
        return LatticeState{i, exact.heading};
      }
    }
    return std::nullopt;
  }

  PlanResult Finish(const LatticeSearch& search, LatticeKey key, const Pose& goal_W, bool partial) const {
    PlanResult result;
    result.path_W = search.PathTo(key);
    // A goal off the lattice is joined by a free straight segment when there is one.
    const bool reached = !partial && JoinGoal(result.path_W, goal_W, map_, lattice_.setup().safety_radius_m);
    result.status = reached ? Status::kFound : Status::kPartial;
    result.cost_s = vehicle_.PathTimeS(result.path_W);
    result.iterations = static_cast<std::int64_t>(search.search().settled());
    result.message = "lattice path through " + std::to_string(search.search().settled()) + " settled states";
    return result;
  }

  PlanResult DoPlan(const PlanRequest& request, const StopCondition& stop) override {
    collision_.Reset();
    PlanResult result;
    bool partial = false;
    const std::optional<LatticeState> goal = GoalState(request.goal_W, request.allow_partial, &partial);
    if (!goal) {
      result.status = Status::kGoalBlocked;
      result.message = lattice_.InLattice(lattice_.Nearest(request.goal_W.position_W))
                           ? "the goal's lattice state is not free"
                           : "the goal is outside the lattice (bounds, levels)";
      return result;
    }
    LatticeSearch search(lattice_, collision_, vehicle_, request.start_W, TimeToHeuristic(lattice_, vehicle_, *goal));
    if (!search.started()) {
      result.status = Status::kStartBlocked;
      result.message = "no free lattice state joins the start";
      return result;
    }
    const LatticeKey target = goal->key();
    while (const auto s = search.Next()) {
      if (s->key == target) return Finish(search, target, request.goal_W, partial);
      const auto settled = static_cast<std::int64_t>(search.search().settled());
      if (settled >= config_.max_states) break;
      if ((settled & 1023) == 0 && stop.ShouldStop(settled)) {
        result.status = Status::kStopped;
        result.message = "stopped after " + std::to_string(settled) + " states";
        return result;
      }
    }
    result.status = Status::kNoPath;
    result.iterations = static_cast<std::int64_t>(search.search().settled());
    result.message = "no lattice path (" + std::to_string(result.iterations) + " states settled)";
    return result;
  }

  // One Dijkstra from the start until every goal's state is settled.
  std::vector<PlanResult> DoPlanMany(const Pose& start_W, const std::vector<Pose>& goals_W,
                                     const StopCondition& stop) override {
    collision_.Reset();
    std::vector<PlanResult> results(goals_W.size());
    std::unordered_multimap<LatticeKey, std::size_t> wanted;
    for (std::size_t i = 0; i < goals_W.size(); ++i) {
      bool partial = false;
      const std::optional<LatticeState> goal = GoalState(goals_W[i], false, &partial);
      results[i].status = goal ? Status::kNoPath : Status::kGoalBlocked;
      results[i].message = goal ? "no lattice path" : "the goal's lattice state is not free";
      if (goal) wanted.emplace(goal->key(), i);
    }
    LatticeSearch search(lattice_, collision_, vehicle_, start_W);
    if (!search.started()) {
      for (PlanResult& r : results) {
        if (r.status == Status::kNoPath)
          r.status = Status::kStartBlocked, r.message = "no free lattice state joins the start";
      }
      return results;
    }
    std::size_t left = wanted.size();
    while (left > 0) {
      const auto s = search.Next();
      if (!s) break;
      const auto [lo, hi] = wanted.equal_range(s->key);
      for (auto it = lo; it != hi; ++it, --left)
        results[it->second] = Finish(search, s->key, goals_W[it->second], false);
      const auto settled = static_cast<std::int64_t>(search.search().settled());
      if (settled >= config_.max_states || ((settled & 1023) == 0 && stop.ShouldStop(settled))) break;
    }
    return results;
  }

  LatticeShortestConfig config_;
  const Vehicle& vehicle_;
  const Map& map_;
  StateLattice lattice_;
  LatticeCollision collision_;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddPathPlanner<LatticeShortestPlanner, LatticeShortestConfig>(
      "lattice_shortest",
      "seed 000: least-time paths through the 4D state lattice, precomputed swaths, unknown space blocked");
}

}  // namespace
}  // namespace mavex::lattice

MAVEX_PLUGIN_LIBRARY(mavex::lattice::RegisterPlugins)
