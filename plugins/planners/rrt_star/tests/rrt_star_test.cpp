#include "rrt_star.h"
#include "grid_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "grid_map.h"
#include "lattice_search.h"

namespace mavex::rrt_star {
namespace {

using Status = PlanResult::Status;
using testing::GridMap;

const Aabb kBounds{{0.0, 0.0, 0.0}, {10.0, 6.0, 3.0}};

// Fewer expansions than the default: the brute-force GridMap answers sphere queries slowly.
RrtStarConfig Small() {
  RrtStarConfig config;
  config.max_iterations = 600;
  config.refine_iterations = 100;
  return config;
}

// A free room with a wall at x = 5 (0.2 m thick) and a 1.4 m door at y in [2.3, 3.7].
std::unique_ptr<GridMap> RoomWithDoor() {
  auto map = std::make_unique<GridMap>(kBounds, 0.1);
  map->Fill(kBounds, VoxelState::kFree);
  map->Fill(Aabb{{4.9, 0.0, 0.0}, {5.1, 2.3, 3.0}}, VoxelState::kOccupied);
  map->Fill(Aabb{{4.9, 3.7, 0.0}, {5.1, 6.0, 3.0}}, VoxelState::kOccupied);
  return map;
}

void ExpectCollisionFree(const RrtStar& planner, const std::vector<Eigen::Vector3d>& points) {
  ASSERT_GE(points.size(), 2u);
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    EXPECT_TRUE(planner.collision().IsSegmentFree(points[i], points[i + 1])) << "segment " << i;
  }
}

TEST(RrtStar, GoesThroughTheDoor) {
  const auto map = RoomWithDoor();
  RrtStar planner(*map, kBounds, 0.5, Small(), 7);
  const Eigen::Vector3d start(2.0, 1.0, 1.5), goal(8.0, 1.0, 1.5);
  const RrtStarOutcome out = planner.Plan(start, goal, false, StopCondition::Never());
  ASSERT_EQ(out.status, Status::kFound) << out.message;
  EXPECT_EQ(out.points_W.front(), start);
  EXPECT_EQ(out.points_W.back(), goal);
  ExpectCollisionFree(planner, out.points_W);
  // Through the door: some waypoint near x = 5 lies in the door's span.
  bool through = false;
  for (std::size_t i = 0; i + 1 < out.points_W.size(); ++i) {
    const Eigen::Vector3d& a = out.points_W[i];
    const Eigen::Vector3d& b = out.points_W[i + 1];
    if ((a.x() - 5.0) * (b.x() - 5.0) <= 0.0) {
      const double y = a.y() + (b.y() - a.y()) * (5.0 - a.x()) / (b.x() - a.x());
      through = y > 2.3 + 0.5 && y < 3.7 - 0.5;
    }
  }
  EXPECT_TRUE(through);
  EXPECT_LE(out.iterations, Small().max_iterations);
  // Shortcut: no waypoint can be dropped.
  EXPECT_EQ(lattice::ShortcutPath(out.points_W,
                                  [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
                                    return planner.collision().IsSegmentFree(a, b);
                                  })
                .size(),
            out.points_W.size());
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < out.points_W.size(); ++i) length += (out.points_W[i + 1] - out.points_W[i]).norm();
  EXPECT_LT(length, 1.3 * (2 * std::hypot(3.0, 2.0)));  // near the shortest (~7.2 m)
}

TEST(RrtStar, StraightLineWhenInSight) {
  const auto map = RoomWithDoor();
  RrtStar planner(*map, kBounds, 0.5, Small(), 1);
  const RrtStarOutcome out = planner.Plan({1, 1, 1.5}, {4, 5, 1.5}, false, StopCondition::Never());
  ASSERT_EQ(out.status, Status::kFound);
  EXPECT_EQ(out.points_W.size(), 2u);
}

