#pragma once
// The classic frontier baseline (Yamauchi 1997; seed 000's reference [11]): go to the reachable
// frontier with the shortest path. The algorithm alone, over the core interfaces.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <unordered_map>
#include <vector>

#include "grid_search.h"
#include "mavex/core/goal_selector.h"
#include "mavex/core/map.h"
#include "mavex/core/params.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/vehicle.h"
#include "travel_yaws.h"

namespace mavex::nearest_frontier {

struct NearestFrontierConfig {
  int max_plans = 4;
  int targets_per_block = 8;
  double lattice_step_m = 0.25;
  double reach_m = 3.0;
  double max_elevation_deg = 22.0;
  bool wavefront_fallback = true;
  template <class V>
  void Visit(V& v) {
    v("max_plans", max_plans, "paths planned per selection at most, to the targets of lowest wavefront cost first")
        .AtLeast(1);
    v("targets_per_block", targets_per_block,
      "frontier voxels of a block offered to the wavefront at most, spread over it")
        .AtLeast(1);
    v("lattice_step_m", lattice_step_m,
      "spacing of the wavefront lattice over known free space, m (rounded to a multiple of half a voxel)")
        .Within(0.02, 5.0);
    v("reach_m", reach_m, "farthest a viewpoint (a reached lattice point) may be from its frontier voxel, m")
        .Positive();
    v("max_elevation_deg", max_elevation_deg,
      "steepest angle above or below the horizon from a viewpoint to its frontier voxel, deg")
        .Within(1.0, 89.0);
    v("wavefront_fallback", wavefront_fallback, "fly the shortcut wavefront path where the path planner finds none");
  }
};

/// A frontier voxel to clear, of one frontier block. `look_W` is the centre of the face it
/// shares with its unknown neighbour (UnknownNeighbourInBounds): the point a viewpoint must see,
/// for a ray through it enters the unknown. `goal_W` is the voxel lifted or lowered into the
/// sampling band.
struct FrontierTarget {
  std::uint64_t block = 0;
  int frontier_voxels = 0;
  Eigen::Vector3d voxel_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d look_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();
  double distance_m = 0.0;  // straight line from the vehicle to the goal
};

/// Usable frontier targets, nearest first (ties by Morton code): of each block with at least
/// `request.min_frontier_voxels` voxels, not blacklisted, up to `per_block` of its frontier voxels
/// in the bounds that face unknown space in the bounds — the one nearest to the vehicle, then
/// each one farthest from those taken, so that a block whose nearest voxel cannot be seen from
/// known free space still offers others.
/// Voxels for which `skip` is true are left out.
std::vector<FrontierTarget> FrontierTargets(const Map& map, const GoalRequest& request, const SamplingRegion& area,
                                            int per_block = 1,
                                            const std::function<bool(const Eigen::Vector3d& voxel_W)>& skip = {});

/// Frontier voxels a selection has looked at without clearing them: the target of a goal the
/// vehicle then stood at (facing as planned), or a target whose viewpoint is where the vehicle
/// already stands and faces. Seen from there, the voxel stayed a frontier voxel (its unknown side
/// lies inside a solid the coarse voxel hides, or out of the camera's view), so it is not
/// offered again: a selector never repeats a goal that taught the map nothing.
class TriedVoxels {
 public:
  /// Voxels `resolution_m` wide; a viewpoint is reached within that distance and 0.2 rad of yaw.
  explicit TriedVoxels(double resolution_m) : resolution_m_(resolution_m) {}
  /// The goal just selected and the frontier voxel it is to clear.
  void Went(const Pose& goal_W, const Eigen::Vector3d& voxel_W) { last_ = Last{goal_W, voxel_W}; }
  /// Called before each selection: the last goal's voxel is tried if the vehicle stands there
  /// and the voxel is still free and faces unknown space in the bounds.
  void Update(const Map& map, const Pose& current_W, const Aabb& bounds_W);
  bool At(const Pose& current_W, const Pose& viewpoint_W) const;
  void Add(const Eigen::Vector3d& voxel_W);
  bool Contains(const Eigen::Vector3d& voxel_W) const;
  std::size_t size() const { return tried_.size(); }
  void Clear() {
    last_.reset();
    tried_.clear();
  }

