// Plugin glue: the `nbvp` GoalSelector over Nbvp, with the Context's map, sensor (the view's
// frustum and range), vehicle (safety radius) and exploration bounds. It needs no
// path planner: the flown path is the first edge of the tree, checked as the tree grew, or
// (global_fallback) the nearest frontier's wavefront path (nearest_frontier's algorithm).
#include <algorithm>
#include <cmath>

#include "mavex/core/context.h"
#include "mavex/core/errors.h"
#include "mavex/core/goal_selector.h"
#include "mavex/core/plugin.h"
#include "mavex/core/sensor.h"
#include "mavex/core/vehicle.h"
#include "nbvp.h"
#include "nearest_frontier.h"

namespace mavex::nbvp {
namespace {

ViewModel ViewOf(const Sensor& sensor, const NbvpConfig& config) {
  const SensorSpecs& specs = sensor.specs();
  ViewModel view;
  view.X_BS = specs.X_BS;
  view.tan_half_hfov = std::tan(0.5 * specs.hfov_rad);
  view.tan_half_vfov = std::tan(0.5 * specs.vfov_rad);
  view.range_m = config.gain_range_m.value_or(specs.max_range_m);
  return view;
}

Workspace WorkspaceOf(const Context& context) {
  if (!context.exploration_bounds_W.IsValid()) {
    throw UsageError(context.block + ": nbvp samples its tree in the exploration bounds, and the host gave none");
  }
  const VehicleSpecs& vehicle = context.vehicle().specs();
  // The least clearance keeps the body off every voxel corner the sphere does not cover.
  const double resolution_m = context.map().specs().resolution_m;
  return Workspace{context.exploration_bounds_W, vehicle.PlanningRadiusM(resolution_m),
                   SphereRadiusForClearance(vehicle.body_radius_m, resolution_m)};
}

class NbvpSelector final : public GoalSelector {
 public:
  NbvpSelector(const NbvpConfig& config, const Context& context)
      : map_(context.map()),
        max_speed_mps_(context.vehicle().specs().max_speed_mps),
        global_fallback_(config.global_fallback),
        planner_(config, ViewOf(context.sensor(), config), WorkspaceOf(context), context.PluginSeed()),
        area_(context.sampling_region()),
        radius_m_(context.vehicle().specs().PlanningRadiusM(context.map().specs().resolution_m)),
        tried_(context.map().specs().resolution_m) {}

 private:
  GoalResult DoSelect(const GoalRequest& request, const StopCondition& stop) override {
    GoalResult result;
    if (!AnyFrontier(request)) {
      result.status = GoalResult::Status::kExhausted;
      result.message = "no frontier left";
      return result;
    }
    tried_.Update(map_, request.current_W, area_.bounds_W);
    const PlanOutcome plan = planner_.Plan(map_, request.current_W, stop);
    result.message = plan.message;
    for (std::size_t n = 1; n < plan.tree.size(); ++n) {
      GoalCandidate candidate;
      candidate.pose_W = plan.tree[n].pose_W;
      candidate.utility = plan.tree[n].gain;
      candidate.gain = plan.tree[n].view_m3;
      candidate.cost_s = plan.tree[n].distance_m / max_speed_mps_;
      candidate.plan_status = PlanResult::Status::kFound;
      result.candidates.push_back(candidate);
    }
    switch (plan.status) {
      case PlanOutcome::Status::kFound:
        result.status = GoalResult::Status::kFound;
        result.goal_W = plan.tree[plan.first].pose_W;
        result.path_W.waypoints_W = {request.current_W, result.goal_W};
        result.utility = plan.tree[plan.best].gain;
        break;
      case PlanOutcome::Status::kNoGain:
        result.status = GoalResult::Status::kExhausted;
        break;
      case PlanOutcome::Status::kNoEdge:
        result.status = GoalResult::Status::kNoReachable;
        break;
      case PlanOutcome::Status::kStopped:
        result.status = GoalResult::Status::kStopped;
        break;
    }
    if (global_fallback_ &&
        (plan.status == PlanOutcome::Status::kNoGain || plan.status == PlanOutcome::Status::kNoEdge)) {
      Fallback(request, result);
    }
    return result;
  }

  // The tree saw nothing worth flying to (coarse voxels shut its edges out of a room whose every
  // view is known) though frontier remains: the nearest frontier's wavefront path, once a target.
  void Fallback(const GoalRequest& request, GoalResult& result) {
    nearest_frontier::WavefrontOptions options;
    options.radius_m = radius_m_;
    options.bounds_W = area_.bounds_W;
    options.min_z_m = area_.min_z_m;
    options.max_z_m = area_.max_z_m;
    const nearest_frontier::FrontierPath path = nearest_frontier::PathToNearestFrontier(
        map_, request, area_, options, nearest_frontier::NearestFrontierConfig{}.targets_per_block,
        [&](const Eigen::Vector3d& v) { return tried_.Contains(v); });
    if (path.block == 0) {  // frontier is left that no reachable viewpoint sees: not the end
      result.message +=
          "; no frontier target of " + std::to_string(path.targets) + " is reachable through known free space";
      result.status = GoalResult::Status::kNoReachable;
      result.candidates.insert(result.candidates.end(), path.unviewable.begin(), path.unviewable.end());
      return;
    }
    tried_.Went(path.path_W.waypoints_W.back(), path.voxel_W);
    result.status = GoalResult::Status::kFound;
    result.path_W = path.path_W;
    result.goal_W = path.path_W.waypoints_W.back();
    result.target_block = path.block;
    result.utility = 0.0;
    result.message += "; flying to the nearest frontier (block " + std::to_string(path.block) + ")";
  }
  void DoReset() override {
    planner_.Reset();
    tried_.Clear();
  }

  // The usual end of exploration: no frontier block worth the name (and not given up on).
  bool AnyFrontier(const GoalRequest& request) const { return !UsableFrontierBlocks(map_, request).empty(); }

  const Map& map_;
  double max_speed_mps_;
  bool global_fallback_;
  Nbvp planner_;
  SamplingRegion area_;
  double radius_m_;
  nearest_frontier::TriedVoxels tried_;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddGoalSelector<NbvpSelector, NbvpConfig>(
      "nbvp",
      "receding-horizon next-best-view (Bircher et al. 2016): RRT of viewpoints, unknown volume seen, first edge flown",
      GoalSelectorSpecs{false});  // its tree is the planner: a config may leave out path_planner
}

}  // namespace
}  // namespace mavex::nbvp

MAVEX_PLUGIN_LIBRARY(mavex::nbvp::RegisterPlugins)
