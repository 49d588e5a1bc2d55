#pragma once
// The classic frontier baseline (Yamauchi 1997; seed 000's reference [11]): go to the reachable
// frontier with the shortest path. The algorithm alone, over the core interfaces.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mavex/core/goal_selector.h"
#include "mavex/core/map.h"
#include "mavex/core/params.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/vehicle.h"

namespace mavex::nearest_frontier {

struct NearestFrontierConfig {
  int max_plans = 12;
  template <class V>
  void Visit(V& v) {
    v("max_plans", max_plans, "paths planned per selection at most, to the nearest targets first").AtLeast(1);
  }
};

/// One frontier block's target: its frontier voxel nearest to the vehicle (inside the bounds),
/// and the goal position — that voxel lifted or lowered into the sampling band.
struct FrontierTarget {
  std::uint64_t block = 0;
  int frontier_voxels = 0;
  Eigen::Vector3d voxel_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  double distance_m = 0.0;  // straight line from the vehicle to the goal
};

struct Area {
  Aabb bounds_W;                  // exploration bounds (invalid: everywhere)
  double min_z_m = -1e9, max_z_m = 1e9;  // sampling band
};

/// Usable frontier targets, nearest first (ties by Morton code): blocks with at least
/// `request.min_frontier_voxels` voxels, not blacklisted, with a frontier voxel in the bounds.
std::vector<FrontierTarget> FrontierTargets(const Map& map, const GoalRequest& request, const Area& area);

/// Yaws along a path: every waypoint after the first faces along the segment that reaches it,
/// the last faces `look_at_W` (horizontally) unless it is within 0.1 m.
void AssignTravelYaws(Path& path_W, const Eigen::Vector3d& look_at_W);

/// Plans to the targets in order, at most `max_plans`, stopping once the straight-line time to
/// the next target (an admissible bound) is no better than the best path found; picks the
/// shortest flight time (ties: the nearer target). Utility is 1 / (1 + flight time in s).
GoalResult SelectNearest(const std::vector<FrontierTarget>& targets, const GoalRequest& request, PathPlanner& planner,
                         const Vehicle& vehicle, int max_plans, const StopCondition& stop);

}  // namespace mavex::nearest_frontier
