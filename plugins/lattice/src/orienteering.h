#pragma once
// The orienteering problem of seed 000 §II-C (Heng et al. 2015): a path from node 0 to node n-1
// through a subset of the nodes between, each visited at most once, of total cost within a budget,
// that maximises the sum of the visited nodes' weights (the modular surrogate of the coverage).
// The algorithm alone: instances come from the lattice_coverage planner (or tests, benchmarks).
#include <cstdint>
#include <string>
#include <vector>

namespace mavex::lattice {

struct OrienteeringInstance {
  std::vector<double> weight;             // per node; those of the two ends are not collected
  std::vector<std::vector<double>> cost;  // cost[i][j] >= 0, may be asymmetric
  double budget = 0.0;
  int size() const { return static_cast<int>(weight.size()); }
  /// An empty string when well formed (at least the two ends, a square cost matrix of finite
  /// non-negative costs, finite non-negative weights, a budget >= cost[0][n-1]); else why not.
  std::string Check() const;
};

struct OrienteeringSolution {
  std::vector<int> route;  // 0 first, n-1 last
  double objective = 0.0;  // sum of the weights of the nodes between
  double cost = 0.0;
};

double RouteCost(const OrienteeringInstance& instance, const std::vector<int>& route);

/// An instance as JSON ({"weights": [...], "costs": [[...], ...], "budget": B}), for recording
/// instances from runs and for `mavex bench orienteering`.
std::string InstanceToJson(const OrienteeringInstance& instance);
/// Reads InstanceToJson()'s text; std::runtime_error naming `source` and what is wrong when the
/// text is no such instance or the instance is malformed (Check()).
OrienteeringInstance InstanceFromJson(const std::string& text, const std::string& source);

/// A fast heuristic: cheapest insertion by weight per added cost while the budget holds, each
/// insertion followed by 2-opt moves that shorten the route, then swaps of a visited node for an
/// unvisited heavier one while any improves the objective. Deterministic; the route 0 -> n-1 when
/// nothing fits. Requires a well formed instance (Check()).
OrienteeringSolution SolveOrienteeringHeuristic(const OrienteeringInstance& instance);

/// The optimum by enumerating every ordered subset, for tests (n <= 9).
OrienteeringSolution SolveOrienteeringExactly(const OrienteeringInstance& instance);

}  // namespace mavex::lattice

namespace mavex::lattice {

struct MipOptions {
  std::int64_t max_nodes = 2000;  // branch-and-bound nodes (deterministic)
  double time_limit_s = 3.0;      // wall clock (seed 000's planning budget); binding only on slow machines
};

struct MipSolution {
  OrienteeringSolution solution;  // the best found, never worse than the warm start
  double bound = 0.0;             // CBC's best possible objective
  bool optimal = false;
  std::int64_t nodes = 0;
};

/// The orienteering MIP (x_ij on arcs, y_i on visits, Miller-Tucker-Zemlin order variables) solved
/// by COIN-OR CBC, warm-started by `start` (a feasible route, e.g. the heuristic's), under the node
/// and time limits. Requires a well formed instance (Check()). In `orienteering_mip.cpp`, the
/// `mavex_coverage_path` library (links CBC).
MipSolution SolveOrienteeringMip(const OrienteeringInstance& instance, const OrienteeringSolution& start,
                                 const MipOptions& options);

}  // namespace mavex::lattice
