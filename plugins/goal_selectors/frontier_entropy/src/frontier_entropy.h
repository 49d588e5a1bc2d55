#pragma once
// Seed 001 §IV-D to IV-F (Dai et al. 2020, "Fast Frontier-based Information-driven Autonomous
// Exploration with an MAV"): candidates sampled from the Morton-sorted frontier blocks, each scored
// by the map entropy its best yaw sees over the time to fly there, u = H(x) / T(W). The algorithm
// alone, over the core interfaces.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "mavex/core/goal_selector.h"
#include "mavex/core/map.h"
#include "mavex/core/params.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/utility.h"
#include "mavex/core/vehicle.h"
#include "travel_yaws.h"

namespace mavex::frontier_entropy {

struct FrontierEntropyConfig {
  int candidates = 20;                     // N_c (seed 001, Table I)
  std::optional<int> min_frontier_voxels;  // the block filter; null: mission.min_frontier_voxels
  UtilityRef utility{"entropy"};           // a utility that optimises yaw (sparse_entropy)
  bool plan_only_possible_winners = true;  // rank by the admissible bound H / straight-line time
  bool optimise_path_yaws = true;          // intermediate waypoints get the best yaw too (§IV-F.2)
  bool trade_yaw_for_time = false;         // the goal's yaw maximises H / T, not H (the paper's)
  std::optional<double> min_turn_deg;      // a smaller turn in place is no candidate; null: hfov / 2
  double min_entropy_bits = 0.0;           // a frontier candidate seeing less is unusable (0: none)
  template <class V>
  void Visit(V& v) {
    v("candidates", candidates, "N_c: frontier candidates sampled per iteration (the current position is added)")
        .Within(1, 10000);
    v("min_frontier_voxels", min_frontier_voxels,
      "blocks with fewer frontier voxels are not sampled; null: mission.min_frontier_voxels");
    v("utility", utility, "the entry of `utilities:` scoring a position and choosing its yaw (type sparse_entropy)");
    v("plan_only_possible_winners", plan_only_possible_winners,
      "plan candidates in order of H / straight-line time and stop once none can beat the best path found");
    v("optimise_path_yaws", optimise_path_yaws, "give each intermediate waypoint of the chosen path its best yaw");
    v("trade_yaw_for_time", trade_yaw_for_time,
      "give each candidate the yaw of highest entropy over travel time, not of highest entropy (the paper's)");
    v("min_entropy_bits", min_entropy_bits,
      "a frontier candidate whose best view sees less entropy, bits, counts against its block like a blocked goal (0: "
      "none)")
        .NonNegative();
    v("min_turn_deg", min_turn_deg,
      "the current position is a candidate only for a turn at least this large, deg; null: half the camera's "
      "horizontal field of view");
  }
  template <class R>
  void Validate(R& rules) {
    rules.Check(!min_frontier_voxels || *min_frontier_voxels >= 1, "min_frontier_voxels",
                "must be at least 1 (or null)");
    rules.Check(!min_turn_deg || (*min_turn_deg >= 0.0 && *min_turn_deg <= 180.0), "min_turn_deg",
                "must be in [0, 180] (or null)");
  }
};

struct Candidate {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  std::uint64_t block = 0;  // Morton code of its frontier block; 0 for the current position
  bool current = false;     // the vehicle's own position (a turn in place)
};

/// §IV-D: the blocks with at least `min_frontier_voxels` frontier voxels, not blacklisted, holding
/// a frontier voxel inside the bounds that faces unknown space inside them (F~, in Morton order);
/// every ceil(N_rem / N_c)-th of them from the first; in each, one of those voxels drawn uniformly
/// from `rng`, its height clamped into the sampling band. Then the current position.
std::vector<Candidate> SampleCandidates(const Map& map, const GoalRequest& request, const SamplingRegion& area, int n_c,
                                        int min_frontier_voxels, std::mt19937_64& rng);

using lattice::IntersectYawArcs;  // travel_yaws.h
using lattice::YawArc;

/// What the selection needs besides the map.
struct SelectionInputs {
  PathPlanner& planner;
  const Vehicle& vehicle;
  Utility& utility;     // optimises yaw
  double min_turn_rad;  // a turn in place smaller than this is no candidate
};

/// How SelectByEntropy chooses (FrontierEntropyConfig's switches).
struct SelectOptions {
  bool plan_only_possible_winners = true;
  bool optimise_path_yaws = true;
  bool trade_yaw_for_time = false;
  double min_entropy_bits = 0.0;
};

/// A yaw for a view and what it is worth after a flight of `length_m`.
struct YawRate {
  double yaw_rad = 0.0;
  double entropy = 0.0;  // H at that yaw
  double time_s = 0.0;   // T = max(length / v_max, |yaw change| / w_max)
  double utility = 0.0;  // H / T; 0 when no yaw is allowed
};
/// The yaw of highest H / T among `views` (the first of equal ones), turns smaller than
/// min_turn_rad from start_yaw_rad left out.
YawRate BestYawRate(const std::vector<YawValue>& views, double start_yaw_rad, double length_m,
                    const VehicleSpecs& vehicle, double min_turn_rad = 0.0);

/// §IV-E/F: scores every candidate's yaw and entropy (its best yaw; with `trade_yaw_for_time`,
/// the yaw of best H / T among those the utility weighed, T growing with the turn), plans to them (partial paths
/// allowed: an unsafe candidate moves to the safe end of its path, where its entropy is evaluated again), utility = H /
/// max(length / v_max, |yaw change| / w_max). With `plan_only_possible_winners`, candidates are planned in order of the
/// upper bound H / straight-line time and planning stops when no remaining bound beats the best utility found
/// (candidates not planned report PlanResult::Status::kStopped; with `trade_yaw_for_time` the bound is taken over every
/// yaw; a frontier candidate seeing no entropy at all, or less than `min_entropy_bits`, is not planned and reports
/// kGoalBlocked, so the mission gives up on its block). The current position is a pure turn, skipped when its best yaw
/// is less than `min_turn_rad` from the current one. Intermediate waypoints of the chosen path get
/// their best yaw (`optimise_path_yaws`) among those that slow no segment: reachable at w_max
/// from the previous waypoint's yaw within the segment's flight time at v_max, and leaving the
/// goal's yaw reachable the same way over the rest of the path. kExhausted without candidates; kNoReachable when no
/// candidate has a path.
GoalResult SelectByEntropy(const std::vector<Candidate>& candidates, const GoalRequest& request,
                           const SelectionInputs& inputs, const SelectOptions& options, const StopCondition& stop);

}  // namespace mavex::frontier_entropy
