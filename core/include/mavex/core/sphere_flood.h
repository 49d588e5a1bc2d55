#pragma once
// The lattice of safety-sphere centres over a map, and the part of it a start reaches: what
// rrt_star's lattice search walks and proves goals unreachable with, and what the mission floods
// before it calls a run stuck (sim::FrontierReach).
#include <Eigen/Core>
#include <cstdint>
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

/// The lattice points within a box that a flood through free spheres (radius_m; unknown space
/// as `unknown` says, blocked by default) reaches from its seeds, 6-connected: one sphere check a point, kept in flat
/// bit sets over the box (two bits a lattice point of the box). Not thread-safe; the map must not change while it is
/// used.
class MAVEX_API SphereFlood {
 public:
  SphereFlood(const Map& map, const Aabb& bounds_W, double radius_m, UnknownSpace unknown = UnknownSpace::kBlocked);

  double step_m() const { return step_m_; }
  Eigen::Vector3d Point(const Eigen::Vector3i& i) const { return origin_W_ + step_m_ * i.cast<double>(); }
  /// The lattice index nearest to p (rounded).
  Eigen::Vector3i Nearest(const Eigen::Vector3d& p_W) const;
  bool InBox(const Eigen::Vector3i& i) const;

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

 private:
  std::size_t Index(const Eigen::Vector3i& i) const;

  const Map& map_;
  double radius_m_;
  UnknownSpace unknown_;
  double step_m_;
  Eigen::Vector3d origin_W_;
  Eigen::Vector3i lo_ = Eigen::Vector3i::Zero(), size_ = Eigen::Vector3i::Zero();
  std::vector<bool> seen_, reached_bits_;
  std::vector<Eigen::Vector3i> reached_;
  std::int64_t checks_ = 0;
  bool complete_ = false;
};

}  // namespace mavex
