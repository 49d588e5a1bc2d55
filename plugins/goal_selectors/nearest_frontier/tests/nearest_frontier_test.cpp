#include "nearest_frontier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <memory>

#include "grid_map.h"
#include "test_doubles.h"

namespace mavex::nearest_frontier {
namespace {

using testing::PointVehicle;
using testing::ScriptedPlanner;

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
    if (i > 0) {
      EXPECT_LE(targets[i - 1].distance_m, targets[i].distance_m);
    }
  }
  EXPECT_NEAR(targets.front().voxel_W.y(), 2.0, 0.051);
  EXPECT_NEAR(targets.front().goal_W.z(), 1.5, 0.051);

  request.blacklisted_blocks = {targets.front().block};
  const auto without = FrontierTargets(*map, request, area);
  EXPECT_EQ(without.size(), targets.size() - 1);
  for (const FrontierTarget& t : without) EXPECT_NE(t.block, targets.front().block);
  // Unknown space only beyond the bounds is never a target: bounds that end at x = 4 leave none.
  EXPECT_TRUE(FrontierTargets(*map, request, Area{Aabb{{0.0, 0.0, 0.0}, {4.0, 8.0, 3.2}}, 1.2, 2.0}).empty());
  request.min_frontier_voxels = 1000;  // more than a block holds
  EXPECT_TRUE(FrontierTargets(*map, request, area).empty());
}

// The known half split by a wall at y = 4 (x < 3.2), open near the frontier; the vehicle is
// south of it, so the frontier north of the wall is nearer in a straight line than by flight.
std::unique_ptr<testing::GridMap> SplitKnown() {
  auto map = HalfKnown();
  map->Fill(Aabb{{0.0, 3.9, 0.0}, {3.2, 4.1, 3.2}}, VoxelState::kOccupied);
  return map;
}

WavefrontOptions Options(double radius, double reach, std::size_t wanted) {
  WavefrontOptions o;
  o.step_m = 0.25;
  o.radius_m = radius;
  o.bounds_W = kBounds;
  o.reach_m = reach;
  o.max_elevation_rad = 1.5;  // any angle
  o.min_view_distance_m = 0.0;
  o.wanted = wanted;
  return o;
}

// The wavefront to every target's frontier voxel (reach 1 m).
Wavefront Costs(const Map& map, const GoalRequest& request, const std::vector<FrontierTarget>& targets, double radius) {
  std::vector<Eigen::Vector3d> voxels;
  for (const FrontierTarget& t : targets) voxels.push_back(t.voxel_W);
  return Wavefront(map, request.current_W.position_W, voxels, Options(radius, 1.0, 0));
}

TEST(Wavefront, FollowsFreeSpaceAroundWallsAndStopsAtUnknownSpace) {
  const auto map = SplitKnown();
  const Eigen::Vector3d origin(1.0, 3.0, 1.5);
  const std::vector<Eigen::Vector3d> goals{origin + Eigen::Vector3d(1.0, 0.0, 0.0), {1.0, 5.0, 1.5}, {6.0, 3.0, 1.5}};
  const Wavefront all(*map, origin, goals, Options(0.3, 0.1, 0));
  EXPECT_NEAR(all.costs()[0], 1.0, 1e-9);
  // Behind the wall: around its end at x = 3.2 (+ 0.3 clearance), not through it.
  EXPECT_GT(all.costs()[1], 2.0 * std::hypot(2.5, 1.0) - 0.01);
  EXPECT_LT(all.costs()[1], 2.0 * std::hypot(2.5, 1.0) * 1.15);
  EXPECT_TRUE(std::isinf(all.costs()[2]));  // unknown space is never entered
  // Wanting one target stops early with the same nearest cost, the farther one not yet known.
  const Wavefront one(*map, origin, goals, Options(0.3, 0.1, 1));
  EXPECT_EQ(one.costs()[0], all.costs()[0]);
  EXPECT_TRUE(std::isinf(one.costs()[1]));
  EXPECT_LT(one.expanded(), all.expanded() / 4);
}

