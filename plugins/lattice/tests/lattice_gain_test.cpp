#include "lattice_gain.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "grid_map.h"
#include "mavex/core/errors.h"
#include "test_doubles.h"

namespace mavex::lattice {
namespace {

using testing::Box;
using ::testing::HasSubstr;

// A gain that a test scripts: `gain(view)`, at most `max` (the lazy bound), counting calls.
class ScriptedGain final : public Utility {
 public:
  std::function<double(const Pose&)> gain;
  int calls = 0;
  explicit ScriptedGain(double max) : Utility(UtilitySpecs{"voxels", false, false, max}) {}

 private:
  UtilityResult DoEvaluate(const UtilityRequest& request) override {
    ++calls;
    return UtilityResult{gain(request.view_W), request.view_W.yaw_rad, {}};
  }
};

// A free room x in [-2, 1.5], unknown beyond: the frontier is its +x face.
struct Scene {
  testing::GridMap map{Box(-3, -3, 0, 3, 3, 2), 0.1};
  testing::PointVehicle vehicle;  // 1 m/s, 1 rad/s, R 0.5
  testing::ScriptedPlanner planner;
  LatticeSetup setup;
  std::unique_ptr<StateLattice> lattice;
  std::unique_ptr<LatticeCollision> collision;
  Scene() {
    map.Fill(Box(-2.02, -2.02, 0.02, 1.52, 2.02, 1.98), VoxelState::kFree);
    LatticeConfig config;
    config.fixed_height_m = 1.0;
    setup = MakeSetup(config, "goal_selector", 0.1, M_PI / 2.0, 0.3, Box(-3, -3, 0, 3, 3, 2), 0.8, 1.2);
    lattice = std::make_unique<StateLattice>(setup, vehicle);
    collision = std::make_unique<LatticeCollision>(*lattice, map);
  }
  GoalResult Select(ScriptedGain& gain, const LatticeGainConfig& config, double* chosen = nullptr) {
    GoalRequest request;
    request.current_W = Pose(Eigen::Vector3d(-1.05, 0.05, 1.0), 0.0);
    return SelectByGain(config, GainTools{*lattice, *collision, vehicle, planner, gain}, map, Box(-3, -3, 0, 3, 3, 2),
                        request, StopCondition::Never(), chosen);
  }
};

TEST(SelectByGain, ChoosesTheBestU1NearTheFrontierAndStopsByTheBound) {
  Scene scene;
  ScriptedGain gain(1000.0);
  // The views facing +x see the unknown space: 1000 voxels; the others nothing.
  gain.gain = [](const Pose& p) { return std::cos(p.yaw_rad) > 0.99 ? 1000.0 : 0.0; };
  LatticeGainConfig config;
  config.lambda_per_s = 0.5;
  double chosen = 0.0;
  const GoalResult r = scene.Select(gain, config, &chosen);
  ASSERT_EQ(r.status, GoalResult::Status::kFound) << r.message;
  EXPECT_DOUBLE_EQ(chosen, 1000.0);
  EXPECT_NEAR(r.goal_W.yaw_rad, 0.0, 1e-9);
  EXPECT_GT(r.goal_W.position_W.x(), 1.5 - 0.3 - 0.2 - 0.2 - 1e-9);  // as near the frontier as the sphere lets it be
  ASSERT_FALSE(r.candidates.empty());
  EXPECT_NEAR(r.utility, 1000.0 * std::exp(-0.5 * r.candidates.front().cost_s), 1e-9);
  EXPECT_GT(r.candidates.front().cost_s, 1.5);  // at least the 2 m to the frontier at 1 m/s, less the reach
  EXPECT_THAT(r.message, HasSubstr("stopped by the bound"));
  // The first state scoring the maximum wins: nothing later can beat it, so few are evaluated.
  EXPECT_LT(gain.calls, 40);
  EXPECT_EQ(scene.planner.calls, 1);
}

TEST(SelectByGain, PrefersANearStateWithLessGainWhenLambdaIsLarge) {
  Scene scene;
  // Far states see much more (1000 at x > 1), near ones 300.
  ScriptedGain gain(1000.0);
  gain.gain = [](const Pose& p) { return p.position_W.x() > 0.9 ? 1000.0 : 300.0; };
  LatticeGainConfig config;
  config.frontier_reach_m = 10.0;  // every state is "on a frontier"
  config.max_evaluations = 1000000;
  config.lambda_per_s = 0.01;
  const GoalResult far = scene.Select(gain, config);
  ASSERT_EQ(far.status, GoalResult::Status::kFound);
  EXPECT_GT(far.goal_W.position_W.x(), 0.9);
  config.lambda_per_s = 5.0;
  const GoalResult near = scene.Select(gain, config);
  ASSERT_EQ(near.status, GoalResult::Status::kFound);
  EXPECT_LT(near.goal_W.position_W.x(), 0.9);
}

TEST(SelectByGain, ExhaustedWithoutFrontiersOrGain) {
  Scene scene;
  ScriptedGain gain(1000.0);
  gain.gain = [](const Pose&) { return 0.0; };
  const GoalResult none = scene.Select(gain, LatticeGainConfig{});
  EXPECT_EQ(none.status, GoalResult::Status::kExhausted);
  EXPECT_THAT(none.message, HasSubstr("sees unknown space"));
  scene.map.Fill(Box(-3, -3, 0, 3, 3, 2), VoxelState::kFree);  // no frontier left
  const GoalResult empty = scene.Select(gain, LatticeGainConfig{});
  EXPECT_EQ(empty.status, GoalResult::Status::kExhausted);
  EXPECT_THAT(empty.message, HasSubstr("no lattice state lies near a usable frontier"));
}

// The room with a wall at x in [0, 0.2] whose door (free voxels at |y| < 0.2) is too narrow for the 0.3 m
// sphere and wide enough for 0.15 m: the frontier beyond is reached by the narrow lattice only.
TEST(SelectByGain, LeavesThroughADoorTooNarrowForThePlanningRadiusByTheNarrowLattice) {
  Scene scene;
  scene.map.Fill(Box(-0.02, -2.02, 0.02, 0.22, -0.17, 1.98), VoxelState::kOccupied);
  scene.map.Fill(Box(-0.02, 0.17, 0.02, 0.22, 2.02, 1.98), VoxelState::kOccupied);
  ScriptedGain gain(1000.0);
  gain.gain = [](const Pose& p) { return p.position_W.x() > 0.2 ? 1000.0 : 0.0; };
  LatticeGainConfig config;
  EXPECT_EQ(scene.Select(gain, config).status, GoalResult::Status::kExhausted);

  LatticeSetup narrow_setup = scene.setup;
  narrow_setup.safety_radius_m = 0.15;
  StateLattice narrow(narrow_setup, scene.vehicle);
  LatticeCollision narrow_collision(narrow, scene.map);
  GoalRequest request;
  request.current_W = Pose(Eigen::Vector3d(-1.05, 0.05, 1.0), 0.0);
  double chosen = -1.0;
  const GoalResult r = SelectByGain(
      config,
      GainTools{*scene.lattice, *scene.collision, scene.vehicle, scene.planner, gain, &narrow, &narrow_collision},
      scene.map, Box(-3, -3, 0, 3, 3, 2), request, StopCondition::Never(), &chosen);
  ASSERT_EQ(r.status, GoalResult::Status::kFound) << r.message;
  EXPECT_THAT(r.message, HasSubstr("narrow passage"));
  EXPECT_DOUBLE_EQ(r.path_W.radius_m, 0.15);
  EXPECT_DOUBLE_EQ(chosen, 0.0);      // no replanning on its gain
  EXPECT_EQ(scene.planner.calls, 0);  // the planner keeps the 0.3 m the door does not fit
  EXPECT_GT(r.goal_W.position_W.x(), 0.2);
  EXPECT_TRUE(
      scene.map.IsSphereFree(r.goal_W.position_W, 0.3, UnknownSpace::kBlocked));  // the goal fits the planning radius
  bool fits_planning_radius = true;
  for (std::size_t i = 1; i < r.path_W.size(); ++i) {
    const Eigen::Vector3d& a = r.path_W.waypoints_W[i - 1].position_W;
    const Eigen::Vector3d& b = r.path_W.waypoints_W[i].position_W;
    EXPECT_TRUE(scene.map.IsSweptSphereFree(a, b, 0.15, UnknownSpace::kBlocked));
    fits_planning_radius = fits_planning_radius && scene.map.IsSweptSphereFree(a, b, 0.3, UnknownSpace::kBlocked);
  }
  EXPECT_FALSE(fits_planning_radius);  // through the door
}

TEST(NarrowRadiusM, TheBodysClearanceByDefaultZeroForOffAndAboveThePlanningRadiusAnError) {
  const VehicleSpecs vehicle{1.5, 0.75, 0.5, 0.2};
  LatticeGainConfig config;
  EXPECT_NEAR(NarrowRadiusM(config, "goal_selector", vehicle, 0.1), 0.2 + std::sqrt(3.0) / 2.0 * 0.1, 1e-12);
  EXPECT_EQ(NarrowRadiusM(config, "goal_selector", VehicleSpecs{1.5, 0.75, 0.2, 0.2}, 0.1),
            0.0);  // nothing narrower than the planning radius
  config.narrow_radius_m = 0.0;
  EXPECT_EQ(NarrowRadiusM(config, "goal_selector", vehicle, 0.1), 0.0);
  config.narrow_radius_m = 0.35;
  EXPECT_EQ(NarrowRadiusM(config, "goal_selector", vehicle, 0.1), 0.35);
  config.narrow_radius_m = 0.5;
  try {
    NarrowRadiusM(config, "goal_selector", vehicle, 0.1);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("goal_selector.narrow_radius_m"));
    EXPECT_THAT(e.what(), HasSubstr("planning radius 0.5"));
  }
}

}  // namespace
}  // namespace mavex::lattice
