// SphereFlood: the lattice points a start reaches, and the verdicts it keeps across map changes.
#include "mavex/core/sphere_flood.h"

#include <gtest/gtest.h>

#include "grid_map.h"

namespace mavex {
namespace {

using testing::Box;
using testing::GridMap;

// Two rooms, 3 x 4 m each, joined by a door 1.2 m wide in the wall at x = 3.
std::unique_ptr<GridMap> TwoRooms() {
  auto map = std::make_unique<GridMap>(Box(0, 0, 0, 6, 4, 2), 0.1);
  map->Fill(Box(0, 0, 0, 6, 4, 2), VoxelState::kFree);
  map->Fill(Box(2.9, 0, 0, 3.1, 1.4, 2), VoxelState::kOccupied);
  map->Fill(Box(2.9, 2.6, 0, 3.1, 4, 2), VoxelState::kOccupied);
  return map;
}

TEST(SphereFlood, AFloodAfterAChangeQueriesOnlyNearItAndAnswersAsAFreshOne) {
  const auto map = TwoRooms();
  const Aabb bounds = Box(0, 0, 0, 6, 4, 2);
  SphereFlood kept(*map, bounds, 0.3);
  const std::vector<Eigen::Vector3i> seeds{kept.Nearest({1.0, 2.0, 1.0})};
  ASSERT_TRUE(kept.Flood(seeds, 10000000, StopCondition::Never()));
  const Eigen::Vector3i beyond = kept.Nearest({5.0, 2.0, 1.0});
  EXPECT_TRUE(kept.Reached(beyond));  // through the door
  const std::int64_t first = kept.sphere_queries();
  EXPECT_GT(first, 20000);
  // The same map: nothing is queried again.
  ASSERT_TRUE(kept.Flood(seeds, 10000000, StopCondition::Never()));
  EXPECT_EQ(kept.sphere_queries(), 0);
  const Eigen::Vector3i door = kept.Nearest({3.0, 2.0, 1.0});
  EXPECT_TRUE(kept.IsFree(door));
  // The door shut: only the points near it are queried again, and the far room is cut off.
  map->Fill(Box(2.9, 1.4, 0, 3.1, 2.6, 2), VoxelState::kOccupied);
  EXPECT_FALSE(kept.IsFree(door));  // a search asking between floods sees the map as it is
  ASSERT_TRUE(kept.Flood(seeds, 10000000, StopCondition::Never()));
  EXPECT_FALSE(kept.Reached(beyond));
  EXPECT_GT(kept.sphere_queries(), 0);
  EXPECT_LT(kept.sphere_queries(), first / 4);
  SphereFlood fresh(*map, bounds, 0.3);
  ASSERT_TRUE(fresh.Flood(seeds, 10000000, StopCondition::Never()));
  EXPECT_EQ(kept.reached(), fresh.reached());
  // Open again: as a fresh flood once more.
  map->Fill(Box(2.9, 1.4, 0, 3.1, 2.6, 2), VoxelState::kFree);
  ASSERT_TRUE(kept.Flood(seeds, 10000000, StopCondition::Never()));
  EXPECT_TRUE(kept.Reached(beyond));
  EXPECT_LT(kept.sphere_queries(), first / 4);
  SphereFlood reopened(*map, bounds, 0.3);
  ASSERT_TRUE(reopened.Flood(seeds, 10000000, StopCondition::Never()));
  EXPECT_EQ(kept.reached(), reopened.reached());
}

// The body-centred lattice holds the cubic one (each cubic point is one of its points) and
// more: through a door 1.0 m clear between wall voxels (their centres 2 R + r apart at R = 0.5,
// r = 0.1) the free sphere centres lie strictly between the cubic lattice's planes, off its
// points' columns; the cell centres reach them.
TEST(SphereFlood, TheBodyCentredLatticeHoldsTheCubicOneAndPassesADoorTwoRadiiAndAVoxelWide) {
  auto map = std::make_unique<GridMap>(Box(0, 0, 0, 6, 4, 2), 0.1);
  map->Fill(Box(0, 0, 0, 6, 4, 2), VoxelState::kFree);
  map->Fill(Box(2.9, 0, 0, 3.1, 1.5, 2), VoxelState::kOccupied);
  map->Fill(Box(2.9, 2.5, 0, 3.1, 4, 2), VoxelState::kOccupied);
  const Aabb bounds = Box(0, 0, 0, 6, 4, 2);
  SphereFlood cubic(*map, bounds, 0.5);
  SphereFlood centred(*map, bounds, 0.5, UnknownSpace::kBlocked, SphereFlood::Lattice::kBodyCentred);
  EXPECT_DOUBLE_EQ(centred.step_m(), 0.5 * cubic.step_m());
  const Eigen::Vector3i start = cubic.Nearest({1.0, 2.0, 1.0});
  ASSERT_TRUE(cubic.Flood({start}, 10000000, StopCondition::Never()));
  ASSERT_TRUE(centred.Flood({centred.Nearest(cubic.Point(start))}, 10000000, StopCondition::Never()));
  for (const Eigen::Vector3i& i : cubic.reached()) ASSERT_TRUE(centred.Reached(centred.Nearest(cubic.Point(i))));
  EXPECT_GT(centred.reached().size(), cubic.reached().size());
  const Eigen::Vector3d beyond(5.0, 2.0, 1.0);
  EXPECT_TRUE(centred.Reached(centred.Nearest(beyond)));
  // The door 0.1 m narrower (the centres 2 R apart): no sphere's centre is more than R from both.
  map->Fill(Box(2.9, 1.5, 0, 3.1, 1.6, 2), VoxelState::kOccupied);
  ASSERT_TRUE(centred.Flood({centred.Nearest(cubic.Point(start))}, 10000000, StopCondition::Never()));
  EXPECT_FALSE(centred.Reached(centred.Nearest(beyond)));
}

// A map that cannot tell what changed (here: a grid off the map's voxel grid) has every verdict
// queried again.
TEST(SphereFlood, AMapThatCannotTellWhatChangedHasEveryPointQueriedAgain) {
  auto map = std::make_unique<GridMap>(Box(0.05, 0, 0, 3.05, 2, 2), 0.1);
  map->Fill(Box(0.05, 0, 0, 3.05, 2, 2), VoxelState::kFree);
  SphereFlood flood(*map, Box(0.05, 0, 0, 3.05, 2, 2), 0.3);
  const std::vector<Eigen::Vector3i> seeds{flood.Nearest({1.0, 1.0, 1.0})};
  ASSERT_TRUE(flood.Flood(seeds, 10000000, StopCondition::Never()));
  map->Fill(Box(2.5, 0, 0, 3.05, 2, 2), VoxelState::kOccupied);
  ASSERT_TRUE(flood.Flood(seeds, 10000000, StopCondition::Never()));
  SphereFlood fresh(*map, Box(0.05, 0, 0, 3.05, 2, 2), 0.3);
  ASSERT_TRUE(fresh.Flood(seeds, 10000000, StopCondition::Never()));
  EXPECT_EQ(flood.sphere_queries(), fresh.sphere_queries());  // every point it saw
  EXPECT_EQ(flood.reached(), fresh.reached());
}

}  // namespace
}  // namespace mavex
