// A goal selector that fails mid-run: it sends the vehicle on short hops, then throws a mavex
// RuntimeError at its `fail_at`-th selection — to check a run that ends in a plugin error keeps
// its rows and says so in summary.json. And one whose paths are blocked as it gives them: a turn
// in place, then `length_m` along the world heading `heading_deg`, through whatever the map holds
// occupied there — to check the mission gives up a block whose path it must drop every time.
// And one that misbehaves at its `at`-th selection: it hangs there, deaf to its stop condition
// (`hang`), or gives a path with a NaN waypoint (`nan_path`) — to check the watchdog and the
// interface's post-conditions. And one that never finds a path (`probe_pathless_selector`): every
// usable frontier block a candidate without one, until none is left — to check what the mission
// makes of a run that cannot go on.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "mavex/core/context.h"
#include "mavex/core/errors.h"
#include "mavex/core/goal_selector.h"
#include "mavex/core/map.h"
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
    if (++selections_ >= fail_at_)
      throw mavex::RuntimeError("probe selector failed at selection " + std::to_string(selections_));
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

struct MisbehavingConfig {
  std::string behaviour = "hang";
  int at = 2;
  template <class V>
  void Visit(V& v) {
    v("behaviour", behaviour, "what it does at selection `at`").OneOf({"hang", "nan_path"});
    v("at", at, "the selection that misbehaves").AtLeast(1);
  }
};

class MisbehavingSelector final : public mavex::GoalSelector {
 public:
  MisbehavingSelector(const MisbehavingConfig& config, const mavex::Context& context)
      : config_(config), logger_(context.logger) {}

 private:
  mavex::GoalResult DoSelect(const mavex::GoalRequest& request, const mavex::StopCondition&) override {
    mavex::GoalResult result;
    result.status = mavex::GoalResult::Status::kFound;
    result.goal_W = request.current_W;
    result.goal_W.yaw_rad += 0.5;
    result.path_W.waypoints_W = {request.current_W, result.goal_W};
    result.utility = 1.0;
    if (++selections_ < config_.at) return result;
    if (config_.behaviour == "hang") {
      if (logger_) logger_->Log(mavex::LogLevel::kWarning, "probe_misbehaving_selector hangs now");
      for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    result.path_W.waypoints_W.back().position_W.x() = std::numeric_limits<double>::quiet_NaN();
    return result;
  }
  MisbehavingConfig config_;
  mavex::Logger* logger_;
  int selections_ = 0;
};

struct BlockedConfig {
  double length_m = 3.0;
  double heading_deg = -45.0;
  template <class V>
  void Visit(V& v) {
    v("length_m", length_m, "length of the path's last leg, m").Positive();
    v("heading_deg", heading_deg, "its heading in the world frame, degrees");
  }
};

class BlockedPathSelector final : public mavex::GoalSelector {
 public:
  BlockedPathSelector(const BlockedConfig& config, const mavex::Context& context)
      : leg_W_(config.length_m * Eigen::Vector3d(std::cos(config.heading_deg * M_PI / 180.0),
                                                 std::sin(config.heading_deg * M_PI / 180.0), 0.0)),
        map_(context.map()) {}

 private:
  mavex::GoalResult DoSelect(const mavex::GoalRequest& request, const mavex::StopCondition&) override {
    mavex::GoalResult result;
    for (const mavex::FrontierBlock& block : map_.FrontierBlocks()) {
      if (std::binary_search(request.blacklisted_blocks.begin(), request.blacklisted_blocks.end(), block.morton))
        continue;
      const mavex::Pose& at = request.current_W;
      mavex::Pose turned = at;
      turned.yaw_rad += 0.3;
      mavex::Pose end = at;
      end.position_W += leg_W_;
      result.status = mavex::GoalResult::Status::kFound;
      result.path_W.waypoints_W = {at, turned, end};
      result.goal_W = end;
      result.target_block = block.morton;
      result.utility = 1.0;
      return result;
    }
    result.status = mavex::GoalResult::Status::kExhausted;
    result.message = "every frontier block given up";
    return result;
  }
  Eigen::Vector3d leg_W_;
  const mavex::Map& map_;
};

struct PathlessConfig {
  template <class V>
  void Visit(V&) {}
};

class PathlessSelector final : public mavex::GoalSelector {
 public:
  PathlessSelector(const PathlessConfig&, const mavex::Context& context) : map_(context.map()) {}

 private:
  mavex::GoalResult DoSelect(const mavex::GoalRequest& request, const mavex::StopCondition&) override {
    mavex::GoalResult result;
    result.status = mavex::GoalResult::Status::kExhausted;
    result.message = "every frontier block given up";
    for (const mavex::FrontierBlock* block : mavex::UsableFrontierBlocks(map_, request)) {
      mavex::GoalCandidate c;
      c.block = block->morton;
      c.plan_status = mavex::PlanResult::Status::kNoPath;
      c.counts_against_block = false;  // the probe's failure, not the block's
      result.candidates.push_back(c);
      result.status = mavex::GoalResult::Status::kNoReachable;
      result.message = "the probe finds no path";
    }
    return result;
  }
  const mavex::Map& map_;
};

void Register(mavex::Registrar& registrar) {
  registrar.AddGoalSelector<FailingSelector, FailingConfig>("probe_failing_selector", "throws at a given selection");
  registrar.AddGoalSelector<FailingSelector, FailingConfig>("probe/failing", "the same under a vendor/name");
  registrar.AddGoalSelector<BlockedPathSelector, BlockedConfig>("probe_blocked_path_selector",
                                                                "paths blocked as given");
  registrar.AddGoalSelector<MisbehavingSelector, MisbehavingConfig>("probe_misbehaving_selector",
                                                                    "hangs or gives a NaN path");
  registrar.AddGoalSelector<PathlessSelector, PathlessConfig>("probe_pathless_selector", "never finds a path");
}

}  // namespace probe

MAVEX_PLUGIN_LIBRARY(probe::Register)
