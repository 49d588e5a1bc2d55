// The post-conditions the non-virtual public calls check after a plugin's hook (postconditions.h):
// each broken promise is a RuntimeError that says what was wrong.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "mavex/core/errors.h"
#include "mavex/core/goal_selector.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "mavex/core/vehicle.h"

namespace mavex {
namespace {

using ::testing::HasSubstr;

// Answers whatever `answer` makes of the request.
class ScriptedPlanner final : public PathPlanner {
 public:
  ScriptedPlanner() : PathPlanner(PlannerSpecs{}) {}
  std::function<PlanResult(const PlanRequest&)> answer;

 private:
  PlanResult DoPlan(const PlanRequest& request, const StopCondition&) override { return answer(request); }
};

PlanResult Found(std::vector<Pose> waypoints, PlanResult::Status status = PlanResult::Status::kFound) {
  PlanResult result;
  result.status = status;
  result.path_W.waypoints_W = std::move(waypoints);
  return result;
}

std::string PlanError(ScriptedPlanner& planner, const PlanRequest& request) {
  try {
    (void)planner.Plan(request, StopCondition::Never());
  } catch (const RuntimeError& e) {
    return e.what();
  }
  return "";
}

TEST(Postconditions, APlanIsAPathFromTheStartAndAFoundOneEndsAtTheGoal) {
  ScriptedPlanner planner;
  PlanRequest request;
  request.start_W = Pose({0, 0, 1}, 0);
  request.goal_W = Pose({2, 0, 1}, 0);
  const Pose mid({1, 0, 1}, 0);

  planner.answer = [&](const PlanRequest& r) { return Found({r.start_W, mid, r.goal_W}); };
  EXPECT_EQ(PlanError(planner, request), "");
  planner.answer = [&](const PlanRequest& r) { return Found({r.start_W, mid}, PlanResult::Status::kPartial); };
  EXPECT_EQ(PlanError(planner, request), "");  // a partial plan stops short

  planner.answer = [&](const PlanRequest&) { return Found({}); };
  EXPECT_THAT(PlanError(planner, request), HasSubstr("found plan: the path is empty"));
  planner.answer = [&](const PlanRequest& r) { return Found({mid, r.goal_W}); };
  EXPECT_THAT(PlanError(planner, request), HasSubstr("the path starts at (1, 0, 1), not at the start (0, 0, 1)"));
  planner.answer = [&](const PlanRequest& r) { return Found({r.start_W, mid}); };
  EXPECT_THAT(PlanError(planner, request), HasSubstr("found plan ends at (1, 0, 1), not at the goal (2, 0, 1)"));
  planner.answer = [&](const PlanRequest& r) { return Found({r.start_W, Pose({NAN, 0, 1}, 0), r.goal_W}); };
  EXPECT_THAT(PlanError(planner, request), HasSubstr("a waypoint is not finite"));
  planner.answer = [&](const PlanRequest& r) {
    PlanResult result = Found({r.start_W, r.goal_W});
    result.cost_s = NAN;
    return result;
  };
  EXPECT_THAT(PlanError(planner, request), HasSubstr("cost"));
  planner.answer = [&](const PlanRequest& r) { return Found({r.start_W, r.goal_W}, PlanResult::Status::kNoPath); };
  EXPECT_THAT(PlanError(planner, request), HasSubstr("a plan with status no_path holds a path"));
  // PlanMany's results are checked against their own goals.
  planner.answer = [&](const PlanRequest& r) { return Found({r.start_W, mid}); };
  EXPECT_THROW((void)planner.PlanMany(request.start_W, {request.goal_W}, StopCondition::Never()), RuntimeError);
}

class ScriptedSelector final : public GoalSelector {
 public:
  std::function<GoalResult(const GoalRequest&)> answer;

