#pragma once
// Seed 000 §II-B (Heng et al. 2015): goal selection on the state lattice. Candidates are the
// lattice states near usable frontier voxels; each is scored U1 = I(s) e^(-lambda l_min), I from a
// utility (Alg. 1), l_min the least flight time through the lattice; states are evaluated lazily
// in Dijkstra order from the current pose, and the search stops once max(I) e^(-lambda l) cannot
// beat the best score. The algorithm alone, over the core interfaces (the `lattice_gain` plugin
// adds the glue).
#include <cstdint>
#include <optional>
#include <unordered_map>

#include "mavex/core/goal_selector.h"
#include "mavex/core/params.h"
#include "mavex/core/utility.h"
#include "state_lattice.h"

namespace mavex::lattice {

struct LatticeGainConfig {
  LatticeConfig lattice;
  UtilityRef utility{"gain"};
  double lambda_per_s = 0.1;
  double min_gain_fraction = 0.002;
  std::optional<int> min_frontier_voxels;
  std::optional<double> frontier_reach_m;
  std::int64_t max_states = 1000000;
  int max_evaluations = 64;
  int recorded_candidates = 20;
  std::optional<double> narrow_radius_m;
  template <class V>
  void Visit(V& v) {
    lattice.Visit(v);
    v("utility", utility, "the entry of `utilities:` giving I(s) and its bound max(I) (type lattice_info_gain)");
    v("lambda_per_s", lambda_per_s,
      "lambda of U1 = I exp(-lambda l), 1/s (l: flight time); chosen by the sweep in docs/results/heng2015.md")
        .NonNegative();
    v("min_gain_fraction", min_gain_fraction,
      "a state seeing fewer unknown voxels than this fraction of max(I) is no candidate")
        .Within(0.0, 1.0);
    v("min_frontier_voxels", min_frontier_voxels,
      "blocks with fewer frontier voxels are ignored; null: mission.min_frontier_voxels");
    v("frontier_reach_m", frontier_reach_m,
      "a state is on a frontier when the lattice position nearest to a usable frontier voxel (levels clamped) lies "
      "this close, m (null: planning radius + 1 spacing)")
        .Positive();
    v("max_states", max_states, "lattice states settled per selection at most").AtLeast(1);
    v("max_evaluations", max_evaluations,
      "frontier states evaluated per selection at most once one is a candidate, nearest first; then the best so far "
      "wins (bounds planning time; the paper has none)")
        .AtLeast(1);
    v("recorded_candidates", recorded_candidates, "the best evaluated states kept in iterations.csv").Within(1, 10000);
    v("narrow_radius_m", narrow_radius_m,
      "when no frontier state is reachable at the planning radius, the lattice is searched again at this smaller one, "
      "m, "
      "for a way through a passage the map has narrowed (a door whose jambs were seen late); the goal still fits the "
      "planning radius "
      "(null: the body's clearance, vehicle.body_radius_m + (sqrt 3 / 2) resolution; 0: off)")
        .NonNegative();
  }
};

/// The lattice positions on a frontier: within `reach_m` of the lattice position nearest to a
/// usable frontier voxel (in the bounds, facing unknown space in them, its block not blacklisted
/// and holding at least `min_frontier_voxels`), levels clamped: a lattice at a fixed height sees
/// frontiers above and below it from beside them. Each comes with the block of the nearest such
/// position's voxel (the lowest Morton code among equals).
struct OnFrontier {
  double distance_m;
  std::uint64_t block;
};
std::unordered_map<LatticeKey, OnFrontier> FrontierStates(const StateLattice& lattice, const Map& map,
                                                          const Aabb& bounds_W, const GoalRequest& request,
                                                          int min_frontier_voxels, double reach_m);

/// What the selection uses besides the map.
struct GainTools {
  const StateLattice& lattice;
  LatticeCollision& collision;
  const Vehicle& vehicle;
  PathPlanner& planner;
  Utility& utility;  // with a finite specs().max_value
  /// The same lattice at a smaller radius and its checks, searched when no frontier state is
  /// reachable at the planning radius; none: no such search.
  const StateLattice* narrow_lattice = nullptr;
  LatticeCollision* narrow_collision = nullptr;
};

/// The radius of the narrow search a config asks for on a map of this resolution (0: none):
/// narrow_radius_m, else the body's clearance sphere; ConfigError naming `block` when it is not
/// below the planning radius.
double NarrowRadiusM(const LatticeGainConfig& config, const std::string& block, const VehicleSpecs& vehicle,
                     double resolution_m);

/// One selection: kExhausted when no state near a frontier is reachable with a gain of at least
/// min_gain_fraction max(I); the chosen state's path from the planner (the lattice's own path
/// when the planner finds none). The utility is told first that the current pose has been
/// observed from (Utility::Observed). The current view is no candidate. At most max_evaluations states
/// are evaluated once one is a candidate (after which the best so far wins). When no candidate is
/// reachable at the planning radius and the tools have a narrow lattice, it is searched the same
/// way for candidates whose sphere of the planning radius is free: the chosen one is reached by
/// the narrow lattice's path, whose Path::radius_m says so, and `chosen_gain` is 0 (no replanning
/// on its gain half way through the passage).
GoalResult SelectByGain(const LatticeGainConfig& config, const GainTools& tools, const Map& map, const Aabb& bounds_W,
                        const GoalRequest& request, const StopCondition& stop, double* chosen_gain);

}  // namespace mavex::lattice
