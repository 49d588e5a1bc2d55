#pragma once
// The lattice of safety-sphere centres over a map, and the part of it a start reaches: what
// rrt_star's lattice search walks and proves goals unreachable with, and what the mission floods
// before it calls a run stuck (sim::FrontierReach).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

#include "mavex/core/export.h"
#include "mavex/core/map.h"
#include "mavex/core/stop_condition.h"
#include "mavex/core/types.h"

namespace mavex {

/// The spacing of the sphere lattice for spheres of radius_m on voxels resolution_m wide, m:
/// r / ceil(r / s), s = max(R / 2, r / 2) the step between the spheres of a swept-sphere check,
/// so that an edge between 6-neighbours is free when both of its spheres are. Its points lie at
/// the voxel centres and every spacing between them: c + h i, c = (r/2, r/2, r/2).
MAVEX_API double SphereLatticeStepM(double resolution_m, double radius_m);

/// The integer points of a box, [lo, lo + size), indexed x fastest (as Map::StatesInBox): the
/// flat arrays of a flood and of the mission's reach test.
struct IndexBox {
  Eigen::Vector3i lo = Eigen::Vector3i::Zero(), size = Eigen::Vector3i::Zero();

  std::int64_t count() const { return std::int64_t{size.x()} * size.y() * size.z(); }
  bool Contains(const Eigen::Vector3i& i) const {
    const Eigen::Vector3i d = i - lo;
    return (d.array() >= 0).all() && (d.array() < size.array()).all();
  }
  std::size_t Index(const Eigen::Vector3i& i) const {
    const Eigen::Vector3i d = i - lo;
    return static_cast<std::size_t>((std::int64_t{d.z()} * size.y() + d.y()) * size.x() + d.x());
  }
  Eigen::Vector3i Point(std::size_t index) const {
    const int x = static_cast<int>(index % size.x());
    index /= size.x();
    return lo + Eigen::Vector3i(x, static_cast<int>(index % size.y()), static_cast<int>(index / size.y()));
  }
};

/// The lattice points within a box that a flood through free spheres (radius_m; unknown space
/// as `unknown` says, blocked by default) reaches from its seeds, 6-connected: one sphere check a point, kept in flat
/// bit sets over the box. The verdicts outlive a flood: a later Flood() on a changed map checks again only the points
/// whose spheres cover a block whose voxel states changed since (Map::ChangedBlocksSince; all of them when the map
/// cannot tell), so a flood kept across map revisions costs what changed, with the answers of fresh checks. Not
/// thread-safe; the map must not change during a Flood().
class MAVEX_API SphereFlood {
 public:
  /// kCubic: the points above, 6 neighbours each. kBodyCentred: those and the points half a step
  /// off them on every axis (the cells' centres), each also joined to its 8 diagonal neighbours
  /// (0.87 h apart, within one segment step, so an edge is free when its ends are). The second
  /// set catches free centres strictly between two planes of the first: a door whose wall voxels'
  /// centres lie 2 R + r apart (1.0 m clear at R = 0.5, r = 0.1), where the cubic points lie
  /// exactly R from a wall voxel's centre and rounding decides (a tree passes it).
  enum class Lattice { kCubic, kBodyCentred };
  SphereFlood(const Map& map, const Aabb& bounds_W, double radius_m, UnknownSpace unknown = UnknownSpace::kBlocked,
              Lattice lattice = Lattice::kCubic);

  /// The index steps from a point to its neighbours: the 6 axis steps (cubic: 1, body-centred:
  /// 2), then for the body-centred lattice the 8 diagonal ones (+-1, +-1, +-1), x's sign fastest.
  static const std::vector<Eigen::Vector3i>& NeighbourSteps(Lattice lattice);
  /// Whether index i is a point of the lattice (body-centred: its three indices all even or all odd).
  static bool OnLattice(const Eigen::Vector3i& i, Lattice lattice) {
    const int parity = i.x() & 1;
    return lattice == Lattice::kCubic || ((i.y() & 1) == parity && (i.z() & 1) == parity);
  }
  /// The spacing of the index grid, m: the lattice step, half of it when body-centred (whose
  /// points are the indices with all three even, the cubic lattice's 2 i, or all three odd).
  double step_m() const { return step_m_; }
  Eigen::Vector3d Point(const Eigen::Vector3i& i) const { return origin_W_ + step_m_ * i.cast<double>(); }
  /// The lattice index nearest to p (rounded).
  Eigen::Vector3i Nearest(const Eigen::Vector3d& p_W) const;

  /// Floods from the seeds (each checked like any other point), with at most max_checks sphere
  /// checks in all; polls `stop` for its deadline and cancel flag. Returns complete().
  bool Flood(const std::vector<Eigen::Vector3i>& seeds, std::int64_t max_checks, const StopCondition& stop);
  /// The flood met every point its seeds reach (it did not run out of checks, was not stopped,
  /// and some seed was free).
  bool complete() const { return complete_; }
  /// Whether the flood reached lattice point i (free and connected to a free seed).
  bool Reached(const Eigen::Vector3i& i) const;
  /// The points reached, in the order they were.
  const std::vector<Eigen::Vector3i>& reached() const { return reached_; }
  /// Sphere queries made since the last Flood() began (points whose verdict could not be reused).
  std::int64_t sphere_queries() const { return sphere_queries_; }
  /// Whether lattice point i's sphere is free on the map as it is now, from the verdicts kept
  /// (checked and kept when there is none): what a search over the same lattice asks.
  bool IsFree(const Eigen::Vector3i& i);

 private:
  // Forgets the verdicts the map's changes since they were made may have moved.
  void ForgetChangedVerdicts();
  // The verdict of box point k (index i): kept, or queried and kept.
  bool Verdict(std::size_t k, const Eigen::Vector3i& i);

  const Map& map_;
  double radius_m_;
  UnknownSpace unknown_;
  Lattice lattice_;
  double step_m_;
  Eigen::Vector3d origin_W_;
  IndexBox box_;  // the lattice points inside the bounds
  std::vector<bool> reached_bits_;
  std::vector<Eigen::Vector3i> reached_;
  bool complete_ = false;
  std::vector<bool> checked_, free_;  // the verdicts kept, for the map at verdicts_revision_
  std::optional<std::uint64_t> verdicts_revision_;
  std::int64_t sphere_queries_ = 0;
};

}  // namespace mavex
