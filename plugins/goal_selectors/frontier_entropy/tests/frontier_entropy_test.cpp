// Candidate sampling over the Morton-sorted frontier blocks, and the selection by entropy over
// travel time with and without planning only the candidates that can still win.
#include "frontier_entropy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <set>

#include "grid_map.h"
#include "test_doubles.h"

namespace mavex::frontier_entropy {
namespace {

using testing::GridMap;
using testing::PointVehicle;
using testing::ScriptedPlanner;

const Aabb kBounds{{0.0, 0.0, 0.0}, {12.8, 12.8, 3.2}};

// A known (free) slab x < 6.4 open to unknown beyond: frontier voxels at x = 6.3, in 2 x 1 x ...
// blocks of 8^3 voxels (0.8 m) along y and z.
std::unique_ptr<GridMap> Slab() {
  auto map = std::make_unique<GridMap>(kBounds, 0.1);
  map->Fill(Aabb{{0.0, 0.0, 0.0}, {6.4, 12.8, 3.2}}, VoxelState::kFree);
  return map;
}

GoalRequest At(const Eigen::Vector3d& p, double yaw = 0.0) {
  GoalRequest request;
  request.current_W = Pose(p, yaw);
  return request;
}

// The blocks holding the slab's open face (the grid's outside counts as unknown, so voxels on the
// bounds' faces are frontier voxels too, but they face unknown space outside the bounds only).
std::vector<FrontierBlock> OpenFaceBlocks(const GridMap& map) {
  std::vector<FrontierBlock> blocks;
  for (const FrontierBlock& b : map.FrontierBlocks()) {
    if (std::abs(b.centre_W.x() - 6.0) < 1e-6) blocks.push_back(b);
  }
  return blocks;
}

TEST(SampleCandidates, TakesEveryCeilNremOverNcThBlockInMortonOrderAndOneSeededVoxelInEach) {
  const auto slab = Slab();
  const GridMap& map = *slab;
  const std::vector<FrontierBlock> blocks = OpenFaceBlocks(map);
  ASSERT_EQ(blocks.size(), 64u);  // 16 blocks along y x 4 along z, in Morton order
  const SamplingRegion area{kBounds, 1.0, 2.0};
  std::mt19937_64 rng(42);
  const std::vector<Candidate> c = SampleCandidates(map, At({3.0, 6.0, 1.5}), area, 20, 1, rng);
  // ceil(64 / 20) = 4: blocks 0, 4, ..., 60 -> 16, then the current position.
  ASSERT_EQ(c.size(), 17u);
  for (std::size_t k = 0; k < 16; ++k) {
    EXPECT_EQ(c[k].block, blocks[4 * k].morton) << k;
    EXPECT_FALSE(c[k].current);
    EXPECT_NEAR(c[k].position_W.x(), 6.35, 1e-9);
    EXPECT_GE(c[k].position_W.z(), 1.0);  // clamped into the band
    EXPECT_LE(c[k].position_W.z(), 2.0);
    // Inside its block (0.8 m cubes) but for the clamped height.
    EXPECT_NEAR(c[k].position_W.y(), blocks[4 * k].centre_W.y(), 0.4);
  }
  EXPECT_TRUE(c.back().current);
  EXPECT_EQ(c.back().position_W, Eigen::Vector3d(3.0, 6.0, 1.5));
  // The same seed gives the same voxels; another seed other voxels in the same blocks.
  std::mt19937_64 same(42), other(43);
  const std::vector<Candidate> again = SampleCandidates(map, At({3.0, 6.0, 1.5}), area, 20, 1, same);
  const std::vector<Candidate> moved = SampleCandidates(map, At({3.0, 6.0, 1.5}), area, 20, 1, other);
  int differ = 0;
  for (std::size_t k = 0; k < 16; ++k) {
    EXPECT_EQ(again[k].position_W, c[k].position_W);
    EXPECT_EQ(moved[k].block, c[k].block);
    differ += moved[k].position_W != c[k].position_W;
  }
  EXPECT_GT(differ, 8);
}

TEST(SampleCandidates, DrawsEveryFrontierVoxelOfABlockAlikeAndSkipsSmallBlacklistedAndOutOfBoundsOnes) {
  const auto slab = Slab();
  const GridMap& map = *slab;
  const std::vector<FrontierBlock> blocks = OpenFaceBlocks(map);
  // Uniform over a block's 64 usable voxels (8 x 8 in the plane): 1000 draws from the first
  // block alone (every other frontier block blacklisted).
  GoalRequest only_first = At({3.0, 6.0, 1.5});
  for (const FrontierBlock& b : map.FrontierBlocks()) {
    if (b.morton != blocks[0].morton) only_first.blacklisted_blocks.push_back(b.morton);
  }
  std::mt19937_64 rng(7);
  std::map<double, int> by_y;
  const SamplingRegion everywhere{kBounds, -1e9, 1e9};
  for (int n = 0; n < 1000; ++n) {
    const std::vector<Candidate> c = SampleCandidates(map, only_first, everywhere, 20, 1, rng);
    ASSERT_EQ(c.size(), 2u);
    ++by_y[std::round(c[0].position_W.y() * 20) / 20];
  }
  ASSERT_EQ(by_y.size(), 8u);
  for (const auto& [y, count] : by_y) EXPECT_NEAR(count, 125, 40) << y;  // 1000 draws over 8 rows
  // Blacklisted blocks and blocks outside the bounds are not sampled; nor blocks below the threshold.
  GoalRequest request = At({3.0, 6.0, 1.5});
  request.blacklisted_blocks = {blocks[0].morton};
  const SamplingRegion low{Aabb{{0.0, 0.0, 0.0}, {12.8, 12.8, 1.6}}, -1e9, 1e9};
  const std::vector<Candidate> c = SampleCandidates(map, request, low, 100, 1, rng);
  std::set<std::uint64_t> sampled;
  for (const Candidate& k : c) sampled.insert(k.block);
  EXPECT_EQ(sampled.count(blocks[0].morton), 0u);
  for (const Candidate& k : c) EXPECT_LE(k.position_W.z(), 1.6 + 1e-9);
  EXPECT_EQ(SampleCandidates(map, At({3.0, 6.0, 1.5}), everywhere, 20, 1000, rng).size(),
            1u);  // all below the threshold
}

// Entropy by position, with a best yaw pointing along +x.
class FieldUtility final : public Utility {
 public:
  std::function<double(const Eigen::Vector3d&)> field;
  double best_yaw = 0.0;
  int evaluations = 0;
  FieldUtility() : Utility(UtilitySpecs{"bits", true, false}) {}

