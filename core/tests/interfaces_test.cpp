// The checks every implementation gets from the non-virtual public calls, and the reference
// GridMap's answers on hand-made maps.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "grid_map.h"
#include "mavex/core/errors.h"
#include "mavex/core/goal_selector.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "mavex/core/vehicle.h"

namespace mavex {
namespace {

using testing::GridMap;
using ::testing::HasSubstr;

std::unique_ptr<GridMap> RoomWithWall() {
  // 4 x 4 x 2 m at 0.1 m: free everywhere, a wall 0.2 m thick at x in [1.9, 2.1].
  auto map = std::make_unique<GridMap>(Aabb{{0, 0, 0}, {4, 4, 2}}, 0.1);
  map->Fill(Aabb{{0, 0, 0}, {4, 4, 2}}, VoxelState::kFree);
  map->Fill(Aabb{{1.9, 0, 0}, {2.1, 4, 2}}, VoxelState::kOccupied);
  return map;
}

DepthFrame ValidFrame() {
  DepthFrame frame;
  frame.intrinsics = CameraIntrinsics::FromHorizontalFov(4, 3, M_PI / 2.0);
  frame.max_range_m = 5.0;
  frame.depth_m.assign(12, 1.0f);
  return frame;
}

TEST(Map, IntegrateRejectsBadFramesBeforeThePlugin) {
  auto room = RoomWithWall();
  GridMap& map = *room;
  DepthFrame frame = ValidFrame();
  frame.X_WS.translation().x() = NAN;
  EXPECT_THAT([&] { map.Integrate(frame); }, ::testing::ThrowsMessage<UsageError>(HasSubstr("pose is not finite")));
  frame = ValidFrame();
  frame.depth_m.resize(11);
  EXPECT_THAT([&] { map.Integrate(frame); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("11 pixels, intrinsics say 4x3")));
  frame = ValidFrame();
  frame.max_range_m = NAN;
  EXPECT_THAT([&] { map.Integrate(frame); }, ::testing::ThrowsMessage<UsageError>(HasSubstr("range")));
}

TEST(Map, QueriesRejectNonFiniteArguments) {
  const auto room = RoomWithWall();
  const GridMap& map = *room;
  EXPECT_THROW(map.State({NAN, 0, 0}), UsageError);
  EXPECT_THROW(map.SphereState({1, 1, 1}, -0.1), UsageError);
  EXPECT_THROW(map.SweptSphereState({1, 1, 1}, {INFINITY, 1, 1}, 0.1), UsageError);
  EXPECT_THROW(map.Raycast({1, 1, 1}, {2, 0, 0}, 3.0), UsageError);  // not a unit vector
}

TEST(GridMap, AnswersStatesAndEntropy) {
  const auto room = RoomWithWall();
  const GridMap& map = *room;
  EXPECT_EQ(map.State({1.0, 1.0, 1.0}), VoxelState::kFree);
  EXPECT_EQ(map.State({2.0, 1.0, 1.0}), VoxelState::kOccupied);
  EXPECT_EQ(map.State({9.0, 1.0, 1.0}), VoxelState::kUnknown);
  EXPECT_DOUBLE_EQ(map.EntropyBits({9.0, 1.0, 1.0}), 1.0);
  EXPECT_NEAR(map.EntropyBits({1.0, 1.0, 1.0}), 0.4689955935892812, 1e-12);  // H(0.1)
}

TEST(GridMap, SphereAndSweptSphereStates) {
  const auto room = RoomWithWall();
  const GridMap& map = *room;
  EXPECT_EQ(map.SphereState({1.0, 2.0, 1.0}, 0.5), VoxelState::kFree);
  EXPECT_EQ(map.SphereState({1.5, 2.0, 1.0}, 0.5), VoxelState::kOccupied);
  EXPECT_EQ(map.SphereState({1.0, 2.0, 1.7}, 0.5), VoxelState::kUnknown);  // pokes above the map
  EXPECT_EQ(map.SweptSphereState({0.5, 1, 1}, {0.5, 3, 1}, 0.3), VoxelState::kFree);
  EXPECT_EQ(map.SweptSphereState({0.5, 2, 1}, {3.5, 2, 1}, 0.3), VoxelState::kOccupied);
  EXPECT_TRUE(map.IsSphereFree({1.0, 2.0, 1.7}, 0.5, UnknownSpace::kFree));
  EXPECT_FALSE(map.IsSphereFree({1.0, 2.0, 1.7}, 0.5, UnknownSpace::kBlocked));
}

TEST(GridMap, RaycastStopsAtTheWallAndSumsEntropy) {
  const auto room = RoomWithWall();
  const GridMap& map = *room;
  const RaycastResult hit = map.Raycast({0.55, 2.05, 1.05}, {1, 0, 0}, 5.0);
  EXPECT_EQ(hit.status, RaycastResult::Status::kHit);
  EXPECT_NEAR(hit.distance_m, 1.35, 0.02);
  EXPECT_EQ(hit.voxels_crossed, 14);
  EXPECT_NEAR(hit.entropy_bits, 14 * 0.4689955935892812, 1e-9);
  const RaycastResult miss = map.Raycast({0.55, 2.05, 1.05}, {0, 1, 0}, 1.0);
  EXPECT_EQ(miss.status, RaycastResult::Status::kMaxRange);
}

TEST(GridMap, FrontierBlocksAreFreeVoxelsNextToUnknown) {
  GridMap map(Aabb{{0, 0, 0}, {1.6, 0.8, 0.8}}, 0.1);             // 16 x 8 x 8 voxels = two blocks
  map.Fill(Aabb{{0, 0, 0}, {0.8, 0.8, 0.8}}, VoxelState::kFree);  // the first block is free
  const auto& blocks = map.FrontierBlocks();
  ASSERT_EQ(blocks.size(), 1u);
  // Free voxels with an unknown neighbour: the face at x = 0.8 (next to the unknown block) and
  // the block's outer faces (outside the map is unknown): the whole 8^3 shell, 8^3 - 6^3.
  EXPECT_EQ(blocks[0].frontier_voxels, 8 * 8 * 8 - 6 * 6 * 6);
  EXPECT_EQ(map.FrontierVoxels(blocks[0]).size(), static_cast<std::size_t>(blocks[0].frontier_voxels));
  EXPECT_NEAR(map.KnownVolumeM3(), 0.8 * 0.8 * 0.8, 1e-9);
}

class LinePlanner final : public PathPlanner {
 public:
  LinePlanner() : PathPlanner(PlannerSpecs{}) {}
  int calls = 0;
  std::chrono::milliseconds takes{0};

