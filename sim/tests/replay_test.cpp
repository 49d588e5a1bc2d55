#include "mavex/sim/replay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "grid_map.h"
#include "mavex/core/errors.h"

namespace mavex::sim {
namespace {

namespace fs = std::filesystem;
const Aabb kBounds{{0.0, 0.0, 0.0}, {6.0, 4.0, 3.0}};

fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "mavex_replay_test" / name;
  fs::remove_all(dir);
  return dir;
}

SensorSpecs Camera() {
  SensorSpecs s;
  s.intrinsics = CameraIntrinsics::FromHorizontalFov(64, 48, M_PI / 2);
  s.hfov_rad = M_PI / 2;
  s.vfov_rad = 2.0 * std::atan(24.0 / s.intrinsics.fy_px);
  s.max_range_m = 2.0;
  s.rate_hz = 10.0;
  return s;
}

// A frame at `t` from (x, 2, 1.5) looking along +x (camera z forward, x right, y down).
DepthFrame FrameAt(double x, double t) {
  DepthFrame f;
  f.time_s = t;
  f.intrinsics = Camera().intrinsics;
  f.max_range_m = Camera().max_range_m;
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  f.X_WS.linear() = R;
  f.X_WS.translation() = Eigen::Vector3d(x, 2.0, 1.5);
  return f;
}

std::vector<VoxelState> Replayed(const std::vector<VoxelChange>& changes, const ReplayGrid& grid,
                                 std::uint32_t up_to_frame) {
  std::vector<VoxelState> states(static_cast<std::size_t>(grid.size()), VoxelState::kUnknown);
  for (const VoxelChange& c : changes) {
    if (c.frame <= up_to_frame) states[static_cast<std::size_t>(c.voxel)] = c.state;
  }
  return states;
}

std::vector<VoxelState> MapStates(const Map& map, const ReplayGrid& grid) {
  std::vector<VoxelState> states(static_cast<std::size_t>(grid.size()));
  map.StatesInBox(grid.first_voxel, grid.dims, states.data());
  return states;
}

TEST(ReplayGrid, HoldsTheBoundsGrownByTheMarginInWholeVoxels) {
  const ReplayGrid grid = ReplayGrid::Around(Aabb{{-1.05, 0.0, 0.0}, {1.0, 0.5, 0.3}}, 0.2, 0.1);
  EXPECT_EQ(grid.first_voxel, Eigen::Vector3i(-13, -2, -2));
  EXPECT_EQ(grid.dims, Eigen::Vector3i(25, 9, 7));
  for (const std::int64_t i : {std::int64_t{0}, std::int64_t{1234}, grid.size() - 1})
    EXPECT_EQ(grid.Linear(grid.Voxel(i)), i);
}

TEST(ReplayRecorder, RecordsWhatFramesChangeAtItsPeriodAndEndsEqualToTheMap) {
  const fs::path dir = Fresh("changes");
  testing::GridMap map(kBounds, 0.1);
  ReplayRecorder recorder(dir, map, Camera(), kBounds, ReplayOptions{0.5});
  map.Fill(Aabb{{1.0, 1.0, 1.0}, {2.5, 3.0, 2.0}}, VoxelState::kFree);
  map.Fill(Aabb{{2.5, 1.0, 1.0}, {2.6, 3.0, 2.0}}, VoxelState::kOccupied);
  recorder.Frame(map, FrameAt(1.0, 0.0), 0);  // scanned: the first frame
  map.Fill(Aabb{{2.6, 1.0, 1.0}, {2.7, 3.0, 2.0}}, VoxelState::kOccupied);
  recorder.Frame(map, FrameAt(1.0, 0.1), 1);                             // within the period: not yet
  map.Fill(Aabb{{2.5, 1.0, 1.0}, {2.56, 3.0, 2.0}}, VoxelState::kFree);  // a wall voxel freed
  recorder.Frame(map, FrameAt(1.0, 0.5), 5);                             // scanned
  map.Fill(Aabb{{2.8, 1.0, 1.0}, {2.9, 3.0, 2.0}}, VoxelState::kOccupied);
  recorder.Frame(map, FrameAt(1.0, 0.6), 6);
  recorder.Finish(map);

  ReplayGrid grid;
  const std::vector<VoxelChange> changes = ReadMapChanges(dir / "replay" / "map_changes.bin", grid);
  EXPECT_EQ(grid.first_voxel, recorder.grid().first_voxel);
  EXPECT_EQ(grid.dims, recorder.grid().dims);
  ASSERT_FALSE(changes.empty());
  std::set<std::uint32_t> frames;
  for (const VoxelChange& c : changes) frames.insert(c.frame);
  EXPECT_EQ(frames, (std::set<std::uint32_t>{0, 5, 6}));
  EXPECT_EQ(Replayed(changes, grid, 6), MapStates(map, grid));
  // At frame 0 the replay holds the map as it was then: the second layer of the wall not yet.
  const std::vector<VoxelState> at0 = Replayed(changes, grid, 0);
  EXPECT_EQ(at0[grid.Linear(Eigen::Vector3i(25, 20, 15))], VoxelState::kOccupied);
  EXPECT_EQ(at0[grid.Linear(Eigen::Vector3i(26, 20, 15))], VoxelState::kUnknown);
  EXPECT_EQ(Replayed(changes, grid, 5)[grid.Linear(Eigen::Vector3i(25, 20, 15))], VoxelState::kFree);

  const nlohmann::json meta = nlohmann::json::parse(std::ifstream(dir / "replay" / "meta.json"));
  EXPECT_EQ(meta["format"], "mavex-replay 1");
  EXPECT_EQ(meta["sensor"]["width_px"], 64);
}

TEST(ReplayRecorder, SeesChangesBehindTheCameraOnlyWhereTouched) {
  const fs::path dir = Fresh("touch");
  testing::GridMap map(kBounds, 0.1);
  ReplayRecorder recorder(dir, map, Camera(), kBounds, ReplayOptions{0.0});
  map.Fill(Aabb{{0.1, 0.1, 0.1}, {0.3, 0.3, 0.3}}, VoxelState::kFree);  // behind the camera at x = 4
  recorder.Frame(map, FrameAt(4.0, 0.0), 0);
  ReplayGrid grid;
  EXPECT_TRUE(ReadMapChanges(dir / "replay" / "map_changes.bin", grid).empty());
  recorder.Touch(Aabb{{0.0, 0.0, 0.0}, {0.5, 0.5, 0.5}});
  recorder.Frame(map, FrameAt(4.0, 0.1), 1);
  const std::vector<VoxelChange> changes = ReadMapChanges(dir / "replay" / "map_changes.bin", grid);
  EXPECT_EQ(Replayed(changes, grid, 1), MapStates(map, grid));
}

TEST(ReplayRecorder, WritesAnIterationPerLine) {
  const fs::path dir = Fresh("iterations");
  testing::GridMap map(kBounds, 0.1);
  ReplayRecorder recorder(dir, map, Camera(), kBounds, ReplayOptions{});
  GoalResult goal;
  goal.status = GoalResult::Status::kFound;
  goal.goal_W = Pose(Eigen::Vector3d(1.0, 2.0, 1.5), 0.5);
  goal.path_W.waypoints_W = {Pose(Eigen::Vector3d(0.5, 2.0, 1.5), 0.0), goal.goal_W};
  GoalCandidate c;
  c.pose_W = goal.goal_W;
  c.utility = 3.0;
  c.plan_status = PlanResult::Status::kFound;
  goal.candidates = {c, c};
  recorder.Iteration(1, 2.5, 24, goal, map);
  goal.status = GoalResult::Status::kExhausted;
  goal.candidates.clear();
  recorder.Iteration(2, 3.0, 29, goal, map);
  std::ifstream in(dir / "replay" / "iterations.jsonl");
  std::string first, second;
  std::getline(in, first);
  std::getline(in, second);
  const nlohmann::json a = nlohmann::json::parse(first), b = nlohmann::json::parse(second);
  EXPECT_EQ(a["iteration"], 1);
  EXPECT_EQ(a["frame"], 24);
  EXPECT_EQ(a["candidates"].size(), 2u);
  EXPECT_EQ(a["candidates"][0]["status"], "found");
  EXPECT_EQ(a["path"].size(), 2u);
  EXPECT_EQ(b["status"], "exhausted");
  EXPECT_TRUE(b["goal"].is_null());
  EXPECT_TRUE(b["path"].empty());
}

TEST(ReadMapChanges, NamesTheFileOfAMissingForeignOrTruncatedReplay) {
  const fs::path dir = Fresh("bad");
  ReplayGrid grid;
  EXPECT_THROW(
      {
        try {
          ReadMapChanges(dir / "none.bin", grid);
        } catch (const RuntimeError& e) {
          EXPECT_NE(std::string(e.what()).find("none.bin: cannot read"), std::string::npos);
          throw;
        }
      },
      RuntimeError);
  fs::create_directories(dir);
  std::ofstream(dir / "foreign.bin") << "not a replay at all, but long enough for a header";
  EXPECT_THROW(ReadMapChanges(dir / "foreign.bin", grid), RuntimeError);
  {
    testing::GridMap map(kBounds, 0.1);
    ReplayRecorder recorder(dir, map, Camera(), kBounds, ReplayOptions{0.0});
    map.Fill(Aabb{{1.0, 1.0, 1.0}, {2.5, 3.0, 2.0}}, VoxelState::kFree);
    recorder.Frame(map, FrameAt(1.0, 0.0), 0);
  }
  const fs::path file = dir / "replay" / "map_changes.bin";
  EXPECT_FALSE(ReadMapChanges(file, grid).empty());
  fs::resize_file(file, fs::file_size(file) - 3);
  try {
    ReadMapChanges(file, grid);
    FAIL() << "a truncated file was read";
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mavex::sim
