#include "mavex/viewer/replay_page.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "grid_map.h"
#include "mavex/core/errors.h"
#include "mavex/sim/replay.h"

namespace mavex::viewer {
namespace {

namespace fs = std::filesystem;
const Aabb kBounds{{0.0, 0.0, 0.0}, {6.0, 4.0, 3.0}};

// A run directory of three frames whose replay saw a wall appear and part of it go.
fs::path SmallRun(const std::string& name, std::int64_t* occupied_at_end) {
  const fs::path dir = fs::temp_directory_path() / "mavex_view_test" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  testing::GridMap map(kBounds, 0.1);
  SensorSpecs camera;
  camera.intrinsics = CameraIntrinsics::FromHorizontalFov(64, 48, M_PI / 2);
  camera.hfov_rad = M_PI / 2;
  camera.vfov_rad = 1.0;
  camera.max_range_m = 2.0;
  sim::ReplayRecorder recorder(dir, map, camera, kBounds, sim::ReplayOptions{0.0});
  std::ofstream trajectory(dir / "trajectory.tum"), series(dir / "timeseries.csv");
  trajectory << "# t x y z qx qy qz qw\n";
  series << "t_s,explored_volume_m3,explored_fraction,coverage_fraction,path_length_m\n";
  for (int frame = 0; frame < 3; ++frame) {
    if (frame == 0) map.Fill(Aabb{{2.5, 1.0, 1.0}, {2.7, 3.0, 2.0}}, VoxelState::kOccupied);
    if (frame == 2) map.Fill(Aabb{{2.5, 1.0, 1.0}, {2.56, 3.0, 2.0}}, VoxelState::kFree);
    DepthFrame f;
    f.time_s = 0.1 * frame;
    f.intrinsics = camera.intrinsics;
    f.max_range_m = camera.max_range_m;
    f.X_WS.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    f.X_WS.translation() = Eigen::Vector3d(1.0, 2.0, 1.5);
    recorder.Frame(map, f, frame);
    trajectory << f.time_s << " 1 2 1.5 0 0 0 1\n";
    series << f.time_s << ",0," << 0.1 * frame << ",0,0\n";
    if (frame == 1) {
      GoalResult goal;
      goal.status = GoalResult::Status::kFound;
      goal.goal_W = Pose(Eigen::Vector3d(2.0, 2.0, 1.5), 0.0);
      goal.candidates.resize(3);
      recorder.Iteration(1, f.time_s, frame, goal, map);
    }
  }
  recorder.Finish(map);
  std::vector<VoxelState> states(static_cast<std::size_t>(recorder.grid().size()));
  map.StatesInBox(recorder.grid().first_voxel, recorder.grid().dims, states.data());
  *occupied_at_end = std::count(states.begin(), states.end(), VoxelState::kOccupied);
  std::ofstream(dir / "config.yaml") << "# a config with a script end tag in it: </script>\nseed: 1\n";
  return dir;
}

nlohmann::json PageData(const std::string& page) {
  const std::string open = "<script id=\"mavex-data\" type=\"application/json\">";
  const std::size_t begin = page.find(open) + open.size();
  return nlohmann::json::parse(page.substr(begin, page.find("</script>", begin) - begin));
}

TEST(ReplayPage, HoldsTheRunAndNeedsNoNetwork) {
  std::int64_t occupied = 0;
  const fs::path dir = SmallRun("one", &occupied);
  PageOptions options;
  options.world_mesh = false;
  std::vector<PageStats> stats;
  const std::string page = ReplayPage({dir}, options, &stats);
  ASSERT_EQ(stats.size(), 1u);
  EXPECT_EQ(stats[0].frames, 3);
  EXPECT_EQ(stats[0].iterations, 1);
  EXPECT_GT(occupied, 0);
  EXPECT_EQ(stats[0].occupied_final, occupied);
  EXPECT_GT(stats[0].occupied_ever, stats[0].occupied_final);  // the freed layer
  EXPECT_EQ(page.find("/*MAVEX_"), std::string::npos);         // every slot filled
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_NE(page.find("REVISION=\"111\""), std::string::npos);  // three.js inlined
  const nlohmann::json data = PageData(page);                   // the config's "</script>" did not end the data early
  ASSERT_EQ(data["runs"].size(), 1u);
  const nlohmann::json& run = data["runs"][0];
  EXPECT_EQ(run["occupied"]["count"], stats[0].occupied_ever);
  EXPECT_EQ(run["iterations"][0]["candidates"].size(), 3u);
  EXPECT_NE(run["config_yaml"].get<std::string>().find("</script>"), std::string::npos);
  EXPECT_TRUE(run["summary"].is_null());  // no summary.json: a run cut short still shows
}

TEST(ReplayPage, PutsRunsSideBySide) {
  std::int64_t occupied = 0;
  const fs::path a = SmallRun("a", &occupied), b = SmallRun("b", &occupied);
  PageOptions options;
  options.world_mesh = false;
  EXPECT_EQ(PageData(ReplayPage({a, b}, options))["runs"].size(), 2u);
}

TEST(ReplayPage, ARunWithoutAReplayIsAnErrorNamingIt) {
  const fs::path dir = fs::temp_directory_path() / "mavex_view_test" / "no_replay";
  fs::remove_all(dir);
  fs::create_directories(dir);
  try {
    ReplayPage({dir}, PageOptions{});
    FAIL() << "no error";
  } catch (const RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.string() + ": no replay/"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("output.recording"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mavex::viewer