 private:
  PlanResult DoPlan(const PlanRequest& request, const StopCondition&) override {
    ++calls;
    std::this_thread::sleep_for(takes);
    PlanResult result;
    result.status = PlanResult::Status::kFound;
    result.path_W.waypoints_W = {request.start_W, request.goal_W};
    return result;
  }
};

TEST(PathPlanner, PlanChecksTheRequestAndFillsTheLength) {
  LinePlanner planner;
  PlanRequest request;
  request.goal_W = Pose({3, 4, 0}, 0);
  EXPECT_DOUBLE_EQ(planner.Plan(request, StopCondition::Never()).length_m, 5.0);
  request.goal_W.yaw_rad = NAN;
  EXPECT_THROW((void)planner.Plan(request, StopCondition::Never()), UsageError);
  request.goal_W.yaw_rad = 0.0;
  request.length_budget_m = 0.0;
  EXPECT_THROW((void)planner.Plan(request, StopCondition::Never()), UsageError);
  EXPECT_EQ(planner.calls, 1);
}

TEST(PathPlanner, CountsTheWallTimeSpentPlanning) {
  LinePlanner planner;
  EXPECT_EQ(planner.busy_s(), 0.0);
  planner.takes = std::chrono::milliseconds(20);
  (void)planner.Plan(PlanRequest{}, StopCondition::Never());
  const double one = planner.busy_s();
  EXPECT_GE(one, 0.02);
  (void)planner.PlanMany(Pose(), {Pose({1, 0, 0}, 0), Pose({0, 2, 0}, 0)}, StopCondition::Never());
  EXPECT_GE(planner.busy_s(), one + 0.04);  // PlanMany's time counted once (its Plans are DoPlans)
}

TEST(PathPlanner, PlanManyDefaultsToOnePlanPerGoal) {
  LinePlanner planner;
  const auto results = planner.PlanMany(Pose(), {Pose({1, 0, 0}, 0), Pose({0, 2, 0}, 0)}, StopCondition::Never());
  ASSERT_EQ(results.size(), 2u);
  EXPECT_DOUBLE_EQ(results[1].length_m, 2.0);
  EXPECT_EQ(planner.calls, 2);
}

class ConstantSensor final : public Sensor {
 public:
  ConstantSensor() : Sensor(Specs()) {}
  static SensorSpecs Specs() {
    SensorSpecs specs;
    specs.intrinsics = CameraIntrinsics::FromHorizontalFov(8, 6, M_PI / 2.0);
    specs.max_range_m = 5.0;
    specs.X_BS.translation() = Eigen::Vector3d(0.1, 0.0, 0.0);
    return specs;
  }