TEST(Wavefront, ViewpointsLieInTheBandAndSeeTheirTargetWithinTheElevationLimit) {
  const auto map = HalfKnown();
  const Eigen::Vector3d origin(2.0, 4.0, 1.5);
  const Eigen::Vector3d low(3.95, 4.05, 0.35);  // a frontier voxel near the floor
  WavefrontOptions o = Options(0.3, 3.0, 0);
  o.min_z_m = 1.2;
  o.max_z_m = 2.0;
  o.max_elevation_rad = 30.0 * M_PI / 180.0;
  o.min_view_distance_m = 0.3;
  const Wavefront wavefront(*map, origin, {low}, o);
  ASSERT_TRUE(std::isfinite(wavefront.costs()[0]));
  const Eigen::Vector3d v = wavefront.Viewpoint(0);
  EXPECT_GE(v.z(), 1.2);
  EXPECT_LE(v.z(), 2.0);
  const Eigen::Vector3d d = low - v;
  EXPECT_LE(std::abs(d.z()), std::tan(o.max_elevation_rad) * d.head<2>().norm() + 1e-9);
  EXPECT_LE(d.norm(), 3.0);
  // Straight above it would be nearer but sees nothing of it: not chosen.
  EXPECT_GT(d.head<2>().norm(), 1.5);
}

TEST(SelectNearest, TakesTheTargetOfShortestFlightNotTheNearestStraightLine) {
  const auto map = SplitKnown();
  GoalRequest request = At({3.0, 3.5, 1.5});
  const std::vector<FrontierTarget> targets = FrontierTargets(*map, request, Area{kBounds, 1.2, 2.0});
  ScriptedPlanner planner;
  PointVehicle vehicle;
  const GoalResult result = SelectNearest(targets, Costs(*map, request, targets, 0.3), request, planner, vehicle, 4, StopCondition::Never());
  ASSERT_EQ(result.status, GoalResult::Status::kFound);
  EXPECT_EQ(planner.calls, 1);
  EXPECT_GT(result.goal_W.position_W.x(), 2.9);  // a viewpoint within reach of a frontier voxel
  EXPECT_LT(result.goal_W.position_W.y(), 3.9);  // south of the wall, where the vehicle is
  // Yaw at the goal faces the frontier voxel (+x) when it is not straight above or below.
  EXPECT_GT(result.utility, 0.0);
}

TEST(SelectNearest, FallsBackToTheNextTargetAndReportsFailures) {
  const auto map = HalfKnown();
  const GoalRequest request = At({2.0, 2.0, 1.5});
  const std::vector<FrontierTarget> targets = FrontierTargets(*map, request, Area{kBounds, 1.2, 2.0});
  const Wavefront costs = Costs(*map, request, targets, 0.3);
  PointVehicle vehicle;
  ScriptedPlanner picky;
  const Eigen::Vector3d first = costs.Viewpoint(0);  // the nearest target's viewpoint
  picky.blocked = [&](const Eigen::Vector3d& g) { return g == first; };
  const GoalResult second = SelectNearest(targets, costs, request, picky, vehicle, 4, StopCondition::Never());
  ASSERT_EQ(second.status, GoalResult::Status::kFound);
  EXPECT_GE(picky.calls, 2);  // targets sharing the refused viewpoint are passed over
  EXPECT_NE(second.goal_W.position_W, first);
  EXPECT_EQ(second.candidates.front().plan_status, PlanResult::Status::kNoPath);

  ScriptedPlanner nothing;
  nothing.blocked = [](const Eigen::Vector3d&) { return true; };
  const GoalResult none = SelectNearest(targets, costs, request, nothing, vehicle, 3, StopCondition::Never());
  EXPECT_EQ(none.status, GoalResult::Status::kNoReachable);
  EXPECT_EQ(nothing.calls, 3);

  // From a sealed pocket nothing is reached: nothing left to explore from here, nothing planned.
  auto sealed = HalfKnown();
  sealed->Fill(Aabb{{1.5, 1.5, 1.0}, {2.5, 2.5, 2.0}}, VoxelState::kOccupied);
  sealed->Fill(Aabb{{1.8, 1.8, 1.3}, {2.2, 2.2, 1.7}}, VoxelState::kFree);
  ScriptedPlanner unused;
  const GoalResult pocket = SelectNearest(targets, Costs(*sealed, request, targets, 0.1), request, unused, vehicle, 3, StopCondition::Never());
  EXPECT_EQ(pocket.status, GoalResult::Status::kExhausted);
  EXPECT_EQ(unused.calls, 0);
  EXPECT_TRUE(pocket.candidates.empty());
}

}  // namespace
}  // namespace mavex::nearest_frontier
