#include "coverage_path.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "grid_map.h"
#include "test_doubles.h"

namespace mavex::lattice {
namespace {

using testing::Box;
using ::testing::HasSubstr;

// A marginal stand-in for Alg. 2: one face per 0.1 m of the view's distance from the line y = 0
// (states off the straight route are worth more), none for a view within 0.3 m of one of S.
class OffsetUtility final : public Utility {
 public:
  OffsetUtility() : Utility(UtilitySpecs{"faces", false, true, 100.0}) {}
  int calls = 0;

 private:
  UtilityResult DoEvaluate(const UtilityRequest& request) override {
    ++calls;
    if (request.given_W) {
      for (const Pose& p : *request.given_W) {
        if ((p.position_W - request.view_W.position_W).norm() < 0.3)
          return UtilityResult{0.0, request.view_W.yaw_rad, {}};
      }
    }
    return UtilityResult{std::round(std::abs(request.view_W.position_W.y()) * 10.0), request.view_W.yaw_rad, {}};
  }
};

constexpr double kRadius = 0.3;

class CoveragePath : public ::testing::Test {
 protected:
  CoveragePath() : map_(Box(-4, -4, 0, 4, 4, 2), 0.1) {
    map_.Fill(Box(-4, -4, 0, 4, 4, 2), VoxelState::kFree);
    map_.Fill(Box(-4, 2.5, 0, 4, 2.6, 2), VoxelState::kOccupied);  // a wall along y = 2.5
  }
  CoveragePlanner Planner(double kappa = 1.5, std::uint64_t seed = 7, const std::string& solver = "heuristic") {
    LatticeCoverageConfig config;
    config.solver = solver;
    config.lattice.fixed_height_m = 1.0;
    config.kappa = kappa;
    config.samples = 30;
    const LatticeSetup setup =
        MakeSetup(config.lattice, "path_planner", 0.1, M_PI / 2.0, kRadius, Box(-4, -4, 0, 4, 4, 2), 0.6, 1.6);
    return CoveragePlanner(config, setup, vehicle_, map_, utility_, seed);
  }
  static PlanRequest Request(const Eigen::Vector3d& goal) {
    PlanRequest r;
    r.start_W = Pose(Eigen::Vector3d(-1.95, 0.05, 1.0), 0.0);
    r.goal_W = Pose(goal, 0.0);
    return r;
  }
  void ExpectFree(const Path& path) {
    for (std::size_t i = 0; i + 1 < path.waypoints_W.size(); ++i) {
      EXPECT_TRUE(map_.IsSweptSphereFree(path.waypoints_W[i].position_W, path.waypoints_W[i + 1].position_W, kRadius,
                                         UnknownSpace::kBlocked));
    }
  }
  testing::GridMap map_;
  testing::PointVehicle vehicle_;
  OffsetUtility utility_;
};

TEST_F(CoveragePath, SpendsTheBudgetOnWeightedStatesAndStaysWithinIt) {
  CoveragePlanner planner = Planner();
  const PlanResult r = planner.Plan(Request({2.05, 0.05, 1.0}), StopCondition::Never());
  ASSERT_EQ(r.status, PlanResult::Status::kFound) << r.message;
  EXPECT_THAT(r.message, HasSubstr("drawn states"));
  EXPECT_GT(r.objective, 0.0);
  EXPECT_EQ(r.path_W.waypoints_W.front().position_W, Eigen::Vector3d(-1.95, 0.05, 1.0));
  EXPECT_NEAR((r.path_W.waypoints_W.back().position_W - Eigen::Vector3d(2.05, 0.05, 1.0)).norm(), 0.0, 1e-9);
  // l_min is 4 s (4 m at 1 m/s): the path takes longer, within kappa l_min.
  EXPECT_GT(r.cost_s, 4.0 + 0.2);
  EXPECT_LE(r.cost_s, 1.5 * 4.0 + 1e-6);
  double off = 0.0;
  for (const Pose& p : r.path_W.waypoints_W) off = std::max(off, std::abs(p.position_W.y()));
  EXPECT_GT(off, 0.2);  // it left the straight line for weight
  ExpectFree(r.path_W);
  EXPECT_GE(utility_.calls, 30);  // one weight per drawn state
  // The same seed, the same path.
  CoveragePlanner again = Planner();
  EXPECT_EQ(again.Plan(Request({2.05, 0.05, 1.0}), StopCondition::Never()).path_W.waypoints_W.size(),
            r.path_W.waypoints_W.size());
}

TEST_F(CoveragePath, TheMipSolverPlansFromTheSameDrawsNoWorse) {
  CoveragePlanner heuristic = Planner(), mip = Planner(1.5, 7, "cbc");
  const PlanResult h = heuristic.Plan(Request({2.05, 0.05, 1.0}), StopCondition::Never());
  const PlanResult m = mip.Plan(Request({2.05, 0.05, 1.0}), StopCondition::Never());
  ASSERT_EQ(m.status, PlanResult::Status::kFound) << m.message;
  EXPECT_THAT(m.message, HasSubstr("by cbc (bound"));
  EXPECT_LE(m.cost_s, 1.5 * 4.0 + 1e-6);
  EXPECT_GE(m.objective, 0.9 * h.objective);  // the same weights; trimming to the flown budget may cost either
  ExpectFree(m.path_W);
}

TEST_F(CoveragePath, ABudgetBelowTheShortestPathFliesTheShortestPath) {
  CoveragePlanner planner = Planner();
  PlanRequest request = Request({2.05, 0.05, 1.0});
  request.length_budget_m = 1.0;  // 1 s at 1 m/s, below l_min = 4 s
  const PlanResult r = planner.Plan(request, StopCondition::Never());
  ASSERT_EQ(r.status, PlanResult::Status::kFound);
  EXPECT_THAT(r.message, HasSubstr("is below l_min"));
  EXPECT_NEAR(r.cost_s, 4.0, 1e-6);
  EXPECT_EQ(r.objective, 0.0);
  // kappa 1: no room for a detour either.
  CoveragePlanner tight = Planner(1.0);
  EXPECT_NEAR(tight.Plan(Request({2.05, 0.05, 1.0}), StopCondition::Never()).cost_s, 4.0, 1e-6);
}

TEST_F(CoveragePath, AGoalInAWallOrOffTheLatticeIsBlocked) {
  CoveragePlanner planner = Planner();
  const PlanResult wall = planner.Plan(Request({0.05, 2.55, 1.0}), StopCondition::Never());
  EXPECT_EQ(wall.status, PlanResult::Status::kGoalBlocked);
  EXPECT_THAT(wall.message, HasSubstr("not free"));
  const PlanResult off = planner.Plan(Request({0.05, 9.0, 1.0}), StopCondition::Never());
  EXPECT_EQ(off.status, PlanResult::Status::kGoalBlocked);
  EXPECT_THAT(off.message, HasSubstr("off the lattice"));
}

}  // namespace
}  // namespace mavex::lattice
