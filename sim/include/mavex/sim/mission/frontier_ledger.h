#pragma once
// The mission's frontier bookkeeping: which frontier blocks it has given up on. A block is
// blacklisted after `blacklist_after_failures` failures; the failures are the selector's verdicts
// on its candidates (GoalCandidate::CountsAgainstBlock), flights to a block that taught the map
// nothing of it, and a path blocked as given that stalled the vehicle twice in a row for one
// block (the contract in core/include/mavex/core/goal_selector.h).
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "mavex/core/goal_selector.h"
#include "mavex/core/map.h"
#include "mavex/core/types.h"

namespace mavex::sim {

class FrontierLedger {
 public:
  explicit FrontierLedger(int blacklist_after_failures) : blacklist_after_failures_(blacklist_after_failures) {}

  /// `count` failures against `block` (0: no block, ignored).
  void Fail(std::uint64_t block, int count = 1);
  /// Each candidate the selector says counts against its block.
  void Judge(const GoalResult& goal);
  /// Blacklists these blocks at once; how many were not blacklisted before.
  int GiveUp(const std::vector<std::uint64_t>& blocks);
  /// The blacklist, sorted (for GoalRequest::blacklisted_blocks).
  const std::vector<std::uint64_t>& blacklist() const { return blacklist_; }

  /// What a flight to a goal's target block is measured against: its frontier before.
  struct Visit {
    std::uint64_t block = 0;
    std::vector<Eigen::Vector3d> frontier_before;  // sorted
    double known_before_m3 = 0.0;
    Pose from_W;
  };
  Visit StartVisit(const Map& map, const GoalResult& goal, const Pose& from_W) const;
  /// After the flight, the vehicle idle at `at_W`: a visit whose block is still there, that
  /// taught the map less than the block's frontier is worth and cleared none of its frontier
  /// voxels counts against the block; one to where the vehicle already was, facing as it was,
  /// blacklists it at once (it cannot be cleared from there).
  void EndVisit(const Map& map, const Visit& visit, const Pose& at_W);

  /// The block whose last goal path was dropped as given without moving the vehicle (0: none),
  /// and forgets it: read once when a flight to a goal starts.
  std::uint64_t TakeStalled() { return std::exchange(stalled_block_, 0); }
  /// A goal path for `block` was dropped as given after a step that got the vehicle nowhere;
  /// `stalled_before` is what TakeStalled() gave at the flight's start. Twice in a row fails it.
  /// Such a path failed the mission's check as the selector gave it (its planner tested it
  /// otherwise: a lattice step it did not sweep, a start a step off its lattice point), and after
  /// a step that went nowhere (a turn in place) the same path may come back the next frame, and so
  /// on (nbvp at 0.4 m, seed 8: a replan every frame for 435 s). A single drop counts nothing
  /// (counting every one fired 3-13 times a run in the seed-001 sweep).
  void Stalled(std::uint64_t block, std::uint64_t stalled_before);

 private:
  int blacklist_after_failures_;
  std::map<std::uint64_t, int> failures_;
  std::vector<std::uint64_t> blacklist_;
  std::uint64_t stalled_block_ = 0;
};

/// The frontier voxels of the block with this Morton code, sorted lexicographically (none: not a
/// frontier block).
std::vector<Eigen::Vector3d> SortedFrontierVoxels(const Map& map, std::uint64_t morton);

}  // namespace mavex::sim
