#pragma once
// Which frontier blocks the vehicle can come near: the mission's test before it calls a run
// `stuck`. When every plan fails for mission.stuck_after_failures iterations in a row, either
// the planner fails where a way exists (`stuck`, a planner defect) or every frontier left lies
// where a vehicle of this size cannot go (rooms past doors narrower than its safety sphere,
// space seen through a window or over a wall): then nothing is left to explore, and the mission
// gives those blocks up and ends `no_frontiers` as when the frontier is used up.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "mavex/core/map.h"
#include "mavex/core/types.h"
#include "mavex/sim/mission/frontier_ledger.h"

namespace mavex::sim {

struct ReachOptions {
  double radius_m = 0.5;               // the vehicle's planning radius: a point is flyable when its sphere is free
  double reach_m = 1.5;                // how near a flyable point must come to a frontier voxel, m
  std::int64_t max_points = 50000000;  // sphere checks at most (then the answer is incomplete)
};

struct ReachResult {
  /// The flood met every flyable point it could reach within max_points: only then does
  /// `out_of_reach` prove anything.
  bool complete = false;
  std::int64_t flyable_points = 0;          // lattice points reached
  std::vector<std::uint64_t> out_of_reach;  // of the blocks asked, Morton order
  std::vector<std::uint64_t> within_reach;
};

/// Floods from `start_W` the lattice of sphere centres within `bounds_W` whose sphere of
/// radius_m is free (unknown blocked; mavex::SphereFlood on its body-centred lattice, which holds
/// the planners' cubic one and passes the doors whose wall voxels' centres lie 2 R + r apart, where
/// the cubic lattice's points lie exactly R from the walls and a planner's tree passes), from the
/// lattice points within radius_m of the start (a vehicle too close to a wall moves less than its
/// radius to leave, as the planners' escapes do; none free: incomplete). Then the voxels within
/// reach_m of a point reached, counted in steps to any of the 26 neighbours through voxels not
/// occupied (no farther than reach_m along a straight line, at most sqrt(3) x reach_m: the test
/// leans to `within_reach`, so a planner failure is not passed off as an end of the frontier). A
/// block is within reach when one of its frontier voxels in the bounds is among them.
ReachResult FrontierReach(const Map& map, const std::vector<const FrontierBlock*>& blocks,
                          const Eigen::Vector3d& start_W, const Aabb& bounds_W, const ReachOptions& options);

struct ReachVerdict {
  int given_up = 0;  // blocks newly blacklisted
  std::string note;  // for the termination's detail: "; N frontier blocks lie within reach ..."
  double ms = 0.0;   // wall time
};
/// FrontierReach over the usable frontier blocks (UsableFrontierBlocks with the ledger's
/// blacklist), from the vehicle at `start_W`; when complete, the ledger gives up those out of reach.
ReachVerdict GiveUpFrontierOutOfReach(const Map& map, FrontierLedger& ledger, int min_frontier_voxels,
                                      const Eigen::Vector3d& start_W, const Aabb& bounds_W,
                                      const ReachOptions& options);

}  // namespace mavex::sim
