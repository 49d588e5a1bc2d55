// The mavex command line as a user meets it: exit codes and messages of DESIGN §4.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace {

using ::testing::HasSubstr;
using namespace mavex_test;

fs::path Write(const std::string& name, const std::string& yaml) {
  const fs::path dir = fs::temp_directory_path() / "mavex_cli_test";
  fs::create_directories(dir);
  std::ofstream(dir / name) << yaml;
  return dir / name;
}

const char* const kValid =
    "seed: 3\n"
    "vehicle:\n"
    "  type: multirotor\n"
    "  max_speed_mps: 1.5\n"
    "mission: {start: [0, 0, 1, 0], max_time_s: 100}\n";

TEST(Cli, EveryExampleConfigValidates) {
  int checked = 0;
  for (const auto& item : fs::directory_iterator(MAVEX_SOURCE_DIR "/configs/examples")) {
    if (item.path().extension() != ".yaml") continue;
    const Outcome o = Mavex("validate " + item.path().string());
    EXPECT_EQ(o.code, 0) << item.path() << "\n" << o.output;
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

// Seed 000's Alg. 1 from the view tables against the definition by ray marching, on the apartment
// map the bench records (30 rendered frames integrated into an octree at 0.1 m): the ray tree's
// stated approximation (plugins/lattice/README.md), and the bench's JSON contract.
TEST(Cli, BenchUtilityAgreesWithBruteForceOnARecordedApartmentMap) {
  const fs::path cache = fs::temp_directory_path() / "mavex_cli_test" / "view_cache";  // kept: tables are reused
  ::setenv("MAVEX_CACHE_DIR", cache.c_str(), 1);
  const Outcome o = Mavex("bench utility --world apartment --views 12 --reference-views 12 --utilities lattice_info_gain --json");
  ::unsetenv("MAVEX_CACHE_DIR");
  ASSERT_EQ(o.code, 0) << o.output;
  const nlohmann::json out = nlohmann::json::parse(o.output.substr(o.output.find('{')));
  ASSERT_EQ(out["utilities"].size(), 1u);
  const nlohmann::json& u = out["utilities"][0];
  EXPECT_EQ(u["name"], "lattice_info_gain");
  EXPECT_EQ(u["evaluations"], 12);
  EXPECT_GT(u["median_us"].get<double>(), 0.0);
  EXPECT_GE(u["agreement"].get<double>(), 0.9) << u.dump();
  double seen = 0.0;
  for (const auto& v : u["reference_values"]) seen += v.get<double>();
  EXPECT_GT(seen, 1000.0);  // the views see unknown space: the agreement is not of zeros
  const Outcome unknown = Mavex("bench utility --utilities no_such_utility");
  EXPECT_EQ(unknown.code, 2);  // a bad value, named with what is allowed
  EXPECT_THAT(unknown.output, HasSubstr("no utility plugin 'no_such_utility'; registered: lattice_info_gain, sparse_entropy, zbuffer_coverage"));
}

// Seed 000's Alg. 2 from the same tables against a z-buffer with true depths, on the same map
// (its faces marked observed by the octree as the frames were integrated).
TEST(Cli, BenchUtilityCoverageAgreesWithBruteForce) {
  const fs::path cache = fs::temp_directory_path() / "mavex_cli_test" / "view_cache";
  ::setenv("MAVEX_CACHE_DIR", cache.c_str(), 1);
  const Outcome o = Mavex("bench utility --world apartment --views 12 --reference-views 12 --utilities zbuffer_coverage --json");
  ::unsetenv("MAVEX_CACHE_DIR");
  ASSERT_EQ(o.code, 0) << o.output;
  const nlohmann::json out = nlohmann::json::parse(o.output.substr(o.output.find('{')));
  const nlohmann::json& u = out["utilities"][0];
  EXPECT_EQ(u["name"], "zbuffer_coverage");
  EXPECT_GE(u["agreement"].get<double>(), 0.85) << u.dump();
  double seen = 0.0;
  for (const auto& v : u["reference_values"]) seen += v.get<double>();
  EXPECT_GT(seen, 500.0);  // unobserved faces in view
}

// The orienteering instances recorded from a lattice_coverage run: the bench's JSON contract,
// and the heuristic never above CBC's bound.
TEST(Cli, BenchOrienteeringComparesTheHeuristicWithCbcOnRecordedInstances) {
  const Outcome o = Mavex("bench orienteering --instances " MAVEX_SOURCE_DIR "/tests/data/orienteering --cbc-seconds 1 --json");
  ASSERT_EQ(o.code, 0) << o.output;
  const nlohmann::json out = nlohmann::json::parse(o.output.substr(o.output.find('{')));
  ASSERT_EQ(out["instances"].size(), 5u);
  for (const auto& i : out["instances"]) {
    for (const char* key : {"name", "states", "heuristic_objective", "heuristic_ms", "cbc_objective", "cbc_bound", "cbc_ms"}) EXPECT_TRUE(i.contains(key)) << key;
    EXPECT_EQ(i["states"], 40);
    EXPECT_LE(i["heuristic_objective"].get<double>(), i["cbc_bound"].get<double>() + 1e-6);
    EXPECT_GT(i["heuristic_objective"].get<double>(), 0.0);
  }
  EXPECT_GE(out["median_heuristic_vs_cbc"].get<double>(), 0.9);
  const fs::path bad = FreshDir("bad_instances");
  fs::create_directories(bad);
  std::ofstream(bad / "x.json") << "{\"weights\": [0, 1]}";
  const Outcome broken = Mavex("bench orienteering --instances " + bad.string());
  EXPECT_EQ(broken.code, 2);
  EXPECT_THAT(broken.output, HasSubstr("x.json: not an orienteering instance"));
}

TEST(Cli, HelpListsTheSubcommands) {
  const Outcome o = Mavex("--help");
  EXPECT_EQ(o.code, 0);
  EXPECT_THAT(o.output, HasSubstr("run"));
  EXPECT_THAT(o.output, HasSubstr("validate"));
  EXPECT_THAT(o.output, HasSubstr("plugins"));
  EXPECT_EQ(Mavex("validate --help").code, 0);
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(Mavex("").code, 2);
  EXPECT_EQ(Mavex("fly").code, 2);
  EXPECT_EQ(Mavex("validate").code, 2);
  EXPECT_EQ(Mavex("run --seed -4").code, 2);
}

TEST(Cli, ValidateAcceptsAValidConfig) {
  const Outcome o = Mavex("validate " + Write("valid.yaml", kValid).string());
  EXPECT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("valid"));
}

TEST(Cli, ValidateNamesFileLineColumnAndKey) {
  const fs::path file = Write("typo.yaml", "vehicle:\n  type: multirotor\n  max_speed_mp: 2\n");
  const Outcome o = Mavex("validate " + file.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr(file.string() + ":3:3: vehicle.max_speed_mp: unknown key 'max_speed_mp'"));
  EXPECT_THAT(o.output, HasSubstr("did you mean 'max_speed_mps'?"));
}

TEST(Cli, ValidateRejectsUnknownPluginsWrongTypesAndRanges) {
  Outcome o = Mavex("validate " + Write("plugin.yaml", "vehicle: {type: multirotr}\n").string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("plugin.yaml:1:17: vehicle.type: no vehicle plugin 'multirotr'; registered: multirotor; did you mean 'multirotor'?"));
  o = Mavex("validate " + Write("type.yaml", "vehicle: {type: multirotor, max_speed_mps: fast}\n").string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("type.yaml:1:44: vehicle.max_speed_mps: expected a number, got 'fast'"));
  o = Mavex("validate " + Write("range.yaml", "vehicle: {type: multirotor, body_radius_m: 0.7}\n").string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("range.yaml:1:44: vehicle.body_radius_m: must not exceed safety_radius_m (0.5)"));
  o = Mavex("validate " + Write("neg.yaml", "vehicle: {type: multirotor, max_yaw_rate_radps: -1}\n").string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("vehicle.max_yaw_rate_radps: expected a number > 0, got '-1'"));
}

TEST(Cli, ValidateChecksTheWorldName) {
  const Outcome o = Mavex("validate " + Write("world.yaml", "world: {name: apartmnt}\n").string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("world.yaml:1:15: world.name: no shipped world 'apartmnt'"));
  EXPECT_THAT(o.output, HasSubstr("did you mean 'apartment'?"));
}

TEST(Cli, ValidateReportsEveryProblemOfAFileAtOnce) {
  const Outcome o = Mavex("validate " + Write("many.yaml", "sed: 1\nvehicle: {type: multirotor, max_speed_mps: 0}\nmission: {max_time_s: x}\n").string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("many.yaml:1:1: sed: unknown key"));
  EXPECT_THAT(o.output, HasSubstr("many.yaml:2:44: vehicle.max_speed_mps"));
  EXPECT_THAT(o.output, HasSubstr("many.yaml:3:23: mission.max_time_s"));
}

TEST(Cli, ValidateReportsMissingAndMalformedFiles) {
  Outcome o = Mavex("validate /nonexistent/config.yaml");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("/nonexistent/config.yaml: cannot read the config file"));
  o = Mavex("validate " + Write("broken.yaml", "vehicle: {type: multirotor\n").string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("broken.yaml:2:1: YAML syntax error"));
}

