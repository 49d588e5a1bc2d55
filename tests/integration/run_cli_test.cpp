// `mavex run` as a user meets it: closed-loop runs of the small worlds, their run directories,
// and how a run ends (DESIGN §4, §5).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace {

using ::testing::HasSubstr;
using namespace mavex_test;

// nbvp's tree is its planner (GoalSelectorSpecs::uses_path_planner false): its configs may leave
// out path_planner; a selector that plans paths may not.
TEST(CliRun, ASelectorThatPlansNoPathsNeedsNoPathPlannerBlock) {
  const fs::path config = Write(
      "no_planner.yaml", "world: {file: " MAVEX_SOURCE_DIR
                         "/tests/data/worlds/two_rooms.yaml}\n"
                         "map: {type: octree, resolution_m: 0.2}\n"
                         "sensor: {type: depth_camera, width_px: 64, height_px: 48, range_m: 5.0, rate_hz: 5.0}\n"
                         "vehicle: {type: multirotor, max_speed_mps: 1.0, safety_radius_m: 0.35, body_radius_m: 0.2}\n"
                         "goal_selector: {type: nbvp}\n"
                         "mission: {start: [-1.5, 0.0, 1.2, 0.0], max_time_s: 20.0, sampling_z_m: [0.8, 1.6]}\n");
  const fs::path dir = FreshDir("no_planner");
  const Outcome o = Mavex("run " + config.string() + " --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("two_rooms with nbvp + none on octree"));
  EXPECT_EQ(ReadJson(dir / "summary.json")["path_planner"], "none");
  EXPECT_GT(ReadJson(dir / "summary.json")["planning_iterations"].get<int>(), 0);
  const Outcome nf =
      Mavex("run " + config.string() + " --out " + dir.string() + " --set goal_selector.type=nearest_frontier");
  EXPECT_EQ(nf.code, 2);
  EXPECT_THAT(nf.output, HasSubstr("a run needs the blocks path_planner"));
}

// `mavex bench run`: the run as `mavex run` makes it, then the stages of its frame loop, which
// add up to the loop's wall time; both renderers fly the small world the same way.
TEST(CliRun, BenchRunSplitsTheWallTimeIntoStages) {
  const fs::path dir = FreshDir("bench_run");
  const Outcome o = Mavex("bench run " + kSmallRun + " --json --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const nlohmann::json b = nlohmann::json::parse(o.output.substr(o.output.find('{')));
  const nlohmann::json s = ReadJson(dir / "summary.json");
  EXPECT_EQ(b["frames"], s["frames"]);
  double total_ms = 0.0;
  for (const char* stage : {"render", "integrate", "judge", "plan", "record", "other"}) {
    ASSERT_TRUE(b["stages"].contains(stage)) << stage;
    EXPECT_GE(b["stages"][stage]["total_ms"].get<double>(), 0.0) << stage;
    total_ms += b["stages"][stage]["total_ms"].get<double>();
  }
  EXPECT_NEAR(total_ms, 1000.0 * s["wall_time_s"].get<double>(), 1.0);
  EXPECT_GT(b["observable_faces_ms"].get<double>(), 0.0);
  EXPECT_GT(b["stages"]["render"]["total_ms"].get<double>(), 0.0);
  const fs::path embree = FreshDir("bench_run_embree");
  const Outcome table = Mavex("bench run " + kSmallRun + " --set sensor.renderer=embree --out " + embree.string());
  ASSERT_EQ(table.code, 0) << table.output;
  EXPECT_THAT(table.output, HasSubstr("integrate"));
  EXPECT_EQ(Lines(dir / "trajectory.tum"), Lines(embree / "trajectory.tum"));
}

// Seed 000's full planner (lattice_gain goals, lattice_coverage paths weighted by
// zbuffer_coverage) flies the small world; its parameters and references are checked.
TEST(CliRun, TheCoveragePlannerFliesTheSmallWorldAndRejectsBadParameters) {
  const fs::path cache = fs::temp_directory_path() / "mavex_cli_test" / "view_cache";
  ::setenv("MAVEX_CACHE_DIR", cache.c_str(), 1);
  const std::string full =
      " --set 'utilities.gain={type: lattice_info_gain, min_face_pixels: 4}'"
      " --set 'utilities.coverage={type: zbuffer_coverage, min_face_pixels: 4}'"
      " --set 'goal_selector={type: lattice_gain, utility: gain}'";
  const fs::path dir = FreshDir("run_coverage");
  const Outcome o = Mavex("run " + kSmallRun + full +
                          " --set 'path_planner={type: lattice_coverage, utility: coverage}' --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const nlohmann::json s = ReadJson(dir / "summary.json");
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GT(s["explored_fraction"].get<double>(), 0.8);
  EXPECT_GT(s["coverage_observable_fraction"].get<double>(), 0.5);
  const auto fails = [&](const std::string& planner, const std::string& says, const std::string& more = "") {
    const Outcome bad = Mavex("run " + kSmallRun + full + " --set 'path_planner=" + planner + "'" + more + " --out " +
                              FreshDir("run_bad").string());
    EXPECT_EQ(bad.code, 2) << planner;
    EXPECT_THAT(bad.output, HasSubstr(says)) << planner;
  };
  fails("{type: lattice_coverage, utility: coverage, kappa: 0.5}", "path_planner.kappa");
  fails("{type: lattice_coverage, utility: coverage, samples: 0}", "path_planner.samples");
  fails("{type: lattice_coverage, utility: gain}", "the utility 'gain' is not marginal");
  fails("{type: lattice_coverage, utility: coverage, solver: gurobi}", "path_planner.solver");
  fails("{type: lattice_coverage, utility: coverage}", "zbuffer_coverage needs a map that records observed faces",
        " --set map.type=octomap");
  ::unsetenv("MAVEX_CACHE_DIR");
}

TEST(CliRun, FliesASmallWorldAndWritesTheRunDirectoryOfDesign5) {
  const fs::path dir = FreshDir("run_small");
  const Outcome o = Mavex("run " + kSmallRun + " --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("run directory     " + dir.string()));
  for (const char* file :
       {"config.yaml", "summary.json", "timeseries.csv", "iterations.csv", "trajectory.tum", "map.bt"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / file)) << file;
  }
  const nlohmann::json s = ReadJson(dir / "summary.json");
  for (const char* key : {"mavex_version",
                          "source_id",
                          "seed",
                          "world",
                          "map",
                          "goal_selector",
                          "path_planner",
                          "termination",
                          "sim_time_s",
                          "mission_time_with_planning_s",
                          "wall_time_s",
                          "path_length_m",
                          "explorable_volume_m3",
                          "explored_volume_m3",
                          "explored_fraction",
                          "time_to_90_s",
                          "time_to_95_s",
                          "surface_faces_total",
                          "surface_faces_observed",
                          "coverage_fraction",
                          "planning_iterations",
                          "planning_ms",
                          "collisions",
                          "min_clearance_m",
                          "frames"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  for (const char* key : {"mean", "median", "p95", "max"}) EXPECT_TRUE(s["planning_ms"].contains(key)) << key;
  EXPECT_EQ(s["termination"], "no_frontiers");
  EXPECT_EQ(s["world"], "two_rooms");
  EXPECT_EQ(s["seed"], 5);
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GT(s["min_clearance_m"].get<double>(), 0.2);
  EXPECT_GT(s["explored_fraction"].get<double>(), 0.8);
  EXPECT_GT(s["coverage_fraction"].get<double>(), 0.3);
  EXPECT_GT(s["path_length_m"].get<double>(), 3.0);
  EXPECT_EQ(s["explored_voxels"], s["explored_voxels_recount"]);  // the incremental count is exact
  // One timeseries and trajectory row per frame, one iterations row per planning iteration.
  const auto series = Lines(dir / "timeseries.csv");
  ASSERT_FALSE(series.empty());
  // DESIGN §5's columns first; after them, the coverage of the observable faces (issue 19).
  EXPECT_EQ(series[0],
            "t_s,explored_volume_m3,explored_fraction,coverage_fraction,path_length_m,coverage_observable_fraction,map_"
            "faces_observed");
  EXPECT_GT(s["surface_faces_observable"].get<long>(), 0);
  EXPECT_LE(s["surface_faces_observable"].get<long>(), s["surface_faces_total"].get<long>());
  EXPECT_GE(s["coverage_observable_fraction"].get<double>(), s["coverage_fraction"].get<double>());
  EXPECT_LE(s["coverage_observable_fraction"].get<double>(), 1.0);
  // The map's own count of observed faces (its voxels, not the judge's) is of the same order.
  EXPECT_GT(s["map_faces_observed"].get<double>(), 0.5 * s["surface_faces_observed"].get<double>());
  EXPECT_LT(s["map_faces_observed"].get<double>(), 2.0 * s["surface_faces_observed"].get<double>());
  EXPECT_EQ(static_cast<long>(series.size()) - 1, s["frames"].get<long>());
  EXPECT_EQ(static_cast<long>(Lines(dir / "trajectory.tum").size()) - 1, s["frames"].get<long>());
  const auto iterations = Lines(dir / "iterations.csv");
  EXPECT_EQ(iterations[0].rfind(
                "iteration,t_s,planning_ms,candidates,goal_x,goal_y,goal_z,goal_yaw,utility,path_length_m", 0),
            0u);
  EXPECT_EQ(iterations[0].substr(iterations[0].rfind(',')), ",path_planning_ms");
  EXPECT_LE(s["path_planning_ms"]["max"].get<double>(),
            s["planning_ms"]["max"].get<double>());  // a part of each selection
  EXPECT_EQ(static_cast<long>(iterations.size()) - 1, s["planning_iterations"].get<long>());
  // The effective config runs again as it is.
  EXPECT_EQ(Mavex("validate " + (dir / "config.yaml").string()).code, 0);
}

TEST(CliRun, TheSameSeedGivesTheSameRun) {
  const fs::path a = FreshDir("same_a"), b = FreshDir("same_b");
  ASSERT_EQ(Mavex("run " + kSmallRun + " --out " + a.string()).code, 0);
  ASSERT_EQ(Mavex("run " + kSmallRun + " --out " + b.string()).code, 0);
  EXPECT_EQ(WithoutWallTimes(ReadJson(a / "summary.json")), WithoutWallTimes(ReadJson(b / "summary.json")));
  for (const char* file : {"timeseries.csv", "trajectory.tum"}) EXPECT_EQ(Lines(a / file), Lines(b / file)) << file;
  auto without_wall =
      [](std::vector<std::string> rows) {  // iterations.csv minus its wall times: planning_ms, path_planning_ms (last)
        for (std::string& row : rows) {
          row.erase(row.rfind(','));
          const std::size_t first = row.find(','), second = row.find(',', first + 1), third = row.find(',', second + 1);
          row.erase(second, third - second);
        }
        return rows;
      };
  EXPECT_EQ(without_wall(Lines(a / "iterations.csv")), without_wall(Lines(b / "iterations.csv")));
}

// mission.overlap renders frames ahead and judges faces on a worker: the run must be the one
// made without it, bit for bit; with a noisy (stateful) sensor nothing is rendered ahead.
TEST(CliRun, OverlappingTheFrameWorkFliesTheSameRun) {
  const fs::path on = FreshDir("overlap_on"), off = FreshDir("overlap_off"), noisy = FreshDir("overlap_noisy");
  ASSERT_EQ(Mavex("run " + kSmallRun + " --out " + on.string()).code, 0);
  ASSERT_EQ(Mavex("run " + kSmallRun + " --set mission.overlap=false --out " + off.string()).code, 0);
  nlohmann::json a = WithoutWallTimes(ReadJson(on / "summary.json")),
                 b = WithoutWallTimes(ReadJson(off / "summary.json"));
  EXPECT_GT(a["frames_rendered_ahead"]["used"].get<int>(), a["frames"].get<int>() / 2);
  EXPECT_EQ(b["frames_rendered_ahead"]["used"], 0);
  a.erase("frames_rendered_ahead");
  b.erase("frames_rendered_ahead");
  EXPECT_EQ(a, b);
  for (const char* file : {"timeseries.csv", "trajectory.tum"}) EXPECT_EQ(Lines(on / file), Lines(off / file)) << file;
  ASSERT_EQ(Mavex("run " + kSmallRun + " --set sensor.noise_stddev_per_m=0.01 --out " + noisy.string()).code, 0);
  EXPECT_EQ(ReadJson(noisy / "summary.json")["frames_rendered_ahead"]["used"], 0);
}

// A vehicle with dynamics flies another, slower run of its own: the same twice (its gusts are
// seeded), with the overlap on, no collision at the flown poses.
TEST(CliRun, AVehicleWithDynamicsFliesItsOwnRunTheSameWayTwice) {
  const fs::path a = FreshDir("dynamic_a"), b = FreshDir("dynamic_b"), kinematic = FreshDir("dynamic_off");
  const std::string args = "run " + kSmallRun + " --set 'vehicle.dynamics={gust_accel_mps2: 0.5}'";
  const Outcome o = Mavex(args + " --out " + a.string());
  ASSERT_EQ(o.code, 0) << o.output;
  ASSERT_EQ(Mavex(args + " --out " + b.string()).code, 0);
  ASSERT_EQ(Mavex("run " + kSmallRun + " --out " + kinematic.string()).code, 0);
  const nlohmann::json s = ReadJson(a / "summary.json"), k = ReadJson(kinematic / "summary.json");
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GT(s["explored_fraction"].get<double>(), 0.9);
  EXPECT_GT(s["frames_rendered_ahead"]["used"].get<int>(), s["frames"].get<int>() / 2);
  EXPECT_EQ(WithoutWallTimes(s), WithoutWallTimes(ReadJson(b / "summary.json")));
  EXPECT_EQ(Lines(a / "trajectory.tum"), Lines(b / "trajectory.tum"));
  EXPECT_NE(Lines(a / "trajectory.tum"), Lines(kinematic / "trajectory.tum"));
  // The same path costs more time with dynamics: it starts, corners and stops within its limits.
  EXPECT_GT(s["sim_time_s"].get<double>() / s["path_length_m"].get<double>(),
            k["sim_time_s"].get<double>() / k["path_length_m"].get<double>());
}

TEST(CliRun, EveryGoalSelectorExploresTheSmallWorldTheSameWayTwice) {
  for (const std::string selector : {"nbvp", "frontier_entropy", "frontier_tour"}) {
    const fs::path a = FreshDir(selector + "_a"), b = FreshDir(selector + "_b");
    const std::string args =
        "run " + kSmallRun + " --set utilities.entropy.type=sparse_entropy --set goal_selector.type=" + selector;
    const Outcome o = Mavex(args + " --out " + a.string());
    ASSERT_EQ(o.code, 0) << o.output;
    ASSERT_EQ(Mavex(args + " --out " + b.string()).code, 0);
    const nlohmann::json s = ReadJson(a / "summary.json");
    EXPECT_EQ(s["goal_selector"], selector);
    EXPECT_EQ(s["termination"], "no_frontiers") << selector << ": " << s["termination_detail"];
    EXPECT_EQ(s["collisions"], 0) << selector;
    EXPECT_GT(s["explored_fraction"].get<double>(), 0.9) << selector;
    EXPECT_EQ(WithoutWallTimes(s), WithoutWallTimes(ReadJson(b / "summary.json"))) << selector;
    EXPECT_EQ(Lines(a / "trajectory.tum"), Lines(b / "trajectory.tum")) << selector;
  }
}

TEST(CliRun, ChargedPlanningTimeRunsOnTheMissionClock) {
  const fs::path dir = FreshDir("charged");
  ASSERT_EQ(Mavex("run " + kSmallRun + " --out " + dir.string() + " --set mission.charge_planning_time=true").code, 0);
  const nlohmann::json s = ReadJson(dir / "summary.json");
  const double planning_s = s["planning_ms"]["mean"].get<double>() * s["planning_iterations"].get<double>() / 1e3;
  EXPECT_NEAR(s["mission_time_with_planning_s"].get<double>(), s["sim_time_s"].get<double>() + planning_s, 1e-6);
  const std::vector<std::string> rows = Lines(dir / "timeseries.csv");
  const double last_t = std::stod(rows.back().substr(0, rows.back().find(',')));
  EXPECT_GT(last_t, s["sim_time_s"].get<double>());  // frames are stamped with the mission clock
}

TEST(CliRun, BadStartsAndPluginValuesAreConfigErrorsAndWriteNothing) {
  struct Case {
    std::string set, expected;
  };
  const Case cases[] = {
      {"mission.start=[1.8,0.8,0.4,0]", "mission.start: the start [1.8, 0.8, 0.4] is"},  // inside the crate
      {"mission.start=[9,0,1,0]", "mission.start: the start [9.0, 0.0, 1.0] is outside the exploration bounds"},
      {"mission.start=[-2.95,0,1.2,0]", "closer than vehicle.body_radius_m (0.2)"},  // against the west wall
      {"vehicle.max_speed_mps=-1", "vehicle.max_speed_mps"},
      {"sensor.width_px=0", "sensor.width_px"},
      {"world.file=nowhere.yaml", "world.file"},
  };
  for (const Case& c : cases) {
    const fs::path dir = FreshDir("bad_start");
    const Outcome o = Mavex("run " + kSmallRun + " --out " + dir.string() + " --set '" + c.set + "'");
    EXPECT_EQ(o.code, 2) << c.set << ": " << o.output;
    EXPECT_THAT(o.output, HasSubstr(c.expected)) << c.set;
    EXPECT_FALSE(fs::exists(dir)) << c.set << ": nothing is written for a config error";
  }
  const Outcome unknown = Mavex("run " + kSmallRun + " --set world.name=atlantis --set \"world.file=''\"");
  EXPECT_EQ(unknown.code, 2) << unknown.output;
  EXPECT_THAT(unknown.output, HasSubstr("atlantis"));
}

TEST(CliRun, APluginErrorMidRunExitsThreeAndKeepsWhatWasWritten) {
  const fs::path dir = FreshDir("plugin_error");
  const std::string probes = std::string(MAVEX_PROBE_DIR) + "/probe_failing_selector";
  const Outcome o = Mavex("run " + kSmallRun + " --out " + dir.string() + " --set plugin_paths=[" + probes +
                          "] --set 'goal_selector={type: probe_failing_selector, fail_at: 3}'");
  EXPECT_EQ(o.code, 3) << o.output;
  // The error names its block, plugin and library.
  const std::string named = "goal_selector (probe_failing_selector, " + probes +
                            "/libprobe_failing_selector.so): probe selector failed at selection 3";
  EXPECT_THAT(o.output, HasSubstr(named));
  const nlohmann::json s = ReadJson(dir / "summary.json");
  EXPECT_EQ(s["termination"], "error");
  EXPECT_THAT(s["termination_detail"].get<std::string>(), HasSubstr(named));
  EXPECT_EQ(s["planning_iterations"], 2);  // the two that worked
  EXPECT_GT(s["frames"].get<long>(), 1);
  EXPECT_EQ(static_cast<long>(Lines(dir / "timeseries.csv").size()) - 1, s["frames"].get<long>());
  EXPECT_TRUE(fs::is_regular_file(dir / "map.bt"));
}

// A vendor/name plugin (the documented naming) names a run directory of one folder.
TEST(CliRun, AVendorSlashNamePluginMakesOneRunDirectory) {
  const fs::path out = FreshDir("vendor_name");
  const std::string probes = std::string(MAVEX_PROBE_DIR) + "/probe_failing_selector";
  const Outcome o = Mavex("run " + kSmallRun + " --set output.dir=" + out.string() + " --set plugin_paths=[" + probes +
                          "] --set 'goal_selector={type: probe/failing, fail_at: 1}'");
  EXPECT_EQ(o.code, 3) << o.output;  // it fails at its first selection, after the run directory is made
  std::vector<fs::path> entries(fs::directory_iterator(out), fs::directory_iterator{});
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_TRUE(fs::is_directory(entries[0]));
  EXPECT_EQ(entries[0].filename().string().rfind("two_rooms-probe+failing-seed5-", 0), 0u) << entries[0];
  EXPECT_TRUE(fs::is_regular_file(entries[0] / "summary.json"));
}

// A path the mission drops after one step every time it is given (it runs through the divider of
// the two rooms) counts against its block: the block is given up, and the run ends rather than
// turning in place and replanning every frame until the cap (nbvp at 0.4 m, seed 8: 3243 times).
TEST(CliRun, APathBlockedAsGivenCountsAgainstItsBlock) {
  const fs::path dir = FreshDir("blocked_as_given");
  const std::string probes = std::string(MAVEX_PROBE_DIR) + "/probe_failing_selector";
  const Outcome o = Mavex("run " + kSmallRun + " --out " + dir.string() + " --set plugin_paths=[" + probes +
                          "] --set 'goal_selector={type: probe_blocked_path_selector, heading_deg: -45.0}'");
  ASSERT_EQ(o.code, 0) << o.output;
  const nlohmann::json s = ReadJson(dir / "summary.json");
  EXPECT_EQ(s["termination"], "no_frontiers") << s.dump();
  EXPECT_LT(s["sim_time_s"].get<double>(), 60.0);
  EXPECT_GE(s["replans"]["blocked_as_given"].get<int>(), 3);
  EXPECT_EQ(s["replans"]["blocked_as_given"], s["replans"]["path_blocked"]);
  EXPECT_EQ(s["collisions"], 0);
}

// A selector that finds no path: before the mission calls the run stuck it gives up the frontier
// the vehicle cannot come near (all of it, with a reach too short to come near any), and a run with
// nothing left to give up is stuck, saying how much frontier lies within reach.
TEST(CliRun, ARunWithoutPathsEndsStuckOnlyWhileFrontierLiesWithinReach) {
  const std::string probes = std::string(MAVEX_PROBE_DIR) + "/probe_failing_selector";
  const std::string run = "run " + kSmallRun + " --set plugin_paths=[" + probes +
                          "] --set goal_selector.type=probe_pathless_selector --out ";
  const fs::path within = FreshDir("pathless_within");
  ASSERT_EQ(Mavex(run + within.string()).code, 0);
  const nlohmann::json stuck = ReadJson(within / "summary.json");
  EXPECT_EQ(stuck["termination"], "stuck") << stuck.dump();
  EXPECT_THAT(stuck["termination_detail"].get<std::string>(), HasSubstr("frontier blocks lie within 1.5"));
  EXPECT_EQ(stuck["frontier_blocks_out_of_reach"], 0);
  EXPECT_EQ(stuck["planning_iterations"], 10);

  const fs::path beyond = FreshDir("pathless_beyond");
  ASSERT_EQ(Mavex(run + beyond.string() + " --set mission.frontier_reach_m=0.01").code, 0);
  const nlohmann::json ended = ReadJson(beyond / "summary.json");
  EXPECT_EQ(ended["termination"], "no_frontiers") << ended.dump();
  EXPECT_GT(ended["frontier_blocks_out_of_reach"].get<int>(), 0);
  EXPECT_EQ(ended["frontier_blocks_out_of_reach"], ended["blacklisted_blocks"]);

  const fs::path off = FreshDir("pathless_off");
  ASSERT_EQ(Mavex(run + off.string() + " --set mission.frontier_reach_m=0").code, 0);
  const nlohmann::json plain = ReadJson(off / "summary.json");
  EXPECT_EQ(plain["termination"], "stuck");
  EXPECT_THAT(plain["termination_detail"].get<std::string>(), ::testing::Not(HasSubstr("within")));
}

// Ctrl-C, and a closed terminal or ssh session, once the flight has begun (its tenth frame is
// written: a sanitizer build takes a while to get there).
TEST(CliRun, AnInterruptedRunSaysSoInItsSummary) {
  for (const std::string signal : {"INT", "HUP"}) {
    const fs::path dir = FreshDir("interrupted");
    const std::string rows = (dir / "timeseries.csv").string();
    const std::string command = "sh -c 'MAVEX_PLUGIN_PATH= " MAVEX_EXE " run " MAVEX_SOURCE_DIR
                                "/configs/default.yaml --out " +
                                dir.string() + " > /dev/null 2>&1 & pid=$!; i=0; while [ $i -lt 1200 ] && [ $(cat " +
                                rows + " 2>/dev/null | wc -l) -lt 11 ]; do sleep 0.1; i=$((i+1)); done; kill -" +
                                signal + " $pid; wait $pid; echo \"exit $?\"'";
    FILE* pipe = popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    char buffer[256] = {};
    const std::size_t n = fread(buffer, 1, sizeof(buffer) - 1, pipe);
    pclose(pipe);
    EXPECT_THAT(std::string(buffer, n), HasSubstr("exit 130")) << signal;
    const nlohmann::json s = ReadJson(dir / "summary.json");
    EXPECT_EQ(s["termination"], "interrupted") << signal;
    EXPECT_GT(s["frames"].get<long>(), 0);
    EXPECT_EQ(static_cast<long>(Lines(dir / "timeseries.csv").size()) - 1, s["frames"].get<long>());
  }
}

}  // namespace
