// The mission's parts alone: the judge's clearance, the frontier ledger, the run files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <algorithm>
#include <csignal>
#include <fstream>
#include <sstream>

#include "grid_map.h"
#include "mavex/sim/mission/frontier_ledger.h"
#include "mavex/sim/mission/judge.h"
#include "mavex/sim/mission/run_files.h"
#include "wall_world.h"

namespace mavex::sim {
namespace {

using test_worlds::Wall;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string Slurp(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ClearanceJudge, CountsEachEntryIntoTheBodyRadiusOnce) {
  const MeshWorld world = Wall();
  ClearanceJudge judge(world, 0.2);
  judge.Point(Eigen::Vector3d(0.0, 0.0, 0.0), 0.0);
  EXPECT_NEAR(judge.min_clearance_m(), 2.0, 1e-6);
  // Towards the wall to 0.1 m of it, along it, back, and in again: two entries.
  judge.Segment({0.0, 0.0, 0.0}, {1.9, 0.0, 0.0}, 0.0, 1.9);
  judge.Segment({1.9, 0.0, 0.0}, {1.9, 1.0, 0.0}, 1.9, 2.9);
  judge.Segment({1.9, 1.0, 0.0}, {1.0, 1.0, 0.0}, 2.9, 3.8);
  judge.Segment({1.0, 1.0, 0.0}, {1.85, 1.0, 0.0}, 3.8, 4.65);
  ASSERT_EQ(judge.events().size(), 2u);
  // The first sample inside 0.2 m: 2 cm steps from x = 0 reach x = 1.82 at t = 1.82 s.
  EXPECT_NEAR(judge.events()[0]["t_s"].get<double>(), 1.82, 0.011);
  EXPECT_LT(judge.events()[0]["clearance_m"].get<double>(), 0.2);
  EXPECT_NEAR(judge.min_clearance_m(), 0.1, 1e-6);
}

TEST(ClearanceJudge, SamplesLongSegmentsAtMostTwoCentimetresApart) {
  const MeshWorld world = Wall();
  ClearanceJudge judge(world, 0.2);
  // A straight pass through the wall: its ends are clear, the middle is inside.
  judge.Segment({1.5, 0.0, 0.0}, {2.7, 0.0, 0.0}, 0.0, 1.0);
  EXPECT_EQ(judge.events().size(), 1u);
  EXPECT_LT(judge.min_clearance_m(), 0.02);
}

// A 2 x 2 x 2 m grid: unknown but for a known free slab, so the slab's face is a frontier.
std::unique_ptr<testing::GridMap> Slab() {
  auto map = std::make_unique<testing::GridMap>(testing::Box(0, 0, 0, 2, 2, 2), 0.1);
  map->Fill(testing::Box(0, 0, 0, 2, 2, 0.95), VoxelState::kFree);
  return map;
}

GoalResult FoundFor(std::uint64_t block) {
  GoalResult goal;
  goal.status = GoalResult::Status::kFound;
  goal.target_block = block;
  return goal;
}

TEST(FrontierLedger, BlacklistsABlockAfterItsFailuresSorted) {
  FrontierLedger ledger(2);
  ledger.Fail(9);
  ledger.Fail(3, 2);
  ledger.Fail(0, 5);  // no block
  EXPECT_EQ(ledger.blacklist(), (std::vector<std::uint64_t>{3}));
  ledger.Fail(9);
  ledger.Fail(9);
  EXPECT_EQ(ledger.blacklist(), (std::vector<std::uint64_t>{3, 9}));
}

TEST(FrontierLedger, CountsTheCandidatesTheSelectorSaysCountAgainstTheirBlock) {
  FrontierLedger ledger(1);
  GoalResult goal;
  GoalCandidate no_path, stopped, low_gain, blocked_but_excused;
  no_path.block = 1;
  no_path.plan_status = PlanResult::Status::kNoPath;
  stopped.block = 2;
  stopped.plan_status = PlanResult::Status::kStopped;
  low_gain.block = 3;
  low_gain.plan_status = PlanResult::Status::kFound;
  low_gain.counts_against_block = true;
  blocked_but_excused.block = 4;
  blocked_but_excused.plan_status = PlanResult::Status::kGoalBlocked;
  blocked_but_excused.counts_against_block = false;
  goal.candidates = {no_path, stopped, low_gain, blocked_but_excused};
  ledger.Judge(goal);
  EXPECT_EQ(ledger.blacklist(), (std::vector<std::uint64_t>{1, 3}));
}

TEST(FrontierLedger, AVisitThatClearsNothingCountsAndOneFromWhereTheVehicleStoodBlacklists) {
  auto map = Slab();
  ASSERT_FALSE(map->FrontierBlocks().empty());
  const std::uint64_t block = map->FrontierBlocks().front().morton;
  const Pose here(Eigen::Vector3d(1.0, 1.0, 0.5), 0.0);
  const Pose there(Eigen::Vector3d(0.5, 0.5, 0.5), 1.0);

  FrontierLedger moved(3);
  moved.EndVisit(*map, moved.StartVisit(*map, FoundFor(block), here), there);
  EXPECT_TRUE(moved.blacklist().empty());  // one failure of three
  moved.Fail(block, 2);
  EXPECT_EQ(moved.blacklist(), (std::vector<std::uint64_t>{block}));

  FrontierLedger stayed(3);
  stayed.EndVisit(*map, stayed.StartVisit(*map, FoundFor(block), here), here);
  EXPECT_EQ(stayed.blacklist(), (std::vector<std::uint64_t>{block}));
}

TEST(FrontierLedger, AVisitThatClearedFrontierOrEmptiedTheBlockCountsNothing) {
  auto map = Slab();
  const std::uint64_t block = map->FrontierBlocks().front().morton;
  const Pose here(Eigen::Vector3d(1.0, 1.0, 0.5), 0.0);
  FrontierLedger ledger(1);
  const FrontierLedger::Visit visit = ledger.StartVisit(*map, FoundFor(block), here);
  ASSERT_FALSE(visit.frontier_before.empty());
  map->Fill(testing::Box(0, 0, 0, 2, 2, 2), VoxelState::kFree);  // the block is gone
  ledger.EndVisit(*map, visit, here);
  EXPECT_TRUE(ledger.blacklist().empty());
  ledger.EndVisit(*map, ledger.StartVisit(*map, FoundFor(0), here), here);  // no target block
  EXPECT_TRUE(ledger.blacklist().empty());
}

TEST(FrontierLedger, APathStalledAsGivenTwiceInARowForOneBlockCounts) {
  FrontierLedger ledger(1);
  ledger.Stalled(7, ledger.TakeStalled());  // once: nothing
  EXPECT_TRUE(ledger.blacklist().empty());
  ledger.Stalled(8, ledger.TakeStalled());  // another block: nothing
  EXPECT_TRUE(ledger.blacklist().empty());
  ledger.TakeStalled();  // a flight that was not stalled in between
  ledger.Stalled(8, ledger.TakeStalled());
  EXPECT_TRUE(ledger.blacklist().empty());
  ledger.Stalled(8, ledger.TakeStalled());  // twice in a row
  EXPECT_EQ(ledger.blacklist(), (std::vector<std::uint64_t>{8}));
}

TEST(SortedFrontierVoxels, IsEmptyForABlockThatIsNoFrontierBlock) {
  auto map = Slab();
  const FrontierBlock& block = map->FrontierBlocks().front();
  const std::vector<Eigen::Vector3d> voxels = SortedFrontierVoxels(*map, block.morton);
  EXPECT_EQ(static_cast<int>(voxels.size()), block.frontier_voxels);
  EXPECT_TRUE(std::is_sorted(voxels.begin(), voxels.end(), [](const auto& a, const auto& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  }));
  EXPECT_TRUE(SortedFrontierVoxels(*map, block.morton + 12345).empty());
}

class RunFilesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("mavex_run_files_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RunFilesTest, WritesHeadersAndRowsAndRemovesAStaleSummary) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "summary.json") << "{}";
  {
    RunFiles files(dir_, false);
    EXPECT_FALSE(fs::exists(dir_ / "summary.json"));
    files.Frame(FrameRow{0.2, 1.5, 0.25, 0.125, 0.3, 0.5, std::nullopt}, Pose(Eigen::Vector3d(1, 2, 3), M_PI / 2));
    GoalResult goal = FoundFor(5);
    goal.goal_W = Pose(Eigen::Vector3d(4, 5, 6), 0.5);
    goal.utility = 2.5;
    goal.path_W.waypoints_W = {Pose(Eigen::Vector3d(1, 2, 3), 0.0), goal.goal_W};
    GoalCandidate c;
    c.plan_status = PlanResult::Status::kFound;
    goal.candidates = {c, c};
    files.Iteration(1, 0.2, 12.5, 3.0, goal);
    GoalResult none;
    none.status = GoalResult::Status::kNoReachable;
    files.Iteration(2, 0.4, 1.0, 0.0, none);
    files.WriteText("summary.json", "{\"x\": 1}\n");
  }
  EXPECT_EQ(Slurp(dir_ / "timeseries.csv"),
            "t_s,explored_volume_m3,explored_fraction,coverage_fraction,path_length_m,coverage_observable_fraction,map_"
            "faces_observed\n"
            "0.2,1.5,0.25,0.125,0.3,0.5,nan\n");
  EXPECT_EQ(Slurp(dir_ / "trajectory.tum"), "# t x y z qx qy qz qw\n0.2 1 2 3 0 0 0.7071067812 0.7071067812\n");
  const std::string iterations = Slurp(dir_ / "iterations.csv");
  EXPECT_NE(iterations.find("\n1,0.2,12.5,2,4,5,6,0.5,2.5,5.196152423,found,found found,3\n"), std::string::npos)
      << iterations;
  EXPECT_NE(iterations.find("\n2,0.4,1,0,,,,,,,no_reachable,,0\n"), std::string::npos) << iterations;
  EXPECT_EQ(Slurp(dir_ / "summary.json"), "{\"x\": 1}\n");
}

TEST_F(RunFilesTest, RecordsTheRowsAndBytesEachFileHolds) {
  RunFiles files(dir_, false);
  for (int i = 0; i < 3; ++i) files.Frame(FrameRow{0.1 * i, 1.0, 0.5, 0.25, 0.0, 0.5, 7}, Pose());
  files.Close();
  const nlohmann::ordered_json record = files.Record();
  EXPECT_EQ(record["timeseries.csv"]["rows"], 3);
  EXPECT_EQ(record["trajectory.tum"]["rows"], 3);
  EXPECT_EQ(record["iterations.csv"]["rows"], 0);
  for (const char* name : {"timeseries.csv", "trajectory.tum", "iterations.csv"})
    EXPECT_EQ(record[name]["bytes"].get<std::int64_t>(), static_cast<std::int64_t>(fs::file_size(dir_ / name))) << name;
}

// A full disk: every write to /dev/full fails with ENOSPC once the stream flushes.
TEST_F(RunFilesTest, AFullDiskThrowsNamingTheFile) {
  fs::create_directories(dir_);
  fs::create_symlink("/dev/full", dir_ / "trajectory.tum");
  try {
    RunFiles files(dir_, false);
    FAIL() << "the header's write to a full disk passed";
  } catch (const RuntimeError& e) {
    EXPECT_THAT(e.what(), HasSubstr((dir_ / "trajectory.tum").string() + ": cannot write (No space left on device)"));
  }
}

// The disk fills mid-run (a file size limit: writes past it fail with EFBIG): the rows end at the
// last whole one the record vouches for, and closing does not throw again.
TEST_F(RunFilesTest, ADiskThatFillsMidRunEndsTheRecordAtTheLastWholeRow) {
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit old_limit{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  std::string message;
  nlohmann::ordered_json record;
  {
    RunFiles files(dir_, false);
    rlimit small = old_limit;
    small.rlim_cur = 3000;
    ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
    try {
      for (int i = 0; i < 1000; ++i) files.Frame(FrameRow{0.1 * i, 1.0, 0.5, 0.25, 0.0, 0.5, 7}, Pose());
    } catch (const RuntimeError& e) {
      message = e.what();
    }
    ::setrlimit(RLIMIT_FSIZE, &old_limit);
    EXPECT_NO_THROW(files.Close());
    record = files.Record();
  }
  std::signal(SIGXFSZ, old_handler);
  EXPECT_THAT(message, HasSubstr("timeseries.csv: cannot write (File too large)"));
  const std::int64_t rows = record["timeseries.csv"]["rows"], bytes = record["timeseries.csv"]["bytes"];
  EXPECT_GT(rows, 10);
  EXPECT_LT(rows, 1000);
  const std::string text = Slurp(dir_ / "timeseries.csv");
  ASSERT_GE(static_cast<std::int64_t>(text.size()), bytes);
  const std::string vouched = text.substr(0, static_cast<std::size_t>(bytes));
  EXPECT_EQ(vouched.back(), '\n');
  EXPECT_EQ(std::count(vouched.begin(), vouched.end(), '\n'), rows + 1);
}

TEST_F(RunFilesTest, SaysWhenItCannotCreateTheDirectory) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "file") << "x";
  EXPECT_THROW(RunFiles(dir_ / "file" / "run", false), RuntimeError);
}

TEST(Stats, GivesMeanMedianNearestRankP95AndMax) {
  std::vector<double> values;
  for (int i = 20; i >= 1; --i) values.push_back(i);
  const nlohmann::ordered_json s = Stats(values);
  EXPECT_DOUBLE_EQ(s["mean"].get<double>(), 10.5);
  EXPECT_DOUBLE_EQ(s["median"].get<double>(), 10.5);
  EXPECT_DOUBLE_EQ(s["p95"].get<double>(), 19.0);
  EXPECT_DOUBLE_EQ(s["max"].get<double>(), 20.0);
  EXPECT_TRUE(Stats({})["median"].is_null());
  EXPECT_DOUBLE_EQ(Stats({3.0})["p95"].get<double>(), 3.0);
}

}  // namespace
}  // namespace mavex::sim
