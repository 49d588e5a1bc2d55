// SelectNearestFrontier (the selector's whole selection) and PathToNearestFrontier (nbvp's fallback).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "nearest_frontier.h"
#include "test_doubles.h"
#include "test_maps.h"

namespace mavex::nearest_frontier {
namespace {

using namespace test_maps;
using testing::PointVehicle;
using testing::ScriptedPlanner;

TEST(SelectNearestFrontier, LooksFartherWhenEveryNearTargetWasSeenFromWhereTheVehicleStands) {
  // A known room with two small unknown pockets in its end walls: one straight ahead of the
  // vehicle, 1 m away, one behind it beyond the viewpoints' reach. Office, 0.1 m: the wavefront
  // settled only the pockets ahead, each already seen from here, and the run ended no_frontiers
  // at 13.8 % explored.
  auto map = std::make_unique<testing::GridMap>(kBounds, 0.1);
  map->Fill(kBounds, VoxelState::kOccupied);
  map->Fill(Aabb{{0.3, 0.3, 0.3}, {6.0, 7.7, 2.9}}, VoxelState::kFree);
  map->Fill(Aabb{{6.0, 3.9, 1.4}, {6.2, 4.1, 1.6}}, VoxelState::kUnknown);
  map->Fill(Aabb{{0.1, 3.9, 1.4}, {0.3, 4.1, 1.6}}, VoxelState::kUnknown);
  const GoalRequest request = At({5.0, 4.0, 1.5});
  const SamplingRegion area{kBounds, 1.2, 2.0};
  NearestFrontierConfig config;
  WavefrontOptions options = Options(0.3, 3.0, 0);
  options.min_view_distance_m = 0.3;
  ScriptedPlanner planner;
  PointVehicle vehicle;
  // One search for the nearest max_plans targets finds only those seen from here.
  TriedVoxels once(0.1);
  const std::vector<FrontierTarget> targets = FrontierTargets(*map, request, area, config.targets_per_block);
  std::vector<Eigen::Vector3d> looks;
  for (const FrontierTarget& t : targets) looks.push_back(t.look_W);
  WavefrontOptions wanted = options;
  wanted.wanted = static_cast<std::size_t>(config.max_plans);
  const GoalResult one = SelectNearest(targets, Wavefront(*map, request.current_W.position_W, looks, wanted), request,
                                       planner, vehicle, config.max_plans, StopCondition::Never(), {}, &once);
  EXPECT_EQ(one.status, GoalResult::Status::kExhausted);
  EXPECT_EQ(once.size(), 4u);
  // The selection searches again without them and flies to the pocket behind.
  TriedVoxels tried(0.1);
  const GoalResult result =
      SelectNearestFrontier(*map, request, area, config, options, planner, vehicle, StopCondition::Never(), tried);
  ASSERT_EQ(result.status, GoalResult::Status::kFound);
  EXPECT_LT(result.goal_W.position_W.x(), 3.5);
  EXPECT_EQ(tried.size(), 4u);
  // With every pocket tried, no target is left, but frontier is: not the end (GoalSelector's
  // contract), every usable block counted against, so the mission gives them up; then exhausted.
  tried.Add({0.35, 3.95, 1.45});
  tried.Add({0.35, 4.05, 1.45});
  tried.Add({0.35, 3.95, 1.55});
  tried.Add({0.35, 4.05, 1.55});
  const GoalResult left =
      SelectNearestFrontier(*map, request, area, config, options, planner, vehicle, StopCondition::Never(), tried);
  EXPECT_EQ(left.status, GoalResult::Status::kNoReachable);
  GoalRequest given_up = request;
  for (const FrontierBlock* block : UsableFrontierBlocks(*map, request)) {
    const auto counted = std::count_if(left.candidates.begin(), left.candidates.end(), [&](const GoalCandidate& c) {
      return c.block == block->morton && c.CountsAgainstBlock();
    });
    EXPECT_EQ(counted, 1) << "block " << block->morton;
    given_up.blacklisted_blocks.push_back(block->morton);
  }
  EXPECT_EQ(left.candidates.size(), given_up.blacklisted_blocks.size());
  std::sort(given_up.blacklisted_blocks.begin(), given_up.blacklisted_blocks.end());
  EXPECT_EQ(
      SelectNearestFrontier(*map, given_up, area, config, options, planner, vehicle, StopCondition::Never(), tried)
          .status,
      GoalResult::Status::kExhausted);
}

TEST(SelectNearestFrontier, FrontierNoReachablePointSeesIsGivenUpNotCalledTheEnd) {
  // The vehicle in a sealed pocket of the known half: the wavefront searches all it reaches and
  // gives no target a viewpoint. Before, kExhausted: the run ended no_frontiers with frontier left.
  auto map = HalfKnown();
  map->Fill(Aabb{{1.5, 1.5, 1.0}, {2.5, 2.5, 2.0}}, VoxelState::kOccupied);
  map->Fill(Aabb{{1.8, 1.8, 1.3}, {2.2, 2.2, 1.7}}, VoxelState::kFree);
  const GoalRequest request = At({2.0, 2.0, 1.5});
  const SamplingRegion area{kBounds, 1.2, 2.0};
  ScriptedPlanner planner;
  PointVehicle vehicle;
  TriedVoxels tried(0.1);
  const GoalResult result = SelectNearestFrontier(*map, request, area, NearestFrontierConfig{}, Options(0.3, 3.0, 0),
                                                  planner, vehicle, StopCondition::Never(), tried);
  EXPECT_EQ(result.status, GoalResult::Status::kNoReachable);
  EXPECT_EQ(planner.calls, 0);
  const std::vector<const FrontierBlock*> usable = UsableFrontierBlocks(*map, request);
  ASSERT_FALSE(usable.empty());
  ASSERT_EQ(result.candidates.size(), usable.size());
  for (std::size_t i = 0; i < usable.size(); ++i) {
    EXPECT_EQ(result.candidates[i].block, usable[i]->morton);
    EXPECT_TRUE(result.candidates[i].CountsAgainstBlock());
  }
}

TEST(SelectNearestFrontier, SearchesAgainAtTheVoxelSpacingWhereTheLatticeMissesAPassage) {
  // Two rooms joined by a corridor 6 voxels wide: a 0.3 m sphere passes only within 0.05 m of
  // its axis (x = 1.1), where no point of a 0.25 m lattice from x = 1.0 lies.
  auto map = std::make_unique<testing::GridMap>(kBounds, 0.1);
  map->Fill(kBounds, VoxelState::kOccupied);
  map->Fill(Aabb{{0.3, 0.3, 0.3}, {3.0, 3.0, 2.9}}, VoxelState::kFree);
  map->Fill(Aabb{{0.8, 3.0, 0.3}, {1.4, 5.0, 2.9}}, VoxelState::kFree);
  map->Fill(Aabb{{0.3, 5.0, 0.3}, {3.0, 7.0, 2.9}}, VoxelState::kFree);
  map->Fill(Aabb{{1.0, 7.0, 1.4}, {1.2, 7.2, 1.6}}, VoxelState::kUnknown);  // the frontier, beyond
  const GoalRequest request = At({1.0, 1.5, 1.5});
  const SamplingRegion area{kBounds, 1.2, 2.0};
  WavefrontOptions options = Options(0.3, 3.0, 0);
  std::vector<Eigen::Vector3d> looks;
  for (const FrontierTarget& t : FrontierTargets(*map, request, area, 8)) looks.push_back(t.look_W);
  ASSERT_FALSE(looks.empty());
  const Wavefront coarse(*map, request.current_W.position_W, looks, options);
  EXPECT_TRUE(coarse.exhausted());
  EXPECT_TRUE(std::all_of(coarse.costs().begin(), coarse.costs().end(), [](double c) { return std::isinf(c); }));
  ScriptedPlanner planner;
  PointVehicle vehicle;
  TriedVoxels tried(0.1);
  const GoalResult result = SelectNearestFrontier(*map, request, area, NearestFrontierConfig{}, options, planner,
                                                  vehicle, StopCondition::Never(), tried);
  ASSERT_EQ(result.status, GoalResult::Status::kFound) << result.message;
  EXPECT_GT(result.goal_W.position_W.y(), 3.0);  // in the corridor, or beyond it
}

TEST(PathToNearestFrontier, FliesKnownFreeSpaceAroundTheWallToAViewpointFacingTheFrontier) {
  const auto map = SplitKnown();
  GoalRequest request = At({1.0, 5.0, 1.5});  // north of the wall
  WavefrontOptions o = Options(0.3, 3.0, 0);
  o.max_elevation_rad = 0.4;
  const FrontierPath path = PathToNearestFrontier(*map, request, SamplingRegion{kBounds, 1.2, 2.0}, o, 8);
  ASSERT_NE(path.block, 0u);
  EXPECT_GT(path.targets, 0u);
  ASSERT_GE(path.path_W.size(), 2u);
  EXPECT_EQ(path.path_W.waypoints_W.front().position_W, request.current_W.position_W);
  for (std::size_t i = 1; i + 1 < path.path_W.size(); ++i) {
    EXPECT_TRUE(map->IsSweptSphereFree(path.path_W.waypoints_W[i].position_W, path.path_W.waypoints_W[i + 1].position_W,
                                       0.3, UnknownSpace::kBlocked));
  }
  const Pose& end = path.path_W.waypoints_W.back();
  EXPECT_GT(end.position_W.y(), 4.1);                // the nearest frontier is on the vehicle's side of the wall
  EXPECT_LT(std::abs(WrapAngle(end.yaw_rad)), 1.2);  // facing the frontier (+x) at the end
  // Standing at that viewpoint, facing away: a turn in place to face it. Before, a path of one
  // point was no path, the target was never tried, and nbvp said kExhausted (maze 0.2 m, seed 1:
  // `no_frontiers` at 83.9 %; with the contract kept, `stuck`).
  GoalRequest there = At(end.position_W);
  there.current_W.yaw_rad = end.yaw_rad + M_PI;
  const FrontierPath turn = PathToNearestFrontier(*map, there, SamplingRegion{kBounds, 1.2, 2.0}, o, 8);
  ASSERT_NE(turn.block, 0u);
  ASSERT_EQ(turn.path_W.size(), 2u);
  EXPECT_EQ(turn.path_W.waypoints_W[0].position_W, end.position_W);
  EXPECT_EQ(turn.path_W.waypoints_W[1].position_W, end.position_W);
  EXPECT_LT(std::abs(WrapAngle(turn.path_W.waypoints_W[1].yaw_rad - end.yaw_rad)), 0.8);
  // Skipping every voxel leaves nothing to fly to.
  const FrontierPath none = PathToNearestFrontier(*map, request, SamplingRegion{kBounds, 1.2, 2.0}, o, 8,
                                                  [](const Eigen::Vector3d&) { return true; });
  EXPECT_EQ(none.block, 0u);
  EXPECT_TRUE(none.path_W.waypoints_W.empty());
}

}  // namespace
}  // namespace mavex::nearest_frontier
