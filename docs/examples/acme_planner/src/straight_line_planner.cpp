// acme/straight_line: the simplest useful PathPlanner. It flies the straight segment from start
// to goal if the vehicle's safety sphere swept along it stays in free space; otherwise, when the
// request allows a partial path, it stops at the last safe point on the way.
#include <mavex/core/map.h>
#include <mavex/core/path_planner.h>
#include <mavex/core/plugin.h>
#include <mavex/core/vehicle.h>

#include <cmath>
#include <optional>

namespace acme {

// Parameters: declared once, read strictly from YAML, listed by `mavex plugins`.
struct StraightLineConfig {
  double step_m = 0.1;
  bool unknown_is_free = false;
  std::optional<double> clearance_m;

  template <class V>
  void Visit(V& v) {
    v("step_m", step_m, "step of the search for the last safe point, m").Positive();
    v("unknown_is_free", unknown_is_free, "fly through unknown space (default: treat it as blocked)");
    v("clearance_m", clearance_m,
      "clearance to keep, m (null: the vehicle's planning radius, VehicleSpecs::PlanningRadiusM)")
        .NonNegative();
  }
};

class StraightLinePlanner final : public mavex::PathPlanner {
 public:
  StraightLinePlanner(const StraightLineConfig& config, const mavex::Context& context)
      : mavex::PathPlanner(mavex::PlannerSpecs{}),
        config_(config),
        map_(context.map()),  // throws UsageError if the host gave no map
        vehicle_(context.vehicle()),
        clearance_m_(config.clearance_m.value_or(vehicle_.specs().PlanningRadiusM(map_.specs().resolution_m))),
        unknown_(config.unknown_is_free ? mavex::UnknownSpace::kFree : mavex::UnknownSpace::kBlocked) {}

 private:
  using Status = mavex::PlanResult::Status;

  mavex::PlanResult DoPlan(const mavex::PlanRequest& request, const mavex::StopCondition& stop) override {
    const Eigen::Vector3d a = request.start_W.position_W;
    const Eigen::Vector3d b = request.goal_W.position_W;
    if (!map_.IsSphereFree(a, clearance_m_, unknown_)) return Fail(Status::kStartBlocked, "start is not free");
    if (map_.IsSweptSphereFree(a, b, clearance_m_, unknown_))
      return Done(Status::kFound, request.start_W, request.goal_W, 1);
    if (!request.allow_partial) {
      const bool goal_free = map_.IsSphereFree(b, clearance_m_, unknown_);
      return Fail(goal_free ? Status::kNoPath : Status::kGoalBlocked,
                  goal_free ? "the straight segment is blocked" : "goal is not free");
    }
    // Walk towards the goal while the segment so far stays free.
    const double length = (b - a).norm();
    const Eigen::Vector3d direction = (b - a) / length;
    double safe = 0.0;
    std::int64_t iterations = 0;
    for (double s = config_.step_m; s < length; s += config_.step_m, ++iterations) {
      if (stop.ShouldStop(iterations)) return Fail(Status::kStopped, "stopped", iterations);
      if (!map_.IsSweptSphereFree(a, a + s * direction, clearance_m_, unknown_)) break;
      safe = s;
    }
    if (safe <= 0.0) return Fail(Status::kNoPath, "no safe step towards the goal", iterations);
    const mavex::Pose end(a + safe * direction, request.goal_W.yaw_rad);
    return Done(Status::kPartial, request.start_W, end, iterations);
  }

  mavex::PlanResult Done(Status status, const mavex::Pose& start, const mavex::Pose& end,
                         std::int64_t iterations) const {
    mavex::PlanResult result;
    result.status = status;
    result.path_W.waypoints_W = {start, end};
    result.cost_s = vehicle_.PathTimeS(result.path_W);
    result.iterations = iterations;
    result.message = status == Status::kFound ? "straight segment is free" : "stopped at the last safe point";
    return result;
  }

  static mavex::PlanResult Fail(Status status, const char* why, std::int64_t iterations = 0) {
    mavex::PlanResult result;
    result.status = status;
    result.iterations = iterations;
    result.message = why;
    return result;
  }

  StraightLineConfig config_;
  const mavex::Map& map_;
  const mavex::Vehicle& vehicle_;
  double clearance_m_;
  mavex::UnknownSpace unknown_;
};

void RegisterPlugins(mavex::Registrar& registrar) {
  registrar.AddPathPlanner<StraightLinePlanner, StraightLineConfig>(
      "acme/straight_line", "straight segment if its swept safety sphere is free (example plugin)");
}

}  // namespace acme

MAVEX_PLUGIN_LIBRARY(acme::RegisterPlugins)
