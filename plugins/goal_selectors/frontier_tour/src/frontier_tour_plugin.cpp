// Plugin glue: the `frontier_tour` GoalSelector over ClusterSet and SelectByTour, with the
// Context's map, camera, vehicle, path planner, exploration bounds and sampling band.
#include "frontier_tour.h"
#include "mavex/core/context.h"
#include "mavex/core/plugin.h"
#include "mavex/core/sensor.h"

namespace mavex::frontier_tour {
namespace {

class FrontierTourSelector final : public GoalSelector {
 public:
  FrontierTourSelector(const FrontierTourConfig& config, const Context& context)
      : config_(config),
        map_(context.map()),
        vehicle_(context.vehicle()),
        planner_(context.path_planner()),
        area_(context.sampling_region()),
        clusters_(config.cluster_size_m) {
    const SensorSpecs& camera = context.sensor().specs();
    view_.radius_m = vehicle_.specs().PlanningRadiusM(map_.specs().resolution_m);
    view_.max_view_distance_m = config.max_view_distance_m;
    view_.ring_points = config.ring_points;
    view_.max_viewpoints = config.viewpoints_per_cluster;
    view_.max_voxels_checked = config.max_voxels_checked;
    view_.hfov_rad = camera.hfov_rad;
    view_.vfov_rad = camera.vfov_rad;
    view_.range_m = camera.max_range_m;
    view_.known_free_first = config.sight == "known_free_first";
  }

 private:
  GoalResult DoSelect(const GoalRequest& request, const StopCondition& stop) override {
    min_frontier_voxels_ = request.min_frontier_voxels;
    const std::vector<Cluster>& clusters = clusters_.Update(map_, request, area_, view_);
    std::vector<std::vector<double>> times;
    if (config_.wavefront_max_nodes > 0) {
      times = StartTimes(map_, request.current_W, clusters, vehicle_, area_,
                         StartTimeOptions{config_.lattice_step_m, static_cast<std::size_t>(config_.wavefront_max_nodes),
                                          view_.radius_m});
    }
    GoalResult result = SelectByTour(clusters, request, planner_, vehicle_,
                                     TourOptions{config_.max_plans, config_.refine_clusters, config_.max_tour_clusters,
                                                 config_.min_cluster_fraction, config_.spread_turns},
                                     stop, config_.wavefront_max_nodes > 0 ? &times : nullptr);
    result.message += " (" + std::to_string(clusters_.searched()) + " clusters' viewpoints searched anew)";
    for (const GoalCandidate& c : result.candidates) {
      if (c.CountsAgainstBlock()) clusters_.Forget(c.block);
    }
    return result;
  }
  // Worth nothing once its frontier block is gone (or too small to count): the mission replans.
  double DoCurrentUtility(const GoalResult& goal) override {
    return map_.FrontierVoxelsIn(goal.target_block) >= min_frontier_voxels_ ? goal.utility : 0.0;
  }
  void DoReset() override { clusters_.Clear(); }

  FrontierTourConfig config_;
  const Map& map_;
  const Vehicle& vehicle_;
  PathPlanner& planner_;
  SamplingRegion area_;
  ViewOptions view_;
  ClusterSet clusters_;
  int min_frontier_voxels_ = 1;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddGoalSelector<FrontierTourSelector, FrontierTourConfig>(
      "frontier_tour",
      "global tour over frontier clusters with viewpoints (after FUEL): nearest neighbour + 2-opt, refined near the "
      "vehicle");
}

}  // namespace
}  // namespace mavex::frontier_tour

MAVEX_PLUGIN_LIBRARY(mavex::frontier_tour::RegisterPlugins)
