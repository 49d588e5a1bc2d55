#include "frontier_tour.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <random>

#include "grid_map.h"
#include "test_doubles.h"

namespace mavex::frontier_tour {
namespace {

using testing::PointVehicle;
using testing::ScriptedPlanner;

// Costs between points on a line (start at 0): |a - b|.
struct LineCosts {
  std::vector<double> from_start;
  std::vector<std::vector<double>> between;
  explicit LineCosts(const std::vector<double>& xs) : between(xs.size(), std::vector<double>(xs.size())) {
    for (std::size_t a = 0; a < xs.size(); ++a) {
      from_start.push_back(std::abs(xs[a]));
      for (std::size_t b = 0; b < xs.size(); ++b) between[a][b] = std::abs(xs[a] - xs[b]);
    }
  }
};

TEST(SolveOpenTour, TwoOptMendsTheNearestNeighboursTour) {
  // Nearest neighbour: 1, 3, 5, then back to -1.5 (11.5); the best: -1.5 first (8).
  const LineCosts c({1.0, -1.5, 3.0, 5.0});
  const std::vector<int> order = SolveOpenTour(c.from_start, c.between);
  EXPECT_EQ(order, (std::vector<int>{1, 0, 2, 3}));
  EXPECT_DOUBLE_EQ(TourCost(order, c.from_start, c.between), 8.0);
  EXPECT_DOUBLE_EQ(TourCost(SolveOpenTour(c.from_start, c.between, 0), c.from_start, c.between), 11.5);  // no pass
  EXPECT_TRUE(SolveOpenTour({}, {}).empty());
}

TEST(SolveOpenTour, EndsWhereNoReversalShortensItAndNearTheOptimumOfSmallTours) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<Eigen::Vector2d> p(7);
    for (auto& q : p) q = Eigen::Vector2d(u(rng), u(rng));
    std::vector<double> from_start;
    std::vector<std::vector<double>> between(p.size(), std::vector<double>(p.size()));
    for (std::size_t a = 0; a < p.size(); ++a) {
      from_start.push_back(p[a].norm());
      for (std::size_t b = 0; b < p.size(); ++b) between[a][b] = (p[a] - p[b]).norm();
    }
    std::vector<int> order = SolveOpenTour(from_start, between);
    const double cost = TourCost(order, from_start, between);
    EXPECT_LE(cost, TourCost(SolveOpenTour(from_start, between, 0), from_start, between) + 1e-9);
    for (std::size_t i = 0; i + 1 < order.size(); ++i) {
      for (std::size_t j = i + 1; j < order.size(); ++j) {
        std::vector<int> reversed = order;
        std::reverse(reversed.begin() + i, reversed.begin() + j + 1);
        EXPECT_GE(TourCost(reversed, from_start, between), cost - 1e-9) << trial;
      }
    }
    std::vector<int> all(p.size());
    std::iota(all.begin(), all.end(), 0);
    double best = 1e18;
    do best = std::min(best, TourCost(all, from_start, between));
    while (std::next_permutation(all.begin(), all.end()));
    EXPECT_LE(cost, 1.25 * best) << trial;  // 2-opt is no exact solver; near the optimum here
  }
}

const Aabb kBounds{{0.0, 0.0, 0.0}, {12.8, 12.8, 3.2}};

// A known slab x < 6.4 open to unknown beyond, with a wall across it at x = 4.0-4.2.
std::unique_ptr<testing::GridMap> SlabWithWall() {
  auto map = std::make_unique<testing::GridMap>(kBounds, 0.1);
  map->Fill(Aabb{{0.0, 0.0, 0.0}, {6.4, 12.8, 3.2}}, VoxelState::kFree);
  map->Fill(Aabb{{4.0, 0.0, 0.0}, {4.2, 12.8, 3.2}}, VoxelState::kOccupied);
  return map;
}

ViewOptions Camera() {
  ViewOptions o;
  o.radius_m = 0.5;
  o.max_view_distance_m = 3.0;
  o.hfov_rad = M_PI / 2;
  o.vfov_rad = M_PI / 3;
  o.range_m = 5.0;
  return o;
}

