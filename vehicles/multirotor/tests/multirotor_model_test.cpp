#include "multirotor_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mavex::multirotor {
namespace {

VehicleSpecs Specs() { return VehicleSpecs{2.0, 0.5, 0.5, 0.2}; }

TEST(MultirotorModel, SegmentTimeIsTheSlowerOfTranslationAndRotation) {
  const MultirotorModel model(Specs());
  EXPECT_DOUBLE_EQ(model.SegmentTime(Pose({0, 0, 0}, 0), Pose({4, 0, 0}, 0)), 2.0);    // 4 m at 2 m/s
  EXPECT_DOUBLE_EQ(model.SegmentTime(Pose({0, 0, 0}, 0), Pose({0, 0, 0}, 1.5)), 3.0);  // 1.5 rad at 0.5 rad/s
  EXPECT_DOUBLE_EQ(model.SegmentTime(Pose({0, 0, 0}, 0), Pose({1, 0, 0}, 1.0)), 2.0);
  // Yaw turns the short way: from 3 rad to -3 rad is 2*pi - 6 rad.
  EXPECT_NEAR(model.SegmentTime(Pose({0, 0, 0}, 3.0), Pose({0, 0, 0}, -3.0)), (2 * M_PI - 6.0) / 0.5, 1e-12);
}

TEST(MultirotorModel, MovesAtConstantRateAndArrivesTogether) {
  MultirotorModel model(Specs());
  model.Reset(Pose({0, 0, 1}, 0));
  Path path;
  path.waypoints_W = {Pose({4, 0, 1}, 1.0)};  // 2 s either way
  model.Follow(path);
  VehicleStep step = model.Advance(0.5);
  EXPECT_TRUE(step.pose_W.position_W.isApprox(Eigen::Vector3d(1, 0, 1)));
  EXPECT_NEAR(step.pose_W.yaw_rad, 0.25, 1e-12);
  EXPECT_NEAR(step.distance_m, 1.0, 1e-12);
  EXPECT_FALSE(step.path_done);
  step = model.Advance(2.0);  // overshoots the end: stops there, reports the time used
  EXPECT_TRUE(step.pose_W.position_W.isApprox(Eigen::Vector3d(4, 0, 1)));
  EXPECT_NEAR(step.elapsed_s, 1.5, 1e-12);
  EXPECT_NEAR(step.distance_m, 3.0, 1e-12);
  EXPECT_TRUE(step.path_done);
  EXPECT_TRUE(model.idle());
}

TEST(MultirotorModel, PassesSeveralWaypointsInOneStep) {
  MultirotorModel model(Specs());
  model.Reset(Pose({0, 0, 0}, 0));
  Path path;
  path.waypoints_W = {Pose({1, 0, 0}, 0), Pose({1, 1, 0}, 0), Pose({1, 1, 1}, 0), Pose({3, 1, 1}, 0)};
  model.Follow(path);
  const VehicleStep step = model.Advance(1.75);  // 0.5 + 0.5 + 0.5 s, then 0.25 s into the last
  EXPECT_TRUE(step.pose_W.position_W.isApprox(Eigen::Vector3d(1.5, 1, 1)));
  EXPECT_NEAR(step.distance_m, 3.5, 1e-12);
}

TEST(MultirotorModel, TurnsOnTheSpotTheShortWay) {
  MultirotorModel model(Specs());
  model.Reset(Pose({0, 0, 0}, 3.0));
  Path path;
  path.waypoints_W = {Pose({0, 0, 0}, -3.0)};
  model.Follow(path);
  const VehicleStep step = model.Advance(0.5);
  EXPECT_NEAR(step.pose_W.yaw_rad, WrapAngle(3.0 + 0.25), 1e-12);  // increasing, through pi
  EXPECT_EQ(step.distance_m, 0.0);
}

TEST(MultirotorModel, IdleWithoutAPath) {
  MultirotorModel model(Specs());
  model.Reset(Pose({1, 2, 3}, 0.5));
  const VehicleStep step = model.Advance(1.0);
  EXPECT_TRUE(step.path_done);
  EXPECT_EQ(step.elapsed_s, 0.0);
  EXPECT_TRUE(step.pose_W.position_W.isApprox(Eigen::Vector3d(1, 2, 3)));
}

}  // namespace
}  // namespace mavex::multirotor