TEST(RrtStar, SameSeedSamePath) {
  const auto map = RoomWithDoor();
  RrtStar a(*map, kBounds, 0.5, Small(), 42), b(*map, kBounds, 0.5, Small(), 42);
  for (int i = 0; i < 2; ++i) {
    const RrtStarOutcome pa = a.Plan({2, 1, 1.5}, {8.0, 1.0 + i, 1.5}, false, StopCondition::Never());
    const RrtStarOutcome pb = b.Plan({2, 1, 1.5}, {8.0, 1.0 + i, 1.5}, false, StopCondition::Never());
    ASSERT_EQ(pa.status, Status::kFound);
    EXPECT_EQ(pa.points_W, pb.points_W);
    EXPECT_EQ(pa.iterations, pb.iterations);
  }
}

TEST(RrtStar, PartialPathEndsSafelyBeforeAGoalNextToUnknownSpace) {
  GridMap map(kBounds, 0.1);
  map.Fill(Aabb{{0.0, 0.0, 0.0}, {6.0, 6.0, 3.0}}, VoxelState::kFree);  // unknown beyond x = 6
  RrtStar planner(map, kBounds, 0.5, Small(), 3);
  const Eigen::Vector3d start(2, 3, 1.5), goal(6.1, 3, 1.5);
  EXPECT_EQ(planner.Plan(start, goal, false, StopCondition::Never()).status, Status::kGoalBlocked);
  const RrtStarOutcome out = planner.Plan(start, goal, true, StopCondition::Never());
  ASSERT_EQ(out.status, Status::kPartial) << out.message;
  EXPECT_TRUE(planner.collision().IsPointFree(out.points_W.back()));
  EXPECT_LT((out.points_W.back() - goal).norm(), RrtStarConfig{}.partial_max_gap_m);
  EXPECT_GT((out.points_W.back() - goal).norm(), 0.5);  // the safety radius keeps it off the frontier
  ExpectCollisionFree(planner, out.points_W);
}

// Free space past the planning bounds (y > 6) and a shelf: a blocked goal's nearest free point
// lies past the bounds or above the goals' band, and is not taken; a start just outside the
// bounds is led back in (issue 20: a run that flew out of its bounds ended `stuck`).
TEST(RrtStar, ReplacedGoalsAndEscapesStayInsideTheBoundsAndTheBand) {
  const Aabb map_box{{0.0, 0.0, 0.0}, {10.0, 8.0, 4.0}};
  GridMap map(map_box, 0.1);
  map.Fill(map_box, VoxelState::kFree);
  map.Fill(Aabb{{4.6, 5.3, 0.0}, {5.4, 5.7, 4.0}}, VoxelState::kOccupied);  // a pillar at the bounds' edge
  map.Fill(Aabb{{0.0, 0.0, 1.6}, {2.0, 5.0, 2.0}}, VoxelState::kOccupied);  // a shelf
  Aabb band = kBounds;
  band.min_W.z() = 0.5;
  band.max_W.z() = 2.2;
  RrtStar planner(map, kBounds, 0.5, Small(), 3, band);
  RrtStar unbanded(map, kBounds, 0.5, Small(), 3);

  const Eigen::Vector3d behind_pillar(5.0, 5.9, 1.0);  // free 0.5 m past the bounds, 1.0 m inside them
  const RrtStarOutcome a = planner.Plan({5.0, 2.0, 1.0}, behind_pillar, true, StopCondition::Never());
  ASSERT_EQ(a.status, Status::kPartial) << a.message;
  EXPECT_TRUE(kBounds.Contains(a.points_W.back()));
  EXPECT_NEAR((a.points_W.back() - behind_pillar).norm(), 1.0, 1e-9);
  ExpectCollisionFree(planner, a.points_W);

  const Eigen::Vector3d on_shelf(1.5, 2.5, 2.1);  // free 0.5 m above, 1.0 m beside in the band
  const RrtStarOutcome above = unbanded.Plan({5.0, 2.5, 2.1}, on_shelf, true, StopCondition::Never());
  ASSERT_EQ(above.status, Status::kPartial) << above.message;
  EXPECT_GT(above.points_W.back().z(), 2.5);  // without a band the nearest point is above
  const RrtStarOutcome beside = planner.Plan({5.0, 2.5, 2.1}, on_shelf, true, StopCondition::Never());
  ASSERT_EQ(beside.status, Status::kPartial) << beside.message;
  EXPECT_TRUE(band.Contains(beside.points_W.back()));

  const Eigen::Vector3d outside(5.0, 6.3, 1.0);  // past the bounds, behind the pillar: no way back in near
  EXPECT_EQ(planner.Plan(outside, {5.0, 2.0, 1.0}, false, StopCondition::Never()).status, Status::kStartBlocked);
  const Eigen::Vector3d beside_pillar(3.0, 6.3, 1.0);
  const RrtStarOutcome back = planner.Plan(beside_pillar, {5.0, 2.0, 1.0}, false, StopCondition::Never());
  ASSERT_EQ(back.status, Status::kFound) << back.message;
  EXPECT_EQ(back.points_W.front(), beside_pillar);
  for (std::size_t i = 1; i < back.points_W.size(); ++i) EXPECT_TRUE(kBounds.Contains(back.points_W[i])) << i;
}

