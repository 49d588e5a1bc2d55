#pragma once
// Seed 000 §II-C (Heng et al. 2015): the coverage path from a to b through the state lattice.
// Budget B = kappa l_min(a, b) (flight time); N lattice states drawn from the ellipse
// l(a, s) + l(s, b) <= B (one Dijkstra from a, one backwards from b), each weighted by its
// marginal coverage given the states drawn before it (a marginal utility: zbuffer_coverage), the
// orienteering problem over them solved (orienteering.h), and the route flown along shortest
// lattice paths between its states. The algorithm alone (the `lattice_coverage` plugin is glue).
#include <chrono>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <unordered_map>

#include "mavex/core/params.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/utility.h"
#include "state_lattice.h"

namespace mavex::lattice {

struct LatticeCoverageConfig {
  LatticeConfig lattice;
  UtilityRef utility{"coverage"};
  double kappa = 1.5;
  int samples = 120;
  std::string solver = "heuristic";
  std::int64_t cbc_max_nodes = 2000;
  double cbc_time_limit_s = 3.0;
  std::int64_t max_states = 1000000;
  std::optional<std::string> record_dir;
  template <class V>
  void Visit(V& v) {
    lattice.Visit(v);
    v("utility", utility, "the entry of `utilities:` giving C(s | S), a marginal utility (type zbuffer_coverage)");
    v("kappa", kappa,
      "path budget B = kappa l_min(a, b), the least flight time to the goal (seed 000: 1.5); "
      "PlanRequest::length_budget_m, when set, is read as a flight time at full speed")
        .AtLeast(1.0);
    v("samples", samples, "N: lattice states drawn from the budget's ellipse and weighted (the modular surrogate)")
        .Within(1, 10000);
    v("solver", solver,
      "orienteering solver: heuristic (insertion, 2-opt, swaps); cbc (the MIP with COIN-OR CBC, warm-started by the "
      "heuristic)")
        .OneOf({"heuristic", "cbc"});
    v("cbc_max_nodes", cbc_max_nodes, "cbc: branch-and-bound nodes at most (deterministic)").AtLeast(0);
    v("cbc_time_limit_s", cbc_time_limit_s,
      "cbc: wall-clock limit, s (seed 000: 3 s); where it binds, results depend on the machine")
        .Positive();
    v("max_states", max_states, "lattice states settled per search at most").AtLeast(1);
    v("record_dir", record_dir,
      "write each orienteering instance solved here as instance-<n>.json (for mavex bench orienteering; null: none)");
  }
};

/// One planner's state: its lattice, collision cache and generator (draws differ per call, the
/// sequence is the seed's).
class CoveragePlanner {
 public:
  CoveragePlanner(const LatticeCoverageConfig& config, const LatticeSetup& setup, const Vehicle& vehicle,
                  const Map& map, Utility& utility, std::uint64_t seed);
  /// kGoalBlocked (goal state not free or off the lattice), kStartBlocked, kNoPath, kStopped;
  /// else kFound with the coverage path, or the shortest path when the budget is below l_min,
  /// no state lies in the ellipse or none fits when flown (the message says which). objective:
  /// the surrogate's value of the visited states.
  PlanResult Plan(const PlanRequest& request, const StopCondition& stop);

 private:
  std::unordered_map<LatticeKey, double> CostsTo(const LatticeState& goal, double bound, const StopCondition& stop);
  std::optional<Path> Segment(const Pose& from_W, const LatticeState& to, const StopCondition& stop);
  // The flown path as a plan, joined to the goal (JoinGoal: else partial).
  PlanResult Finish(const Path& path, const Pose& goal_W, double objective, const std::string& how,
                    std::chrono::steady_clock::time_point start) const;

  LatticeCoverageConfig config_;
  const Vehicle& vehicle_;
  Utility& utility_;
  StateLattice lattice_;
  LatticeCollision collision_;
  std::mt19937_64 rng_;
  int recorded_ = 0;
};

}  // namespace mavex::lattice