TEST(FindViewpoints, FaceTheClusterFromFreeSpaceInTheBandAndInSightOfIt) {
  const auto map = SlabWithWall();
  std::vector<Eigen::Vector3d> voxels;
  for (double y = 6.05; y < 7.0; y += 0.1) {
    for (double z = 1.05; z < 2.0; z += 0.1) voxels.emplace_back(6.35, y, z);
  }
  const Eigen::Vector3d centre(6.35, 6.5, 1.5);
  const SamplingRegion area{kBounds, 1.0, 2.0};
  const std::vector<Viewpoint> views = FindViewpoints(*map, voxels, centre, area, Camera());
  ASSERT_FALSE(views.empty());
  EXPECT_LE(views.size(), 3u);
  for (const Viewpoint& v : views) {
    const Eigen::Vector3d& p = v.pose_W.position_W;
    EXPECT_GT(p.x(), 4.2 + 0.5);  // between the wall and the frontier: the wall hides it from beyond
    EXPECT_LT(p.x(), 6.4 - 0.5);
    EXPECT_TRUE(map->IsSphereFree(p, 0.5, UnknownSpace::kBlocked));
    EXPECT_NEAR(v.pose_W.yaw_rad, std::atan2(centre.y() - p.y(), centre.x() - p.x()), 1e-12);
    EXPECT_GE(2 * v.sees, views.front().sees);
  }
  EXPECT_TRUE(std::is_sorted(views.begin(), views.end(),
                             [](const Viewpoint& a, const Viewpoint& b) { return a.sees > b.sees; }));
  // Out of the band: none.
  EXPECT_TRUE(FindViewpoints(*map, voxels, centre, SamplingRegion{kBounds, 5.0, 6.0}, Camera()).empty());
}

TEST(FindViewpoints, CountFacesInKnownFreeSightAndOnlyWithoutAnyThoseNotHidden) {
  // The faces of a frontier at x = 6.4, its lower half (z < 1.5) behind a curtain of unknown
  // voxels (x 6.2-6.3): what lies behind unknown space may be a wall, so with known_free_first no
  // viewpoint sees that half.
  auto map = SlabWithWall();
  std::vector<Eigen::Vector3d> faces;
  for (double y = 6.05; y < 7.0; y += 0.1) {
    for (double z = 1.05; z < 2.0; z += 0.1) faces.emplace_back(6.4, y, z);
  }
  const Eigen::Vector3d centre(6.35, 6.5, 1.5);
  const SamplingRegion area{kBounds, 1.0, 2.0};
  ViewOptions o = Camera();
  o.known_free_first = true;
  const std::vector<Viewpoint> open = FindViewpoints(*map, faces, centre, area, o);
  map->Fill(Aabb{{6.2, 0.0, 0.0}, {6.3, 12.8, 1.5}}, VoxelState::kUnknown);
  const std::vector<Viewpoint> curtained = FindViewpoints(*map, faces, centre, area, o);
  const std::vector<Viewpoint> unoccluded = FindViewpoints(*map, faces, centre, area, Camera());
  ASSERT_FALSE(unoccluded.empty());
  EXPECT_EQ(unoccluded.front().sees, 25);  // the default counts faces behind unknown voxels too
  ASSERT_FALSE(open.empty());
  ASSERT_FALSE(curtained.empty());
  // Every 4th of the 100 faces is checked (at most 32): 25, of which 10 above z = 1.5.
  EXPECT_EQ(open.front().sees, 25);
  EXPECT_LE(curtained.front().sees, 10);
  EXPECT_GT(curtained.front().sees, 0);
  // Behind a curtain over all of it, the faces no occupied voxel hides count: the cluster is still
  // visited (what is behind the curtain may be free), not given up.
  map->Fill(Aabb{{6.2, 0.0, 0.0}, {6.3, 12.8, 3.2}}, VoxelState::kUnknown);
  const std::vector<Viewpoint> hidden = FindViewpoints(*map, faces, centre, area, o);
  ASSERT_FALSE(hidden.empty());
  EXPECT_EQ(hidden.front().sees, 25);
  map->Fill(Aabb{{6.2, 0.0, 0.0}, {6.3, 12.8, 3.2}}, VoxelState::kOccupied);
  EXPECT_TRUE(FindViewpoints(*map, faces, centre, area, o).empty());
}

