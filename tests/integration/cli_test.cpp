// The mavex command line as a user meets it: exit codes and messages of DESIGN §4.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string output;  // stdout and stderr
};

Outcome Mavex(const std::string& args) {
  const std::string command = "MAVEX_PLUGIN_PATH= " MAVEX_EXE " " + args + " 2>&1";
  Outcome outcome;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return outcome;
  char buffer[4096];
  while (const std::size_t n = fread(buffer, 1, sizeof(buffer), pipe)) outcome.output.append(buffer, n);
  const int status = pclose(pipe);
  outcome.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return outcome;
}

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

TEST(Cli, RunOfTheDefaultConfigNamesThePluginsThisBuildLacks) {
  // Until the map and planner plugins land, the default config cannot run: it must say so as a
  // config error (exit 2), not pretend or crash. Update when they land.
  const Outcome o = Mavex("run " MAVEX_SOURCE_DIR "/configs/default.yaml");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("map.type: no map plugin 'octree'"));
  EXPECT_THAT(o.output, HasSubstr("path_planner.type: no path_planner plugin 'rrt_star'"));
  EXPECT_THAT(o.output, ::testing::Not(HasSubstr("sensor")));  // the shipped depth_camera accepts its block
}

}  // namespace
