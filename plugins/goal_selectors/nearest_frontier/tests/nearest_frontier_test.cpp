#include "nearest_frontier.h"

#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "grid_map.h"

namespace mavex::nearest_frontier {
namespace {

class PointVehicle final : public Vehicle {
 public:
  PointVehicle() : Vehicle(VehicleSpecs{1.0, 1.0, 0.5, 0.2}) {}

 private:
  void DoReset(const Pose& p) override { pose_ = p; }
  void DoFollow(const Path&) override {}
  VehicleStep DoAdvance(double) override { return {}; }
  const Pose& DoPose() const override { return pose_; }
  bool DoIdle() const override { return true; }
  std::size_t DoNextWaypoint() const override { return 0; }
  double DoSegmentTimeS(const Pose& a, const Pose& b) const override {
    return std::max((b.position_W - a.position_W).norm(), YawDistance(a.yaw_rad, b.yaw_rad));
  }
  Pose pose_;
};

// Answers with a path through `via(goal)` (a detour) or fails where `blocked(goal)`.
class ScriptedPlanner final : public PathPlanner {
 public:
  std::function<Eigen::Vector3d(const Eigen::Vector3d&)> via = [](const Eigen::Vector3d& g) { return g; };
  std::function<bool(const Eigen::Vector3d&)> blocked = [](const Eigen::Vector3d&) { return false; };
  int calls = 0;
  ScriptedPlanner() : PathPlanner(PlannerSpecs{}) {}

 private:
  PlanResult DoPlan(const PlanRequest& request, const StopCondition&) override {
    ++calls;
    PlanResult result;
    if (blocked(request.goal_W.position_W)) return result;
    result.status = PlanResult::Status::kFound;
    result.path_W.waypoints_W = {request.start_W, Pose(via(request.goal_W.position_W), 0.0), request.goal_W};
    return result;
  }
};

const Aabb kBounds{{0.0, 0.0, 0.0}, {8.0, 8.0, 3.2}};

// A walled, known half (x < 4) open to the unknown half: frontier voxels at x = 3.95.
std::unique_ptr<testing::GridMap> HalfKnown() {
  auto map = std::make_unique<testing::GridMap>(kBounds, 0.1);
  map->Fill(Aabb{{0.0, 0.0, 0.0}, {4.0, 8.0, 3.2}}, VoxelState::kOccupied);
  map->Fill(Aabb{{0.3, 0.3, 0.3}, {4.0, 7.7, 2.9}}, VoxelState::kFree);
  return map;
}

GoalRequest At(const Eigen::Vector3d& p) {
  GoalRequest request;
  request.current_W = Pose(p, 0.0);
  return request;
}

TEST(FrontierTargets, NearestFirstInsideTheBoundsAndBandWithoutBlacklistedOrSmallBlocks) {
  const auto map = HalfKnown();
  GoalRequest request = At({2.0, 2.0, 1.5});
  const Area area{Aabb{{0.0, 0.0, 0.0}, {8.0, 6.0, 3.2}}, 1.2, 2.0};
  const std::vector<FrontierTarget> targets = FrontierTargets(*map, request, area);
  ASSERT_FALSE(targets.empty());
  for (std::size_t i = 0; i < targets.size(); ++i) {
    EXPECT_NEAR(targets[i].voxel_W.x(), 3.95, 1e-9);
    EXPECT_LE(targets[i].voxel_W.y(), 6.0);  // the bounds cut y > 6
    EXPECT_GE(targets[i].goal_W.z(), 1.2);
    EXPECT_LE(targets[i].goal_W.z(), 2.0);
    if (i > 0) EXPECT_LE(targets[i - 1].distance_m, targets[i].distance_m);
  }
  EXPECT_NEAR(targets.front().voxel_W.y(), 2.0, 0.051);
  EXPECT_NEAR(targets.front().goal_W.z(), 1.5, 0.051);

  request.blacklisted_blocks = {targets.front().block};
  const auto without = FrontierTargets(*map, request, area);
  EXPECT_EQ(without.size(), targets.size() - 1);
  for (const FrontierTarget& t : without) EXPECT_NE(t.block, targets.front().block);
  request.min_frontier_voxels = 1000;  // more than a block holds
  EXPECT_TRUE(FrontierTargets(*map, request, area).empty());
}

TEST(SelectNearest, TakesTheShortestFlightNotTheNearestStraightLine) {
  const auto map = HalfKnown();
  const GoalRequest request = At({2.0, 2.0, 1.5});
  const std::vector<FrontierTarget> targets = FrontierTargets(*map, request, Area{kBounds, 1.2, 2.0});
  ScriptedPlanner planner;
  PointVehicle vehicle;
  // The nearest target is reachable only by a 10 m detour; the others directly.
  const Eigen::Vector3d nearest = targets.front().goal_W;
  planner.via = [&](const Eigen::Vector3d& g) { return g == nearest ? Eigen::Vector3d(2.0, 7.0, 1.5) : g; };
  const GoalResult result = SelectNearest(targets, request, planner, vehicle, 50, StopCondition::Never());
  ASSERT_EQ(result.status, GoalResult::Status::kFound);
  EXPECT_NE(result.target_block, targets.front().block);
  EXPECT_EQ(result.target_block, targets[1].block);
  // The bound stops the search: targets farther than the best flight are never planned to.
  EXPECT_LT(planner.calls, static_cast<int>(targets.size()));
  EXPECT_EQ(static_cast<int>(result.candidates.size()), planner.calls);
  // Yaws: travel direction, then facing the frontier voxel (+x).
  EXPECT_NEAR(result.path_W.waypoints_W.back().yaw_rad, 0.0, 0.6);
}

TEST(SelectNearest, StraightLinesNeedOnePlanAndFailuresAreReported) {
  const auto map = HalfKnown();
  const GoalRequest request = At({2.0, 2.0, 1.5});
  const std::vector<FrontierTarget> targets = FrontierTargets(*map, request, Area{kBounds, 1.2, 2.0});
  PointVehicle vehicle;
  ScriptedPlanner direct;
  EXPECT_EQ(SelectNearest(targets, request, direct, vehicle, 50, StopCondition::Never()).target_block, targets.front().block);
  EXPECT_EQ(direct.calls, 1);

  ScriptedPlanner nothing;
  nothing.blocked = [](const Eigen::Vector3d&) { return true; };
  const GoalResult none = SelectNearest(targets, request, nothing, vehicle, 5, StopCondition::Never());
  EXPECT_EQ(none.status, GoalResult::Status::kNoReachable);
  EXPECT_EQ(nothing.calls, 5);
  EXPECT_EQ(none.candidates.size(), 5u);
  EXPECT_EQ(SelectNearest({}, request, direct, vehicle, 5, StopCondition::Never()).status, GoalResult::Status::kExhausted);
}

}  // namespace
}  // namespace mavex::nearest_frontier
