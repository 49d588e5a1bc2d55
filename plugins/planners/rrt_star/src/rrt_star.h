#pragma once
// Informed RRT* (OMPL) in R^3 over a mavex Map, with deterministic seeding and greedy path
// shortcutting. The algorithm alone: no plugin glue (rrt_star_plugin.cpp adds that).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lattice_search.h"
#include "mavex/core/config.h"
#include "mavex/core/map.h"
#include "mavex/core/params.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/stop_condition.h"

namespace mavex::rrt_star {

struct RrtStarConfig {
  std::int64_t max_iterations = 5000;    // deterministic cap on tree expansions
  std::int64_t refine_iterations = 200;  // expansions spent improving the first exact solution
  std::optional<double> solve_time_s;    // wall budget per plan (results then depend on the machine)
  std::optional<double> range_m;         // longest edge (null: OMPL's 0.2 * extent of the bounds)
  double goal_bias = 0.05;
  std::string unknown_space = "blocked";
  double partial_max_gap_m = 1.5;
  bool simplify = true;
  std::int64_t lattice_max_nodes = 100000;
  std::int64_t pocket_max_nodes = 20000;
  std::int64_t reach_max_nodes = 2000000;
  std::string lattice = "cubic";
  bool door_search = false;

  template <class V>
  void Visit(V& v) {
    v("max_iterations", max_iterations, "tree expansions per plan at most (deterministic)").AtLeast(1);
    v("refine_iterations", refine_iterations, "expansions after the first exact solution, to shorten it").NonNegative();
    v("solve_time_s", solve_time_s,
      "wall-clock budget per plan, s (null: none; when hit, results depend on the machine)")
        .Positive();
    v("range_m", range_m, "longest tree edge, m (null: OMPL's default, 0.2 x the bounds' largest extent)").Positive();
    v("goal_bias", goal_bias, "probability of sampling the goal").Within(0.0, 1.0);
    v("unknown_space", unknown_space, "how unknown voxels count in collision checks").OneOf({"blocked", "free"});
    v("partial_max_gap_m", partial_max_gap_m,
      "with allow_partial, an unsafe goal is replaced by the nearest valid point this close to it, m")
        .Positive();
    v("simplify", simplify, "shortcut the path greedily (deterministic) after solving");
    v("lattice_max_nodes", lattice_max_nodes,
      "when the tree finds no path, an A* lattice search checks this many points at most (0: none)")
        .NonNegative();
    v("pocket_max_nodes", pocket_max_nodes,
      "before that search, a flood from the goal checks this many points at most for a pocket sealed off from the "
      "start (0: none)")
        .NonNegative();
    v("reach_max_nodes", reach_max_nodes,
      "when that flood runs out, one from the start checks this many points at most for the space it reaches; goals "
      "outside it, then and later on the same map, get no lattice search (it would fail; 0: none)")
        .NonNegative();
    v("lattice", lattice,
      "the lattice of the searches and floods after a failed tree: cubic (the voxel centres), or body_centred (and "
      "the cells' centres: free space strictly between two planes of the cubic one, as in a door 2 R + r wide "
      "between its wall voxels' centres)")
        .OneOf({"cubic", "body_centred"});
    v("door_search", door_search,
      "on the cubic lattice, a goal outside the start's flood that the body-centred lattice's flood reaches (past a "
      "door 2 R + r wide between its wall voxels' centres) gets a lattice search on that lattice instead of a tree");
  }
  SphereFlood::Lattice LatticeKind() const {
    return lattice == "body_centred" ? SphereFlood::Lattice::kBodyCentred : SphereFlood::Lattice::kCubic;
  }
};

/// The collision model: the vehicle is a sphere of the safety radius R. A state is valid when its
/// sphere is free; a segment when its end spheres are and the spheres of radius sqrt(R^2 + s^2/4)
/// at the inner points every s (s = R/2, at least half a voxel) are free: a union that holds the
/// capsule of radius R, but for slivers within s^2/(32 R) of it next to the ends (4 mm at R = 0.5);
/// a segment shorter than s is checked at its ends only (a sliver up to L^2/(8 R) at its middle).
class SphereCollision {
 public:
  SphereCollision(const Map& map, double radius_m, UnknownSpace unknown);
  bool IsPointFree(const Eigen::Vector3d& p_W) const { return map_.IsSphereFree(p_W, radius_m_, unknown_); }
  bool IsSegmentFree(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W) const;
  /// The valid point in `within_W` nearest to `p_W` within `max_distance_m` (a lattice of
  /// half-radius steps, searched by distance, ties in lattice order) whose segment from `p_W`
  /// passes no occupied voxel but the one holding `p_W` (a vehicle whose own voxel turned
  /// occupied must get out); none if there is none.
  std::optional<Eigen::Vector3d> NearestFreePoint(const Eigen::Vector3d& p_W, double max_distance_m,
                                                  const Aabb& within_W) const;
  double radius_m() const { return radius_m_; }
  UnknownSpace unknown() const { return unknown_; }
  /// The step between the spheres of a segment check, m.
  double segment_step_m() const { return spacing_m_; }
  double resolution_m() const { return map_.specs().resolution_m; }