 private:
  void DoRender(DepthFrame& frame) override { frame.depth_m[0] = 2.0f; }
};

TEST(Sensor, RenderFillsTheFrameHeaderAndStartsAllInvalid) {
  ConstantSensor sensor;
  const DepthFrame frame = sensor.Render(Pose({1, 0, 0}, M_PI / 2.0), 3.5);
  EXPECT_EQ(frame.time_s, 3.5);
  EXPECT_TRUE(frame.X_WS.translation().isApprox(Eigen::Vector3d(1.0, 0.1, 0.0)));
  ASSERT_EQ(frame.depth_m.size(), 48u);
  EXPECT_EQ(frame.At(0, 0), 2.0f);
  EXPECT_TRUE(std::isnan(frame.At(1, 0)));
  EXPECT_THROW(sensor.Render(Pose({NAN, 0, 0}, 0), 0.0), UsageError);
}

class CountUtility final : public Utility {
 public:
  CountUtility() : Utility(UtilitySpecs{"voxels", false, false}) {}

 private:
  UtilityResult DoEvaluate(const UtilityRequest& request) override { return {1.0, request.view_W.yaw_rad, {}}; }
};

TEST(Utility, EvaluateRefusesWhatTheSpecsDoNotOffer) {
  CountUtility utility;
  UtilityRequest request;
  EXPECT_EQ(utility.Evaluate(request).value, 1.0);
  request.optimise_yaw = true;
  EXPECT_THROW(utility.Evaluate(request), UsageError);
  request.optimise_yaw = false;
  const std::vector<Pose> given{Pose()};
  request.given_W = &given;
  EXPECT_THROW(utility.Evaluate(request), UsageError);
}

class NoGoal final : public GoalSelector {
  GoalResult DoSelect(const GoalRequest&, const StopCondition&) override { return {}; }
};

TEST(GoalSelector, SelectRejectsANonFinitePose) {
  NoGoal selector;
  GoalRequest request;
  EXPECT_EQ(selector.Select(request, StopCondition::Never()).status, GoalResult::Status::kExhausted);
  request.current_W.position_W.z() = NAN;
  EXPECT_THROW((void)selector.Select(request, StopCondition::Never()), UsageError);
}

TEST(VehicleSpecs, ThePlanningRadiusGrowsOnlyWhereVoxelsAreTooCoarseForTheBody) {
  VehicleSpecs v;  // R 0.5, body 0.2
  EXPECT_DOUBLE_EQ(v.PlanningRadiusM(0.1), 0.5);
  EXPECT_DOUBLE_EQ(v.PlanningRadiusM(0.2), 0.5);
  EXPECT_DOUBLE_EQ(v.PlanningRadiusM(0.4), 0.2 + kVoxelHalfDiagonal * 0.4);  // 0.546: the corners of 0.4 m voxels
  // The worst voxel a free sphere leaves out, its centre just outside along a diagonal: its
  // nearest corner is the body's radius away with the planning radius, 0.15 m with R = 0.5.
  const Eigen::Vector3d diagonal = Eigen::Vector3d::Ones().normalized();
  const auto corner_distance = [&](double radius) {
    return (radius * diagonal - Eigen::Vector3d::Constant(0.2)).norm();
  };
  EXPECT_NEAR(corner_distance(v.PlanningRadiusM(0.4)), 0.2, 1e-12);
  EXPECT_LT(corner_distance(v.safety_radius_m), 0.16);
}

}  // namespace
}  // namespace mavex
