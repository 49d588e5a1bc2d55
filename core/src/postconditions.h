#pragma once
// What every implementation of a role owes its caller, checked by the non-virtual public calls
// after the plugin's hook returns (interfaces.cpp). A broken promise is a RuntimeError naming the
// plugin ("block (plugin, library)"), the call and what was wrong: a bug of the plugin, reported
// where it happens rather than as a wrong flight later.
#include "mavex/core/goal_selector.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "mavex/core/vehicle.h"

namespace mavex::postconditions {

/// How far a path's first waypoint may lie from the start it was asked for, m.
constexpr double kStartToleranceM = 1e-6;

/// ok(): a path of finite waypoints from `start` (kFound without an objective: to the goal too),
/// a finite cost >= 0; otherwise no path.
void CheckPlan(const PathPlanner& planner, const char* call, const PlanResult& result, const Pose& start_W,
               const Pose* goal_W);
/// kFound: a finite goal and utility and a path of finite waypoints from the current pose.
void CheckSelection(const GoalSelector& selector, const GoalResult& result, const Pose& current_W);
/// The image keeps its size; every depth is NaN or in (0, max_range].
void CheckFrame(const Sensor& sensor, const DepthFrame& frame);
/// A finite pose, 0 <= elapsed <= dt, a finite distance >= 0.
void CheckStep(const Vehicle& vehicle, const VehicleStep& step, double dt_s);
/// A time >= 0 (infinity allowed: a segment the vehicle cannot fly).
void CheckTime(const Vehicle& vehicle, const char* call, double time_s);  // SegmentTimeS, PathTimeS
/// A finite value >= 0 and a finite yaw.
void CheckUtility(const Utility& utility, const UtilityResult& result);

}  // namespace mavex::postconditions
