#pragma once
#include <cstdint>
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
  double time_s = 0.0;                           // simulated mission time
  /// Frontier blocks (Morton codes) the mission gave up on after repeated planning failures,
  /// sorted.
  std::vector<std::uint64_t> blacklisted_blocks;
  /// Frontier blocks with fewer frontier voxels than this are ignored (mission.min_frontier_voxels).
  int min_frontier_voxels = 1;
};

/// One candidate the selector scored (kept for iterations.csv and debugging).
struct GoalCandidate {
  Pose pose_W;
  double utility = 0.0;      // the selector's score (e.g. entropy / travel time)
  double gain = 0.0;         // the view's raw value in its utility's unit
  double cost_s = 0.0;       // travel time from the current pose
  PlanResult::Status plan_status = PlanResult::Status::kNoPath;
  std::uint64_t block = 0;   // the frontier block it came from (0 if none)
};

struct GoalResult {
  /// kFound: goal and path set. kExhausted: nothing left to explore (no usable frontier), the
  /// mission's "no_frontiers". kNoReachable: candidates exist but no path was found to any.
  enum class Status { kFound, kExhausted, kNoReachable, kStopped };
  Status status = Status::kExhausted;
  Pose goal_W;
  Path path_W;               // from the current pose, with yaws assigned
  double utility = 0.0;
  std::uint64_t target_block = 0;
  std::vector<GoalCandidate> candidates;
  std::string message;
};
MAVEX_API const char* ToString(GoalResult::Status status);

/// Chooses where to go next. Uses the map, the vehicle, the path planner (for costs and paths)
/// and the named utilities of its Context. One caller at a time; deterministic for a fixed seed
/// and an iteration-capped StopCondition.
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