TEST(RrtStar, ReportsBlockedStartsAndUnreachableGoals) {
  const auto map = RoomWithDoor();
  map->Fill(Aabb{{7.0, 0.0, 0.0}, {10.0, 6.0, 3.0}}, VoxelState::kOccupied);
  map->Fill(Aabb{{8.0, 2.0, 1.0}, {9.5, 4.0, 2.5}}, VoxelState::kFree);  // a sealed pocket
  RrtStarConfig config;
  config.max_iterations = 300;
  RrtStar planner(*map, kBounds, 0.5, config, 5);
  EXPECT_EQ(planner.Plan({7.55, 1.0, 1.5}, {2, 2, 1.5}, true, StopCondition::Never()).status, Status::kStartBlocked);
  EXPECT_EQ(planner.Plan({-1.0, 1.0, 1.5}, {2, 2, 1.5}, true, StopCondition::Never()).status, Status::kStartBlocked);
  const RrtStarOutcome out = planner.Plan({2, 3, 1.5}, {8.75, 3, 1.75}, false, StopCondition::Never());
  EXPECT_EQ(out.status, Status::kNoPath) << out.message;
  EXPECT_EQ(out.iterations, 300);
  EXPECT_NE(out.message.find("sealed off from the start"), std::string::npos) << out.message;
  // Another goal in the same pocket, on the same map and from the same start: known at once.
  const RrtStarOutcome again = planner.Plan({2, 3, 1.5}, {8.8, 3.05, 1.75}, false, StopCondition::Never());
  EXPECT_EQ(again.status, Status::kNoPath);
  EXPECT_EQ(again.iterations, 0);
  // The map changed: searched again, and the stop condition stops the tree.
  map->Fill(Aabb{{0.5, 0.5, 0.5}, {0.6, 0.6, 0.6}}, VoxelState::kFree);
  const RrtStarOutcome stopped = planner.Plan({2, 3, 1.5}, {8.75, 3, 1.75}, false, StopCondition::AfterIterations(10));
  EXPECT_EQ(stopped.status, Status::kStopped);
  // A pocket larger than its flood's budget is left to the start's flood (no lattice search where
  // the start reaches none of the goal's lattice points); with that out of its budget too, to the
  // lattice search.
  config.pocket_max_nodes = 10;
  RrtStar start_flood(*map, kBounds, 0.5, config, 5);
  const RrtStarOutcome outside = start_flood.Plan({2, 3, 1.5}, {8.75, 3, 1.75}, false, StopCondition::Never());
  EXPECT_EQ(outside.status, Status::kNoPath);
  EXPECT_NE(outside.message.find("lattice points the start reaches"), std::string::npos) << outside.message;
  EXPECT_EQ(outside.message.find("lattice search"), std::string::npos) << outside.message;
  // Another goal there: no tree reaches it (the start's flood of spheres of TreeReachRadiusM,
  // made beside the first, meets none of its lattice points), so none is grown.
  const RrtStarOutcome again_outside = start_flood.Plan({2, 3, 1.5}, {8.8, 3.05, 1.75}, false, StopCondition::Never());
  EXPECT_EQ(again_outside.status, Status::kNoPath);
  EXPECT_EQ(again_outside.iterations, 0);
  EXPECT_NE(again_outside.message.find("no tree reaches the goal"), std::string::npos) << again_outside.message;
  config.reach_max_nodes = 10;
  RrtStar small_flood(*map, kBounds, 0.5, config, 5);
  const RrtStarOutcome searched = small_flood.Plan({2, 3, 1.5}, {8.75, 3, 1.75}, false, StopCondition::Never());
  EXPECT_EQ(searched.status, Status::kNoPath);
  EXPECT_NE(searched.message.find("lattice search"), std::string::npos) << searched.message;
  // On a changed map the last flood is a hint, checked on the new map's flood: the goal is still
  // out of reach; once the pocket opens towards the room, a tree is grown again.
  map->Fill(Aabb{{0.5, 0.5, 0.5}, {0.6, 0.6, 0.6}}, VoxelState::kOccupied);
  EXPECT_EQ(start_flood.Plan({2, 3, 1.5}, {8.75, 3, 1.75}, false, StopCondition::Never()).iterations, 0);
  map->Fill(Aabb{{7.0, 2.0, 1.0}, {8.0, 4.0, 2.5}}, VoxelState::kFree);
  const RrtStarOutcome opened = start_flood.Plan({2, 3, 1.5}, {8.75, 3, 1.75}, false, StopCondition::Never());
  EXPECT_NE(opened.status, Status::kNoPath) << opened.message;
}