TEST(Cli, SetOverridesAnyKeyAndIsNamedInErrors) {
  const std::string file = Write("valid.yaml", kValid).string();
  Outcome o = Mavex("validate " + file + " --set vehicle.max_speed_mps=2.5 --set mission.start=[1,2,1,0] --effective -");
  EXPECT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("max_speed_mps: 2.5\n"));
  EXPECT_THAT(o.output, HasSubstr("start: [1.0, 2.0, 1.0, 0.0]"));
  o = Mavex("validate " + file + " --set vehicle.max_speed_mps=-1");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("--set vehicle.max_speed_mps=-1: vehicle.max_speed_mps: expected a number > 0"));
}

// Switching a plugin block's type on the command line drops the old plugin's keys from the file
// (default.yaml's frontier_entropy has `utility` and `candidates`, unknown to nearest_frontier).
TEST(Cli, SetSwitchesAPluginTypeAndDropsTheOldPluginsKeys) {
  const std::string config = MAVEX_SOURCE_DIR "/configs/default.yaml";
  const Outcome o = Mavex("validate " + config + " --set goal_selector.type=nearest_frontier --effective -");
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("note: --set goal_selector.type=nearest_frontier: dropped goal_selector's keys of "
                                  "'frontier_entropy' (utility, candidates)"));
  EXPECT_THAT(o.output, HasSubstr("type: nearest_frontier"));
  // A key set on the command line stays, before or after the switch; one the new type lacks is an error.
  EXPECT_EQ(Mavex("validate " + config + " --set goal_selector.type=nearest_frontier --set goal_selector.max_plans=2").code, 0);
  const Outcome bad = Mavex("validate " + config + " --set goal_selector.candidates=5 --set goal_selector.type=nearest_frontier");
  EXPECT_EQ(bad.code, 2);
  EXPECT_THAT(bad.output, HasSubstr("goal_selector.candidates: unknown key 'candidates'"));
  // The same type again changes nothing.
  const Outcome same = Mavex("validate " + config + " --set goal_selector.type=frontier_entropy");
  EXPECT_EQ(same.code, 0) << same.output;
  EXPECT_THAT(same.output, Not(HasSubstr("dropped")));
}