 private:
  UtilityResult DoEvaluate(const UtilityRequest& request) override {
    ++evaluations;
    return UtilityResult{
        field(request.view_W.position_W), request.optimise_yaw ? best_yaw : request.view_W.yaw_rad, {}};
  }
};

std::vector<Candidate> Line(const std::vector<double>& xs) {
  std::vector<Candidate> c;
  for (const double x : xs) c.push_back(Candidate{{x, 0.0, 1.5}, static_cast<std::uint64_t>(100 + x), false});
  c.push_back(Candidate{{0.0, 0.0, 1.5}, 0, true});
  return c;
}

TEST(SelectByEntropy, PicksTheBestEntropyOverTimeAndPlansOnlyWhatCanStillWin) {
  PointVehicle vehicle;
  FieldUtility utility;
  utility.field = [](const Eigen::Vector3d& p) {
    return p.x() > 0.5 ? 10.0 * std::sqrt(p.x()) : 0.0;
  };  // H grows slower than T
  for (const bool prune : {false, true}) {
    ScriptedPlanner planner;
    planner.via = [](const Eigen::Vector3d& g) {
      return Eigen::Vector3d(g.x() / 2, 1.0, g.z());
    };  // a 1 m detour sideways
    const SelectionInputs inputs{planner, vehicle, utility, 5.0 * M_PI / 180.0};
    const GoalResult r =
        SelectByEntropy(Line({1, 2, 3, 8, 16}), At({0.0, 0.0, 1.5}), inputs, {prune, false}, StopCondition::Never());
    ASSERT_EQ(r.status, GoalResult::Status::kFound) << r.message;
    // u = 10 sqrt(x) / path length, the path 2 sqrt((x/2)^2 + 1) long: x = 1: 4.47, 2: 5.00, 3: 4.80, 8: 3.43.
    EXPECT_EQ(r.goal_W.position_W.x(), 2.0) << prune;
    EXPECT_NEAR(r.utility, 10.0 * std::sqrt(2.0) / (2.0 * std::sqrt(2.0)), 1e-9);
    EXPECT_EQ(r.target_block, 102u);
    ASSERT_EQ(r.candidates.size(), 6u);
    if (prune) {
      // Bounds 10 sqrt(x) / x: x = 1 (10), 2 (7.07), 3 (5.77) are planned; 8 (3.5) and 16 (2.5) cannot beat 5.
      EXPECT_EQ(planner.calls, 3);
      EXPECT_EQ(r.candidates[3].plan_status, PlanResult::Status::kStopped);
      EXPECT_EQ(r.candidates[4].plan_status, PlanResult::Status::kStopped);
    } else {
      EXPECT_EQ(planner.calls, 5);
    }
    // The goal faces the utility's best yaw; the turn in place (yaw 0 -> 0) is no candidate.
    EXPECT_EQ(r.path_W.waypoints_W.back().yaw_rad, 0.0);
    EXPECT_EQ(r.candidates[5].plan_status, PlanResult::Status::kStopped);
  }
}

TEST(SelectByEntropy, PruningNeverChangesTheChoice) {
  PointVehicle vehicle;
  FieldUtility utility;
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> xs, hs;
    for (int k = 0; k < 8; ++k) {
      xs.push_back(1.0 + 10.0 * (rng() % 1000) / 1000.0);
      hs.push_back((rng() % 1000) / 10.0);
    }
    utility.field = [&](const Eigen::Vector3d& p) {
      for (std::size_t k = 0; k < xs.size(); ++k) {
        if (std::abs(p.x() - xs[k]) < 1e-9) return hs[k];
      }
      return 0.0;
    };
    std::vector<Eigen::Vector3d> chosen;
    for (const bool prune : {false, true}) {
      ScriptedPlanner planner;
      planner.via = [&](const Eigen::Vector3d& g) { return Eigen::Vector3d(g.x() / 2, 0.2 * g.x(), g.z()); };
      planner.blocked = [&](const Eigen::Vector3d& g) { return std::fmod(g.x() * 7.0, 1.0) < 0.2; };
      const SelectionInputs inputs{planner, vehicle, utility, 0.1};
      const GoalResult r =
          SelectByEntropy(Line(xs), At({0.0, 0.0, 1.5}), inputs, {prune, false}, StopCondition::Never());
      chosen.push_back(r.status == GoalResult::Status::kFound ? r.goal_W.position_W : Eigen::Vector3d::Constant(-1));
    }
    EXPECT_EQ(chosen[0], chosen[1]) << trial;
  }
}

TEST(SelectByEntropy, TurnsInPlaceMovesUnsafeCandidatesAndSaysWhenNothingIsLeft) {
  PointVehicle vehicle;
  FieldUtility utility;
  utility.field = [](const Eigen::Vector3d& p) {
    return p.x() < 0.5 ? 50.0 : 1.0;
  };  // behind the vehicle: a turn is best
  utility.best_yaw = M_PI;
  ScriptedPlanner planner;
  const SelectionInputs inputs{planner, vehicle, utility, 5.0 * M_PI / 180.0};
  GoalResult r = SelectByEntropy(Line({3}), At({0.0, 0.0, 1.5}), inputs, {true, false}, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound);
  EXPECT_EQ(r.target_block, 0u);  // the current position
  ASSERT_EQ(r.path_W.size(), 2u);
  EXPECT_EQ(r.path_W.waypoints_W.back().position_W, Eigen::Vector3d(0.0, 0.0, 1.5));
  EXPECT_DOUBLE_EQ(r.path_W.waypoints_W.back().yaw_rad, M_PI);
  EXPECT_DOUBLE_EQ(r.utility, 50.0 / M_PI);  // a half turn at 1 rad/s

  // A candidate next to an obstacle: the path ends short of it, and its view is scored there.
  utility.field = [](const Eigen::Vector3d& p) { return p.x() > 0.5 ? p.x() : 0.0; };
  utility.best_yaw = 0.3;
  planner.ends = [](const Eigen::Vector3d& g) { return Eigen::Vector3d(g.x() - 1.0, g.y(), g.z()); };
  r = SelectByEntropy(Line({4}), At({0.0, 0.0, 1.5}), inputs, {true, true}, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound);
  EXPECT_EQ(r.goal_W.position_W.x(), 3.0);
  EXPECT_EQ(r.candidates[0].plan_status, PlanResult::Status::kPartial);
  EXPECT_DOUBLE_EQ(r.candidates[0].gain, 3.0);
  // The goal and the intermediate waypoint face the utility's best yaw.
  EXPECT_EQ(r.goal_W.yaw_rad, 0.3);
  EXPECT_EQ(r.path_W.waypoints_W[1].yaw_rad, 0.3);

  planner.blocked = [](const Eigen::Vector3d&) { return true; };
  r = SelectByEntropy(Line({4}), At({0.0, 0.0, 1.5}), inputs, {true, false}, StopCondition::Never());
  EXPECT_EQ(r.status, GoalResult::Status::kNoReachable);
  EXPECT_EQ(r.candidates[0].plan_status, PlanResult::Status::kNoPath);  // counts against its block
  r = SelectByEntropy(Line({}), At({0.0, 0.0, 1.5}), inputs, {true, false}, StopCondition::Never());
  EXPECT_EQ(r.status, GoalResult::Status::kExhausted);
  // A candidate that sees nothing is not planned, and counts against its block.
  utility.field = [](const Eigen::Vector3d&) { return 0.0; };
  planner.calls = 0;
  r = SelectByEntropy(Line({4}), At({0.0, 0.0, 1.5}), inputs, {true, false}, StopCondition::Never());
  EXPECT_EQ(r.status, GoalResult::Status::kNoReachable);
  EXPECT_EQ(r.candidates[0].plan_status, PlanResult::Status::kStopped);  // not planned
  EXPECT_TRUE(r.candidates[0].CountsAgainstBlock());
  EXPECT_EQ(planner.calls, 0);
}

// An unsafe candidate whose safe end is where the vehicle is: a turn in place, held to the least
// turn (issue 20: with T near 0, such goals were worth ~1e9 and chosen again and again, the
// vehicle hovering in known space).
TEST(SelectByEntropy, APathThatEndsWhereTheVehicleIsMustTurnAsFarAsATurnInPlace) {
  PointVehicle vehicle;
  FieldUtility utility;
  utility.field = [](const Eigen::Vector3d&) { return 5.0; };
  ScriptedPlanner planner;
  planner.ends = [](const Eigen::Vector3d&) { return Eigen::Vector3d(0.0, 0.0, 1.5); };  // the start
  planner.via = planner.ends;
  const SelectionInputs inputs{planner, vehicle, utility, 5.0 * M_PI / 180.0};
  std::vector<Candidate> candidates = Line({2});
  candidates.pop_back();   // no turn-in-place candidate of its own
  utility.best_yaw = 0.0;  // where it looks already
  GoalResult r = SelectByEntropy(candidates, At({0.0, 0.0, 1.5}), inputs, {true, false}, StopCondition::Never());
  EXPECT_EQ(r.status, GoalResult::Status::kNoReachable) << r.message;
  EXPECT_TRUE(r.candidates[0].CountsAgainstBlock());                         // planned, but nothing to see at its end
  EXPECT_NE(r.candidates[0].plan_status, PlanResult::Status::kGoalBlocked);  // the planner's answer stays
  utility.best_yaw = M_PI / 2;
  r = SelectByEntropy(candidates, At({0.0, 0.0, 1.5}), inputs, {true, false}, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound) << r.message;
  EXPECT_DOUBLE_EQ(r.utility, 5.0 / (M_PI / 2));  // a quarter turn at 1 rad/s
}

TEST(SelectByEntropy, AnEntropyFloorLeavesPoorCandidatesUnplannedAndCountedAgainstTheirBlocks) {
  PointVehicle vehicle;
  FieldUtility utility;
  utility.field = [](const Eigen::Vector3d& p) { return p.x() < 0.5 ? 0.0 : p.x() < 3.0 ? 3.0 : 6.0; };
  ScriptedPlanner planner;
  const SelectionInputs inputs{planner, vehicle, utility, 5.0 * M_PI / 180.0};
  SelectOptions options;
  // Without a floor the near candidate wins (3 bits over 2 s against 6 over 6 s).
  GoalResult r = SelectByEntropy(Line({2, 6}), At({0.0, 0.0, 1.5}), inputs, options, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound);
  EXPECT_EQ(r.goal_W.position_W.x(), 2.0);
  // With 4 bits it is not planned and counts against its block; the far one wins.
  options.min_entropy_bits = 4.0;
  planner.calls = 0;
  r = SelectByEntropy(Line({2, 6}), At({0.0, 0.0, 1.5}), inputs, options, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound);
  EXPECT_EQ(r.goal_W.position_W.x(), 6.0);
  EXPECT_EQ(r.candidates[0].plan_status, PlanResult::Status::kStopped);
  EXPECT_TRUE(r.candidates[0].CountsAgainstBlock());
  EXPECT_EQ(planner.calls, 1);
  // Above every candidate's entropy nothing is planned.
  options.min_entropy_bits = 7.0;
  planner.calls = 0;
  r = SelectByEntropy(Line({2, 6}), At({0.0, 0.0, 1.5}), inputs, options, StopCondition::Never());
  EXPECT_EQ(r.status, GoalResult::Status::kNoReachable);
  EXPECT_TRUE(r.candidates[1].CountsAgainstBlock());
  EXPECT_EQ(planner.calls, 0);
}

TEST(BestYawRate, TradesEntropyAgainstTheTimeToTurn) {
  const VehicleSpecs v{1.0, 0.5, 0.5, 0.2};  // 1 m/s, 0.5 rad/s
  const std::vector<YawValue> views{{0.0, 4.0}, {M_PI / 2, 6.0}, {M_PI, 9.0}};
  // 2 m: T = 2, pi, 2 pi s; H / T = 2, 1.91, 1.43.
  YawRate r = BestYawRate(views, 0.0, 2.0, v);
  EXPECT_EQ(r.yaw_rad, 0.0);
  EXPECT_DOUBLE_EQ(r.utility, 2.0);
  // 8 m: every turn fits in the flight; the most entropy wins.
  r = BestYawRate(views, 0.0, 8.0, v);
  EXPECT_EQ(r.yaw_rad, M_PI);
  EXPECT_DOUBLE_EQ(r.time_s, 8.0);
  EXPECT_DOUBLE_EQ(r.entropy, 9.0);
  // In place, turns below the floor are left out; with all of them out, nothing is allowed.
  r = BestYawRate(views, 0.0, 0.0, v, 0.1);
  EXPECT_EQ(r.yaw_rad, M_PI / 2);
  EXPECT_DOUBLE_EQ(r.utility, 6.0 / M_PI);
  EXPECT_EQ(BestYawRate(views, 0.0, 0.0, v, 4.0).utility, 0.0);
}

// Entropy by yaw, the same everywhere: a little straight ahead (yaw 0), much behind (yaw pi).
class BehindUtility final : public Utility {
 public:
  BehindUtility() : Utility(UtilitySpecs{"bits", true, false}) {}