TEST(RrtStar, AStartWhoseOwnVoxelTurnedOccupiedLeavesIt) {
  // The map's coarse voxels: the vehicle's own voxel can be marked occupied by a surface inside
  // it that the vehicle itself keeps clear of. The way out may cross that voxel, no other.
  const auto map = RoomWithDoor();
  map->Fill(Aabb{{2.0, 2.0, 1.4}, {2.1, 2.1, 1.5}}, VoxelState::kOccupied);
  RrtStar planner(*map, kBounds, 0.5, Small(), 5);
  const RrtStarOutcome out = planner.Plan({2.05, 2.05, 1.45}, {2.0, 4.0, 1.5}, false, StopCondition::Never());
  ASSERT_EQ(out.status, Status::kFound) << out.message;
  ASSERT_GE(out.points_W.size(), 3u);
  EXPECT_TRUE(planner.collision().IsPointFree(out.points_W[1]));
  EXPECT_LE((out.points_W[1] - out.points_W[0]).norm(), 1.0 + 1e-9);  // within 2 R
  ExpectCollisionFree(planner, {out.points_W.begin() + 1, out.points_W.end()});
}

// A room 3 m tall beside a shelf whose free sphere centres (R = 0.5) form a sliver 2 cm thick,
// between two planes of the lattice: the vehicle can stop there (a partial goal put at the edge
// of free space), yet no segment longer than one step leaves it.
std::unique_ptr<GridMap> RoomAndShelf() {
  auto map = std::make_unique<GridMap>(kBounds, 0.1);
  map->Fill(kBounds, VoxelState::kOccupied);
  map->Fill(Aabb{{0.0, 0.0, 0.0}, {3.0, 3.0, 3.0}}, VoxelState::kFree);
  map->Fill(Aabb{{3.0, 0.0, 0.5}, {6.0, 3.0, 1.52}}, VoxelState::kFree);
  return map;
}

