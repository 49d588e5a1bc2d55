// Plugin glue: the `rrt_star` PathPlanner over RrtStar, in the Context's exploration bounds with
// the vehicle's safety radius. Yaws: the start's yaw, then the goal's at every later waypoint
// (callers that care assign their own; PlannerSpecs::plans_yaw is false).
#include "mavex/core/context.h"
#include "mavex/core/errors.h"
#include "mavex/core/plugin.h"
#include "mavex/core/vehicle.h"
#include "rrt_star.h"

namespace mavex::rrt_star {
namespace {

Aabb PlanningBounds(const Context& context) {
  if (context.exploration_bounds_W.IsValid()) return context.exploration_bounds_W;
  throw UsageError(context.block + ": rrt_star plans inside the exploration bounds, which the host did not give");
}

// The bounds within the height band in which goals are sampled: where a replaced goal may lie.
Aabb GoalBounds(const Context& context) {
  Aabb goals = PlanningBounds(context);
  goals.min_W.z() = std::max(goals.min_W.z(), context.sampling_min_z_m);
  goals.max_W.z() = std::min(goals.max_W.z(), context.sampling_max_z_m);
  return goals.IsValid() ? goals : PlanningBounds(context);
}

class RrtStarPlanner final : public PathPlanner {
 public:
  RrtStarPlanner(const RrtStarConfig& config, const Context& context)
      : PathPlanner(PlannerSpecs{}),
        vehicle_(context.vehicle()),
        planner_(context.map(), PlanningBounds(context),
                 context.vehicle().specs().PlanningRadiusM(context.map().specs().resolution_m), config,
                 context.PluginSeed(), GoalBounds(context)) {}

 private:
  PlanResult DoPlan(const PlanRequest& request, const StopCondition& stop) override {
    const RrtStarOutcome outcome =
        planner_.Plan(request.start_W.position_W, request.goal_W.position_W, request.allow_partial, stop);
    PlanResult result;
    result.status = outcome.status;
    result.iterations = outcome.iterations;
    result.message = outcome.message;
    for (std::size_t i = 0; i < outcome.points_W.size(); ++i) {
      result.path_W.waypoints_W.emplace_back(outcome.points_W[i],
                                             i == 0 ? request.start_W.yaw_rad : request.goal_W.yaw_rad);
    }
    if (!result.path_W.empty()) result.cost_s = vehicle_.PathTimeS(result.path_W, request.start_velocity_W);
    return result;
  }
  void DoReset() override { planner_.Reset(); }

  const Vehicle& vehicle_;
  RrtStar planner_;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddPathPlanner<RrtStarPlanner, RrtStarConfig>(
      "rrt_star", "OMPL informed RRT* in R^3 with greedy shortcutting; sphere checks against the map, seeded");
}

}  // namespace
}  // namespace mavex::rrt_star

MAVEX_PLUGIN_LIBRARY(mavex::rrt_star::RegisterPlugins)
