// Loads the example plugin installed by out_of_tree.cmake by its name in example.yaml and flies
// it against a hand-made map: a real plan, not just a listing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "grid_map.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/registry.h"
#include "mavex/core/vehicle.h"
#include "mavex/sim/experiment.h"

namespace mavex {
namespace {

class OutOfTreeExample : public ::testing::Test {
 protected:
  void SetUp() override {
    registry_.LoadFolders({MAVEX_OOT_PLUGIN_DIR});
    ASSERT_NE(registry_.Find(Role::kPathPlanner, "acme/straight_line"), nullptr) << "example plugin not installed";
    experiment_.emplace(CheckExperiment(ConfigDocument::Load(MAVEX_EXAMPLE_CONFIG), registry_, false));
    map_.Fill(Aabb{{0, 0, 0}, {6, 4, 3}}, VoxelState::kFree);
    map_.Fill(Aabb{{3.0, 0, 0}, {3.2, 4, 3}}, VoxelState::kOccupied);  // a wall across x = 3.1
    const ConfigSource& source = experiment_->document.source();
    Context context;
    context.block = "vehicle";
    const PluginBlock& v = experiment_->plugins.at(Role::kVehicle);
    vehicle_ = registry_.Create<Vehicle>(v.type, ConfigBlock{v.node, v.key_path, &source, {"type"}}, context);
    context.block = "path_planner";
    context.map_ptr = &map_;
    context.vehicle_ptr = vehicle_.get();
    const PluginBlock& p = experiment_->plugins.at(Role::kPathPlanner);
    planner_ = registry_.Create<PathPlanner>(p.type, ConfigBlock{p.node, p.key_path, &source, {"type"}}, context);
  }

  Registry registry_;
  std::optional<Experiment> experiment_;
  testing::GridMap map_{Aabb{{0, 0, 0}, {6, 4, 3}}, 0.1};
  Handle<Vehicle> vehicle_;
  Handle<PathPlanner> planner_;
};

TEST_F(OutOfTreeExample, PlansTheFreeStraightSegment) {
  PlanRequest request;
  request.start_W = Pose({0.5, 1.0, 1.5}, 0.0);
  request.goal_W = Pose({2.5, 3.0, 1.5}, 1.0);
  const PlanResult result = planner_->Plan(request, StopCondition::AfterIterations(1000));
  ASSERT_EQ(result.status, PlanResult::Status::kFound) << result.message;
  EXPECT_NEAR(result.length_m, std::sqrt(8.0), 1e-9);
  EXPECT_NEAR(result.cost_s, std::sqrt(8.0) / 1.5, 1e-9);  // v_max of example.yaml
}

TEST_F(OutOfTreeExample, StopsAtTheLastSafePointBeforeAWall) {
  PlanRequest request;
  request.start_W = Pose({1.0, 2.0, 1.5}, 0.0);
  request.goal_W = Pose({5.0, 2.0, 1.5}, 0.0);
  EXPECT_EQ(planner_->Plan(request, StopCondition::AfterIterations(1000)).status, PlanResult::Status::kNoPath);
  request.allow_partial = true;
  const PlanResult partial = planner_->Plan(request, StopCondition::AfterIterations(1000));
  ASSERT_EQ(partial.status, PlanResult::Status::kPartial);
  const double end_x = partial.path_W.waypoints_W.back().position_W.x();
  // Keeps the 0.3 m safety radius of example.yaml from the wall's voxel centres (x = 3.05),
  // within one 0.05 m step.
  EXPECT_LE(end_x, 3.05 - 0.3 + 1e-9);
  EXPECT_GE(end_x, 3.05 - 0.3 - 0.06);
}

}  // namespace
}  // namespace mavex