TEST(Cli, EffectiveConfigIsItselfValid) {
  const fs::path effective = fs::temp_directory_path() / "mavex_cli_test" / "effective.yaml";
  Outcome o = Mavex("validate " + Write("valid.yaml", kValid).string() + " --effective " + effective.string());
  ASSERT_EQ(o.code, 0) << o.output;
  std::ifstream in(effective);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THAT(text, HasSubstr("max_yaw_rate_radps: 0.75  # default"));
  o = Mavex("validate " + effective.string());
  EXPECT_EQ(o.code, 0) << o.output;
}

TEST(Cli, PluginsJsonListsEveryShippedPluginWithItsParameters) {
  const Outcome o = Mavex("plugins --json");
  ASSERT_EQ(o.code, 0) << o.output;
  const nlohmann::json json = nlohmann::json::parse(o.output);
  const auto& plugins = json.at("plugins");
  const auto multirotor = std::find_if(plugins.begin(), plugins.end(), [](const auto& p) { return p.at("name") == "multirotor"; });
  ASSERT_NE(multirotor, plugins.end());
  EXPECT_EQ(multirotor->at("role"), "vehicle");
  EXPECT_THAT(multirotor->at("library").template get<std::string>(), HasSubstr("libmavex_multirotor.so"));
  const auto& params = multirotor->at("parameters");
  ASSERT_EQ(params.size(), 4u);
  EXPECT_EQ(params[0].at("name"), "max_speed_mps");
  EXPECT_EQ(params[0].at("type"), "number");
  EXPECT_EQ(params[0].at("default"), 1.5);
  EXPECT_FALSE(params[0].at("doc").template get<std::string>().empty());
}

