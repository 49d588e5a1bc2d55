#pragma once
// A* over a lattice of sphere centres: the fallback of rrt_star for passages too narrow for
// uniform sampling to find. Complete at the lattice's spacing: where a path runs through lattice
// points, it is found (or the search runs out of nodes).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <unordered_set>
#include <utility>
#include <vector>

#include "mavex/core/map.h"
#include "mavex/core/sphere_flood.h"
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
/// for its deadline and cancel flag only. `verdicts`, a flood of the same lattice (collision model and bounds),
/// answers the checks from the verdicts it keeps (the same answers; a point still counts as a check).
/// On the body-centred lattice (`lattice`, SphereFlood::Lattice) the cells' centres are points too.
LatticeOutcome LatticeSearch(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& start_W,
                             const Eigen::Vector3d& goal_W, std::int64_t max_nodes, const StopCondition& stop,
                             SphereFlood* verdicts = nullptr,
                             SphereFlood::Lattice lattice = SphereFlood::Lattice::kCubic);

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
  explicit SealedPockets(SphereFlood::Lattice lattice = SphereFlood::Lattice::kCubic) : lattice_(lattice) {}
  /// Forgets every pocket unless they were found for this map revision and start.
  void Keep(std::uint64_t map_revision, const Eigen::Vector3d& start_W);
  /// Whether every lattice point a path to `goal_W` could end at (the free corners of its cell in
  /// free sight of it) lies in a known pocket.
  bool Holds(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& goal_W) const;
  enum class Seal { kSealed, kMeetsStart, kTooLarge };
  /// Floods the lattice from the goal's end points: when fewer than `max_nodes` points connect to
  /// them and none is a corner of the start's cell, they are remembered as a pocket (kSealed);
  /// kMeetsStart when the start was met, kTooLarge when the budget ran out (a path may exist).
  Seal Flood(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& goal_W,
             std::int64_t max_nodes, SphereFlood* verdicts = nullptr);
  std::size_t points() const { return sealed_.size(); }

 private:
  SphereFlood::Lattice lattice_;
  std::optional<std::uint64_t> revision_;
  Eigen::Vector3d start_W_ = Eigen::Vector3d::Zero();
  std::unordered_set<std::uint64_t> sealed_;  // lattice keys
};

/// The lattice points one start reaches on one revision of the map: a mavex::SphereFlood (the
/// same lattice) from the free corners of the start's cell in free sight of it, as the lattice
/// search joins a start. Once the flood has met every point the start reaches, a goal none of
/// whose end points (the free corners of its cell in free sight) it met has no lattice path: the
/// lattice search, which would search to its limit and fail, is left out, for every such goal
/// on this map from this start (a selection's candidates). Made for a goal whose pocket is too
/// large for SealedPockets: the space behind a window or a door too narrow for the vehicle
/// (office_larics' rooms), where each goal cost a pocket flood and a lattice search to their
/// limits after its tree. The flood's sphere verdicts are kept across revisions (SphereFlood):
/// a flood on a changed map checks again only where the map changed.
class ReachableLattice {
 public:
  explicit ReachableLattice(SphereFlood::Lattice lattice = SphereFlood::Lattice::kCubic) : lattice_(lattice) {}
  /// Forgets the flood unless it was made for this map revision and start.
  void Keep(std::uint64_t map_revision, const Eigen::Vector3d& start_W);
  /// Whether a flood was made for this revision and start (complete or not).
  bool flooded() const { return flooded_; }
  /// Floods with at most max_nodes sphere checks (`stop`: its deadline and cancel flag).
  void Flood(const Map& map, const SphereCollision& collision, const Aabb& bounds_W, std::int64_t max_nodes,
             const StopCondition& stop);
  /// Whether the flood is complete and met none of the goal's end points (and it has some).
  bool Excludes(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& goal_W) const;
  /// Whether the flood met one of the goal's end points (a lattice path reaches it).
  bool Reaches(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& goal_W) const;
  /// The same of the last flood made, whatever its revision and start (a hint, not a proof).
  bool LastExcludes(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& goal_W) const;
  /// Lattice points the flood reached (0: none made).
  std::size_t points() const { return flooded_ ? flood_->reached().size() : 0; }
  /// The flood's kept verdicts, for searches over the same lattice (made on first use).
  SphereFlood& Verdicts(const Map& map, const SphereCollision& collision, const Aabb& bounds_W);

 private:
  // The goal's end points and how many of them the last flood reached (it must exist).
  std::pair<std::size_t, std::size_t> EndsReached(const SphereCollision& collision, const Aabb& bounds_W,
                                                  const Eigen::Vector3d& goal_W) const;

  std::optional<std::uint64_t> revision_;
  Eigen::Vector3d start_W_ = Eigen::Vector3d::Zero();
  SphereFlood::Lattice lattice_;
  std::optional<SphereFlood> flood_;  // made once: the map, bounds and sphere stay
  bool flooded_ = false;
};

}  // namespace mavex::rrt_star
