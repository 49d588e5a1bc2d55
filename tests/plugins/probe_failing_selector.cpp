// A goal selector that fails mid-run: it sends the vehicle on short hops, then throws a mavex
// RuntimeError at its `fail_at`-th selection — to check a run that ends in a plugin error keeps
// its rows and says so in summary.json.
#include "mavex/core/context.h"
#include "mavex/core/errors.h"
#include "mavex/core/goal_selector.h"
#include "mavex/core/plugin.h"

namespace probe {

struct FailingConfig {
  int fail_at = 3;
  template <class V>
  void Visit(V& v) {
    v("fail_at", fail_at, "selection that throws").AtLeast(1);
  }
};

class FailingSelector final : public mavex::GoalSelector {
 public:
  FailingSelector(const FailingConfig& config, const mavex::Context&) : fail_at_(config.fail_at) {}

 private:
  mavex::GoalResult DoSelect(const mavex::GoalRequest& request, const mavex::StopCondition&) override {
    if (++selections_ >= fail_at_) throw mavex::RuntimeError("probe selector failed at selection " + std::to_string(selections_));
    mavex::GoalResult result;
    result.status = mavex::GoalResult::Status::kFound;
    result.goal_W = request.current_W;
    result.goal_W.yaw_rad += 0.5;  // a turn in place: safe anywhere
    result.path_W.waypoints_W = {request.current_W, result.goal_W};
    result.utility = 1.0;
    return result;
  }
  int fail_at_;
  int selections_ = 0;
};

void Register(mavex::Registrar& registrar) {
  registrar.AddGoalSelector<FailingSelector, FailingConfig>("probe_failing_selector", "throws at a given selection");
}

}  // namespace probe

MAVEX_PLUGIN_LIBRARY(probe::Register)
