// Assembling a run from the shipped plugins (label plugin: they are loaded from the build tree).
#include "mavex/sim/mission/assembly.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mavex/core/errors.h"

namespace mavex::sim {
namespace {

const std::string kConfig = std::string(MAVEX_TEST_DATA_DIR) + "/configs/two_rooms_run.yaml";

Experiment Check(Registry& registry, const std::vector<std::string>& overrides = {}) {
  return CheckExperiment(ConfigDocument::Load(kConfig, overrides), registry);
}

TEST(AssembleRun, CreatesEveryRoleNamedByItsBlockWithTheMissionsBand) {
  Registry registry;
  const Experiment experiment = Check(registry);
  StderrLogger logger(LogLevel::kError);
  AssembledRun parts;
  AssembleRun(experiment, registry, logger, parts);
  EXPECT_THAT(parts.map->origin(), ::testing::StartsWith("map (octree, "));
  EXPECT_THAT(parts.sensor->origin(), ::testing::StartsWith("sensor (depth_camera, "));
  EXPECT_THAT(parts.vehicle->origin(), ::testing::StartsWith("vehicle (multirotor, "));
  ASSERT_TRUE(parts.planner);
  EXPECT_THAT(parts.planner->origin(), ::testing::StartsWith("path_planner (rrt_star, "));
  EXPECT_THAT(parts.selector->origin(), ::testing::StartsWith("goal_selector (nearest_frontier, "));
  EXPECT_EQ(parts.world.file.name, "two_rooms");
  EXPECT_DOUBLE_EQ(parts.sampling_min_z_m, 0.8);
  EXPECT_DOUBLE_EQ(parts.sampling_max_z_m, 1.6);
  EXPECT_DOUBLE_EQ(parts.bounds_W.max_W.x(), 3.2);
  EXPECT_EQ(CheckedStart(experiment, parts).position_W, Eigen::Vector3d(-1.5, 0.0, 1.2));
}

TEST(AssembleRun, LeavesThePlannerOutForASelectorThatNeedsNone) {
  Registry registry;
  Experiment experiment = Check(registry, {"goal_selector.type=nbvp", "map.resolution_m=0.4"});
  experiment.plugins.erase(Role::kPathPlanner);
  StderrLogger logger(LogLevel::kError);
  AssembledRun parts;
  AssembleRun(experiment, registry, logger, parts);
  EXPECT_FALSE(parts.planner);
  EXPECT_THAT(parts.selector->origin(), ::testing::StartsWith("goal_selector (nbvp, "));
}

TEST(CheckedStart, RefusesAStartInAWallAtMissionStart) {
  Registry registry;
  const Experiment experiment = Check(registry, {"mission.start=[0.0, 2.1, 1.2, 0.0]"});
  StderrLogger logger(LogLevel::kError);
  AssembledRun parts;
  AssembleRun(experiment, registry, logger, parts);
  try {
    CheckedStart(experiment, parts);
    FAIL() << "a start inside the north wall was accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("mission.start"));
  }
}

}  // namespace
}  // namespace mavex::sim
