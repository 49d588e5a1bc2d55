#pragma once
// The contract every GoalSelector plugin keeps with the mission (goal_selector.h): after a look
// around it finds a goal whose path from the vehicle is clear; its candidates come from usable
// frontier blocks (a blacklisted block is left out); kExhausted exactly when no usable frontier
// block is left; the same goal for the same seed; a return within kStopSlackS of a wall-time budget
// or a cancel. The scene's path_planner and utilities are the selector's (PluginUnderTest::scene;
// `path_planner: null` for a selector that plans its own paths). Join with
//   INSTANTIATE_TEST_SUITE_P(Name, GoalSelectorConformance, ::testing::Values(PluginUnderTest{"name"}),
//   PluginTestName);
#include "mavex/conformance/scene.h"
#include "mavex/core/goal_selector.h"

namespace mavex::conformance {

class GoalSelectorConformance : public ::testing::TestWithParam<PluginUnderTest> {
 protected:
  /// A fresh scene seen from Scene::Start() (none: `look` false) and the selector under test in it.
  void Build(bool look = true);
  GoalRequest Request() const;
  GoalResult Select(const GoalRequest& request, const StopCondition& stop, double* elapsed_s = nullptr);

  std::unique_ptr<Scene> scene_;
  Handle<GoalSelector> selector_;
};

}  // namespace mavex::conformance
