#include "mavex/sim/path_check.h"

#include <gtest/gtest.h>

#include "grid_map.h"

namespace mavex::sim {
namespace {

const Aabb kBounds{{0.0, 0.0, 0.0}, {8.0, 4.0, 3.0}};

// A known room, free but for a wall at x in [4.0, 4.2) that ends at y = 2.0.
std::unique_ptr<testing::GridMap> Room() {
  auto map = std::make_unique<testing::GridMap>(kBounds, 0.1);
  map->Fill(kBounds, VoxelState::kFree);
  map->Fill(Aabb{{4.0, 0.0, 0.0}, {4.2, 2.0, 3.0}}, VoxelState::kOccupied);
  return map;
}

Path Through(std::initializer_list<Eigen::Vector3d> points) {
  Path path;
  for (const Eigen::Vector3d& p : points) path.waypoints_W.emplace_back(p, 0.0);
  return path;
}

TEST(PathAheadBlocked, ChecksTheSegmentsAheadWithinReach) {
  const auto map = Room();
  const Path around = Through({{1.0, 3.0, 1.5}, {7.0, 3.0, 1.5}});
  EXPECT_FALSE(PathAheadBlocked(*map, around, 1, {1.0, 3.0, 1.5}, 0.5, 10.0));
  const Path through = Through({{1.0, 1.0, 1.5}, {2.0, 1.0, 1.5}, {7.0, 1.0, 1.5}});
  EXPECT_TRUE(PathAheadBlocked(*map, through, 1, {1.5, 1.0, 1.5}, 0.5, 10.0));
  // The wall lies on the segment after the first waypoint beyond reach: not checked yet.
  EXPECT_FALSE(PathAheadBlocked(*map, through, 1, {1.5, 1.0, 1.5}, 0.5, 0.2));
  // A vehicle 5 cm off a path planned 0.52 m from the wall's voxel centres (a tracking error)
  // closes in on them; within the plan's corridor (the radius less the error) the path is free.
  const Path margin = Through({{1.0, 2.47, 1.5}, {7.0, 2.47, 1.5}});
  EXPECT_FALSE(PathAheadBlocked(*map, margin, 1, {2.0, 2.47, 1.5}, 0.5, 10.0));
  EXPECT_TRUE(PathAheadBlocked(*map, margin, 1, {2.0, 2.42, 1.5}, 0.5, 10.0));
  EXPECT_FALSE(PathAheadBlocked(*map, margin, 1, {2.0, 2.42, 1.5}, 0.5, 10.0, std::nullopt, 0.45));
  // Unknown space is no obstacle to a path already being flown.
  map->Fill(Aabb{{1.0, 2.5, 1.0}, {2.0, 3.5, 2.0}}, VoxelState::kUnknown);
  EXPECT_FALSE(PathAheadBlocked(*map, around, 1, {0.5, 3.0, 1.5}, 0.5, 10.0));
}

TEST(PathAheadBlocked, APathThatStartsTooCloseToAWallMayLeaveItButNotCloseIn) {
  const auto map = Room();
  // 0.3 m from the wall's face, 0.35 m from its voxels' centres: its 0.5 m sphere is not free.
  const Eigen::Vector3d p(3.7, 1.0, 1.5);
  EXPECT_FALSE(map->IsSphereFree(p, 0.5, UnknownSpace::kFree));
  EXPECT_NEAR(FreeRadiusM(*map, p, 0.5), 0.35, 0.5 / 64 + 1e-9);
  const std::optional<double> leave = LeavingRadiusM(*map, p, 0.5);
  ASSERT_TRUE(leave);
  EXPECT_NEAR(*leave, 0.35 - 0.025, 0.5 / 64 + 1e-9);
  EXPECT_FALSE(LeavingRadiusM(*map, {2.0, 1.0, 1.5}, 0.5));
  const Path away = Through({p, {2.5, 1.0, 1.5}, {1.0, 3.0, 1.5}});
  EXPECT_FALSE(PathAheadBlocked(*map, away, 1, p, 0.5, 10.0, leave));
  // A path that began with a free sphere replans when the sphere closes in on the vehicle.
  EXPECT_TRUE(PathAheadBlocked(*map, away, 1, p, 0.5, 10.0));
  // Only the first segment is a way out.
  const Path later = Through({{3.7, 3.0, 1.5}, p, {2.5, 1.0, 1.5}});
  EXPECT_TRUE(PathAheadBlocked(*map, later, 2, p, 0.5, 10.0, leave));
  const Path along = Through({p, {3.7, 1.9, 1.5}});  // parallel to the wall: clearance kept
  EXPECT_FALSE(PathAheadBlocked(*map, along, 1, p, 0.5, 10.0, leave));
  const Path closer = Through({p, {3.85, 3.0, 1.5}});
  EXPECT_TRUE(PathAheadBlocked(*map, closer, 1, p, 0.5, 10.0, leave));
  // The later segments need the whole sphere again.
  const Path back = Through({p, {2.5, 1.0, 1.5}, {3.6, 1.5, 1.5}});
  EXPECT_TRUE(PathAheadBlocked(*map, back, 1, p, 0.5, 10.0, leave));
  // The clearance to keep is the one where the path began: a vehicle that drifts towards the wall
  // (a tracking error, a creep by less than a quarter voxel a frame) is stopped once it is closer.
  const Eigen::Vector3d drifted(3.74, 1.2, 1.5);
  EXPECT_TRUE(PathAheadBlocked(*map, along, 1, drifted, 0.5, 10.0, leave));
  EXPECT_FALSE(PathAheadBlocked(*map, along, 1, drifted, 0.5, 10.0, LeavingRadiusM(*map, drifted, 0.5)));
  // Inside an occupied voxel there is no clearance to keep.
  EXPECT_EQ(FreeRadiusM(*map, {4.1, 1.0, 1.5}, 0.5), 0.0);
}

}  // namespace
}  // namespace mavex::sim