TEST(RrtStar, AStartOrGoalInASliverOfFreeSpaceIsMovedToOneThatJoinsTheLattice) {
  const auto map = RoomAndShelf();
  RrtStar planner(*map, kBounds, 0.5, Small(), 3);
  const SphereCollision& collision = planner.collision();
  const Eigen::Vector3d sliver(3.3, 1.5, 1.01), room(1.5, 1.5, 1.5);
  ASSERT_TRUE(collision.IsPointFree(sliver));
  ASSERT_FALSE(JoinsLattice(collision, kBounds, sliver));
  ASSERT_TRUE(JoinsLattice(collision, kBounds, room));
  // Out of the sliver first, then on: before, the tree spent its 600 expansions and the lattice
  // search its corners, for no path.
  const RrtStarOutcome out = planner.Plan(sliver, room, false, StopCondition::Never());
  ASSERT_EQ(out.status, Status::kFound) << out.message;
  ASSERT_GE(out.points_W.size(), 3u);
  EXPECT_EQ(out.points_W.front(), sliver);
  EXPECT_TRUE(JoinsLattice(collision, kBounds, out.points_W[1]));
  ExpectCollisionFree(planner, {out.points_W.begin() + 1, out.points_W.end()});
  // A goal there is unsafe: with partial paths, the path ends at a point that joins, near it.
  const RrtStarOutcome partial = planner.Plan(room, sliver, true, StopCondition::Never());
  ASSERT_EQ(partial.status, Status::kPartial) << partial.message;
  EXPECT_TRUE(JoinsLattice(collision, kBounds, partial.points_W.back()));
  EXPECT_LE((partial.points_W.back() - sliver).norm(), Small().partial_max_gap_m);
  EXPECT_EQ(planner.Plan(room, sliver, false, StopCondition::Never()).status, Status::kGoalBlocked);
}

// Rock at r = 0.2 m with an L-shaped duct whose free voxels are five by five (1.0 m): a sphere of
// R = 0.5 fits only within 0.1 m of each leg's axis (the maze's dead ends at 0.2 m are as narrow
// across, though taller).
const Aabb kRock{{0.0, 0.0, 0.0}, {6.0, 4.0, 3.0}};
std::unique_ptr<GridMap> NarrowL() {
  auto map = std::make_unique<GridMap>(kRock, 0.2);
  map->Fill(kRock, VoxelState::kOccupied);
  map->Fill(Aabb{{0.4, 1.0, 1.0}, {5.0, 2.0, 2.0}}, VoxelState::kFree);   // along x: centres y, z 1.1-1.9
  map->Fill(Aabb{{4.0, 1.0, 1.0}, {5.0, 3.95, 2.0}}, VoxelState::kFree);  // along y: centres x 4.1-4.9
  return map;
}

TEST(RrtStar, FindsANarrowPassageThroughTheLattice) {
  const auto map = NarrowL();
  const Eigen::Vector3d start(1.0, 1.5, 1.5), goal(4.5, 3.3, 1.5);
  RrtStarConfig tree_only = Small();
  tree_only.lattice_max_nodes = 0;
  EXPECT_EQ(RrtStar(*map, kRock, 0.5, tree_only, 7).Plan(start, goal, false, StopCondition::Never()).status,
            Status::kNoPath);
  RrtStar planner(*map, kRock, 0.5, Small(), 7);
  const RrtStarOutcome out = planner.Plan(start, goal, false, StopCondition::Never());
  ASSERT_EQ(out.status, Status::kFound) << out.message;
  EXPECT_EQ(out.points_W.front(), start);
  EXPECT_EQ(out.points_W.back(), goal);
  EXPECT_LE(out.points_W.size(), 4u);  // straightened about the corner
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < out.points_W.size(); ++i) length += (out.points_W[i + 1] - out.points_W[i]).norm();
  EXPECT_LT(length, 1.05 * (3.5 + 1.8));
  ExpectCollisionFree(planner, out.points_W);
}

// Two rooms, 0.1 m voxels, joined by a door 1.0 m wide in the wall at x = 3 (its wall voxels'
// centres 1.1 m apart).
const Aabb kDoorRoom{{0.0, 0.0, 0.0}, {6.0, 4.0, 2.0}};
std::unique_ptr<GridMap> DoorBetweenCubicPlanes() {
  auto map = std::make_unique<GridMap>(kDoorRoom, 0.1);
  map->Fill(kDoorRoom, VoxelState::kFree);
  map->Fill(Aabb{{2.9, 0.0, 0.0}, {3.1, 1.5, 2.0}}, VoxelState::kOccupied);
  map->Fill(Aabb{{2.9, 2.5, 0.0}, {3.1, 4.0, 2.0}}, VoxelState::kOccupied);
  return map;
}

