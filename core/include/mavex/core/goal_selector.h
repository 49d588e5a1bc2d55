#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mavex/core/errors.h"
#include "mavex/core/export.h"
#include "mavex/core/map.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/stop_condition.h"
#include "mavex/core/types.h"

namespace mavex {

struct GoalRequest {
  Pose current_W;
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();  // the vehicle's, m/s (Vehicle::velocity_W)
  double time_s = 0.0;                                   // simulated mission time
  /// Frontier blocks (Morton codes) the mission gave up on after repeated planning failures,
  /// sorted.
  std::vector<std::uint64_t> blacklisted_blocks;
  /// Frontier blocks with fewer frontier voxels than this are ignored (mission.min_frontier_voxels).
  int min_frontier_voxels = 1;
};

/// One candidate the selector scored (kept for iterations.csv, the replay and debugging).
struct GoalCandidate {
  Pose pose_W;
  double utility = 0.0;  // the selector's score (e.g. entropy / travel time)
  double gain = 0.0;     // the view's raw value in its utility's unit
  double cost_s = 0.0;   // travel time from the current pose
  /// The path planner's answer for it; kStopped for a candidate not planned.
  PlanResult::Status plan_status = PlanResult::Status::kNoPath;
  std::uint64_t block = 0;  // the frontier block it came from (0 if none)
  /// The selector's verdict for `block`: true when this candidate shows the block cannot be
  /// cleared from here (a goal the planner cannot reach, or one that sees too little to be worth
  /// a flight). Unset: the plan's answer decides (kNoPath and kGoalBlocked count; a blocked start,
  /// a stopped or partial plan do not). See GoalSelector for what the mission does with it.
  std::optional<bool> counts_against_block;

  bool CountsAgainstBlock() const {
    return counts_against_block.value_or(plan_status == PlanResult::Status::kNoPath ||
                                         plan_status == PlanResult::Status::kGoalBlocked);
  }
};

struct GoalResult {
  /// kFound: goal and path set. kExhausted: nothing left to explore (no usable frontier), the
  /// mission's "no_frontiers". kNoReachable: candidates exist but no path was found to any.
  enum class Status { kFound, kExhausted, kNoReachable, kStopped };
  Status status = Status::kExhausted;
  Pose goal_W;
  Path path_W;  // from the current pose, with yaws assigned
  double utility = 0.0;
  std::uint64_t target_block = 0;
  std::vector<GoalCandidate> candidates;
  std::string message;
};
MAVEX_API const char* ToString(GoalResult::Status status);

/// Chooses where to go next. Uses the map, the vehicle, the path planner (for costs and paths)
/// and the named utilities of its Context. One caller at a time; deterministic for a fixed seed
/// and an iteration-capped StopCondition.
///
/// The contract with the mission (sim/src/mission.cpp; docs/writing-a-plugin.md):
/// - Candidates come from UsableFrontierBlocks(map, request): frontier blocks with at least
///   request.min_frontier_voxels frontier voxels that the mission has not given up on
///   (request.blacklisted_blocks). Return kExhausted exactly when none is left: the mission then
///   turns once in place and, if still none, ends the run `no_frontiers`. A selector that never
///   says kExhausted runs to the time cap.
/// - Each candidate with CountsAgainstBlock() counts once against its block; so do a flight to
///   `target_block` that taught the map less than the block's frontier and cleared none of its
///   frontier voxels, and a path the mission's check blocks as given twice in a row. After
///   mission.blacklist_after_failures of these the block is blacklisted: the selector must then
///   leave it out (UsableFrontierBlocks does). Set `target_block` to the block the goal is meant
///   to clear (0: none), or failures to clear it are never counted.
/// - kNoReachable when candidates exist but no path was found: after one turn in place the
///   mission asks again, and after mission.stuck_after_failures in a row ends the run `stuck`.
class MAVEX_API GoalSelector : public PluginObject {
 public:
  virtual ~GoalSelector();
  GoalSelector(const GoalSelector&) = delete;
  GoalSelector& operator=(const GoalSelector&) = delete;

  /// Throws UsageError on a non-finite current pose, else calls DoSelect(), which polls `stop`.
  [[nodiscard]] GoalResult Select(const GoalRequest& request, const StopCondition& stop);
  /// The mission asks whether the goal being flown to is still worth it (replanning when its
  /// utility drops below a fraction of what it was). Default: the utility it was selected with.
  double CurrentUtility(const GoalResult& goal) { return DoCurrentUtility(goal); }
  void Reset() { DoReset(); }

 protected:
  GoalSelector() = default;

 private:
  virtual GoalResult DoSelect(const GoalRequest& request, const StopCondition& stop) = 0;
  virtual double DoCurrentUtility(const GoalResult& goal) { return goal.utility; }
  virtual void DoReset() {}
};

/// The frontier blocks a selection may use, in the map's (Morton) order: at least `min_voxels`
/// frontier voxels and not given up on (`blacklisted`, sorted). The mission ends `no_frontiers`
/// when none is left, so a selector should report kExhausted exactly then.
MAVEX_API std::vector<const FrontierBlock*> UsableFrontierBlocks(const Map& map, int min_voxels,
                                                                 const std::vector<std::uint64_t>& blacklisted);
/// The same with the request's threshold and blacklist.
inline std::vector<const FrontierBlock*> UsableFrontierBlocks(const Map& map, const GoalRequest& request) {
  return UsableFrontierBlocks(map, request.min_frontier_voxels, request.blacklisted_blocks);
}

}  // namespace mavex
