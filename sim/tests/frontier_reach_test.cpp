// The mission's test of which frontier blocks the vehicle can come near (FrontierReach).
#include <gtest/gtest.h>

#include <algorithm>

#include "grid_map.h"
#include "mavex/sim/mission/frontier_reach.h"

namespace mavex::sim {
namespace {

using testing::Box;

// Two rooms, 0.1 m voxels: A (x < 3) where the vehicle starts, B (x > 3.2) behind a wall with a
// door `door_m` wide; unknown space at A's corner (x, y < 0.6) and at B's far end (x > 7); walls
// all round.
std::unique_ptr<testing::GridMap> TwoRooms(double door_m) {
  auto map = std::make_unique<testing::GridMap>(Box(-0.2, -0.2, -0.2, 8.2, 3.2, 2.2), 0.1);
  map->Fill(Box(-0.2, -0.2, -0.2, 8.2, 3.2, 2.2), VoxelState::kOccupied);
  map->Fill(Box(0, 0, 0, 8, 3, 2), VoxelState::kFree);
  map->Fill(Box(3.0, 0, 0, 3.2, 3, 2), VoxelState::kOccupied);
  map->Fill(Box(3.0, 1.5 - 0.5 * door_m, 0, 3.2, 1.5 + 0.5 * door_m, 2), VoxelState::kFree);
  map->Fill(Box(0, 0, 0, 0.6, 0.6, 2), VoxelState::kUnknown);
  map->Fill(Box(7.0, 0, 0, 8, 3, 2), VoxelState::kUnknown);
  return map;
}

std::vector<const FrontierBlock*> AllBlocks(const Map& map) {
  std::vector<const FrontierBlock*> blocks;
  for (const FrontierBlock& b : map.FrontierBlocks()) blocks.push_back(&b);
  return blocks;
}

// Whether the block's frontier voxels lie beyond x = 5 (in room B), all or none.
bool InRoomB(const Map& map, std::uint64_t morton) {
  for (const FrontierBlock& b : map.FrontierBlocks()) {
    if (b.morton != morton) continue;
    const std::vector<Eigen::Vector3d> voxels = map.FrontierVoxels(b);
    const auto beyond = std::count_if(voxels.begin(), voxels.end(), [](const Eigen::Vector3d& p) { return p.x() > 5; });
    EXPECT_TRUE(beyond == 0 || beyond == static_cast<long>(voxels.size()));
    return beyond > 0;
  }
  ADD_FAILURE() << "no block " << morton;
  return false;
}

const Eigen::Vector3d kStart(1.5, 1.5, 1.0);
const Aabb kBounds = Box(0, 0, 0, 8, 3, 2);

TEST(FrontierReach, GivesUpTheFrontierPastADoorTheSphereDoesNotFitThrough) {
  const auto map = TwoRooms(0.6);  // a 0.6 m door for a 0.5 m radius
  const ReachResult reach = FrontierReach(*map, AllBlocks(*map), kStart, kBounds, ReachOptions{0.5, 1.5});
  ASSERT_TRUE(reach.complete);
  EXPECT_GT(reach.flyable_points, 0);
  ASSERT_FALSE(reach.out_of_reach.empty());
  ASSERT_FALSE(reach.within_reach.empty());
  for (const std::uint64_t b : reach.out_of_reach) EXPECT_TRUE(InRoomB(*map, b));
  for (const std::uint64_t b : reach.within_reach) EXPECT_FALSE(InRoomB(*map, b));
  EXPECT_EQ(reach.out_of_reach.size() + reach.within_reach.size(), map->FrontierBlocks().size());
  // From inside B, B's frontier is within reach and A's is not.
  const ReachResult from_b =
      FrontierReach(*map, AllBlocks(*map), Eigen::Vector3d(5.0, 1.5, 1.0), kBounds, ReachOptions{0.5, 1.5});
  ASSERT_TRUE(from_b.complete);
  EXPECT_EQ(from_b.within_reach, reach.out_of_reach);
  // A reach past the door and through room B (4.5 m in 26-neighbour steps): everything.
  EXPECT_TRUE(FrontierReach(*map, AllBlocks(*map), kStart, kBounds, ReachOptions{0.5, 5.0}).out_of_reach.empty());
}

TEST(FrontierReach, AWideEnoughDoorLetsTheFloodThrough) {
  const auto map = TwoRooms(1.4);
  const ReachResult reach = FrontierReach(*map, AllBlocks(*map), kStart, kBounds, ReachOptions{0.5, 1.5});
  ASSERT_TRUE(reach.complete);
  EXPECT_TRUE(reach.out_of_reach.empty());
  EXPECT_EQ(reach.within_reach.size(), map->FrontierBlocks().size());
}

// A 1.0 m door, its wall voxels' centres 1.1 m apart, for spheres of 0.52 m: no point of the
// cubic lattice (the voxel centres) fits through it (each lies 0.5 m from one wall's centres), the
// points between them do (0.55 m from both), and so does a planner's path along the door's axis.
// Before (the cubic lattice), room B was given up while a tree could fly there.
TEST(FrontierReach, ADoorBetweenTheVoxelCentresPlanesIsPassed) {
  const auto map = TwoRooms(1.0);
  ASSERT_TRUE(map->IsSphereFree(Eigen::Vector3d(3.1, 1.5, 1.0), 0.52, UnknownSpace::kBlocked));
  ASSERT_FALSE(map->IsSphereFree(Eigen::Vector3d(3.05, 1.45, 1.05), 0.52, UnknownSpace::kBlocked));
  ASSERT_FALSE(map->IsSphereFree(Eigen::Vector3d(3.05, 1.55, 1.05), 0.52, UnknownSpace::kBlocked));
  const ReachResult reach = FrontierReach(*map, AllBlocks(*map), kStart, kBounds, ReachOptions{0.52, 1.5});
  ASSERT_TRUE(reach.complete);
  EXPECT_TRUE(reach.out_of_reach.empty());
  // A door 0.2 m narrower is shut to it.
  const auto narrow = TwoRooms(0.8);
  EXPECT_FALSE(
      FrontierReach(*narrow, AllBlocks(*narrow), kStart, kBounds, ReachOptions{0.52, 1.5}).out_of_reach.empty());
}

TEST(FrontierReach, ProvesNothingWithoutAFreeStartOrWithinItsBudget) {
  const auto map = TwoRooms(0.6);
  // A start whose sphere, and every sphere within its radius, meets the wall.
  EXPECT_FALSE(
      FrontierReach(*map, AllBlocks(*map), Eigen::Vector3d(3.1, 0.5, 1.0), kBounds, ReachOptions{0.5, 1.5}).complete);
  // 100 sphere checks do not cover room A.
  ReachOptions few{0.5, 1.5};
  few.max_points = 100;
  const ReachResult reach = FrontierReach(*map, AllBlocks(*map), kStart, kBounds, few);
  EXPECT_FALSE(reach.complete);
  EXPECT_TRUE(reach.out_of_reach.empty());
}

TEST(FrontierReach, TheLedgerGivesUpTheBlocksOutOfReachOnce) {
  const auto map = TwoRooms(0.6);
  FrontierLedger ledger(3);
  const ReachVerdict first = GiveUpFrontierOutOfReach(*map, ledger, 1, kStart, kBounds, ReachOptions{0.5, 1.5});
  EXPECT_GT(first.given_up, 0);
  EXPECT_EQ(ledger.blacklist().size(), static_cast<std::size_t>(first.given_up));
  EXPECT_NE(first.note.find("frontier blocks lie within"), std::string::npos) << first.note;
  EXPECT_EQ(GiveUpFrontierOutOfReach(*map, ledger, 1, kStart, kBounds, ReachOptions{0.5, 1.5}).given_up, 0);
}

}  // namespace
}  // namespace mavex::sim