TEST(ClusterSet, SearchesViewpointsOnlyForBlocksWhoseFrontierChanged) {
  const auto map = SlabWithWall();
  ClusterSet set;
  GoalRequest request;
  request.current_W = Pose(Eigen::Vector3d(5.2, 6.4, 1.5), 0.0);
  const SamplingRegion area{kBounds, 1.0, 2.0};
  const std::vector<Cluster> first = set.Update(*map, request, area, Camera());
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(set.searched(), static_cast<int>(first.size()));
  const std::vector<Cluster> second = set.Update(*map, request, area, Camera());
  EXPECT_EQ(set.searched(), 0);
  ASSERT_EQ(second.size(), first.size());
  set.Forget(first[0].block);
  set.Update(*map, request, area, Camera());
  EXPECT_EQ(set.searched(), 1);
  // Every cluster lies on the open face (blocks on the bounds' faces face unknown space outside them only).
  for (const Cluster& c : first) EXPECT_NEAR(c.centre_W.x(), 6.35, 1e-9);
  for (const auto& [block, count] : first[0].members) request.blacklisted_blocks.push_back(block);
  std::sort(request.blacklisted_blocks.begin(), request.blacklisted_blocks.end());
  EXPECT_EQ(set.Update(*map, request, area, Camera()).size(), first.size() - 1);
  // Blocks are clustered: at 0.1 m, cubes of 3 x 3 x 3 blocks (2.4 m).
  EXPECT_GT(first[0].members.size(), 1u);
  for (const auto& [block, count] : first[0].members) EXPECT_GT(count, 0);
}

Cluster At(std::uint64_t block, const std::vector<Eigen::Vector3d>& views) {
  Cluster c;
  c.block = block;
  c.members = {{block, 10}};
  c.centre_W =
      views.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(views[0].x(), views[0].y() + 1.0, views[0].z());
  for (const Eigen::Vector3d& v : views) c.viewpoints.push_back(Viewpoint{Pose(v, 0.0), 10});
  return c;
}

