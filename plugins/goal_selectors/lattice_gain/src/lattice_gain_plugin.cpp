// Plugin glue: the `lattice_gain` GoalSelector over SelectByGain (lattice_gain.h, seed 000
// §II-B) with the Context's map, vehicle, path planner, the named utility (lattice_info_gain) and
// the exploration bounds, and the lattice again at narrow_radius_m for the way out of a room whose
// door the map has narrowed; CurrentUtility re-evaluates the goal's gain, so the mission replans
// when it drops.
#include <cmath>
#include <optional>

#include "lattice_gain.h"
#include "mavex/core/context.h"
#include "mavex/core/errors.h"
#include "mavex/core/goal_selector.h"
#include "mavex/core/plugin.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "mavex/core/vehicle.h"
#include "state_lattice.h"

namespace mavex::lattice {
namespace {

Utility& GainUtility(const Context& context, const std::string& name) {
  Utility& utility = context.utility(name);
  if (!std::isfinite(utility.specs().max_value)) {
    throw ConfigError(
        context.block + ".utility: the utility '" + name +
        "' gives no bound max(I) for lazy evaluation; lattice_gain needs one that does (type lattice_info_gain)");
  }
  return utility;
}

class LatticeGainSelector final : public GoalSelector {
 public:
  LatticeGainSelector(const LatticeGainConfig& config, const Context& context)
      : config_(config),
        map_(context.map()),
        vehicle_(context.vehicle()),
        planner_(context.path_planner()),
        utility_(GainUtility(context, config.utility.name)),
        bounds_W_(context.exploration_bounds_W),
        lattice_(MakeSetup(config.lattice, context), context.vehicle()),
        collision_(lattice_, map_) {
    if (const double r = NarrowRadiusM(config, context.block, vehicle_.specs(), map_.specs().resolution_m); r > 0.0) {
      LatticeSetup setup = lattice_.setup();
      setup.safety_radius_m = r;
      narrow_lattice_.emplace(setup, vehicle_);
      narrow_collision_.emplace(*narrow_lattice_, map_);
    }
  }

 private:
  GoalResult DoSelect(const GoalRequest& request, const StopCondition& stop) override {
    double gain = 0.0;
    GoalResult result = SelectByGain(
        config_,
        GainTools{lattice_, collision_, vehicle_, planner_, utility_, narrow_lattice_ ? &*narrow_lattice_ : nullptr,
                  narrow_collision_ ? &*narrow_collision_ : nullptr},
        map_, bounds_W_, request, stop, &gain);
    if (result.status == GoalResult::Status::kFound) {
      last_goal_ = result.goal_W;
      last_gain_ = gain;
    }
    return result;
  }

  // U1 of the goal with its gain as it is now (the mission replans when it drops).
  double DoCurrentUtility(const GoalResult& goal) override {
    if (last_gain_ <= 0.0 || (goal.goal_W.position_W - last_goal_.position_W).norm() > 1e-9) return goal.utility;
    UtilityRequest view;
    view.view_W = goal.goal_W;
    return goal.utility * utility_.Evaluate(view).value / last_gain_;
  }
  void DoReset() override { last_gain_ = 0.0; }

  LatticeGainConfig config_;
  const Map& map_;
  const Vehicle& vehicle_;
  PathPlanner& planner_;
  Utility& utility_;
  Aabb bounds_W_;
  StateLattice lattice_;
  LatticeCollision collision_;
  std::optional<StateLattice> narrow_lattice_;  // at narrow_radius_m, when there is one
  std::optional<LatticeCollision> narrow_collision_;
  Pose last_goal_;
  double last_gain_ = 0.0;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddGoalSelector<LatticeGainSelector, LatticeGainConfig>(
      "lattice_gain", "Heng et al. 2015: lattice states on frontiers, U1 = I exp(-lambda l), lazily in Dijkstra order");
}

}  // namespace
}  // namespace mavex::lattice

MAVEX_PLUGIN_LIBRARY(mavex::lattice::RegisterPlugins)
