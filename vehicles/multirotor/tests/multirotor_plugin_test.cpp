// The shipped plugin through the loader, as the host builds it from YAML.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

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

TEST(MultirotorPlugin, RejectsBadParameters) {
  Registry registry;
  registry.LoadLibrary(MAVEX_PLUGIN_FILE);
  EXPECT_THAT(
      [&] { Make(registry, "{type: multirotor, body_radius_m: 0.6}"); },
      ::testing::ThrowsMessage<ConfigError>(HasSubstr("vehicle.body_radius_m: must not exceed safety_radius_m")));
  EXPECT_THROW(Make(registry, "{type: multirotor, max_speed_mps: 0}"), ConfigError);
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