TEST(SelectByTour, FliesToTheTourFirstClusterAndFallsBackAlongTheTour) {
  PointVehicle vehicle;
  ScriptedPlanner planner;
  GoalRequest request;
  request.current_W = Pose(Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
  // On a line: x = 1, -1.5, 3, 5. Nearest is x = 1, but the tour goes to -1.5 first.
  const std::vector<Cluster> clusters = {At(1, {{1, 0, 1}}), At(2, {{-1.5, 0, 1}}), At(3, {{3, 0, 1}}),
                                         At(4, {{5, 0, 1}}), At(5, {})};
  GoalResult r = SelectByTour(clusters, request, planner, vehicle, TourOptions{4, 0}, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound) << r.message;
  EXPECT_EQ(r.target_block, 2u);
  EXPECT_EQ(r.goal_W.position_W, Eigen::Vector3d(-1.5, 0, 1));
  EXPECT_NEAR(r.goal_W.yaw_rad, M_PI / 2, 1e-12);  // facing the cluster's centre
  EXPECT_EQ(planner.calls, 1);
  ASSERT_EQ(r.candidates.size(), 5u);
  EXPECT_EQ(r.candidates[0].block, 5u);  // no viewpoint: counted against its block
  EXPECT_TRUE(r.candidates[0].CountsAgainstBlock());
  EXPECT_EQ(r.candidates[0].plan_status, PlanResult::Status::kStopped);  // not planned
  EXPECT_EQ(r.candidates[2].plan_status, PlanResult::Status::kStopped);
  EXPECT_FALSE(r.candidates[2].CountsAgainstBlock());

  // Touring only the two nearest: x = 1 first (1 + 2.5 against 1.5 + 2.5), the others wait.
  r = SelectByTour(clusters, request, planner, vehicle, TourOptions{4, 0, 2}, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound);
  EXPECT_EQ(r.target_block, 1u);
  ASSERT_EQ(r.candidates.size(), 5u);
  EXPECT_EQ(r.candidates[3].block, 3u);
  EXPECT_EQ(r.candidates[3].plan_status, PlanResult::Status::kStopped);

  planner.blocked = [](const Eigen::Vector3d& g) { return g.x() < 0.0; };
  r = SelectByTour(clusters, request, planner, vehicle, TourOptions{4, 0}, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound);
  EXPECT_EQ(r.target_block, 1u);  // the tour's second
  EXPECT_EQ(r.candidates[1].plan_status, PlanResult::Status::kNoPath);
  // A cluster of several blocks without a path: reported against each.
  std::vector<Cluster> two_blocks = clusters;
  two_blocks[1].members = {{2, 10}, {7, 3}};
  r = SelectByTour(two_blocks, request, planner, vehicle, TourOptions{4, 0}, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound);
  EXPECT_EQ(r.candidates[1].block, 2u);
  EXPECT_EQ(r.candidates[2].block, 7u);
  EXPECT_EQ(r.candidates[2].plan_status, PlanResult::Status::kNoPath);

  planner.blocked = [](const Eigen::Vector3d&) { return true; };
  r = SelectByTour(clusters, request, planner, vehicle, TourOptions{2, 0}, StopCondition::Never());
  EXPECT_EQ(r.status, GoalResult::Status::kNoReachable);
  EXPECT_EQ(SelectByTour({}, request, planner, vehicle, TourOptions{}, StopCondition::Never()).status,
            GoalResult::Status::kExhausted);
}

TEST(SelectByTour, SmallClustersWaitWhileALargerOneCanBeToured) {
  PointVehicle vehicle;
  ScriptedPlanner planner;
  GoalRequest request;
  request.current_W = Pose(Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
  // Of 10 frontier voxels each, but cluster 2 (the farther) has 40 more in a second block.
  std::vector<Cluster> clusters = {At(1, {{1, 0, 1}}), At(2, {{4, 0, 1}})};
  clusters[1].members.emplace_back(7, 40);
  TourOptions options{4, 0};
  options.min_cluster_fraction = 0.0;  // none wait
  GoalResult r = SelectByTour(clusters, request, planner, vehicle, options, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound);
  EXPECT_EQ(r.target_block, 1u);       // the nearer first
  options.min_cluster_fraction = 0.2;  // 10 voxels are at least a fifth of 50
  r = SelectByTour(clusters, request, planner, vehicle, options, StopCondition::Never());
  EXPECT_EQ(r.target_block, 1u);
  options.min_cluster_fraction = 0.3;  // they are not
  r = SelectByTour(clusters, request, planner, vehicle, options, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound);
  EXPECT_EQ(r.target_block, 2u);  // the small one waits: reported, not planned, not counted
  ASSERT_EQ(r.candidates.size(), 2u);
  EXPECT_EQ(r.candidates[1].block, 1u);
  EXPECT_EQ(r.candidates[1].plan_status, PlanResult::Status::kStopped);
  EXPECT_FALSE(r.candidates[1].CountsAgainstBlock());
  // No viewpoint sees the large one: the small one is toured.
  clusters[1].viewpoints.clear();
  options.min_cluster_fraction = 1.0;
  r = SelectByTour(clusters, request, planner, vehicle, options, StopCondition::Never());
  EXPECT_EQ(r.target_block, 1u);
}

TEST(SelectByTour, ChoosesTheFirstClustersViewpointsTogether) {
  PointVehicle vehicle;
  ScriptedPlanner planner;
  GoalRequest request;
  request.current_W = Pose(Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
  // The first cluster's best viewpoint lies off the way to the second; its other one on it.
  Cluster first = At(1, {{1, 3, 1}, {1, 0.2, 1}});
  first.viewpoints[1].sees = 6;
  const std::vector<Cluster> clusters = {first, At(2, {{6, 0, 1}})};
  GoalResult r = SelectByTour(clusters, request, planner, vehicle, TourOptions{4, 0}, StopCondition::Never());
  EXPECT_EQ(r.goal_W.position_W, Eigen::Vector3d(1, 3, 1));  // not refined: the best view
  r = SelectByTour(clusters, request, planner, vehicle, TourOptions{4, 2}, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound);
  EXPECT_EQ(r.target_block, 1u);
  EXPECT_EQ(r.goal_W.position_W, Eigen::Vector3d(1, 0.2, 1));
}

TEST(StartTimes, FollowKnownFreeSpaceAroundWallsAndTellWhatCannotBeReached) {
  auto map = SlabWithWall();  // the wall spans the slab: nothing beyond it is reachable
  PointVehicle vehicle;       // 1 m/s, 1 rad/s
  const SamplingRegion area{kBounds, 1.0, 2.0};
  const Pose start(Eigen::Vector3d(2.0, 2.0, 1.5), 0.0);
  const std::vector<Cluster> clusters = {At(1, {{3.0, 2.0, 1.5}}), At(2, {{5.2, 2.0, 1.5}, {3.0, 3.0, 1.5}})};
  StartTimeOptions o{0.25, 0, 0.5};
  std::vector<std::vector<double>> t = StartTimes(*map, start, clusters, vehicle, area, o);
  ASSERT_EQ(t.size(), 2u);
  ASSERT_EQ(t[1].size(), 2u);
  EXPECT_NEAR(t[0][0], 1.0, 0.4);  // in the open: about the straight line
  EXPECT_GE(t[0][0], 1.0);
  EXPECT_GE(t[1][0], kUnreachedS);  // behind the wall: last
  EXPECT_TRUE(std::isfinite(t[1][1]));
  // A door at y = 10-12: around through it, over 3 times the straight 3.2 m.
  map->Fill(Aabb{{4.0, 10.0, 0.0}, {4.2, 12.0, 3.2}}, VoxelState::kFree);
  t = StartTimes(*map, start, clusters, vehicle, area, o);
  EXPECT_GT(t[1][0], 3.0 * 3.2);
  EXPECT_LT(t[1][0], 2.0 * std::hypot(2.1, 9.0) * 1.2);
  // A search cut short gives what lies beyond it a lower bound, not infinity.
  o.max_expanded = 50;
  t = StartTimes(*map, start, clusters, vehicle, area, o);
  EXPECT_LT(t[1][0], kUnreachedS);
  EXPECT_GE(t[1][0], 3.2);
}

TEST(StartTimes, SearchAgainAtTheVoxelSpacingWhereTheLatticeMissesAPassage) {
  // Two rooms joined by a corridor 6 voxels wide: a 0.3 m sphere passes only within 0.05 m of
  // its axis (x = 1.1), where no point of a 0.25 m lattice from x = 1.0 lies.
  auto map = std::make_unique<testing::GridMap>(kBounds, 0.1);
  map->Fill(kBounds, VoxelState::kOccupied);
  map->Fill(Aabb{{0.3, 0.3, 0.3}, {3.0, 3.0, 2.9}}, VoxelState::kFree);
  map->Fill(Aabb{{0.8, 3.0, 0.3}, {1.4, 5.0, 2.9}}, VoxelState::kFree);
  map->Fill(Aabb{{0.3, 5.0, 0.3}, {3.0, 7.0, 2.9}}, VoxelState::kFree);
  PointVehicle vehicle;
  const std::vector<std::vector<double>> t =
      StartTimes(*map, Pose(Eigen::Vector3d(1.0, 1.5, 1.5), 0.0), {At(1, {{1.5, 6.0, 1.5}})}, vehicle,
                 SamplingRegion{kBounds, 1.0, 2.0}, StartTimeOptions{0.25, 0, 0.3});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_LT(t[0][0], kUnreachedS);
  EXPECT_GT(t[0][0], 4.5);  // through the corridor
}

TEST(StartTimes, UseALatticeNoFinerThanTheVoxels) {
  // A U of 3 m wide tunnels in 0.5 m voxels: 40 m along, across, 40 m back. The viewpoint at
  // the end of the way back lies 9 m from the start through the rock, 89 m along the tunnels.
  // 6,000 lattice points reach past it at the voxels' 0.5 m; at 0.25 m they held 8 times the
  // points for the same space, ran out 20 m along, and the time was that lower bound (19.6 s)
  // (the mine's tour went for clusters behind walls, failed to plan to them and ended `stuck`).
  const Aabb bounds{{0.0, 0.0, 0.0}, {48.0, 16.0, 4.0}};
  auto map = std::make_unique<testing::GridMap>(bounds, 0.5);
  map->Fill(bounds, VoxelState::kOccupied);
  map->Fill(Aabb{{1.0, 1.0, 0.5}, {44.0, 4.0, 3.5}}, VoxelState::kFree);
  map->Fill(Aabb{{41.0, 1.0, 0.5}, {44.0, 13.0, 3.5}}, VoxelState::kFree);
  map->Fill(Aabb{{1.0, 10.0, 0.5}, {44.0, 13.0, 3.5}}, VoxelState::kFree);
  PointVehicle vehicle;  // 1 m/s
  const std::vector<std::vector<double>> t =
      StartTimes(*map, Pose(Eigen::Vector3d(2.5, 2.5, 2.0), 0.0), {At(1, {{2.5, 11.5, 2.0}})}, vehicle,
                 SamplingRegion{bounds, 1.5, 2.5}, StartTimeOptions{0.25, 6000, 0.5});
  ASSERT_EQ(t.size(), 1u);
  EXPECT_GT(t[0][0], 80.0);
  EXPECT_LT(t[0][0], 100.0);
}

TEST(SelectByTour, ToursByTheTimesFromTheVehicleAndPassesOverClustersItCannotReach) {
  PointVehicle vehicle;
  ScriptedPlanner planner;
  GoalRequest request;
  request.current_W = Pose(Eigen::Vector3d(0.0, 0.0, 1.0), 0.0);
  // x = 1 is nearest in a straight line but 9 s away around a wall; x = 3 is 3 s away; the third
  // cluster's first viewpoint cannot be reached, its second can.
  const std::vector<Cluster> clusters = {At(1, {{1, 0, 1}}), At(2, {{3, 0, 1}}), At(3, {{-1, 0, 1}}),
                                         At(4, {{-8, 0, 1}, {-6, 0, 1}})};
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<std::vector<double>> times = {{9.0}, {3.0}, {inf}, {inf, 6.0}};
  const GoalResult r =
      SelectByTour(clusters, request, planner, vehicle, TourOptions{4, 0}, StopCondition::Never(), &times);
  ASSERT_EQ(r.status, GoalResult::Status::kFound) << r.message;
  EXPECT_EQ(r.target_block, 2u);
  EXPECT_EQ(planner.calls, 1);
  const auto unreachable =
      std::find_if(r.candidates.begin(), r.candidates.end(), [](const GoalCandidate& c) { return c.block == 3u; });
  ASSERT_NE(unreachable, r.candidates.end());
  EXPECT_EQ(unreachable->plan_status, PlanResult::Status::kNoPath);  // without a plan
  // Cluster 4 enters the tour through its reachable viewpoint.
  const auto skipped =
      std::find_if(r.candidates.begin(), r.candidates.end(), [](const GoalCandidate& c) { return c.block == 4u; });
  ASSERT_NE(skipped, r.candidates.end());
  EXPECT_EQ(skipped->pose_W.position_W, Eigen::Vector3d(-6, 0, 1));
  // Nothing reachable: no plan at all.
  const std::vector<std::vector<double>> none = {{inf}, {inf}, {inf}, {inf, inf}};
  ScriptedPlanner unused;
  const GoalResult n =
      SelectByTour(clusters, request, unused, vehicle, TourOptions{4, 0}, StopCondition::Never(), &none);
  EXPECT_EQ(n.status, GoalResult::Status::kNoReachable);
  EXPECT_EQ(unused.calls, 0);
}

}  // namespace
}  // namespace mavex::frontier_tour
