#pragma once
// A* over a lattice of sphere centres: the fallback of rrt_star for passages too narrow for
// uniform sampling to find. Complete at the lattice's spacing: where a path runs through lattice
// points, it is found (or the search runs out of nodes).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <unordered_set>
#include <vector>

#include "mavex/core/stop_condition.h"
#include "mavex/core/types.h"

namespace mavex::rrt_star {

class SphereCollision;

struct LatticeOutcome {
  std::vector<Eigen::Vector3d> points_W;  // start, turning points, goal; empty when none found
  std::int64_t nodes = 0;                 // lattice points whose sphere was checked
};

/// Lattice points lie at the voxel centres of the map and at every `spacing_m` between them:
/// spacing = r / ceil(r / s), where s is the collision model's segment step, so that an edge
/// between 6-neighbours is free exactly when both its spheres are (one sphere check a node). A
/// corridor whose free centres form a slab one voxel wide (1.2 m walls apart at R = 0.5,
/// r = 0.2) is found through its voxel centres. The start and goal join the lattice through the
/// corners of the lattice cell holding them (free segments). Costs are lengths, the heuristic
/// twice the straight distance to the goal (weighted A*: at most twice the shortest lattice path,
/// for far fewer checks); ties break on lattice order, so the result is deterministic.
/// The path returned is shortened greedily (lattice::ShortcutPath: each kept point jumps to the
/// farthest later point in free sight). At most `max_nodes` sphere checks, then no path; `stop` is polled
/// for its deadline and cancel flag only.
LatticeOutcome LatticeSearch(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& start_W,
                             const Eigen::Vector3d& goal_W, std::int64_t max_nodes, const StopCondition& stop);

/// Whether `p_W` joins the lattice: a corner of the lattice cell holding it is free and in free
/// sight. A point whose sphere is free may not (a sliver of free space narrower than a cell, as at
/// the edge of free space where a partial goal was put): neither the tree nor the lattice search
/// leaves such a start or reaches such a goal.
bool JoinsLattice(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& p_W);

/// Lattice points proven sealed off from one start on one revision of the map: where a goal
/// lies among them, no lattice path reaches it, nor any path but through an opening narrower
/// than the lattice resolves. Seal() floods from a goal (one sphere check a point): a far goal
/// sealed off from the vehicle (free space seen through a window, beyond a wall top the bounds
/// cut) then costs the pocket's size, not a lattice search to its node limit, and later goals in
/// the same pocket cost nothing.
class SealedPockets {
 public:
  /// Forgets every pocket unless they were found for this map revision and start.
  void Keep(std::uint64_t map_revision, const Eigen::Vector3d& start_W);
  /// Whether every lattice point a path to `goal_W` could end at (the free corners of its cell in
  /// free sight of it) lies in a known pocket.
  bool Holds(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& goal_W) const;
  /// Floods the lattice from the goal's end points: when fewer than `max_nodes` points connect to
  /// them and none is a corner of the start's cell, they are remembered as a pocket and the
  /// result is true; false when the start was met or the budget ran out (a path may exist).
  bool Seal(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& goal_W,
            std::int64_t max_nodes);
  std::size_t points() const { return sealed_.size(); }

 private:
  std::optional<std::uint64_t> revision_;
  Eigen::Vector3d start_W_ = Eigen::Vector3d::Zero();
  std::unordered_set<std::uint64_t> sealed_;  // lattice keys
};

}  // namespace mavex::rrt_star
