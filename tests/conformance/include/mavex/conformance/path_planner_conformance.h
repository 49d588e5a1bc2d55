#pragma once
// The contract every PathPlanner plugin keeps (path_planner.h): in a map seen from the start it
// finds a path through known free space whose every segment is clear at its radius, costs what
// the vehicle says it takes, refuses a goal inside a wall, answers the same for the same seed,
// and returns within kStopSlackS of a wall-time budget or a cancel. Join with
//   INSTANTIATE_TEST_SUITE_P(Name, PathPlannerConformance, ::testing::Values(PluginUnderTest{"name", "{params}"}),
//   PluginTestName);
// Planners that fly at a fixed height are asked at z = 1 m (Scene::Start()).
#include "mavex/conformance/scene.h"

namespace mavex::conformance {

class PathPlannerConformance : public ::testing::TestWithParam<PluginUnderTest> {
 protected:
  void SetUp() override;
  /// A fresh planner of the plugin under test in a fresh scene seen from Scene::Start().
  Handle<PathPlanner> Make();
  /// Plans with `stop`, measuring the wall time it took into `elapsed_s`.
  PlanResult Plan(PathPlanner& planner, const PlanRequest& request, const StopCondition& stop,
                  double* elapsed_s = nullptr);
  /// Every segment of the path clear of occupied space at the radius it was planned with.
  ::testing::AssertionResult Clear(const Path& path);

  std::unique_ptr<Scene> scene_;
};

}  // namespace mavex::conformance
