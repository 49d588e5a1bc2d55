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
  const Outcome o =
      Mavex("bench utility --world apartment --views 12 --reference-views 12 --utilities lattice_info_gain --json");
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
  EXPECT_THAT(
      unknown.output,
      HasSubstr(
          "no utility plugin 'no_such_utility'; registered: lattice_info_gain, sparse_entropy, zbuffer_coverage"));
}

// Seed 000's Alg. 2 from the same tables against a z-buffer with true depths, on the same map
// (its faces marked observed by the octree as the frames were integrated).
TEST(Cli, BenchUtilityCoverageAgreesWithBruteForce) {
  const fs::path cache = fs::temp_directory_path() / "mavex_cli_test" / "view_cache";
  ::setenv("MAVEX_CACHE_DIR", cache.c_str(), 1);
  const Outcome o =
      Mavex("bench utility --world apartment --views 12 --reference-views 12 --utilities zbuffer_coverage --json");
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
  const Outcome o =
      Mavex("bench orienteering --instances " MAVEX_SOURCE_DIR "/tests/data/orienteering --cbc-seconds 1 --json");
  ASSERT_EQ(o.code, 0) << o.output;
  const nlohmann::json out = nlohmann::json::parse(o.output.substr(o.output.find('{')));
  ASSERT_EQ(out["instances"].size(), 5u);
  for (const auto& i : out["instances"]) {
    for (const char* key :
         {"name", "states", "heuristic_objective", "heuristic_ms", "cbc_objective", "cbc_bound", "cbc_ms"})
      EXPECT_TRUE(i.contains(key)) << key;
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
  EXPECT_THAT(o.output, HasSubstr("plugin.yaml:1:17: vehicle.type: no vehicle plugin 'multirotr'; registered: "
                                  "multirotor; did you mean 'multirotor'?"));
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
  const Outcome o = Mavex(
      "validate " +
      Write("many.yaml", "sed: 1\nvehicle: {type: multirotor, max_speed_mps: 0}\nmission: {max_time_s: x}\n").string());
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
  Outcome o =
      Mavex("validate " + file + " --set vehicle.max_speed_mps=2.5 --set mission.start=[1,2,1,0] --effective -");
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
  EXPECT_EQ(
      Mavex("validate " + config + " --set goal_selector.type=nearest_frontier --set goal_selector.max_plans=2").code,
      0);
  const Outcome bad =
      Mavex("validate " + config + " --set goal_selector.candidates=5 --set goal_selector.type=nearest_frontier");
  EXPECT_EQ(bad.code, 2);
  EXPECT_THAT(bad.output, HasSubstr("goal_selector.candidates: unknown key 'candidates'"));
  // The same type again changes nothing.
  const Outcome same = Mavex("validate " + config + " --set goal_selector.type=frontier_entropy");
  EXPECT_EQ(same.code, 0) << same.output;
  EXPECT_THAT(same.output, Not(HasSubstr("dropped")));
}

TEST(Cli, UnsetRemovesAKeyOfTheFileBeforeEverySet) {
  const std::string config = MAVEX_SOURCE_DIR "/tests/data/configs/two_rooms_run.yaml";
  const Outcome o = Mavex("validate " + config + " --unset metrics.min_face_pixels --effective -");
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("min_face_pixels: 25  # default"));
  // A whole block goes, and a --set builds it anew whatever its order on the command line.
  const Outcome block =
      Mavex("validate " + config + " --set goal_selector.type=nbvp --unset goal_selector --effective -");
  ASSERT_EQ(block.code, 0) << block.output;
  EXPECT_THAT(block.output, HasSubstr("type: nbvp"));
  const Outcome missing = Mavex("validate " + config + " --unset goal_selector.max_plan");
  EXPECT_EQ(missing.code, 2);
  EXPECT_THAT(missing.output, HasSubstr("--unset goal_selector.max_plan: goal_selector.max_plan: the file has no key "
                                        "'goal_selector.max_plan'; under 'goal_selector' it has type"));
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
  const auto multirotor =
      std::find_if(plugins.begin(), plugins.end(), [](const auto& p) { return p.at("name") == "multirotor"; });
  ASSERT_NE(multirotor, plugins.end());
  EXPECT_EQ(multirotor->at("role"), "vehicle");
  EXPECT_THAT(multirotor->at("library").template get<std::string>(), HasSubstr("libmavex_multirotor.so"));
  const auto& params = multirotor->at("parameters");
  ASSERT_EQ(params.size(), 14u);  // 4, the `dynamics` block and its 9
  EXPECT_EQ(params[4].at("name"), "dynamics");
  EXPECT_EQ(params[5].at("name"), "dynamics.max_accel_mps2");
  EXPECT_EQ(params[5].at("default"), 2.0);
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
  const fs::path malformed =
      Write("malformed_world.yaml",
            "format: mav-worlds/v1\nname: x\nelements:\n  - {id: a, type: box, pose: [0, 0, 0, 0, 0, 0]}\n");
  o = Mavex("world " + malformed.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr(malformed.string() + ":4:5: elements[0].size: a box needs size [x, y, z]"));
  const fs::path missing = Write(
      "missing_mesh.yaml",
      "format: mav-worlds/v1\nname: x\nelements:\n  - {id: m, type: mesh, pose: [0, 0, 0, 0, 0, 0], file: gone.dae}\n");
  o = Mavex("world " + missing.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("gone.dae' not found"));
  Write("bad.dae", "not a mesh");
  const fs::path unreadable = Write(
      "unreadable_mesh.yaml",
      "format: mav-worlds/v1\nname: x\nelements:\n  - {id: m, type: mesh, pose: [0, 0, 0, 0, 0, 0], file: bad.dae}\n");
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
  EXPECT_THAT(o.output,
              HasSubstr("--start: the free space the start reaches has no room for a safety sphere of 0.5 m"));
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
  o = Mavex("run " + kSmallRun + " --out " + dir.string() + " --set world.file=" + world.string() +
            " --set 'mission.start=[0,0,1.2,0]'");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("has no room for the vehicle's safety sphere (vehicle.safety_radius_m 0.35)"));
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
