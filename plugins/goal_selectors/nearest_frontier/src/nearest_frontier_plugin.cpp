// Plugin glue: the `nearest_frontier` GoalSelector over SelectNearest, with the Context's map,
// vehicle, path planner, exploration bounds and sampling band.
#include <algorithm>
#include <cmath>

#include "mavex/core/context.h"
#include "mavex/core/plugin.h"
#include "nearest_frontier.h"

namespace mavex::nearest_frontier {
namespace {

class NearestFrontierSelector final : public GoalSelector {
 public:
  NearestFrontierSelector(const NearestFrontierConfig& config, const Context& context)
      : config_(config),
        map_(context.map()),
        vehicle_(context.vehicle()),
        planner_(context.path_planner()),
        area_(context.sampling_region()),
        tried_(map_.specs().resolution_m) {}

 private:
  GoalResult DoSelect(const GoalRequest& request, const StopCondition& stop) override {
    min_frontier_voxels_ = request.min_frontier_voxels;
    tried_.Update(map_, request.current_W, area_.bounds_W);
    WavefrontOptions options;
    options.step_m = config_.lattice_step_m;
    options.radius_m = vehicle_.specs().PlanningRadiusM(map_.specs().resolution_m);
    options.bounds_W = area_.bounds_W;
    options.reach_m = config_.reach_m;
    options.min_z_m = area_.min_z_m;
    options.max_z_m = area_.max_z_m;
    options.max_elevation_rad = config_.max_elevation_deg * M_PI / 180.0;
    return SelectNearestFrontier(map_, request, area_, config_, options, planner_, vehicle_, stop, tried_);
  }
  void DoReset() override { tried_.Clear(); }
  // Worth nothing once its frontier block is gone (or too small to count): the mission replans.
  double DoCurrentUtility(const GoalResult& goal) override {
    return map_.FrontierVoxelsIn(goal.target_block) >= min_frontier_voxels_ ? goal.utility : 0.0;
  }

  NearestFrontierConfig config_;
  const Map& map_;
  const Vehicle& vehicle_;
  PathPlanner& planner_;
  SamplingRegion area_;
  TriedVoxels tried_;
  int min_frontier_voxels_ = 1;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddGoalSelector<NearestFrontierSelector, NearestFrontierConfig>(
      "nearest_frontier", "classic frontier baseline: the reachable frontier with the shortest flight time");
}

}  // namespace
}  // namespace mavex::nearest_frontier

MAVEX_PLUGIN_LIBRARY(mavex::nearest_frontier::RegisterPlugins)