 private:
  std::uint64_t Key(const Eigen::Vector3d& voxel_W) const;
  struct Last {
    Pose goal_W;
    Eigen::Vector3d voxel_W;
  };
  double resolution_m_;
  std::optional<Last> last_;
  std::vector<std::uint64_t> tried_;  // sorted voxel keys
};

struct WavefrontOptions {
  double step_m = 0.25;                  // lattice spacing
  double radius_m = 0.5;                 // the vehicle's safety radius
  Aabb bounds_W;                         // points outside (if valid) are not entered
  double reach_m = 3.0;                  // farthest a viewpoint may be from its target
  double min_z_m = -1e9, max_z_m = 1e9;  // viewpoints lie in this band (the sampling band)
  double max_elevation_rad = 0.4;        // the target at most this far above or below the horizon
  double min_view_distance_m = 0.3;      // horizontally, from a viewpoint to its target
  std::size_t wanted = 0;                // stop once this many targets are settled (0: search everything)
  std::size_t max_expanded = 0;          // stop after expanding this many points (0: no limit)
  bool lattice_in_band = false;          // the lattice itself kept within a step of the band
};

/// Whether a camera at `from_W` sees `to_W`: the voxels from it to a quarter voxel short of `to_W`
/// (sampled every quarter voxel) are all known free. What lies behind an unknown voxel may be a
/// wall, so a frontier's face is seen only through known free space (FUEL's visibility rule).
bool InKnownFreeSight(const Map& map, const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W);

/// Dijkstra (lattice::BestFirstSearch) over a 26-connected lattice from the vehicle through points whose safety sphere
/// is free (unknown space blocked) — the wavefront of the classic method. A target's cost is the lattice path to its
/// best viewpoint plus the straight gap from there: a reached point in the band, within reach, from which the target is
/// no steeper than `max_elevation_rad` and in sight (known free voxels up to a quarter voxel short of it: behind
/// unknown ones may be a wall), so a camera facing it sees it. The search stops once `wanted` targets have a cost below
/// every cost still to come (they are then the nearest `wanted`); the others keep what they had then (+infinity if
/// none). The flown path comes from the path planner.
class Wavefront {
 public:
  Wavefront(const Map& map, const Eigen::Vector3d& origin_W, const std::vector<Eigen::Vector3d>& targets_W,
            const WavefrontOptions& options);
  const std::vector<double>& costs() const { return costs_; }
  /// For each target with a cost, the reached lattice point that gives it: a valid viewpoint.
  Eigen::Vector3d Viewpoint(std::size_t target) const {
    return anchor_W_ + step_m_ * viewpoint_cells_[target].cast<double>();
  }
  /// The lattice path from the origin to a target's viewpoint (the origin first). An origin
  /// whose own sphere is not free also starts from the valid points within two radii that a
  /// half-voxel sphere reaches from it once out of its voxel (unknown space free), as the path
  /// planners leave a blocked start.
  /// The lattice lies on the map's grid: its spacing `step_m` rounded to a multiple of half a
  /// voxel, its points at multiples of half a voxel (the origin joins the nearest).
  std::vector<Eigen::Vector3d> PathTo(std::size_t target) const;
  std::size_t expanded() const { return expanded_; }
  /// Whether every point reachable from the origin was expanded: a target without a cost is then
  /// unreachable through known free space (at the lattice's spacing).
  bool exhausted() const { return exhausted_; }
  /// The lattice cost of the last point expanded, m: a target without a cost lies farther.
  double searched_m() const { return searched_m_; }