 private:
  const Map& map_;
  double radius_m_;
  double spacing_m_;
  UnknownSpace unknown_;
};

/// The radius of the spheres that are free at every point within (sqrt(3)/2) r of a point of
/// any segment IsSegmentFree() accepts: R less that distance, less the slivers its spheres leave
/// (s^2 / (32 R)), less 1 mm. The lattice points nearest to the points of a valid path (each
/// within (sqrt(3)/2) of a lattice step <= r) are then free for it and 6-connected: where their
/// flood from the start (over the bounds and one voxel more) does not reach the goal, no tree
/// does, nor the lattice search. None when that leaves no radius.
std::optional<double> TreeReachRadiusM(const SphereCollision& collision);

/// One planning problem's answer, positions only (yaws are the caller's).
struct RrtStarOutcome {
  PlanResult::Status status = PlanResult::Status::kNoPath;
  std::vector<Eigen::Vector3d> points_W;
  std::int64_t iterations = 0;
  std::string message;
};

/// Plans in the box `bounds_W`. A start whose sphere is not free (the vehicle came too close to
/// a newly seen surface) or that lies outside the box is left along the shortest free segment
/// into the box first; an unsafe goal, when partial paths are allowed, is replaced by the nearest
/// valid point of `goal_bounds_W` (the box within the goals' height band) within
/// partial_max_gap_m (seed 001 §IV-E: the path ends before the candidate). When the tree finds no path, a lattice
/// search (LatticeSearch) looks for one through passages too narrow for uniform samples. Each
/// Plan() seeds its generators from (seed, plan count), so a sequence of plans is the same for
/// the same seed and map, whatever else runs in the process.
class RrtStar {
 public:
  /// `goal_bounds_W` defaults to `bounds_W`.
  RrtStar(const Map& map, const Aabb& bounds_W, double radius_m, const RrtStarConfig& config, std::uint64_t seed,
          std::optional<Aabb> goal_bounds_W = std::nullopt);

  RrtStarOutcome Plan(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W, bool allow_partial,
                      const StopCondition& stop);
  const SphereCollision& collision() const { return collision_; }
  void Reset() { plans_ = 0; }

 private:
  // Informed RRT* between two valid points: a straight line if it is free, else the tree (if
  // `tree`; else no path). Each call spends one plan's seed.
  RrtStarOutcome Search(const Eigen::Vector3d& start_W, const Eigen::Vector3d& goal_W, bool tree,
                        const StopCondition& stop);
  // Whether no tree reaches the goal from the start (the flood of tree_collision_ proves it),
  // when the last such flood, of any map, said so too (else false, with no flood made).
  bool NoTreeReaches(const Eigen::Vector3d& goal_W, const StopCondition& stop);
  // Whether the start's cubic flood excludes the goal and its body-centred flood reaches it (a
  // door between the cubic lattice's planes), when the last cubic flood, of any map, excluded it
  // too (else false, with no flood made).
  bool PastACubicDoor(const Eigen::Vector3d& goal_W, const StopCondition& stop);

  Aabb bounds_W_, goal_bounds_W_;
  RrtStarConfig config_;
  SphereCollision collision_;
  // Spheres that every point of a tree's path keeps free at the lattice points near it
  // (TreeReachRadiusM), and the bounds one voxel larger: the lattice they flood holds every path
  // a tree can find.
  std::optional<SphereCollision> tree_collision_;
  Aabb tree_bounds_W_;
  const Map& map_;
  SealedPockets pockets_;
  ReachableLattice reach_, tree_reach_;
  ReachableLattice doors_{SphereFlood::Lattice::kBodyCentred};  // PastACubicDoor's flood
  std::uint64_t seed_;
  std::uint64_t plans_ = 0;
};

}  // namespace mavex::rrt_star
