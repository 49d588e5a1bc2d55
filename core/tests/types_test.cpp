#include "mavex/core/types.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "mavex/core/context.h"
#include "mavex/core/errors.h"
#include "mavex/core/stop_condition.h"

namespace mavex {
namespace {

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapAngle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(WrapAngle(-M_PI), M_PI);
  EXPECT_NEAR(WrapAngle(3.0 * M_PI / 2.0), -M_PI / 2.0, 1e-12);
  EXPECT_NEAR(WrapAngle(-5.0 * M_PI / 2.0), -M_PI / 2.0, 1e-12);
}

TEST(YawDistance, TakesTheShortWayRound) {
  EXPECT_NEAR(YawDistance(0.1, -0.1), 0.2, 1e-12);
  EXPECT_NEAR(YawDistance(3.0, -3.0), 2.0 * M_PI - 6.0, 1e-12);
}

TEST(Pose, IsometryRotatesAboutZ) {
  const Pose pose({1.0, 2.0, 3.0}, M_PI / 2.0);
  const Eigen::Vector3d p = pose.ToIsometry() * Eigen::Vector3d(1.0, 0.0, 0.0);
  EXPECT_TRUE(p.isApprox(Eigen::Vector3d(1.0, 3.0, 3.0)));
  EXPECT_FALSE(Pose({NAN, 0.0, 0.0}, 0.0).IsFinite());
  EXPECT_FALSE(Pose({0.0, 0.0, 0.0}, INFINITY).IsFinite());
}

TEST(Path, LengthSumsSegments) {
  Path path;
  EXPECT_EQ(path.LengthM(), 0.0);
  path.waypoints_W = {Pose({0, 0, 0}, 0), Pose({3, 4, 0}, 0), Pose({3, 4, 2}, 1)};
  EXPECT_DOUBLE_EQ(path.LengthM(), 7.0);
}

TEST(Aabb, ContainsAndVolume) {
  const Aabb box{{0, 0, 0}, {2, 3, 4}};
  EXPECT_TRUE(box.IsValid());
  EXPECT_TRUE(box.Contains({2, 3, 4}));
  EXPECT_FALSE(box.Contains({2.1, 0, 0}));
  EXPECT_DOUBLE_EQ(box.VolumeM3(), 24.0);
  EXPECT_FALSE((Aabb{{1, 0, 0}, {0, 1, 1}}).IsValid());
}

TEST(CameraIntrinsics, FromHorizontalFov) {
  const CameraIntrinsics k = CameraIntrinsics::FromHorizontalFov(640, 480, M_PI / 2.0);
  EXPECT_NEAR(k.fx_px, 320.0, 1e-9);
  EXPECT_EQ(k.fy_px, k.fx_px);
  EXPECT_EQ(k.cx_px, 320.0);
  EXPECT_EQ(k.cy_px, 240.0);
  EXPECT_TRUE(k.IsValid());
  EXPECT_FALSE(CameraIntrinsics{}.IsValid());
}

TEST(StopCondition, StopsAtTheIterationCap) {
  const StopCondition stop = StopCondition::AfterIterations(3);
  EXPECT_FALSE(stop.ShouldStop(2));
  EXPECT_TRUE(stop.ShouldStop(3));
  EXPECT_FALSE(StopCondition::Never().ShouldStop(1'000'000'000));
  EXPECT_THROW(StopCondition::AfterIterations(-1), UsageError);
}

TEST(StopCondition, StopsOnTheCancelFlagAndAZeroBudget) {
  std::atomic<bool> cancel{false};
  StopCondition stop = StopCondition::Never();
  stop.WithCancelFlag(&cancel);
  EXPECT_FALSE(stop.ShouldStop(0));
  cancel = true;
  EXPECT_TRUE(stop.ShouldStop(0));
  EXPECT_TRUE(StopCondition::AfterWallTime(0.0).ShouldStop(0));
  EXPECT_THROW(StopCondition::AfterWallTime(NAN), UsageError);
}

TEST(Context, ThrowsNamingTheBlockWhenAPartIsMissing) {
  Context context;
  context.block = "goal_selector";
  try {
    context.map();
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("plugin of block 'goal_selector' needs the map"));
  }
  const std::map<std::string, Utility*> utilities{{"entropy", nullptr}};
  context.utilities_ptr = &utilities;
  try {
    context.utility("entrpy");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(
                              "no utility 'entrpy' under utilities:; defined: entropy; did you mean 'entropy'?"));
  }
}

TEST(Context, PluginSeedsAreStableAndIndependentPerBlock) {
  Context a;
  a.seed = 7;
  a.block = "path_planner";
  Context b = a;
  b.block = "goal_selector";
  Context c = a;
  c.seed = 8;
  EXPECT_EQ(a.PluginSeed(), Context(a).PluginSeed());
  EXPECT_NE(a.PluginSeed(), b.PluginSeed());
  EXPECT_NE(a.PluginSeed(), c.PluginSeed());
  EXPECT_EQ(a.PluginSeed(), 0x796c8f7296718095ull);  // pinned: runs must not change across builds
}

}  // namespace
}  // namespace mavex
