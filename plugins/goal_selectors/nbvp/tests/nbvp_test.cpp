// NBVP on hand-built maps: the view gain against a brute-force frustum raycast and a count by
// hand, the tree's gains, the remembered branch re-used, termination, determinism.
#include "nbvp.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "grid_map.h"

namespace mavex::nbvp {
namespace {

using mavex::testing::Box;
using mavex::testing::GridMap;

// A 90 x 60 deg camera looking along the body's x axis (x_S right = -y_B, y_S down = -z_B).
ViewModel Camera(double range_m) {
  ViewModel view;
  Eigen::Matrix3d R_BS;
  R_BS.col(0) = Eigen::Vector3d(0, -1, 0);
  R_BS.col(1) = Eigen::Vector3d(0, 0, -1);
  R_BS.col(2) = Eigen::Vector3d(1, 0, 0);
  view.X_BS.linear() = R_BS;
  view.tan_half_hfov = std::tan(M_PI / 4);
  view.tan_half_vfov = std::tan(M_PI / 6);
  view.range_m = range_m;
  return view;
}

// Every voxel of the grid, its frustum test written in the body frame with angles, and the
// map's own raycast: the count the issue asks the fast version to equal.
std::int64_t BruteForce(const GridMap& map, const Aabb& grid, double res, const Pose& pose, double range) {
  std::int64_t count = 0;
  const Eigen::Isometry3d X_WB = pose.ToIsometry();
  for (double x = grid.min_W.x() + 0.5 * res; x < grid.max_W.x(); x += res) {
    for (double y = grid.min_W.y() + 0.5 * res; y < grid.max_W.y(); y += res) {
      for (double z = grid.min_W.z() + 0.5 * res; z < grid.max_W.z(); z += res) {
        const Eigen::Vector3d c(x, y, z);
        const Eigen::Vector3d b = X_WB.inverse() * c;
        const double d = (c - pose.position_W).norm();
        if (d > range || b.x() <= 0) continue;
        if (std::atan2(std::abs(b.y()), b.x()) > M_PI / 4 || std::atan2(std::abs(b.z()), b.x()) > M_PI / 6) continue;
        if (map.State(c) != VoxelState::kUnknown) continue;
        if (map.Raycast(pose.position_W, (c - pose.position_W) / d, d).status == RaycastResult::Status::kMaxRange)
          ++count;
      }
    }
  }
  return count;
}

TEST(ViewGain, CountsTheUnknownVoxelsInSightAsABruteForceRaycastDoes) {
  const Aabb grid = Box(-2.0, -3.0, 0.0, 4.0, 3.0, 2.4);
  GridMap map(grid, 0.2);
  map.Fill(Box(-2.0, -3.0, 0.0, 0.8, 3.0, 2.4), VoxelState::kFree);     // the known room
  map.Fill(Box(1.0, -3.0, 0.0, 1.2, 0.3, 2.4), VoxelState::kOccupied);  // a wall hiding part of the rest
  map.Fill(Box(2.6, 1.0, 0.0, 3.0, 1.4, 2.4), VoxelState::kFree);       // a known pocket beyond
  for (const Pose& pose : {Pose(Eigen::Vector3d(0.03, 0.07, 1.23), 0.1), Pose(Eigen::Vector3d(-0.5, 0.4, 1.0), -0.6),
                           Pose(Eigen::Vector3d(0.2, -1.0, 1.5), 0.9)}) {
    const std::int64_t fast = VisibleUnknownVoxels(map, pose, Camera(3.0), grid);
    const std::int64_t brute = BruteForce(map, grid, 0.2, pose, 3.0);
    EXPECT_EQ(fast, brute) << pose.position_W.transpose() << " yaw " << pose.yaw_rad;
    EXPECT_GT(fast, 50);
  }
}

TEST(ViewGain, MatchesACountByHand) {
  // All known free but a 1 x 4 x 4 slab of unknown voxels at x = 2.1; a wall at x 1.0-1.2 hides
  // its half with y < 0 from a camera at the origin looking along +x: 1 x 2 x 4 = 8 in sight.
  const Aabb grid = Box(-1.0, -2.0, 0.0, 3.0, 2.0, 2.4);
  GridMap map(grid, 0.2);
  map.Fill(grid, VoxelState::kFree);
  map.Fill(Box(2.0, -0.4, 0.8, 2.2, 0.4, 1.6), VoxelState::kUnknown);
  EXPECT_EQ(VisibleUnknownVoxels(map, Pose(Eigen::Vector3d(0, 0, 1.2), 0.0), Camera(3.0), grid), 16);
  map.Fill(Box(1.0, -2.0, 0.0, 1.2, 0.0, 2.4), VoxelState::kOccupied);
  EXPECT_EQ(VisibleUnknownVoxels(map, Pose(Eigen::Vector3d(0, 0, 1.2), 0.0), Camera(3.0), grid), 8);
  // Out of range, behind the camera, or outside the bounds counted in: nothing.
  EXPECT_EQ(VisibleUnknownVoxels(map, Pose(Eigen::Vector3d(0, 0, 1.2), 0.0), Camera(1.9), grid), 0);
  EXPECT_EQ(VisibleUnknownVoxels(map, Pose(Eigen::Vector3d(0, 0, 1.2), M_PI), Camera(3.0), grid), 0);
  EXPECT_EQ(VisibleUnknownVoxels(map, Pose(Eigen::Vector3d(0, 0, 1.2), 0.0), Camera(3.0), Box(-1, -2, 0, 1.9, 2, 2.4)),
            0);
}

// A known corridor along x (free, 2 m wide and high) inside unknown space, walls left and right.
struct Corridor {
  Aabb bounds = Box(-1.0, -2.0, 0.0, 12.0, 2.0, 2.4);
  GridMap map{bounds, 0.2};
  Corridor() {
    map.Fill(Box(-1.0, -1.0, 0.0, 12.0, 1.0, 2.4), VoxelState::kFree);
    map.Fill(Box(-1.0, -2.0, 0.0, 12.0, -1.2, 2.4), VoxelState::kOccupied);
    map.Fill(Box(-1.0, 1.2, 0.0, 12.0, 2.0, 2.4), VoxelState::kOccupied);
    map.Fill(Box(6.0, -1.0, 0.0, 12.0, 1.0, 2.4), VoxelState::kUnknown);  // its far half unexplored
  }
  Workspace Space() const { return Workspace{bounds, 0.3, 0.1}; }
};

NbvpConfig Config() {
  NbvpConfig config;
  config.initial_iterations = 80;
  config.gain_range_m = 3.0;
  return config;
}

TEST(Nbvp, EveryNodesGainIsItsParentsPlusItsViewDiscountedByDistance) {
  Corridor c;
  Nbvp nbvp(Config(), Camera(3.0), c.Space(), 7);
  const PlanOutcome out = nbvp.Plan(c.map, Pose(Eigen::Vector3d(0.5, 0.0, 1.2), 0.0), StopCondition::Never());
  ASSERT_EQ(out.status, PlanOutcome::Status::kFound) << out.message;
  EXPECT_EQ(out.samples, 80);
  ASSERT_GT(out.tree.size(), 5u);
  const double voxel = 0.2 * 0.2 * 0.2;
  for (std::size_t n = 1; n < out.tree.size(); ++n) {
    const TreeNode& node = out.tree[n];
    const TreeNode& parent = out.tree[node.parent];
    ASSERT_LT(node.parent, static_cast<int>(n));
    EXPECT_LE((node.pose_W.position_W - parent.pose_W.position_W).norm(), 1.0 + 1e-9);
    EXPECT_NEAR(node.distance_m, parent.distance_m + (node.pose_W.position_W - parent.pose_W.position_W).norm(), 1e-9);
    EXPECT_DOUBLE_EQ(node.view_m3, voxel * VisibleUnknownVoxels(c.map, node.pose_W, Camera(3.0), c.bounds));
    EXPECT_NEAR(node.gain, parent.gain + node.view_m3 * std::exp(-0.5 * node.distance_m), 1e-9);
    EXPECT_GE(node.pose_W.position_W.z(), 0.3 - 1e-9);  // in the bounds less the safety radius
    EXPECT_TRUE(c.map.IsSweptSphereFree(parent.pose_W.position_W, node.pose_W.position_W, 0.3, UnknownSpace::kBlocked));
  }
  // The best node has the highest gain; the first node of its branch is a child of the root.
  for (const TreeNode& node : out.tree) EXPECT_LE(node.gain, out.tree[out.best].gain);
  EXPECT_EQ(out.tree[out.first].parent, 0);
  // It heads for the unknown half.
  EXPECT_GT(out.tree[out.best].pose_W.position_W.x(), 2.0);
}

TEST(Nbvp, TheRestOfTheBestBranchSeedsTheNextTree) {
  Corridor c;
  Nbvp nbvp(Config(), Camera(3.0), c.Space(), 11);
  const PlanOutcome first = nbvp.Plan(c.map, Pose(Eigen::Vector3d(0.5, 0.0, 1.2), 0.0), StopCondition::Never());
  ASSERT_EQ(first.status, PlanOutcome::Status::kFound);
  const std::vector<Pose> memory = nbvp.remembered_branch();
  ASSERT_GE(memory.size(), 1u) << "the best branch should be deeper than one edge here";
  // Remembered: the branch after its first node, outward, ending at the best node.
  EXPECT_TRUE(memory.back().position_W.isApprox(first.tree[first.best].pose_W.position_W));
  EXPECT_DOUBLE_EQ(memory.back().yaw_rad, first.tree[first.best].pose_W.yaw_rad);

  // Fly the first edge; the next tree starts there and holds the branch, before any sample.
  const PlanOutcome second = nbvp.Plan(c.map, first.tree[first.first].pose_W, StopCondition::Never());
  EXPECT_EQ(second.reused, static_cast<int>(memory.size()));
  for (std::size_t k = 0; k < memory.size(); ++k) {
    const TreeNode& node = second.tree[1 + k];
    EXPECT_TRUE(node.reused);
    EXPECT_LT((node.pose_W.position_W - memory[k].position_W).norm(), 1e-9) << k;
    EXPECT_DOUBLE_EQ(node.pose_W.yaw_rad, memory[k].yaw_rad);
  }
  EXPECT_GE(second.tree[second.best].gain, second.tree[memory.size()].gain);  // at least as good as the old branch

  NbvpConfig forget = Config();
  forget.reuse_best_branch = false;
  Nbvp fresh(forget, Camera(3.0), c.Space(), 11);
  fresh.Plan(c.map, Pose(Eigen::Vector3d(0.5, 0.0, 1.2), 0.0), StopCondition::Never());
  EXPECT_EQ(fresh.Plan(c.map, first.tree[first.first].pose_W, StopCondition::Never()).reused, 0);
}

TEST(Nbvp, EndsWhenNothingIsWorthSeeingOrNothingIsReachable) {
  Corridor c;
  c.map.Fill(c.bounds, VoxelState::kFree);  // all known
  NbvpConfig config = Config();
  config.cutoff_iterations = 120;
  Nbvp nbvp(config, Camera(3.0), c.Space(), 3);
  const PlanOutcome none = nbvp.Plan(c.map, Pose(Eigen::Vector3d(0.5, 0.0, 1.2), 0.0), StopCondition::Never());
  EXPECT_EQ(none.status, PlanOutcome::Status::kNoGain) << none.message;
  EXPECT_EQ(none.samples, 120);  // grew to the cutoff looking for gain
  EXPECT_TRUE(nbvp.remembered_branch().empty());

  GridMap boxed(c.bounds, 0.2);  // a free box around the start, everything around unknown
  boxed.Fill(Box(0.0, -0.6, 0.6, 1.0, 0.6, 1.8), VoxelState::kFree);
  // No sample's edge (free 0.5 m beyond its end too) leaves the box; a short grid move does.
  const PlanOutcome boxed_in = nbvp.Plan(boxed, Pose(Eigen::Vector3d(0.5, 0.0, 1.2), 0.0), StopCondition::Never());
  EXPECT_EQ(boxed_in.status, PlanOutcome::Status::kFound) << boxed_in.message;
  EXPECT_GT(boxed_in.escapes, 0);
  for (std::size_t n = 1; n < boxed_in.tree.size(); ++n) {
    EXPECT_TRUE(boxed.IsSweptSphereFree(boxed_in.tree[boxed_in.tree[n].parent].pose_W.position_W,
                                        boxed_in.tree[n].pose_W.position_W, boxed_in.radius_m, UnknownSpace::kBlocked));
  }

  const PlanOutcome stopped =
      nbvp.Plan(boxed, Pose(Eigen::Vector3d(0.5, 0.0, 1.2), 0.0), StopCondition::AfterIterations(5));
  EXPECT_EQ(stopped.status, PlanOutcome::Status::kStopped);
  EXPECT_EQ(stopped.samples, 5);
}

TEST(Nbvp, WhereTheSafetySphereDoesNotFitTheTreeKeepsTheLargestClearanceTheRootHas) {
  Corridor c;
  // 0.25 m from the centres of the voxels along the left wall (free space ends at y = 1.0, the
  // next voxels' centres are at y = 1.1): the 0.3 m sphere covers them, the 0.1 m body does not.
  const Pose start(Eigen::Vector3d(0.5, 0.85, 1.2), 0.0);
  ASSERT_FALSE(c.map.IsSphereFree(start.position_W, 0.3, UnknownSpace::kBlocked));
  Nbvp nbvp(Config(), Camera(3.0), c.Space(), 2);
  const PlanOutcome out = nbvp.Plan(c.map, start, StopCondition::Never());
  ASSERT_EQ(out.status, PlanOutcome::Status::kFound) << out.message;
  EXPECT_GE(out.radius_m, 0.1);
  EXPECT_NEAR(out.radius_m, std::hypot(0.25, 0.1), 0.01);  // to the nearest centre (z centres at 1.1, 1.3)
  EXPECT_TRUE(c.map.IsSphereFree(start.position_W, out.radius_m, UnknownSpace::kBlocked));
  for (std::size_t n = 1; n < out.tree.size(); ++n) {
    const Eigen::Vector3d& a = out.tree[out.tree[n].parent].pose_W.position_W;
    EXPECT_TRUE(c.map.IsSweptSphereFree(a, out.tree[n].pose_W.position_W, out.radius_m, UnknownSpace::kBlocked));
  }
  // From the middle of the corridor the full clearance.
  EXPECT_DOUBLE_EQ(nbvp.Plan(c.map, Pose(Eigen::Vector3d(0.5, 0.0, 1.2), 0.0), StopCondition::Never()).radius_m, 0.3);
  Workspace tight = c.Space();
  tight.min_radius_m = 0.3;  // no less than the safety radius: no sampled edge leaves; a grid move
  Nbvp escaping(Config(), Camera(3.0), tight, 2);  // out of the start's voxel to a free sphere does
  const PlanOutcome escaped = escaping.Plan(c.map, start, StopCondition::Never());
  ASSERT_EQ(escaped.status, PlanOutcome::Status::kFound) << escaped.message;
  EXPECT_GT(escaped.escapes, 0);
  EXPECT_TRUE(c.map.IsSphereFree(escaped.tree[escaped.first].pose_W.position_W, 0.3, UnknownSpace::kBlocked));
}

// A pocket whose one way out is a duct along +z, 0.2 m wider than the sphere: uniform samples
// over the bounds rarely point along it, the grid directions do (issue 20: nbvp ended `stuck`).
TEST(Nbvp, ATreeStillARootAfterTheCutoffTriesTheGridDirections) {
  Corridor c;
  GridMap pocket(c.bounds, 0.2);
  pocket.Fill(Box(0.0, -0.6, 0.6, 1.0, 0.6, 1.8), VoxelState::kFree);    // the pocket: 1.0 x 1.2 x 1.2 m
  pocket.Fill(Box(0.2, -0.4, 1.8, 0.8, 0.4, 2.4), VoxelState::kFree);    // the duct up
  pocket.Fill(Box(-1.0, -2.0, 2.2, 12.0, 2.0, 2.4), VoxelState::kFree);  // open space above it
  NbvpConfig config = Config();
  config.initial_iterations = 10;
  config.cutoff_iterations = 10;
  config.extension_range_m = 0.8;
  config.overshoot_m = 0.0;
  Nbvp nbvp(config, Camera(3.0), c.Space(), 3);
  const Pose start(Eigen::Vector3d(0.5, 0.0, 1.3), 0.0);
  const PlanOutcome out = nbvp.Plan(pocket, start, StopCondition::Never());
  EXPECT_GT(out.escapes, 0);
  ASSERT_GT(out.tree.size(), 1u) << out.message;
  for (std::size_t n = 1; n < out.tree.size(); ++n) {
    const Eigen::Vector3d& a = out.tree[out.tree[n].parent].pose_W.position_W;
    EXPECT_TRUE(pocket.IsSweptSphereFree(a, out.tree[n].pose_W.position_W, out.radius_m, UnknownSpace::kBlocked));
  }
  EXPECT_GT(out.tree[1].pose_W.position_W.z(), start.position_W.z());  // up the duct
}

TEST(Nbvp, TheSameSeedGrowsTheSameTree) {
  Corridor c;
  Nbvp a(Config(), Camera(3.0), c.Space(), 5), b(Config(), Camera(3.0), c.Space(), 5),
      other(Config(), Camera(3.0), c.Space(), 6);
  const Pose start(Eigen::Vector3d(0.5, 0.0, 1.2), 0.0);
  const PlanOutcome x = a.Plan(c.map, start, StopCondition::Never()), y = b.Plan(c.map, start, StopCondition::Never());
  ASSERT_EQ(x.tree.size(), y.tree.size());
  for (std::size_t n = 0; n < x.tree.size(); ++n) {
    EXPECT_EQ(x.tree[n].pose_W.position_W, y.tree[n].pose_W.position_W);
    EXPECT_EQ(x.tree[n].gain, y.tree[n].gain);
  }
  EXPECT_NE(other.Plan(c.map, start, StopCondition::Never()).tree[1].pose_W.position_W, x.tree[1].pose_W.position_W);
}

}  // namespace
}  // namespace mavex::nbvp
