#include "mavex/conformance/goal_selector_conformance.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>

#include "mavex/core/errors.h"

namespace mavex::conformance {

// A program that links every suite and instantiates only its own role's is no failure.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(GoalSelectorConformance);
namespace {

std::vector<std::uint64_t> UsableMortons(const Map& map, const GoalRequest& request) {
  std::vector<std::uint64_t> mortons;
  for (const FrontierBlock* block : UsableFrontierBlocks(map, request)) mortons.push_back(block->morton);
  return mortons;
}

}  // namespace

void GoalSelectorConformance::Build(bool look) {
  selector_.reset();
  scene_ = std::make_unique<Scene>(GetParam().scene);
  if (look) scene_->LookAround(Scene::Start());
  scene_->vehicle().Reset(Scene::Start());
  selector_ = scene_->Create<GoalSelector>(GetParam(), "goal_selector");
}

GoalRequest GoalSelectorConformance::Request() const {
  GoalRequest request;
  request.current_W = Scene::Start();
  request.time_s = 1.0;
  return request;
}

GoalResult GoalSelectorConformance::Select(const GoalRequest& request, const StopCondition& stop, double* elapsed_s) {
  const auto start = std::chrono::steady_clock::now();
  GoalResult result = selector_->Select(request, stop);
  if (elapsed_s) *elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

TEST_P(GoalSelectorConformance, FindsAGoalWithAClearPathAfterALookAround) {
  Build();
  const GoalRequest request = Request();
  const GoalResult goal = Select(request, StopCondition::AfterWallTime(10.0));
  ASSERT_EQ(goal.status, GoalResult::Status::kFound) << ToString(goal.status) << ": " << goal.message;
  const Map& map = scene_->map();
  const double radius = goal.path_W.radius_m > 0.0
                            ? goal.path_W.radius_m
                            : scene_->vehicle().specs().PlanningRadiusM(map.specs().resolution_m);
  for (std::size_t i = 1; i < goal.path_W.waypoints_W.size(); ++i) {
    EXPECT_NE(
        map.SweptSphereState(goal.path_W.waypoints_W[i - 1].position_W, goal.path_W.waypoints_W[i].position_W, radius),
        VoxelState::kOccupied)
        << "segment " << i << " of the goal's path meets occupied space";
  }
  EXPECT_TRUE(scene_->bounds().Contains(goal.goal_W.position_W)) << "a goal outside the exploration bounds";
  EXPECT_TRUE(std::isfinite(selector_->CurrentUtility(goal)));
  const std::vector<std::uint64_t> usable = UsableMortons(map, request);
  if (goal.target_block != 0) {
    EXPECT_TRUE(std::binary_search(usable.begin(), usable.end(), goal.target_block)) << "the target is no usable block";
  }
  for (const GoalCandidate& c : goal.candidates) {
    EXPECT_TRUE(c.pose_W.IsFinite());
    EXPECT_TRUE(std::isfinite(c.utility));
    if (c.block != 0) {
      EXPECT_TRUE(std::binary_search(usable.begin(), usable.end(), c.block)) << "a candidate of no usable block";
    }
  }
}

TEST_P(GoalSelectorConformance, LeavesBlacklistedBlocksOut) {
  Build();
  GoalRequest request = Request();
  const GoalResult first = Select(request, StopCondition::AfterWallTime(10.0));
  ASSERT_EQ(first.status, GoalResult::Status::kFound) << first.message;
  if (first.target_block == 0) GTEST_SKIP() << "the selector names no target block";
  request.blacklisted_blocks = {first.target_block};
  const GoalResult second = Select(request, StopCondition::AfterWallTime(10.0));
  EXPECT_NE(second.target_block, first.target_block);
  for (const GoalCandidate& c : second.candidates) EXPECT_NE(c.block, first.target_block);
}

TEST_P(GoalSelectorConformance, IsExhaustedExactlyWhenNoUsableFrontierIsLeft) {
  Build(false);  // a map that knows nothing has no frontier
  ASSERT_TRUE(scene_->map().FrontierBlocks().empty());
  EXPECT_EQ(Select(Request(), StopCondition::AfterWallTime(10.0)).status, GoalResult::Status::kExhausted);
  Build();
  GoalRequest request = Request();
  for (const FrontierBlock& block : scene_->map().FrontierBlocks()) request.blacklisted_blocks.push_back(block.morton);
  ASSERT_FALSE(request.blacklisted_blocks.empty());
  EXPECT_EQ(Select(request, StopCondition::AfterWallTime(10.0)).status, GoalResult::Status::kExhausted)
      << "every block blacklisted";
  request.blacklisted_blocks.clear();
  request.min_frontier_voxels = 1 << 20;
  EXPECT_EQ(Select(request, StopCondition::AfterWallTime(10.0)).status, GoalResult::Status::kExhausted)
      << "no block big enough";
}

TEST_P(GoalSelectorConformance, TheSameSeedGivesTheSameGoal) {
  Build();
  const GoalResult a = Select(Request(), StopCondition::Never());
  Build();
  const GoalResult b = Select(Request(), StopCondition::Never());
  ASSERT_EQ(a.status, b.status);
  EXPECT_EQ(a.goal_W.position_W, b.goal_W.position_W);
  EXPECT_EQ(a.goal_W.yaw_rad, b.goal_W.yaw_rad);
  EXPECT_EQ(a.target_block, b.target_block);
  ASSERT_EQ(a.path_W.waypoints_W.size(), b.path_W.waypoints_W.size());
  for (std::size_t i = 0; i < a.path_W.waypoints_W.size(); ++i)
    EXPECT_EQ(a.path_W.waypoints_W[i].position_W, b.path_W.waypoints_W[i].position_W);
}

TEST_P(GoalSelectorConformance, ReturnsWithinTheSlackOfABudgetOrACancel) {
  Build();
  double elapsed_s = 0.0;
  const double budget_s = 0.05;
  const GoalResult budgeted = Select(Request(), StopCondition::AfterWallTime(budget_s), &elapsed_s);
  EXPECT_LE(elapsed_s, budget_s + kStopSlackS) << ToString(budgeted.status);
  EXPECT_NE(budgeted.status, GoalResult::Status::kExhausted)
      << "frontiers are left: a stopped selection is not exhausted";
  std::atomic<bool> cancel{true};
  const GoalResult cancelled = Select(Request(), StopCondition().WithCancelFlag(&cancel), &elapsed_s);
  EXPECT_LE(elapsed_s, kStopSlackS) << ToString(cancelled.status);
  EXPECT_NE(cancelled.status, GoalResult::Status::kExhausted)
      << "frontiers are left: a stopped selection is not exhausted";
}

TEST_P(GoalSelectorConformance, RejectsANonFinitePose) {
  Build();
  GoalRequest request = Request();
  request.current_W.yaw_rad = NAN;
  EXPECT_THROW((void)selector_->Select(request, StopCondition::Never()), UsageError);
}

}  // namespace mavex::conformance
