// The shipped plugin through the loader, as the host builds it from YAML.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "mavex/core/registry.h"
#include "mavex/core/vehicle.h"

namespace mavex {
namespace {

using ::testing::HasSubstr;

Handle<Vehicle> Make(Registry& registry, const std::string& yaml) {
  static ConfigSource source{"vehicle.yaml", {}};
  return registry.Create<Vehicle>("multirotor", ConfigBlock{YAML::Load(yaml), "vehicle", &source, {"type"}}, Context{});
}

TEST(MultirotorPlugin, BuildsFromYamlWithItsSpecs) {
  Registry registry;
  registry.LoadLibrary(MAVEX_PLUGIN_FILE);
  const Handle<Vehicle> vehicle = Make(registry, "{type: multirotor, max_speed_mps: 2.5, safety_radius_m: 0.4}");
  EXPECT_EQ(vehicle->specs().max_speed_mps, 2.5);
  EXPECT_EQ(vehicle->specs().max_yaw_rate_radps, 0.75);
  EXPECT_EQ(vehicle->specs().safety_radius_m, 0.4);
  Path path;
  path.waypoints_W = {Pose({0, 0, 1}, 0), Pose({5, 0, 1}, 0), Pose({5, 0, 1}, 1.5)};
  EXPECT_DOUBLE_EQ(vehicle->PathTimeS(path), 2.0 + 2.0);
}

TEST(MultirotorPlugin, BuildsWithDynamicsWhoseTimesChargeAccelerating) {
  Registry registry;
  registry.LoadLibrary(MAVEX_PLUGIN_FILE);
  const Handle<Vehicle> kinematic = Make(registry, "{type: multirotor}");
  EXPECT_FALSE(std::isfinite(kinematic->specs().max_accel_mps2));
  const Handle<Vehicle> vehicle = Make(registry, "{type: multirotor, dynamics: {max_accel_mps2: 2, max_jerk_mps3: 4}}");
  EXPECT_EQ(vehicle->specs().max_accel_mps2, 2.0);
  Path path;
  path.waypoints_W = {Pose({0, 0, 1}, 0), Pose({10, 0, 1}, 0)};
  // 1.25 s and 0.9375 m up to 1.5 m/s and down again, the rest at 1.5 m/s (kinematic: 6.67 s).
  EXPECT_NEAR(vehicle->PathTimeS(path), 2.5 + (10.0 - 1.875) / 1.5, 1e-9);
  EXPECT_NEAR(vehicle->SegmentTimeS(path.waypoints_W[0], path.waypoints_W[1]), 2.5 + (10.0 - 1.875) / 1.5, 1e-9);
  EXPECT_LT(vehicle->PathTimeS(path, Eigen::Vector3d(1.5, 0, 0)), vehicle->PathTimeS(path));
  vehicle->Reset(path.waypoints_W[0]);
  vehicle->Follow(path);
  for (int i = 0; i < 30; ++i) (void)vehicle->Advance(0.1);
  EXPECT_NEAR(vehicle->velocity_W().x(), 1.5, 1e-9);
  EXPECT_EQ(kinematic->velocity_W(), Eigen::Vector3d::Zero());
  EXPECT_GT(vehicle->tracking_error_m(), 0.0);  // the reference leads the flown state as it speeds up
  EXPECT_EQ(kinematic->tracking_error_m(), 0.0);
}

TEST(MultirotorPlugin, RejectsBadParameters) {
  Registry registry;
  registry.LoadLibrary(MAVEX_PLUGIN_FILE);
  EXPECT_THAT(
      [&] { Make(registry, "{type: multirotor, body_radius_m: 0.6}"); },
      ::testing::ThrowsMessage<ConfigError>(HasSubstr("vehicle.body_radius_m: must not exceed safety_radius_m")));
  EXPECT_THROW(Make(registry, "{type: multirotor, max_speed_mps: 0}"), ConfigError);
  EXPECT_THAT([&] { Make(registry, "{type: multirotor, dynamics: {max_accel_mps2: 5}}"); },
              ::testing::ThrowsMessage<ConfigError>(
                  HasSubstr("vehicle.dynamics.tracking_max_accel_mps2: must be at least max_accel_mps2 (5)")));
  EXPECT_THAT([&] { Make(registry, "{type: multirotor, dynamics: {max_acceleration: 2}}"); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("max_acceleration")));
  EXPECT_THAT([&] { Make(registry, "{type: multirotor, dynamics: {gust_accel_mps2: -1}}"); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("vehicle.dynamics.gust_accel_mps2")));
}

TEST(MultirotorPlugin, RejectsNonFinitePosesAndSteps) {
  Registry registry;
  registry.LoadLibrary(MAVEX_PLUGIN_FILE);
  const Handle<Vehicle> vehicle = Make(registry, "{type: multirotor}");
  EXPECT_THROW(vehicle->Reset(Pose({NAN, 0, 0}, 0)), UsageError);
  vehicle->Reset(Pose({0, 0, 1}, 0));
  EXPECT_THROW(vehicle->Advance(0.0), UsageError);
  Path bad;
  bad.waypoints_W = {Pose({1, 0, 1}, INFINITY)};
  EXPECT_THROW(vehicle->Follow(bad), UsageError);
  Path bad_radius;
  bad_radius.waypoints_W = {Pose({1, 0, 1}, 0)};
  bad_radius.radius_m = NAN;
  EXPECT_THAT([&] { vehicle->Follow(bad_radius); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("the path's radius_m")));
  EXPECT_TRUE(vehicle->idle());
}

}  // namespace
}  // namespace mavex