// A door whose wall voxels' centres lie 1.1 m apart, for R = 0.52: free sphere centres only
// within 3 cm of its middle plane, strictly between two planes of the cubic lattice (its points
// sit on the wall voxels' columns, 0.50 and 0.60 m from them); the body-centred lattice's cell
// centres, off the columns, pass it.
TEST(LatticeSearch, TheBodyCentredLatticePassesADoorBetweenTheCubicLatticesPlanes) {
  const Aabb& box = kDoorRoom;
  const auto map = DoorBetweenCubicPlanes();
  const SphereCollision collision(*map, 0.52, UnknownSpace::kBlocked);
  const Eigen::Vector3d start(1.0, 1.0, 1.0), goal(5.0, 3.0, 1.0);
  EXPECT_TRUE(LatticeSearch(collision, box, start, goal, 1000000, StopCondition::Never()).points_W.empty());
  const LatticeOutcome out = LatticeSearch(collision, box, start, goal, 1000000, StopCondition::Never(), nullptr,
                                           SphereFlood::Lattice::kBodyCentred);
  ASSERT_FALSE(out.points_W.empty());
  EXPECT_EQ(out.points_W.front(), start);
  EXPECT_EQ(out.points_W.back(), goal);
  for (std::size_t i = 0; i + 1 < out.points_W.size(); ++i)
    EXPECT_TRUE(collision.IsSegmentFree(out.points_W[i], out.points_W[i + 1])) << i;
  // The start's flood on each lattice says the same.
  ReachableLattice cubic, centred(SphereFlood::Lattice::kBodyCentred);
  for (ReachableLattice* reach : {&cubic, &centred}) {
    reach->Keep(map->revision(), start);
    reach->Flood(*map, collision, box, 10000000, StopCondition::Never());
  }
  EXPECT_TRUE(cubic.Excludes(collision, box, goal));
  EXPECT_FALSE(centred.Excludes(collision, box, goal));
}

// The door above, for the planner on its cubic lattice: once the start's cubic flood has shut the
// goal out (after a tree too small to pass), the next plan to it floods the body-centred lattice,
// finds the goal reached there and searches that lattice instead of growing a tree. Before
// (door_search false), every plan to it was a failed tree.
TEST(RrtStar, AGoalPastADoorOnlyTheBodyCentredLatticePassesGetsThatLatticesSearch) {
  const Aabb& box = kDoorRoom;
  const auto map = DoorBetweenCubicPlanes();
  const Eigen::Vector3d start(1.0, 1.0, 1.0), goal(5.0, 3.0, 1.0);
  RrtStarConfig config;
  config.max_iterations = 20;
  config.pocket_max_nodes = 10;
  for (const bool doors : {false, true}) {
    config.door_search = doors;
    RrtStar planner(*map, box, 0.52, config, 3);
    const RrtStarOutcome first = planner.Plan(start, goal, false, StopCondition::Never());
    EXPECT_EQ(first.status, Status::kNoPath) << first.message;
    EXPECT_NE(first.message.find("lattice points the start reaches"), std::string::npos) << first.message;
    const RrtStarOutcome second = planner.Plan(start, goal, false, StopCondition::Never());
    if (!doors) {
      EXPECT_EQ(second.status, Status::kNoPath) << second.message;
      EXPECT_EQ(second.iterations, 20);
      continue;
    }
    ASSERT_EQ(second.status, Status::kFound) << second.message;
    EXPECT_EQ(second.iterations, 0);
    EXPECT_NE(second.message.find("past a door"), std::string::npos) << second.message;
    EXPECT_EQ(second.points_W.front(), start);
    EXPECT_EQ(second.points_W.back(), goal);
    for (std::size_t i = 0; i + 1 < second.points_W.size(); ++i)
      EXPECT_TRUE(planner.collision().IsSegmentFree(second.points_W[i], second.points_W[i + 1])) << i;
  }
}