 private:
  GoalResult DoSelect(const GoalRequest& request, const StopCondition&) override { return answer(request); }
};

TEST(Postconditions, AFoundGoalIsFiniteWithAPathFromTheCurrentPose) {
  ScriptedSelector selector;
  GoalRequest request;
  request.current_W = Pose({0, 0, 1}, 0);
  GoalResult goal;
  goal.status = GoalResult::Status::kFound;
  goal.goal_W = Pose({1, 0, 1}, 0);
  goal.path_W.waypoints_W = {request.current_W, goal.goal_W};
  selector.answer = [&](const GoalRequest&) { return goal; };
  EXPECT_NO_THROW((void)selector.Select(request, StopCondition::Never()));
  goal.path_W.waypoints_W.erase(goal.path_W.waypoints_W.begin());
  EXPECT_THROW((void)selector.Select(request, StopCondition::Never()), RuntimeError);
  goal.path_W.waypoints_W = {request.current_W, goal.goal_W};
  goal.utility = INFINITY;
  EXPECT_THROW((void)selector.Select(request, StopCondition::Never()), RuntimeError);
  goal.status = GoalResult::Status::kNoReachable;  // nothing is promised then
  EXPECT_NO_THROW((void)selector.Select(request, StopCondition::Never()));
}

class ScriptedSensor final : public Sensor {
 public:
  ScriptedSensor() : Sensor(Specs()) {}
  std::function<void(DepthFrame&)> render;
  static SensorSpecs Specs() {
    SensorSpecs specs;
    specs.intrinsics = CameraIntrinsics::FromHorizontalFov(8, 6, M_PI / 2.0);
    specs.max_range_m = 5.0;
    return specs;
  }

 private:
  void DoRender(DepthFrame& frame) override { render(frame); }
};

TEST(Postconditions, AFrameKeepsItsSizeAndDepthsInRange) {
  ScriptedSensor sensor;
  sensor.render = [](DepthFrame& f) { f.depth_m[3] = 5.0f; };
  EXPECT_NO_THROW(sensor.Render(Pose(), 0.0));
  sensor.render = [](DepthFrame& f) { f.depth_m[3] = -1.0f; };
  EXPECT_THROW(sensor.Render(Pose(), 0.0), RuntimeError);
  sensor.render = [](DepthFrame& f) { f.depth_m[3] = 5.5f; };
  EXPECT_THROW(sensor.Render(Pose(), 0.0), RuntimeError);
  sensor.render = [](DepthFrame& f) { f.depth_m.pop_back(); };
  EXPECT_THROW(sensor.Render(Pose(), 0.0), RuntimeError);
}

class ScriptedVehicle final : public Vehicle {
 public:
  ScriptedVehicle() : Vehicle(VehicleSpecs{1.0, 1.0, 0.5, 0.2}) {}
  VehicleStep step;
  double segment_s = 1.0;

 private:
  void DoReset(const Pose& p) override { pose_ = p; }
  void DoFollow(const Path&) override {}
  VehicleStep DoAdvance(double) override { return step; }
  const Pose& DoPose() const override { return pose_; }
  bool DoIdle() const override { return true; }
  std::size_t DoNextWaypoint() const override { return 0; }
  double DoSegmentTimeS(const Pose&, const Pose&) const override { return segment_s; }
  Pose pose_;
};

TEST(Postconditions, AStepCoversAtMostItsDtAndTimesAreNotNegative) {
  ScriptedVehicle vehicle;
  vehicle.step.elapsed_s = 0.1;
  EXPECT_NO_THROW(vehicle.Advance(0.1));
  vehicle.step.elapsed_s = 0.2;
  EXPECT_THAT([&] { vehicle.Advance(0.1); }, ::testing::ThrowsMessage<RuntimeError>(HasSubstr("the step covered 0.2")));
  vehicle.step.elapsed_s = 0.1;
  vehicle.step.distance_m = -1.0;
  EXPECT_THROW(vehicle.Advance(0.1), RuntimeError);
  vehicle.segment_s = INFINITY;  // a segment it cannot fly
  EXPECT_NO_THROW((void)vehicle.SegmentTimeS(Pose(), Pose()));
  vehicle.segment_s = -1.0;
  EXPECT_THROW((void)vehicle.SegmentTimeS(Pose(), Pose()), RuntimeError);
}

class ScriptedUtility final : public Utility {
 public:
  ScriptedUtility() : Utility(UtilitySpecs{"voxels", false, false}) {}
  double value = 1.0;

 private:
  UtilityResult DoEvaluate(const UtilityRequest& request) override { return {value, request.view_W.yaw_rad, {}}; }
};

TEST(Postconditions, AUtilityIsFiniteAndNotNegative) {
  ScriptedUtility utility;
  EXPECT_NO_THROW(utility.Evaluate(UtilityRequest{}));
  for (const double bad : {-1.0, double(NAN), double(INFINITY)}) {
    utility.value = bad;
    EXPECT_THROW(utility.Evaluate(UtilityRequest{}), RuntimeError) << bad;
  }
}

}  // namespace
}  // namespace mavex
