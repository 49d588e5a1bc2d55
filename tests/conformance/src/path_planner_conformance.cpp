#include "mavex/conformance/path_planner_conformance.h"

#include <atomic>
#include <chrono>
#include <cmath>

#include "mavex/core/errors.h"

namespace mavex::conformance {

// A program that links every suite and instantiates only its own role's is no failure.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(PathPlannerConformance);
namespace {

PlanRequest Request(const Pose& goal) {
  PlanRequest request;
  request.start_W = Scene::Start();
  request.goal_W = goal;
  return request;
}

// Inside the divider, south of the door.
const Pose kInWall(Eigen::Vector3d(4.0, 1.0, 1.0), 0.0);
// A known free pocket in room B that no known free space leads to: the hardest query.
const Pose kPocket(Eigen::Vector3d(6.5, 1.5, 1.0), 0.0);

}  // namespace

void PathPlannerConformance::SetUp() {
  scene_ = std::make_unique<Scene>(GetParam().scene);
  scene_->LookAround(Scene::Start());
  scene_->map().MarkFree(kPocket.position_W, 0.6);
}

Handle<PathPlanner> PathPlannerConformance::Make() { return scene_->Create<PathPlanner>(GetParam(), "path_planner"); }

PlanResult PathPlannerConformance::Plan(PathPlanner& planner, const PlanRequest& request, const StopCondition& stop,
                                        double* elapsed_s) {
  const auto start = std::chrono::steady_clock::now();
  PlanResult result = planner.Plan(request, stop);
  if (elapsed_s) *elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

::testing::AssertionResult PathPlannerConformance::Clear(const Path& path) {
  const Map& map = scene_->map();
  const double radius =
      path.radius_m > 0.0 ? path.radius_m : scene_->vehicle().specs().PlanningRadiusM(map.specs().resolution_m);
  for (std::size_t i = 1; i < path.waypoints_W.size(); ++i) {
    const Eigen::Vector3d &a = path.waypoints_W[i - 1].position_W, &b = path.waypoints_W[i].position_W;
    if (map.SweptSphereState(a, b, radius) == VoxelState::kOccupied) {
      return ::testing::AssertionFailure() << "segment " << i << " from " << a.transpose() << " to " << b.transpose()
                                           << " meets occupied space at radius " << radius;
    }
  }
  return ::testing::AssertionSuccess();
}

TEST_P(PathPlannerConformance, FindsAClearPathThroughKnownFreeSpaceAtTheVehiclesCost) {
  const Handle<PathPlanner> planner = Make();
  const PlanResult result = Plan(*planner, Request(Scene::NearGoal()), StopCondition::Never());
  ASSERT_EQ(result.status, PlanResult::Status::kFound) << result.message;
  EXPECT_TRUE(Clear(result.path_W));
  EXPECT_NEAR(result.length_m, result.path_W.LengthM(), 1e-9);
  const double time_s = scene_->vehicle().PathTimeS(result.path_W);
  EXPECT_NEAR(result.cost_s, time_s, 1e-6 * std::max(1.0, time_s)) << "cost_s is the vehicle's time along the path";
}

TEST_P(PathPlannerConformance, RefusesAGoalInsideAWall) {
  const Handle<PathPlanner> planner = Make();
  const PlanResult result = Plan(*planner, Request(kInWall), StopCondition::Never());
  EXPECT_FALSE(result.ok()) << ToString(result.status) << ": " << result.message;
}

TEST_P(PathPlannerConformance, ThePartialPathToAnUnsafeGoalIsClear) {
  const Handle<PathPlanner> planner = Make();
  PlanRequest request = Request(kInWall);
  request.allow_partial = true;
  const PlanResult result = Plan(*planner, request, StopCondition::AfterWallTime(2.0));
  EXPECT_NE(result.status, PlanResult::Status::kFound) << "a goal inside a wall cannot be reached";
  if (result.ok()) {
    EXPECT_TRUE(Clear(result.path_W));
  }
}

TEST_P(PathPlannerConformance, TheSameSeedGivesTheSamePath) {
  const Handle<PathPlanner> a = Make(), b = Make();
  const PlanResult ra = Plan(*a, Request(Scene::NearGoal()), StopCondition::Never());
  const PlanResult rb = Plan(*b, Request(Scene::NearGoal()), StopCondition::Never());
  ASSERT_EQ(ra.status, rb.status);
  ASSERT_EQ(ra.path_W.waypoints_W.size(), rb.path_W.waypoints_W.size());
  for (std::size_t i = 0; i < ra.path_W.waypoints_W.size(); ++i) {
    EXPECT_EQ(ra.path_W.waypoints_W[i].position_W, rb.path_W.waypoints_W[i].position_W) << "waypoint " << i;
    EXPECT_EQ(ra.path_W.waypoints_W[i].yaw_rad, rb.path_W.waypoints_W[i].yaw_rad) << "waypoint " << i;
  }
}

TEST_P(PathPlannerConformance, ReturnsWithinTheSlackOfAWallTimeBudget) {
  const Handle<PathPlanner> planner = Make();
  const double budget_s = 0.1;
  double elapsed_s = 0.0;
  const PlanResult result = Plan(*planner, Request(kPocket), StopCondition::AfterWallTime(budget_s), &elapsed_s);
  EXPECT_LE(elapsed_s, budget_s + kStopSlackS) << ToString(result.status);
  EXPECT_NE(result.status, PlanResult::Status::kFound) << "no known free space leads into the pocket";
}

TEST_P(PathPlannerConformance, ReturnsWithinTheSlackOfACancel) {
  const Handle<PathPlanner> planner = Make();
  std::atomic<bool> cancel{true};
  double elapsed_s = 0.0;
  const PlanResult result = Plan(*planner, Request(kPocket), StopCondition().WithCancelFlag(&cancel), &elapsed_s);
  EXPECT_LE(elapsed_s, kStopSlackS) << ToString(result.status);
}

TEST_P(PathPlannerConformance, PlanManyAnswersEveryGoalAsItsOwnPlan) {
  const Handle<PathPlanner> planner = Make();
  const std::vector<Pose> goals{Scene::NearGoal(), kInWall, Pose(Eigen::Vector3d(1.0, 4.0, 1.0), 1.0)};
  const std::vector<PlanResult> results = planner->PlanMany(Scene::Start(), goals, StopCondition::AfterWallTime(5.0));
  ASSERT_EQ(results.size(), goals.size());
  EXPECT_EQ(results[0].status, PlanResult::Status::kFound) << results[0].message;
  EXPECT_FALSE(results[1].ok());
  for (const PlanResult& result : results) {
    if (result.ok()) {
      EXPECT_TRUE(Clear(result.path_W));
    }
  }
}

TEST_P(PathPlannerConformance, RejectsANonFiniteRequest) {
  const Handle<PathPlanner> planner = Make();
  EXPECT_THROW((void)planner->Plan(Request(Pose(Eigen::Vector3d(NAN, 1, 1), 0)), StopCondition::Never()), UsageError);
}

}  // namespace mavex::conformance
