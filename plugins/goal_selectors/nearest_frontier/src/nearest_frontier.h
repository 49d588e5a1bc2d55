#pragma once
// The classic frontier baseline (Yamauchi 1997; seed 000's reference [11]): go to the reachable
// frontier with the shortest path. The algorithm alone, over the core interfaces.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "grid_search.h"
#include "travel_yaws.h"
#include "mavex/core/goal_selector.h"
#include "mavex/core/map.h"
#include "mavex/core/params.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/vehicle.h"

namespace mavex::nearest_frontier {

struct NearestFrontierConfig {
  int max_plans = 4;
  double lattice_step_m = 0.25;
  double reach_m = 3.0;
  double max_elevation_deg = 22.0;
  bool wavefront_fallback = true;
  template <class V>
  void Visit(V& v) {
    v("max_plans", max_plans, "paths planned per selection at most, to the targets of lowest wavefront cost first").AtLeast(1);
    v("lattice_step_m", lattice_step_m, "spacing of the wavefront lattice over known free space, m").Within(0.02, 5.0);
    v("reach_m", reach_m, "farthest a viewpoint (a reached lattice point) may be from its frontier voxel, m").Positive();
    v("max_elevation_deg", max_elevation_deg, "steepest angle above or below the horizon from a viewpoint to its frontier voxel, deg").Within(1.0, 89.0);
    v("wavefront_fallback", wavefront_fallback, "fly the shortcut wavefront path where the path planner finds none");
  }
};

/// One frontier block's target: its frontier voxel nearest to the vehicle (inside the bounds).
/// `goal_W` is that voxel lifted or lowered into the sampling band.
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
/// `request.min_frontier_voxels` voxels, not blacklisted, with a frontier voxel in the bounds
/// that faces unknown space in the bounds.
std::vector<FrontierTarget> FrontierTargets(const Map& map, const GoalRequest& request, const Area& area);


struct WavefrontOptions {
  double step_m = 0.25;      // lattice spacing
  double radius_m = 0.5;     // the vehicle's safety radius
  Aabb bounds_W;             // points outside (if valid) are not entered
  double reach_m = 3.0;      // farthest a viewpoint may be from its target
  double min_z_m = -1e9, max_z_m = 1e9;  // viewpoints lie in this band (the sampling band)
  double max_elevation_rad = 0.4;        // the target at most this far above or below the horizon
  double min_view_distance_m = 0.3;      // horizontally, from a viewpoint to its target
  std::size_t wanted = 0;    // stop once this many targets are settled (0: search everything)
};

/// Dijkstra (lattice::BestFirstSearch) over a 26-connected lattice from the vehicle through points whose safety sphere is
/// free (unknown space blocked) — the wavefront of the classic method. A target's cost is the
/// lattice path to its best viewpoint plus the straight gap from there: a reached point in the
/// band, within reach, from which the target is no steeper than `max_elevation_rad` and in sight
/// (no occupied voxel on the way: `Map::Raycast`), so a camera facing it sees it. The search stops once `wanted` targets have a cost below every cost still
/// to come (they are then the nearest `wanted`); the others keep what they had then (+infinity
/// if none). The flown path comes from the path planner.
class Wavefront {
 public:
  Wavefront(const Map& map, const Eigen::Vector3d& origin_W, const std::vector<Eigen::Vector3d>& targets_W,
            const WavefrontOptions& options);
  const std::vector<double>& costs() const { return costs_; }
  /// For each target with a cost, the reached lattice point that gives it: a valid viewpoint.
  Eigen::Vector3d Viewpoint(std::size_t target) const { return origin_W_ + step_m_ * viewpoint_cells_[target].cast<double>(); }
  /// The lattice path from the origin to a target's viewpoint (the origin first).
  std::vector<Eigen::Vector3d> PathTo(std::size_t target) const;
  std::size_t expanded() const { return expanded_; }

 private:
  std::vector<double> costs_;
  std::vector<Eigen::Vector3i> viewpoint_cells_;
  lattice::BestFirstSearch search_;
  Eigen::Vector3d origin_W_;
  double step_m_;
  std::size_t expanded_ = 0;
};

/// Ranks the targets by flight time along the wavefront — max(lattice path / v_max, turn to face
/// the voxel / w_max), the vehicle model's segment time — (ties: the straight-line order of
/// `targets`), then plans
/// to their viewpoints in that order, at most `max_plans`, taking the first path found; where the
/// planner finds none (a narrow passage its sampling missed), `fallback` (if given) turns the
/// target's lattice path into one. Utility is
/// 1 / (1 + flight time in s). kExhausted when the wavefront reaches no target: what frontier is
/// left cannot be reached through known free space.
GoalResult SelectNearest(const std::vector<FrontierTarget>& targets, const Wavefront& wavefront, const GoalRequest& request,
                         PathPlanner& planner, const Vehicle& vehicle, int max_plans, const StopCondition& stop,
                         const std::function<std::vector<Eigen::Vector3d>(std::size_t target)>& fallback = {});

}  // namespace mavex::nearest_frontier