 private:
  UtilityResult DoEvaluate(const UtilityRequest&) override {
    return UtilityResult{12.0, M_PI, {{0.0, 5.0}, {M_PI / 2, 1.0}, {M_PI, 12.0}}};
  }
};

TEST(SelectByEntropy, TradesTheGoalsYawForTimeOrKeepsThePapersBestYaw) {
  PointVehicle vehicle;  // 1 m/s, 1 rad/s
  BehindUtility utility;
  ScriptedPlanner planner;
  const SelectionInputs inputs{planner, vehicle, utility, 5.0 * M_PI / 180.0};
  // A candidate 1 m ahead: facing on, 5 / 1 s; turning round, 12 / pi s (also the turn in place).
  GoalResult r = SelectByEntropy(Line({1}), At({0.0, 0.0, 1.5}), inputs, {true, false, true}, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound);
  EXPECT_EQ(r.target_block, 101u);
  EXPECT_EQ(r.goal_W.yaw_rad, 0.0);
  EXPECT_DOUBLE_EQ(r.utility, 5.0);
  // The paper's: the best yaw, whatever the turn costs; the turn in place then ties and loses to the first.
  r = SelectByEntropy(Line({1}), At({0.0, 0.0, 1.5}), inputs, {true, false, false}, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound);
  EXPECT_EQ(r.target_block, 101u);
  EXPECT_EQ(r.goal_W.yaw_rad, M_PI);
  EXPECT_DOUBLE_EQ(r.utility, 12.0 / M_PI);
  // Far away (8 m) the turn costs nothing: both face behind (and turn in place instead).
  for (const bool trade : {false, true}) {
    r = SelectByEntropy(Line({8}), At({0.0, 0.0, 1.5}), inputs, {false, false, trade}, StopCondition::Never());
    EXPECT_EQ(r.candidates[0].pose_W.yaw_rad, M_PI) << trade;
    EXPECT_DOUBLE_EQ(r.candidates[0].utility, 12.0 / 8.0) << trade;
    EXPECT_EQ(r.target_block, 0u) << trade;
  }
}

// Best yaw by position, the nearest yaw to it that the request's turn allows.
class TurnLimitedUtility final : public Utility {
 public:
  std::function<double(const Eigen::Vector3d&)> best_yaw;
  TurnLimitedUtility() : Utility(UtilitySpecs{"bits", true, false}) {}

