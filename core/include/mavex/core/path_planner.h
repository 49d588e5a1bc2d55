#pragma once
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "mavex/core/errors.h"
#include "mavex/core/export.h"
#include "mavex/core/stop_condition.h"
#include "mavex/core/types.h"

namespace mavex {

class Utility;

struct PlanRequest {
  Pose start_W;
  Pose goal_W;
  /// The vehicle's velocity at the start, m/s in W; cost_s is the flight time from it
  /// (Vehicle::PathTimeS).
  Eigen::Vector3d start_velocity_W = Eigen::Vector3d::Zero();
  /// When the goal itself is unsafe (too close to occupied or unknown space), return the path to
  /// the last safe point before it with status kPartial (seed 001 §IV-E) instead of kGoalBlocked.
  bool allow_partial = false;
  /// Longest acceptable path, m. Coverage planners spend it (seed 000: kappa * l_min).
  double length_budget_m = std::numeric_limits<double>::infinity();
  /// Coverage planners maximise this along the path within the budget; others ignore it. Not owned.
  Utility* objective = nullptr;
};

struct PlanResult {
  enum class Status { kFound, kPartial, kNoPath, kStartBlocked, kGoalBlocked, kStopped };
  Status status = Status::kNoPath;
  Path path_W;  // start first; goal (or the partial end) last; empty unless found
  double length_m = 0.0;
  double cost_s = 0.0;     // flight time of path_W by the Context's vehicle model, s
  double objective = 0.0;  // value of the objective along the path, when one was given
  std::int64_t iterations = 0;
  std::string message;  // one sentence on why, for logs and tests

  bool ok() const { return status == Status::kFound || status == Status::kPartial; }
};
MAVEX_API const char* ToString(PlanResult::Status status);

/// Capabilities of a planner, fixed at construction.
struct PlannerSpecs {
  bool plans_yaw = false;       // sets waypoint yaws itself; otherwise the caller assigns them
  bool uses_objective = false;  // honours PlanRequest::objective and length_budget_m
  bool batched = false;         // PlanMany() is cheaper than one Plan() per goal (one search)
};

/// Finds collision-free paths for one vehicle in one map (both from its Context).
/// One caller at a time. Deterministic for a fixed seed and an iteration-capped StopCondition.
class MAVEX_API PathPlanner : public PluginObject {
 public:
  virtual ~PathPlanner();
  PathPlanner(const PathPlanner&) = delete;
  PathPlanner& operator=(const PathPlanner&) = delete;

  /// Throws UsageError on non-finite poses or a non-positive budget, else calls DoPlan(),
  /// which polls `stop`. Sets length_m from the returned path.
  [[nodiscard]] PlanResult Plan(const PlanRequest& request, const StopCondition& stop);
  /// Paths from one start to many goals (a goal selector's cost queries). One result per goal,
  /// in order. Planners with specs().batched answer from one search (seed 000's lazy Dijkstra).
  [[nodiscard]] std::vector<PlanResult> PlanMany(const Pose& start_W, const std::vector<Pose>& goals_W,
                                                 const StopCondition& stop);
  /// Drops per-episode state (trees, caches).
  void Reset() { DoReset(); }

  const PlannerSpecs& specs() const { return specs_; }
  /// Wall time spent in Plan() and PlanMany() since construction, s: the part of a goal
  /// selection that was path planning (iterations.csv's path_planning_ms).
  double busy_s() const { return busy_s_; }

 protected:
  explicit PathPlanner(PlannerSpecs specs) : specs_(specs) {}

 private:
  virtual PlanResult DoPlan(const PlanRequest& request, const StopCondition& stop) = 0;
  /// Default: one DoPlan() per goal, each with the same stop condition.
  virtual std::vector<PlanResult> DoPlanMany(const Pose& start_W, const std::vector<Pose>& goals_W,
                                             const StopCondition& stop);
  virtual void DoReset() {}

  PlannerSpecs specs_;
  double busy_s_ = 0.0;
};

}  // namespace mavex