 private:
  std::vector<double> costs_;
  std::vector<Eigen::Vector3i> viewpoint_cells_;
  lattice::BestFirstSearch search_;
  Eigen::Vector3d start_W_;  // the origin
  double step_m_;
  Eigen::Vector3d anchor_W_;  // lattice index 0: the grid point nearest to the origin
  std::size_t expanded_ = 0;
  bool exhausted_ = false;
  double searched_m_ = 0.0;
};

/// The wavefront's path to a target's viewpoint made flyable: shortcut where the `radius_m`
/// sphere swept between points is free (unknown space blocked), the first hop, which leaves the
/// vehicle's own position, kept as searched.
std::vector<Eigen::Vector3d> FlyablePath(const Map& map, const Wavefront& wavefront, std::size_t target,
                                         double radius_m);

/// One candidate per usable frontier block (UsableFrontierBlocks, at the block's centre), status
/// kGoalBlocked, counted against the block (GoalCandidate::counts_against_block): what a
/// selector reports when a wavefront that searched all the space it can reach gave no target a
/// viewpoint (the blocks without targets: their voxels were all tried). The mission gives those
/// blocks up after mission.blacklist_after_failures such selections, and the selector says
/// kExhausted only once none is left, as GoalSelector's contract asks, instead of ending the run
/// `no_frontiers` while frontier remains (nbvp, office_larics, seed 2: at 59.2 % with 3,150
/// blocks left).
std::vector<GoalCandidate> UnviewableBlocks(const Map& map, const GoalRequest& request);

/// A path to the frontier target nearest along the wavefront (of those FrontierTargets offers,
/// `per_block` a block, `skip` left out), with yaws facing its look point on arrival: what a
/// selector without a path planner flies when its own search sees nothing (nbvp's global
/// fallback). `block` 0 and an empty path when no target is reachable; then `unviewable` holds
/// UnviewableBlocks if the wavefront searched everything it reaches.
struct FrontierPath {
  Path path_W;
  std::uint64_t block = 0;
  Eigen::Vector3d voxel_W = Eigen::Vector3d::Zero();
  std::size_t targets = 0;  // offered to the wavefront
  std::vector<GoalCandidate> unviewable;
};
FrontierPath PathToNearestFrontier(const Map& map, const GoalRequest& request, const SamplingRegion& area,
                                   WavefrontOptions options, int per_block,
                                   const std::function<bool(const Eigen::Vector3d& voxel_W)>& skip = {});

/// Ranks the targets by flight time along the wavefront — max(lattice path / v_max, turn to face
/// the voxel / w_max), the vehicle model's segment time — (ties: the straight-line order of
/// `targets`), then plans
/// to their viewpoints in that order, at most `max_plans`, taking the first path found; where the
/// planner finds none (a narrow passage its sampling missed), `fallback` (if given) turns the
/// target's lattice path into one. Utility is
/// 1 / (1 + flight time in s). With `tried`, a target whose viewpoint the vehicle already stands
/// at (facing its look point) is added to it and passed over, and the chosen one is recorded
/// (Went). kExhausted when the wavefront reaches no target (SelectNearestFrontier turns that into
/// kNoReachable with UnviewableBlocks: what frontier is left cannot be seen from known free space).
GoalResult SelectNearest(const std::vector<FrontierTarget>& targets, const Wavefront& wavefront,
                         const GoalRequest& request, PathPlanner& planner, const Vehicle& vehicle, int max_plans,
                         const StopCondition& stop,
                         const std::function<std::vector<Eigen::Vector3d>(std::size_t target)>& fallback = {},
                         TriedVoxels* tried = nullptr);

/// One selection of the `nearest_frontier` selector: FrontierTargets without the tried voxels, the
/// Wavefront to them (`options.wanted` = `config.max_plans`), SelectNearest. Where every target
/// the wavefront settled was seen from where the vehicle stands (added to `tried`), the search
/// runs again without them: what is left farther away still counts. A wavefront that reached no
/// target and ran out of space runs again at the map's voxel spacing (a coarser lattice misses
/// passages a sphere only just fits: office, 0.1 m, "none of the 755 frontier targets is
/// reachable" at 95.0 % explored). kExhausted only when no usable block is left; with blocks
/// left but no target untried or reachable, kNoReachable with UnviewableBlocks (every block
/// counted against) where the wavefront searched all it reaches, else without candidates.
GoalResult SelectNearestFrontier(const Map& map, const GoalRequest& request, const SamplingRegion& area,
                                 const NearestFrontierConfig& config, const WavefrontOptions& options,
                                 PathPlanner& planner, const Vehicle& vehicle, const StopCondition& stop,
                                 TriedVoxels& tried);

}  // namespace mavex::nearest_frontier