 private:
  UtilityResult DoEvaluate(const UtilityRequest& request) override {
    const double from = request.view_W.yaw_rad;
    const double turn =
        std::clamp(WrapAngle(best_yaw(request.view_W.position_W) - from), -request.max_turn_rad, request.max_turn_rad);
    return UtilityResult{request.view_W.position_W.x(), WrapAngle(from + turn), {}};
  }
};

TEST(SelectByEntropy, PathYawsNeverSlowASegment) {
  PointVehicle vehicle;  // 1 m/s, 1 rad/s
  TurnLimitedUtility utility;
  // Halfway the best view is to the right (-1 rad), at the goal to the left (1.8 rad).
  utility.best_yaw = [](const Eigen::Vector3d& p) { return p.x() < 1.5 ? -1.0 : 1.8; };
  ScriptedPlanner planner;
  planner.via = [](const Eigen::Vector3d& g) { return Eigen::Vector3d(g.x() / 2, 0.0, g.z()); };
  const SelectionInputs inputs{planner, vehicle, utility, 5.0 * M_PI / 180.0};
  const GoalResult r = SelectByEntropy(Line({2}), At({0.0, 0.0, 1.5}), inputs, {true, true}, StopCondition::Never());
  ASSERT_EQ(r.status, GoalResult::Status::kFound);
  const std::vector<Pose>& w = r.path_W.waypoints_W;
  ASSERT_EQ(w.size(), 3u);
  EXPECT_DOUBLE_EQ(w[2].yaw_rad, 1.8);
  // Within 1 rad of the start's yaw 0 and of the goal's 1.8: [0.8, 1], nearest to -1.
  EXPECT_NEAR(w[1].yaw_rad, 0.8, 1e-12);
  for (std::size_t i = 0; i + 1 < w.size(); ++i) {
    EXPECT_NEAR(vehicle.SegmentTimeS(w[i], w[i + 1]), (w[i + 1].position_W - w[i].position_W).norm(), 1e-12) << i;
  }
}

}  // namespace
}  // namespace mavex::frontier_entropy
