// Plugin glue: the `frontier_entropy` GoalSelector over SampleCandidates and SelectByEntropy,
// with the Context's map, vehicle, path planner, the named utility, the exploration bounds and the
// sampling band.
#include <cmath>

#include "frontier_entropy.h"
#include "mavex/core/context.h"
#include "mavex/core/errors.h"
#include "mavex/core/plugin.h"
#include "mavex/core/sensor.h"

namespace mavex::frontier_entropy {
namespace {

Utility& YawUtility(const Context& context, const std::string& name) {
  Utility& utility = context.utility(name);
  if (!utility.specs().optimises_yaw) {
    throw ConfigError(context.block + ".utility: the utility '" + name +
                      "' does not choose a yaw; frontier_entropy needs one that does (type sparse_entropy)");
  }
  return utility;
}

class FrontierEntropySelector final : public GoalSelector {
 public:
  FrontierEntropySelector(const FrontierEntropyConfig& config, const Context& context)
      : config_(config),
        map_(context.map()),
        inputs_{context.path_planner(), context.vehicle(), YawUtility(context, config.utility.name),
                config.min_turn_deg ? *config.min_turn_deg * M_PI / 180.0 : 0.5 * context.sensor().specs().hfov_rad},
        area_(context.sampling_region()),
        rng_(context.PluginSeed()) {}

 private:
  GoalResult DoSelect(const GoalRequest& request, const StopCondition& stop) override {
    const int threshold = config_.min_frontier_voxels.value_or(request.min_frontier_voxels);
    const std::vector<Candidate> candidates =
        SampleCandidates(map_, request, area_, config_.candidates, threshold, rng_);
    const SelectOptions options{config_.plan_only_possible_winners, config_.optimise_path_yaws,
                                config_.trade_yaw_for_time, config_.min_entropy_bits};
    return SelectByEntropy(candidates, request, inputs_, options, stop);
  }

  FrontierEntropyConfig config_;
  const Map& map_;
  SelectionInputs inputs_;
  SamplingRegion area_;
  std::mt19937_64 rng_;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddGoalSelector<FrontierEntropySelector, FrontierEntropyConfig>(
      "frontier_entropy",
      "Dai et al. 2020: candidates from frontier blocks, utility = entropy of the best yaw / travel time");
}

}  // namespace
}  // namespace mavex::frontier_entropy

MAVEX_PLUGIN_LIBRARY(mavex::frontier_entropy::RegisterPlugins)
