// FrontierTargets, the Wavefront, SelectNearest and TriedVoxels, each alone on hand-built maps.
#include "nearest_frontier.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "grid_map.h"
#include "test_doubles.h"
#include "test_maps.h"

namespace mavex::nearest_frontier {
namespace {

using namespace test_maps;
using testing::PointVehicle;
using testing::ScriptedPlanner;

TEST(FrontierTargets, NearestFirstInsideTheBoundsAndBandWithoutBlacklistedOrSmallBlocks) {
  const auto map = HalfKnown();
  GoalRequest request = At({2.0, 2.0, 1.5});
  const SamplingRegion area{Aabb{{0.0, 0.0, 0.0}, {8.0, 6.0, 3.2}}, 1.2, 2.0};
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
  EXPECT_TRUE(FrontierTargets(*map, request, SamplingRegion{Aabb{{0.0, 0.0, 0.0}, {4.0, 8.0, 3.2}}, 1.2, 2.0}).empty());
  request.min_frontier_voxels = 1000;  // more than a block holds
  EXPECT_TRUE(FrontierTargets(*map, request, area).empty());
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
  const std::vector<FrontierTarget> targets = FrontierTargets(*map, request, SamplingRegion{kBounds, 1.2, 2.0});
  ScriptedPlanner planner;
  PointVehicle vehicle;
  const GoalResult result =
      SelectNearest(targets, Costs(*map, request, targets, 0.3), request, planner, vehicle, 4, StopCondition::Never());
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
  const std::vector<FrontierTarget> targets = FrontierTargets(*map, request, SamplingRegion{kBounds, 1.2, 2.0});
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
  const GoalResult pocket = SelectNearest(targets, Costs(*sealed, request, targets, 0.1), request, unused, vehicle, 3,
                                          StopCondition::Never());
  EXPECT_EQ(pocket.status, GoalResult::Status::kExhausted);
  EXPECT_EQ(unused.calls, 0);
  EXPECT_TRUE(pocket.candidates.empty());
}

TEST(FrontierTargets, SpreadSeveralOverABlockEachLookingThroughTheFaceIntoTheUnknown) {
  const auto map = HalfKnown();
  const GoalRequest request = At({2.0, 2.0, 1.5});
  const SamplingRegion area{kBounds, 1.2, 2.0};
  const std::vector<FrontierTarget> one = FrontierTargets(*map, request, area, 1);
  const std::vector<FrontierTarget> four = FrontierTargets(*map, request, area, 4);
  ASSERT_FALSE(one.empty());
  ASSERT_EQ(four.size(), 4 * one.size());  // every block of the wall holds more than 4
  for (const FrontierTarget& first : one) {
    std::vector<Eigen::Vector3d> of_block;
    for (const FrontierTarget& t : four) {
      if (t.block == first.block) of_block.push_back(t.voxel_W);
    }
    ASSERT_EQ(of_block.size(), 4u);
    EXPECT_EQ(of_block.front(), first.voxel_W);  // the nearest first (both lists nearest first)
    for (std::size_t a = 0; a < of_block.size(); ++a) {
      for (std::size_t b = a + 1; b < of_block.size(); ++b)
        EXPECT_GT((of_block[a] - of_block[b]).norm(), 0.25);  // spread
    }
  }
  for (const FrontierTarget& t : four) {
    // The look point is the middle of the face shared with the unknown neighbour beyond it.
    EXPECT_NEAR((t.look_W - t.voxel_W).norm(), 0.05, 1e-9);
    EXPECT_EQ(map->State(t.voxel_W + 2.0 * (t.look_W - t.voxel_W)), VoxelState::kUnknown);
  }
  // Skipped voxels are never offered; their blocks offer the next ones.
  const Eigen::Vector3d skipped = one.front().voxel_W;
  const auto without = FrontierTargets(*map, request, area, 4, [&](const Eigen::Vector3d& v) { return v == skipped; });
  EXPECT_EQ(without.size(), four.size());
  for (const FrontierTarget& t : without) EXPECT_NE(t.voxel_W, skipped);
}

TEST(Wavefront, AViewThroughUnknownVoxelsIsNoView) {
  auto map = HalfKnown();
  // An unknown cube inside the known half: the middle of its face toward the vehicle is in
  // sight, its centre is not (whatever lies in it may be a wall), though no occupied voxel hides it.
  map->Fill(Aabb{{2.0, 3.7, 1.2}, {2.6, 4.3, 1.8}}, VoxelState::kUnknown);
  const std::vector<Eigen::Vector3d> targets{{2.0, 4.0, 1.5}, {2.3, 4.0, 1.5}};
  const Wavefront wavefront(*map, {1.0, 4.0, 1.5}, targets, Options(0.3, 3.0, 0));
  EXPECT_TRUE(std::isfinite(wavefront.costs()[0]));
  EXPECT_TRUE(std::isinf(wavefront.costs()[1]));
}

TEST(Wavefront, PassesAnOpeningThatOnlyTheMidpointBetweenTwoFreeVoxelsFits) {
  // 0.4 m voxels; a wall at y in [3.2, 3.6) with a slot of two free voxels (x in [2.4, 3.2)).
  // A 0.55 m sphere covers the wall voxels' centres (0.6 m from the slot's middle) only when
  // within 0.05 m of it: a lattice of 0.25 m from the vehicle's position misses it, one on the
  // map's grid (0.2 m) holds it.
  const Aabb bounds{{0.0, 0.0, 0.0}, {6.4, 6.4, 3.2}};
  testing::GridMap map(bounds, 0.4);
  map.Fill(Aabb{{0.0, 0.0, 0.0}, {6.4, 6.4, 3.2}}, VoxelState::kFree);
  map.Fill(Aabb{{0.0, 3.2, 0.0}, {6.4, 3.6, 3.2}}, VoxelState::kOccupied);
  map.Fill(Aabb{{2.4, 3.2, 0.0}, {3.2, 3.6, 3.2}}, VoxelState::kFree);
  WavefrontOptions o = Options(0.55, 0.5, 0);
  o.bounds_W = bounds;
  const Eigen::Vector3d origin(2.87, 1.93, 1.61);  // off the grid
  const Eigen::Vector3d behind(2.8, 5.0, 1.6);
  const Wavefront wavefront(map, origin, {behind}, o);
  ASSERT_TRUE(std::isfinite(wavefront.costs()[0]));
  const std::vector<Eigen::Vector3d> path = wavefront.PathTo(0);
  EXPECT_EQ(path.front(), origin);
  for (const Eigen::Vector3d& p : path) {
    if (p.y() > 3.0 && p.y() < 3.8) {
      EXPECT_NEAR(p.x(), 2.8, 1e-9);  // through the slot's middle
    }
  }
}

TEST(Wavefront, AVehicleWhoseSphereIsNoLongerFreeStartsFromTheFreePointsAroundIt) {
  auto map = HalfKnown();
  // A wall seen late, 0.1 m beside the vehicle: no lattice point one step away has a free
  // sphere, two steps away they have.
  map->Fill(Aabb{{0.0, 0.0, 0.0}, {1.0, 8.0, 3.2}}, VoxelState::kOccupied);
  const Eigen::Vector3d origin(1.15, 4.0, 1.5);
  WavefrontOptions o = Options(0.4, 1.0, 0);
  o.step_m = 0.2;
  const Wavefront wavefront(*map, origin, {{3.95, 4.0, 1.5}}, o);
  ASSERT_TRUE(std::isfinite(wavefront.costs()[0]));
  EXPECT_GT(wavefront.expanded(), 1u);
  const std::vector<Eigen::Vector3d> path = wavefront.PathTo(0);
  EXPECT_EQ(path.front(), origin);
  EXPECT_TRUE(map->IsSphereFree(path[1], 0.4, UnknownSpace::kBlocked));
}

TEST(TriedVoxels, RemembersATargetThatStayedAFrontierOnceTheVehicleStoodAtItsGoal) {
  const auto map = HalfKnown();
  TriedVoxels tried(0.1);
  const Eigen::Vector3d frontier(3.95, 4.05, 1.55), cleared(2.05, 4.05, 1.55);  // the second has no unknown neighbour
  const Pose goal(Eigen::Vector3d(3.0, 4.0, 1.5), 0.0);
  tried.Went(goal, frontier);
  tried.Update(*map, Pose(Eigen::Vector3d(2.0, 4.0, 1.5), 0.0), kBounds);  // not there: replanned on the way
  EXPECT_FALSE(tried.Contains(frontier));
  tried.Update(*map, goal, kBounds);  // nothing went since: nothing to remember
  EXPECT_FALSE(tried.Contains(frontier));
  tried.Went(goal, frontier);
  tried.Update(*map, Pose(goal.position_W, 0.5), kBounds);  // there, but not facing it
  EXPECT_FALSE(tried.Contains(frontier));
  tried.Went(goal, cleared);
  tried.Update(*map, goal, kBounds);  // there, and the voxel cleared
  EXPECT_FALSE(tried.Contains(cleared));
  tried.Went(goal, frontier);
  tried.Update(*map, Pose(goal.position_W + Eigen::Vector3d(0.05, 0.0, 0.0), 0.1), kBounds);
  EXPECT_TRUE(tried.Contains(frontier));
  EXPECT_TRUE(tried.Contains(frontier + Eigen::Vector3d(0.04, -0.04, 0.04)));  // the same voxel
  EXPECT_EQ(tried.size(), 1u);
  tried.Clear();
  EXPECT_FALSE(tried.Contains(frontier));
}

TEST(SelectNearest, PassesOverATargetAlreadySeenFromWhereTheVehicleStandsAndRemembersIt) {
  const auto map = HalfKnown();
  GoalRequest request = At({2.0, 2.0, 1.5});
  const std::vector<FrontierTarget> targets = FrontierTargets(*map, request, SamplingRegion{kBounds, 1.2, 2.0});
  const Wavefront first_costs = Costs(*map, request, targets, 0.3);
  ScriptedPlanner planner;
  PointVehicle vehicle;
  TriedVoxels tried(0.1);
  const GoalResult first =
      SelectNearest(targets, first_costs, request, planner, vehicle, 4, StopCondition::Never(), {}, &tried);
  ASSERT_EQ(first.status, GoalResult::Status::kFound);
  EXPECT_EQ(tried.size(), 0u);
  // Standing at that goal, facing as planned, the same target is not chosen again.
  request.current_W = first.goal_W;
  tried.Update(*map, request.current_W, kBounds);  // the voxel stayed a frontier voxel
  EXPECT_EQ(tried.size(), 1u);
  const std::vector<FrontierTarget> left = FrontierTargets(*map, request, SamplingRegion{kBounds, 1.2, 2.0}, 1,
                                                           [&](const Eigen::Vector3d& v) { return tried.Contains(v); });
  const GoalResult second = SelectNearest(left, Costs(*map, request, left, 0.3), request, planner, vehicle, 4,
                                          StopCondition::Never(), {}, &tried);
  ASSERT_EQ(second.status, GoalResult::Status::kFound);
  EXPECT_FALSE(tried.At(request.current_W, second.goal_W));
}

}  // namespace
}  // namespace mavex::nearest_frontier
