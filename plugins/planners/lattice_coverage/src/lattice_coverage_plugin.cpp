// Plugin glue: the `lattice_coverage` PathPlanner over CoveragePlanner (coverage_path.h, seed 000
// §II-C) with the Context's vehicle, map, the named marginal utility (zbuffer_coverage), the
// lattice keys and the plugin's seed. Waypoints carry the lattice headings (plans_yaw).
#include "coverage_path.h"
#include "mavex/core/context.h"
#include "mavex/core/errors.h"
#include "mavex/core/plugin.h"

namespace mavex::lattice {
namespace {

Utility& MarginalUtility(const Context& context, const std::string& name) {
  Utility& u = context.utility(name);
  if (!u.specs().marginal) {
    throw ConfigError(
        context.block + ".utility: the utility '" + name +
        "' is not marginal (it ignores the states before); lattice_coverage needs one that is (type zbuffer_coverage)");
  }
  return u;
}

class LatticeCoveragePlanner final : public PathPlanner {
 public:
  LatticeCoveragePlanner(const LatticeCoverageConfig& config, const Context& context)
      : PathPlanner(PlannerSpecs{true, true, false}),
        planner_(config, MakeSetup(config.lattice, context), context.vehicle(), context.map(),
                 MarginalUtility(context, config.utility.name), context.PluginSeed()) {}

 private:
  PlanResult DoPlan(const PlanRequest& request, const StopCondition& stop) override {
    return planner_.Plan(request, stop);
  }
  CoveragePlanner planner_;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddPathPlanner<LatticeCoveragePlanner, LatticeCoverageConfig>(
      "lattice_coverage",
      "seed 000: coverage paths through the state lattice, orienteering over sampled states weighted by Alg. 2 within "
      "kappa l_min");
}

}  // namespace
}  // namespace mavex::lattice

MAVEX_PLUGIN_LIBRARY(mavex::lattice::RegisterPlugins)