TEST(Cli, APluginOfAnotherApiVersionExitsThreeNamingFileAndVersions) {
  const std::string dir = std::string(MAVEX_PROBE_DIR) + "/probe_wrong_api";
  Outcome o = Mavex("plugins --plugin-path " + dir);
  EXPECT_EQ(o.code, 3);
  EXPECT_THAT(o.output, HasSubstr("libprobe_wrong_api.so: plugin API version 999"));
  o = Mavex("validate " + Write("bad_plugin.yaml", "plugin_paths: [" + dir + "]\n").string());
  EXPECT_EQ(o.code, 3);
  EXPECT_THAT(o.output, HasSubstr("plugin API version 999"));
}

TEST(Cli, RunSaysWhichBlocksARunNeeds) {
  const Outcome o = Mavex("run " + Write("valid.yaml", kValid).string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("a run needs the blocks world, map, sensor, path_planner, goal_selector"));
}

const std::string kSmallRun = MAVEX_SOURCE_DIR "/tests/data/configs/two_rooms_run.yaml";

// nbvp's tree is its planner (GoalSelectorSpecs::uses_path_planner false): its configs may leave
// out path_planner; a selector that plans paths may not.
TEST(CliRun, ASelectorThatPlansNoPathsNeedsNoPathPlannerBlock) {
  const fs::path config = Write("no_planner.yaml", "world: {file: " MAVEX_SOURCE_DIR "/tests/data/worlds/two_rooms.yaml}\n"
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
  const Outcome nf = Mavex("run " + config.string() + " --out " + dir.string() + " --set goal_selector.type=nearest_frontier");
  EXPECT_EQ(nf.code, 2);
  EXPECT_THAT(nf.output, HasSubstr("a run needs the blocks path_planner"));
}

// Seed 000's full planner (lattice_gain goals, lattice_coverage paths weighted by
// zbuffer_coverage) flies the small world; its parameters and references are checked.
TEST(CliRun, TheCoveragePlannerFliesTheSmallWorldAndRejectsBadParameters) {
  const fs::path cache = fs::temp_directory_path() / "mavex_cli_test" / "view_cache";
  ::setenv("MAVEX_CACHE_DIR", cache.c_str(), 1);
  const std::string full = " --set 'utilities.gain={type: lattice_info_gain, min_face_pixels: 4}'"
                           " --set 'utilities.coverage={type: zbuffer_coverage, min_face_pixels: 4}'"
                           " --set 'goal_selector={type: lattice_gain, utility: gain}'";
  const fs::path dir = FreshDir("run_coverage");
  const Outcome o = Mavex("run " + kSmallRun + full + " --set 'path_planner={type: lattice_coverage, utility: coverage}' --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const nlohmann::json s = ReadJson(dir / "summary.json");
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GT(s["explored_fraction"].get<double>(), 0.8);
  EXPECT_GT(s["coverage_observable_fraction"].get<double>(), 0.5);
  const auto fails = [&](const std::string& planner, const std::string& says, const std::string& more = "") {
    const Outcome bad = Mavex("run " + kSmallRun + full + " --set 'path_planner=" + planner + "'" + more + " --out " + FreshDir("run_bad").string());
    EXPECT_EQ(bad.code, 2) << planner;
    EXPECT_THAT(bad.output, HasSubstr(says)) << planner;
  };
  fails("{type: lattice_coverage, utility: coverage, kappa: 0.5}", "path_planner.kappa");
  fails("{type: lattice_coverage, utility: coverage, samples: 0}", "path_planner.samples");
  fails("{type: lattice_coverage, utility: gain}", "the utility 'gain' is not marginal");
  fails("{type: lattice_coverage, utility: coverage, solver: gurobi}", "path_planner.solver");
  fails("{type: lattice_coverage, utility: coverage}", "zbuffer_coverage needs a map that records observed faces", " --set map.type=octomap");
  ::unsetenv("MAVEX_CACHE_DIR");
}

TEST(CliRun, FliesASmallWorldAndWritesTheRunDirectoryOfDesign5) {
  const fs::path dir = FreshDir("run_small");
  const Outcome o = Mavex("run " + kSmallRun + " --out " + dir.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("run directory     " + dir.string()));
  for (const char* file : {"config.yaml", "summary.json", "timeseries.csv", "iterations.csv", "trajectory.tum", "map.bt"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / file)) << file;
  }
  const nlohmann::json s = ReadJson(dir / "summary.json");
  for (const char* key : {"mavex_version", "source_id", "seed", "world", "map", "goal_selector", "path_planner", "termination", "sim_time_s",
                          "mission_time_with_planning_s", "wall_time_s", "path_length_m", "explorable_volume_m3",
                          "explored_volume_m3", "explored_fraction", "time_to_90_s", "time_to_95_s", "surface_faces_total",
                          "surface_faces_observed", "coverage_fraction", "planning_iterations", "planning_ms", "collisions",
                          "min_clearance_m", "frames"}) {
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
  EXPECT_EQ(series[0], "t_s,explored_volume_m3,explored_fraction,coverage_fraction,path_length_m,coverage_observable_fraction,map_faces_observed");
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
  EXPECT_EQ(iterations[0].rfind("iteration,t_s,planning_ms,candidates,goal_x,goal_y,goal_z,goal_yaw,utility,path_length_m", 0), 0u);
  EXPECT_EQ(iterations[0].substr(iterations[0].rfind(',')), ",path_planning_ms");
  EXPECT_LE(s["path_planning_ms"]["max"].get<double>(), s["planning_ms"]["max"].get<double>());  // a part of each selection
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
  auto without_wall = [](std::vector<std::string> rows) {  // iterations.csv minus its wall times: planning_ms, path_planning_ms (last)
    for (std::string& row : rows) {
      row.erase(row.rfind(','));
      const std::size_t first = row.find(','), second = row.find(',', first + 1), third = row.find(',', second + 1);
      row.erase(second, third - second);
    }
    return rows;
  };
  EXPECT_EQ(without_wall(Lines(a / "iterations.csv")), without_wall(Lines(b / "iterations.csv")));
}

TEST(CliRun, EveryGoalSelectorExploresTheSmallWorldTheSameWayTwice) {
  for (const std::string selector : {"nbvp", "frontier_entropy", "frontier_tour"}) {
    const fs::path a = FreshDir(selector + "_a"), b = FreshDir(selector + "_b");
    const std::string args = "run " + kSmallRun + " --set utilities.entropy.type=sparse_entropy --set goal_selector.type=" + selector;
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
  const std::string named = "goal_selector (probe_failing_selector, " + probes + "/libprobe_failing_selector.so): probe selector failed at selection 3";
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

// Ctrl-C, and a closed terminal or ssh session.
TEST(CliRun, AnInterruptedRunSaysSoInItsSummary) {
  for (const std::string signal : {"INT", "HUP"}) {
    const fs::path dir = FreshDir("interrupted");
    const std::string command = "sh -c 'MAVEX_PLUGIN_PATH= " MAVEX_EXE " run " MAVEX_SOURCE_DIR "/configs/default.yaml --out " + dir.string() +
                                " > /dev/null 2>&1 & pid=$!; sleep 3; kill -" + signal + " $pid; wait $pid; echo \"exit $?\"'";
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

namespace {

// configs/worlds/README.md: triangles and bounding boxes of every shipped world (2 decimals).
struct ShippedWorld {
  const char* name;
  long triangles;
  double min[3], max[3];
};
const ShippedWorld kShippedWorlds[] = {
    {"apartment", 384, {-8.66, -12.55, -0.05}, {12.84, 10.60, 3.05}},
    {"nbvp_flat", 312, {-10, -10, -0.05}, {10, 10, 3.05}},
    {"maze", 444, {-10.10, -15.82, 0}, {9.93, 4.48, 2.5}},
    {"powerplant", 4693 + 204, {-15.86, -60.12, -0.1}, {83.29, 10.0, 48.04}},
    {"office_larics", 672, {-11.02, -15.78, 0}, {25.40, 10.52, 2.5}},
    {"forest_tare", 299750 + 960, {-69.69, -78.42, -0.07}, {83.17, 74.18, 7.69}},
    {"mine_edgar", 22557, {-23.07, -27.45, -1.0}, {501.83, 236.07, 6.02}},
};

TEST(CliWorld, ReportsTheReadmeTrianglesAndBoundingBoxOfEveryShippedWorld) {
  for (const ShippedWorld& w : kShippedWorlds) {
    const Outcome o = Mavex(std::string("world ") + w.name + " --json");
    ASSERT_EQ(o.code, 0) << w.name << "\n" << o.output;
    const nlohmann::json json = nlohmann::json::parse(o.output.substr(o.output.find('{')));
    EXPECT_EQ(json.at("triangles").get<long>(), w.triangles) << w.name;
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(json.at("bounding_box").at("min")[k].get<double>(), w.min[k], 0.006) << w.name;
      EXPECT_NEAR(json.at("bounding_box").at("max")[k].get<double>(), w.max[k], 0.006) << w.name;
    }
  }
}

TEST(CliWorld, MeasuresTheGroundTruthOfTheDefaultConfig) {
  const Outcome o = Mavex("world " MAVEX_SOURCE_DIR "/configs/default.yaml --json");
  ASSERT_EQ(o.code, 0) << o.output;
  const nlohmann::json json = nlohmann::json::parse(o.output);
  EXPECT_EQ(json.at("bounds").at("source"), "config");
  EXPECT_EQ(json.at("start"), nlohmann::json::parse("[0.0, 0.0, 1.0]"));
  const auto& truth = json.at("ground_truth");
  EXPECT_EQ(truth.at("grid"), nlohmann::json::parse("[100, 200, 30]"));
  // The 10 x 20 x 3 m bounds less the walls: most of 600 m^3 is explorable.
  EXPECT_GT(truth.at("explorable_volume_m3").get<double>(), 400.0);
  EXPECT_LT(truth.at("explorable_volume_m3").get<double>(), 600.0);
  EXPECT_GT(truth.at("surface_faces").get<long>(), 10000);
}

TEST(CliWorld, BadWorldsExitWithAMessageNamingTheFile) {
  Outcome o = Mavex("world apartmnt");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("no shipped world 'apartmnt'"));
  EXPECT_THAT(o.output, HasSubstr("did you mean 'apartment'?"));
  const fs::path malformed = Write("malformed_world.yaml", "format: mav-worlds/v1\nname: x\nelements:\n  - {id: a, type: box, pose: [0, 0, 0, 0, 0, 0]}\n");
  o = Mavex("world " + malformed.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr(malformed.string() + ":4:5: elements[0].size: a box needs size [x, y, z]"));
  const fs::path missing = Write("missing_mesh.yaml", "format: mav-worlds/v1\nname: x\nelements:\n  - {id: m, type: mesh, pose: [0, 0, 0, 0, 0, 0], file: gone.dae}\n");
  o = Mavex("world " + missing.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("gone.dae' not found"));
  Write("bad.dae", "not a mesh");
  const fs::path unreadable = Write("unreadable_mesh.yaml", "format: mav-worlds/v1\nname: x\nelements:\n  - {id: m, type: mesh, pose: [0, 0, 0, 0, 0, 0], file: bad.dae}\n");
  o = Mavex("world " + unreadable.string());
  EXPECT_EQ(o.code, 3);
  EXPECT_THAT(o.output, HasSubstr("bad.dae: cannot read the mesh"));
  o = Mavex("world apartment --start 100,0,1");
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("outside the exploration bounds"));
}

// A room with a pillar of four wall boxes and no top or bottom: its inside faces the walls' fronts,
// so no winding test calls it a solid, but it has no room for the vehicle (issue 20 defect 4).
const char kOpenPillarWorld[] =
    "format: mav-worlds/v1\nname: open_pillar\nexploration_bounds_m: {min: [-2, -2, 0], max: [2, 2, 2.5]}\nelements:\n"
    "  - {id: floor, type: box, pose: [0, 0, -0.05, 0, 0, 0], size: [4.4, 4.4, 0.1]}\n"
    "  - {id: ceiling, type: box, pose: [0, 0, 2.55, 0, 0, 0], size: [4.4, 4.4, 0.1]}\n"
    "  - {id: south, type: box, pose: [0, -2.1, 1.25, 0, 0, 0], size: [4.4, 0.2, 2.5]}\n"
    "  - {id: north, type: box, pose: [0, 2.1, 1.25, 0, 0, 0], size: [4.4, 0.2, 2.5]}\n"
    "  - {id: west, type: box, pose: [-2.1, 0, 1.25, 0, 0, 0], size: [0.2, 4.4, 2.5]}\n"
    "  - {id: east, type: box, pose: [2.1, 0, 1.25, 0, 0, 0], size: [0.2, 4.4, 2.5]}\n"
    "  - {id: pillar_w, type: box, pose: [-0.35, 0, 1.25, 0, 0, 0], size: [0.1, 0.8, 2.5]}\n"
    "  - {id: pillar_e, type: box, pose: [0.35, 0, 1.25, 0, 0, 0], size: [0.1, 0.8, 2.5]}\n"
    "  - {id: pillar_s, type: box, pose: [0, -0.35, 1.25, 0, 0, 0], size: [0.6, 0.1, 2.5]}\n"
    "  - {id: pillar_n, type: box, pose: [0, 0.35, 1.25, 0, 0, 0], size: [0.6, 0.1, 2.5]}\n";

TEST(CliWorld, ChecksTheStartAndRefusesOneInsideAnOpenPillar) {
  const fs::path world = Write("open_pillar.yaml", kOpenPillarWorld);
  Outcome o = Mavex("world " + world.string() + " --start 0,0,1.2");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("--start: the free space the start reaches has no room for a safety sphere of 0.5 m"));
  o = Mavex("world " + world.string() + " --start -1.85,0,1.2");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("closer than vehicle.body_radius_m (0.2)"));
  o = Mavex("world " + world.string() + " --start 1.2,1.2,1.2 --json");
  ASSERT_EQ(o.code, 0) << o.output;
  const nlohmann::json j = nlohmann::json::parse(o.output.substr(o.output.find('{')));
  EXPECT_EQ(j["openness"]["not_enclosed_fraction"], 0.0);
  EXPECT_EQ(j["openness"]["open_above_fraction"], 0.0);
  EXPECT_GT(j["openness"]["ceiling_m2"].get<double>(), 14.0);  // 4 x 4 m less the pillar
  // The run refuses it too, before writing anything.
  const fs::path dir = FreshDir("open_pillar");
  o = Mavex("run " + kSmallRun + " --out " + dir.string() + " --set world.file=" + world.string() + " --set 'mission.start=[0,0,1.2,0]'");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("has no room for the vehicle's safety sphere (vehicle.safety_radius_m 0.35)"));
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
