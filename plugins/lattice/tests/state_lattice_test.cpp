#include "state_lattice.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "grid_map.h"
#include "mavex/core/errors.h"
#include "test_doubles.h"

namespace mavex::lattice {
namespace {

using testing::Box;
using ::testing::HasSubstr;

LatticeSetup TestSetup(double spacing = 0.2, std::optional<double> height = 1.0,
                       std::optional<int> shift_voxels = std::nullopt) {
  LatticeConfig config;
  config.spacing_m = spacing;
  config.fixed_height_m = height;
  config.shift_voxels = shift_voxels;
  return MakeSetup(config, "path_planner", 0.1, M_PI / 2.0, 0.3, Box(-3, -3, 0, 3, 3, 2), 0.6, 1.6);
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(StateLattice, HeadingsFollowTheGridDirections) {
  EXPECT_NEAR(Headings()[0].yaw_rad, 0.0, 1e-12);
  EXPECT_NEAR(Headings()[1].yaw_rad, std::atan2(1, 2), 1e-12);
  EXPECT_NEAR(Headings()[4].yaw_rad, M_PI / 2.0, 1e-12);
  for (int i = 1; i < 16; ++i) EXPECT_GT(WrapAngle(Headings()[i].yaw_rad - Headings()[i - 1].yaw_rad), 0.0);
  EXPECT_EQ(NearestHeading(0.1), 0);
  EXPECT_EQ(NearestHeading(M_PI - 0.01), 8);
  EXPECT_EQ(NearestHeading(-M_PI / 2.0), 12);
}

TEST(StateLattice, RejectsASpacingThatIsNoMultipleOfTheResolutionAndAHeightOutsideTheBounds) {
  EXPECT_THAT(ErrorOf([] { TestSetup(0.25); }),
              HasSubstr("path_planner.spacing_m: 0.25 m is not a whole number of map voxels"));
  EXPECT_THAT(ErrorOf([] { TestSetup(0.05); }), HasSubstr("spacing_m"));
  EXPECT_THAT(ErrorOf([] { TestSetup(0.2, 2.5); }),
              HasSubstr("path_planner.fixed_height_m: 2.5 m is outside the exploration bounds"));
  EXPECT_EQ(ErrorOf([] { TestSetup(0.3); }), "");
  const LatticeSetup band = TestSetup(0.2, std::nullopt);
  EXPECT_DOUBLE_EQ(band.origin_z_m, 0.6);
  EXPECT_EQ(band.levels, 6);  // 0.6 .. 1.6
  EXPECT_TRUE(band.vertical_moves);
}

TEST(StateLattice, MovesStayInsideTheFieldOfViewAndCostTheirFlightTime) {
  testing::PointVehicle vehicle;  // 1 m/s, 1 rad/s
  const StateLattice lattice(TestSetup(), vehicle);
  for (int h = 0; h < 16; ++h) {
    int moves = 0, turns = 0;
    for (const Primitive& p : lattice.Primitives(h)) {
      if (p.step == Eigen::Vector3i::Zero()) {
        ++turns;
        EXPECT_NEAR(p.cost_s, YawDistance(Headings()[h].yaw_rad, Headings()[p.to_heading].yaw_rad), 1e-12);
        continue;
      }
      ++moves;
      EXPECT_EQ(p.to_heading, h);
      const double yaw = std::atan2(p.step.y(), p.step.x());
      EXPECT_LE(YawDistance(yaw, Headings()[h].yaw_rad), M_PI / 4.0 + 1e-9);
      EXPECT_NEAR(p.cost_s, 0.2 * p.step.cast<double>().norm(), 1e-12);
    }
    EXPECT_EQ(turns, 2);
    EXPECT_EQ(moves, h % 2 ? 4 : 5);  // axes and diagonals see 5 directions, the others 4
  }
}

TEST(StateLattice, SwathIsTheCapsuleLessTheEndSpheres) {
  testing::PointVehicle vehicle;
  const StateLattice lattice(TestSetup(), vehicle);
  const double r = 0.1, R = 0.3;
  const Eigen::Vector3d p0 = lattice.SubVoxel() * r;
  for (const Primitive& p : lattice.Primitives(1)) {
    if (p.step == Eigen::Vector3i::Zero()) continue;
    const Eigen::Vector3d p1 = p0 + 0.2 * p.step.cast<double>();
    std::set<std::array<int, 3>> swath;
    for (const auto& v : p.swath) swath.insert({v.x(), v.y(), v.z()});
    std::set<std::array<int, 3>> sphere;
    for (const auto& v : lattice.SphereOffsets()) sphere.insert({v.x(), v.y(), v.z()});
    const Eigen::Vector3i end = 2 * p.step;
    for (int z = -8; z <= 8; ++z) {
      for (int y = -8; y <= 12; ++y) {
        for (int x = -8; x <= 12; ++x) {
          const Eigen::Vector3d c = (Eigen::Vector3d(x, y, z).array() + 0.5) * r;
          bool covered = false;
          for (int i = 0; i <= 200 && !covered; ++i) covered = SphereCoversVoxel(p0 + (p1 - p0) * (i / 200.0), R, c, r);
          const bool in_ends = sphere.count({x, y, z}) || sphere.count({x - end.x(), y - end.y(), z - end.z()});
          // The sampled capsule may miss a voxel its exact distance covers by a hair; never the reverse.
          if (covered && !in_ends) {
            EXPECT_TRUE(swath.count({x, y, z})) << x << "," << y << "," << z;
          }
          if (in_ends) {
            EXPECT_FALSE(swath.count({x, y, z}));
          }
        }
      }
    }
  }
}

TEST(LatticeSearch, FindsThePathThroughADoorAndNoneThroughAWall) {
  testing::PointVehicle vehicle;
  testing::GridMap map(Box(-3, -3, 0, 3, 3, 2), 0.1);
  map.Fill(Box(-3, -3, 0, 3, 3, 2), VoxelState::kFree);
  map.Fill(Box(0.0, -3, 0, 0.1, 3, 2), VoxelState::kOccupied);  // a wall at x = 0..0.1
  const StateLattice lattice(TestSetup(), vehicle);
  const Pose start(Eigen::Vector3d(-1.45, 0.05, 1.0), 0.0);
  const Eigen::Vector3i goal = lattice.Nearest(Eigen::Vector3d(1.45, 0.05, 1.0));
  const auto reach = [&] {
    LatticeCollision collision(lattice, map);
    LatticeSearch search(lattice, collision, vehicle, start);
    EXPECT_TRUE(search.started());
    while (const auto s = search.Next()) {
      if (LatticeState::FromKey(s->key).index == goal) return search.PathTo(s->key);
    }
    return Path{};
  };
  EXPECT_TRUE(reach().empty());
  map.Fill(Box(0.0, 1.0, 0, 0.1, 2.0, 2), VoxelState::kFree);  // a door 1 m wide
  const Path path = reach();
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.waypoints_W.front().position_W, start.position_W);
  EXPECT_NEAR((path.waypoints_W.back().position_W - Eigen::Vector3d(1.45, 0.05, 1.0)).norm(), 0.0, 0.11);
  bool through_door = false;
  for (const Pose& p : path.waypoints_W) {
    EXPECT_NEAR(p.position_W.z(), 1.0, 1e-9);
    through_door |= p.position_W.y() > 1.0 && p.position_W.y() < 2.0 && std::abs(p.position_W.x()) < 0.5;
  }
  EXPECT_TRUE(through_door);
}

// R 0.32 m: clear of the voxel centres that lattice points (at voxel centres) lie a whole number
// of voxels from.
LatticeSetup OffGridSetup(std::optional<int> shift_voxels = std::nullopt) {
  LatticeConfig config;
  config.fixed_height_m = 1.0;
  config.shift_voxels = shift_voxels;
  return MakeSetup(config, "path_planner", 0.1, M_PI / 2.0, 0.32, Box(-3, -3, 0, 3, 3, 2), 0.6, 1.6);
}

// A door in a 0.5 m thick wall whose free window for the sphere's centre (R 0.32 m: y in
// (1.27, 1.43), one voxel column) lies between lattice points (y = 1.25, 1.45): passed through
// shifted points, and not without them.
TEST(LatticeSearch, PassesADoorBetweenLatticePointsThroughShiftedPoints) {
  testing::PointVehicle vehicle;
  testing::GridMap map(Box(-3, -3, 0, 3, 3, 2), 0.1);
  map.Fill(Box(-3, -3, 0, 3, 3, 2), VoxelState::kFree);
  map.Fill(Box(0.0, -3, 0, 0.5, 3, 2), VoxelState::kOccupied);
  map.Fill(Box(0.0, 1.0, 0, 0.5, 1.7, 2), VoxelState::kFree);  // 0.7 m wide
  const Pose start(Eigen::Vector3d(-1.45, 0.05, 1.0), 0.0);
  const auto reach = [&](std::optional<int> shift) {
    const StateLattice lattice(OffGridSetup(shift), vehicle);
    LatticeCollision collision(lattice, map);
    LatticeSearch search(lattice, collision, vehicle, start);
    const Eigen::Vector3i goal = lattice.Nearest(Eigen::Vector3d(1.45, 0.05, 1.0));
    while (const auto s = search.Next()) {
      if (LatticeState::FromKey(s->key).index == goal) return search.PathTo(s->key);
    }
    return Path{};
  };
  EXPECT_TRUE(reach(0).empty());
  const Path path = reach(std::nullopt);  // half the spacing: one voxel
  ASSERT_FALSE(path.empty());
  bool through_door = false;
  for (std::size_t i = 0; i + 1 < path.waypoints_W.size(); ++i) {
    const Eigen::Vector3d& a = path.waypoints_W[i].position_W;
    const Eigen::Vector3d& b = path.waypoints_W[i + 1].position_W;
    EXPECT_TRUE(map.IsSweptSphereFree(a, b, 0.32, UnknownSpace::kBlocked)) << a.transpose() << " -> " << b.transpose();
    if (a.x() < 0.25 && b.x() >= 0.25) {  // crossing the wall's middle: in the window
      through_door = true;
      EXPECT_NEAR(a.y() + (b.y() - a.y()) * (0.25 - a.x()) / (b.x() - a.x()), 1.35, 0.08 + 1e-9);
    }
  }
  EXPECT_TRUE(through_door);
}

TEST(LatticeCollision, AFreeStateKeepsItsPointAndABlockedOneMovesToTheNearestFreeVoxel) {
  testing::PointVehicle vehicle;
  testing::GridMap map(Box(-3, -3, 0, 3, 3, 2), 0.1);
  map.Fill(Box(-3, -3, 0, 3, 3, 2), VoxelState::kFree);
  map.Fill(Box(-3, 0.3, 0, 3, 0.4, 2), VoxelState::kOccupied);  // a wall at y = 0.3..0.4
  const StateLattice lattice(OffGridSetup(), vehicle);
  LatticeCollision collision(lattice, map);
  const Eigen::Vector3i far = lattice.Nearest(Eigen::Vector3d(0.05, -1.0, 1.0));
  EXPECT_EQ(collision.StateVoxel(far), lattice.VoxelOf(far));
  const Eigen::Vector3i near =
      lattice.Nearest(Eigen::Vector3d(0.05, 0.05, 1.0));  // 0.3 m from the wall's voxel centres
  ASSERT_TRUE(collision.StateVoxel(near));
  EXPECT_EQ(*collision.StateVoxel(near) - lattice.VoxelOf(near), Eigen::Vector3i(0, -1, 0));
  EXPECT_NEAR(collision.StatePose({near, 0}).position_W.y(), -0.05, 1e-9);
  EXPECT_EQ(collision.StateAt(Eigen::Vector3d(0.05, -0.05, 1.0)), near);
  EXPECT_FALSE(collision.StateAt(Eigen::Vector3d(0.05, 0.05, 1.0)));
  EXPECT_FALSE(
      collision.StateVoxel(lattice.Nearest(Eigen::Vector3d(0.05, 0.45, 1.0))));  // in the wall's sphere and its shifts'
}

TEST(LatticeSearch, UnknownSpaceIsBlocked) {
  testing::PointVehicle vehicle;
  testing::GridMap map(Box(-3, -3, 0, 3, 3, 2), 0.1);
  map.Fill(Box(-3, -3, 0, 0.0, 3, 2), VoxelState::kFree);  // x > 0 stays unknown
  const StateLattice lattice(TestSetup(), vehicle);
  LatticeCollision collision(lattice, map);
  LatticeSearch search(lattice, collision, vehicle, Pose(Eigen::Vector3d(-1.45, 0.05, 1.0), 0.0));
  // Sphere centres 0.3 m or more from the unknown voxels' (x >= 0.05).
  while (const auto s = search.Next())
    EXPECT_LE(collision.StatePose(LatticeState::FromKey(s->key)).position_W.x(), -0.25 + 1e-9);
  EXPECT_GT(search.search().settled(), 100u);
}

}  // namespace
}  // namespace mavex::lattice
