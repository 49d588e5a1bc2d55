// TreeReachRadiusM: the flood of smaller spheres that holds every path a tree can find.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "grid_map.h"
#include "lattice_search.h"
#include "rrt_star.h"

namespace mavex::rrt_star {
namespace {

using Status = PlanResult::Status;
using testing::GridMap;

const Aabb kBounds{{0.0, 0.0, 0.0}, {10.0, 6.0, 3.0}};

// TreeReachRadiusM's claim: every point of a valid path has its nearest lattice point (over the
// bounds and one voxel more) in the flood of its spheres from the start's nearest. Checked on
// paths through doors 0.85-1.15 m wide (2 R = 1.0 m, 2 R' = 0.82 m at r = 0.1) in walls at
// random heights and places, a point every 1 cm.
TEST(TreeReachRadius, EveryPointOfAValidPathHasItsNearestLatticePointInTheFlood) {
  const Aabb kRoom{{0.0, 0.0, 0.0}, {6.0, 4.0, 2.0}};
  const GridMap any_map(kBounds, 0.1);  // the collision model keeps a reference
  const SphereCollision probe(any_map, 0.5, UnknownSpace::kBlocked);
  const std::optional<double> radius = TreeReachRadiusM(probe);
  ASSERT_TRUE(radius);
  EXPECT_NEAR(*radius, 0.5 - 0.0866 - 0.0039 - 0.001, 1e-3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> door(0.85, 1.15), place(0.6, 2.0), x(2.7, 3.1);
  int paths = 0;
  std::vector<double> doors;
  for (int trial = 0; trial < 10; ++trial) {
    auto map = std::make_unique<GridMap>(kRoom, 0.1);
    map->Fill(kRoom, VoxelState::kFree);
    const double wall_x = x(rng), y0 = place(rng), w = door(rng);  // walls and doors off the voxel grid too
    map->Fill(Aabb{{wall_x, 0.0, 0.0}, {wall_x + 0.2, y0, 2.0}}, VoxelState::kOccupied);
    map->Fill(Aabb{{wall_x, y0 + w, 0.0}, {wall_x + 0.2, 4.0, 2.0}}, VoxelState::kOccupied);
    const Eigen::Vector3d start(1.0, 2.0, 1.0), goal(5.0, 2.0, 1.0);
    RrtStarConfig config;  // fewer expansions: the brute-force GridMap answers sphere queries slowly
    config.max_iterations = 600;
    config.refine_iterations = 100;
    config.max_iterations = 1500;
    config.lattice_max_nodes = 0;  // tree paths only
    RrtStar planner(*map, kRoom, 0.5, config, static_cast<std::uint64_t>(trial));
    const RrtStarOutcome out = planner.Plan(start, goal, false, StopCondition::Never());
    if (out.status != Status::kFound) continue;
    ++paths;
    doors.push_back(w);
    const Eigen::Vector3d voxel = Eigen::Vector3d::Constant(0.1);
    SphereFlood flood(*map, Aabb{kRoom.min_W - voxel, kRoom.max_W + voxel}, *radius);
    ASSERT_TRUE(flood.Flood({flood.Nearest(start)}, 100000000, StopCondition::Never()));
    for (std::size_t i = 0; i + 1 < out.points_W.size(); ++i) {
      const Eigen::Vector3d& a = out.points_W[i];
      const Eigen::Vector3d& b = out.points_W[i + 1];
      const int steps = static_cast<int>(std::ceil((b - a).norm() / 0.01));
      for (int k = 0; k <= steps; ++k) {
        const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(k) / steps);
        ASSERT_TRUE(flood.Reached(flood.Nearest(p)))
            << "trial " << trial << ", door " << w << " m, point " << p.transpose();
      }
    }
  }
  EXPECT_GE(paths, 4);  // through doors narrower than 2 R + r too
  EXPECT_LT(*std::min_element(doors.begin(), doors.end()), 1.1);
}

}  // namespace
}  // namespace mavex::rrt_star