TEST(LatticeSearch, GivesUpOnASealedPocketWithinItsBudget) {
  const auto map = NarrowL();
  map->Fill(Aabb{{2.0, 3.0, 0.5}, {3.2, 3.95, 2.5}}, VoxelState::kFree);  // sealed from the duct
  const SphereCollision collision(*map, 0.5, UnknownSpace::kBlocked);
  const Eigen::Vector3d start(1.0, 1.5, 1.5), pocket(2.6, 3.5, 1.5);
  ASSERT_TRUE(collision.IsPointFree(pocket));
  const LatticeOutcome flood = LatticeSearch(collision, kRock, start, pocket, 1000000, StopCondition::Never());
  EXPECT_TRUE(flood.points_W.empty());
  EXPECT_GT(flood.nodes, 100);
  const LatticeOutcome capped = LatticeSearch(collision, kRock, start, pocket, 50, StopCondition::Never());
  EXPECT_TRUE(capped.points_W.empty());
  EXPECT_EQ(capped.nodes, 50);
  // Reachable, and the same answer twice.
  const Eigen::Vector3d goal(4.5, 3.3, 1.5);
  const LatticeOutcome a = LatticeSearch(collision, kRock, start, goal, 1000000, StopCondition::Never());
  ASSERT_FALSE(a.points_W.empty());
  EXPECT_EQ(a.points_W, LatticeSearch(collision, kRock, start, goal, 1000000, StopCondition::Never()).points_W);
}

// The start's flood and the lattice search walk one lattice: a goal the flood excludes has no
// lattice path, and one it does not exclude has one (the duct at 0.2 m: free centres on its axis).
TEST(ReachableLattice, ExcludesExactlyTheGoalsTheLatticeSearchCannotReach) {
  const auto map = NarrowL();
  map->Fill(Aabb{{2.0, 3.0, 0.5}, {3.2, 3.95, 2.5}}, VoxelState::kFree);  // sealed from the duct
  const SphereCollision collision(*map, 0.5, UnknownSpace::kBlocked);
  const Eigen::Vector3d start(1.0, 1.5, 1.5);
  ReachableLattice reach;
  reach.Keep(map->revision(), start);
  EXPECT_FALSE(reach.flooded());
  reach.Flood(*map, collision, kRock, 1000000, StopCondition::Never());
  ASSERT_TRUE(reach.flooded());
  EXPECT_GT(reach.points(), 25u);  // along both arms of the L
  int excluded = 0, reached = 0;
  for (const Eigen::Vector3d& goal :
       {Eigen::Vector3d(2.6, 3.5, 1.5), Eigen::Vector3d(2.5, 3.5, 1.1), Eigen::Vector3d(4.5, 3.3, 1.5),
        Eigen::Vector3d(3.0, 1.5, 1.5), Eigen::Vector3d(4.5, 2.6, 1.5)}) {
    ASSERT_TRUE(collision.IsPointFree(goal) && JoinsLattice(collision, kRock, goal)) << goal.transpose();
    const bool found = !LatticeSearch(collision, kRock, start, goal, 1000000, StopCondition::Never()).points_W.empty();
    EXPECT_EQ(reach.Excludes(collision, kRock, goal), !found) << goal.transpose();
    (found ? reached : excluded) += 1;
  }
  EXPECT_EQ(excluded, 2);
  EXPECT_EQ(reached, 3);
  // Another start, or the map changed: the flood is forgotten.
  reach.Keep(map->revision(), Eigen::Vector3d(1.2, 1.5, 1.5));
  EXPECT_FALSE(reach.flooded());
  // Out of budget: it proves nothing.
  reach.Flood(*map, collision, kRock, 20, StopCondition::Never());
  EXPECT_FALSE(reach.Excludes(collision, kRock, Eigen::Vector3d(2.6, 3.5, 1.5)));
}

}  // namespace
}  // namespace mavex::rrt_star
