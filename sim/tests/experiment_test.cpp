#include "mavex/sim/experiment.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "mavex/core/registry.h"

namespace mavex {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// Checks a config against an empty registry (no plugin libraries loaded).
std::string Problems(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  Registry registry;
  try {
    CheckExperiment(ConfigDocument::Parse(yaml, "exp.yaml", overrides), registry, false);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigDocument, ReportsSyntaxErrorsWithPosition) {
  try {
    ConfigDocument::Parse("seed: 1\nmission: {start: [0, 0\n", "exp.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("exp.yaml:3:1: YAML syntax error"));
  }
}

TEST(ConfigDocument, RejectsARootThatIsNotAMap) {
  EXPECT_THROW(ConfigDocument::Parse("- a\n- b\n", "exp.yaml"), ConfigError);
}

std::string ParseError(const std::string& yaml) {
  try {
    ConfigDocument::Parse(yaml, "exp.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// 570 bytes of nested anchors expand to 10^10 nodes: walking them took 18.6 s and more.
TEST(ConfigDocument, StopsAtAMillionNodesOfExpandedAliases) {
  std::string yaml = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 10; ++i) {
    yaml += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) yaml += (k ? ", *a" : "*a") + std::to_string(i - 1);
    yaml += "]\n";
  }
  EXPECT_THAT(ParseError(yaml), HasSubstr("expands to more than 1000000 YAML nodes (through aliases?)"));
  EXPECT_EQ(ParseError("a: &x [1, 2]\nb: *x\n"), "");         // a few aliases are fine
  std::string value = "[&a0 [x, x, x, x, x, x, x, x, x, x]";  // the same in one --set value
  for (int i = 1; i < 8; ++i) {
    value += ", &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) value += (k ? ", *a" : "*a") + std::to_string(i - 1);
    value += "]";
  }
  EXPECT_THAT(Problems("seed: 1\n", {"mission.note=" + value + "]"}),
              HasSubstr("mission.note: the value expands to more than 1000000 YAML nodes"));
}

TEST(ConfigDocument, RejectsASecondDocumentAndAFileOverItsSizeLimit) {
  EXPECT_THAT(ParseError("seed: 1\n---\nseed: 2\n"), HasSubstr("exp.yaml:2:1: a second YAML document"));
  EXPECT_EQ(ParseError("---\nseed: 1\n...\n"), "") << "one document, its start and end marked";
  // yaml-cpp 0.7's LoadAll looped forever on it, a null document a turn, until memory ran out.
  EXPECT_THAT(ParseError(","), HasSubstr("exp.yaml:1:1: YAML syntax error: a token where a node belongs"));
  EXPECT_THAT(ParseError("seed: 1\n,\n"), HasSubstr("YAML syntax error"));
  const std::filesystem::path big = std::filesystem::temp_directory_path() / "mavex_big_config.yaml";
  std::ofstream(big) << "seed: 1\nnote: '" << std::string(5 << 20, 'x') << "'\n";
  try {
    ConfigDocument::Load(big);
    FAIL() << "a 5 MiB config was read";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("a config or world file holds at most 4 MiB"));
  }
  std::filesystem::remove(big);
}

TEST(ConfigDocument, ReportsAMissingFile) {
  try {
    ConfigDocument::Load("/nonexistent/exp.yaml");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/exp.yaml: cannot read the config file (no such file)"));
  }
  EXPECT_THAT([] { ConfigDocument::Load(std::filesystem::temp_directory_path()); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("(not a regular file)")));
}

TEST(CheckExperiment, ReportsProblemsInFileOrder) {
  const std::string text = Problems("mission: {max_time_s: -1}\nsed: 1\nmap: {type: x}\n", {"seed=-2"});
  const auto first = text.find("exp.yaml:1:");
  const auto second = text.find("exp.yaml:2:");
  const auto third = text.find("exp.yaml:3:");
  const auto override = text.find("--set seed=-2");
  ASSERT_NE(override, std::string::npos) << text;
  EXPECT_LT(first, second);
  EXPECT_LT(second, third);
  EXPECT_LT(third, override);
}

TEST(ConfigDocument, FindsDuplicateKeysThatYamlCppKeepsSilently) {
  const std::string text = Problems("seed: 1\nmission:\n  max_time_s: 10\n  max_time_s: 20\nseed: 2\n");
  EXPECT_THAT(text, HasSubstr("exp.yaml:4:3: mission.max_time_s: duplicate key 'max_time_s' (first at line 3)"));
  EXPECT_THAT(text, HasSubstr("exp.yaml:5:1: seed: duplicate key 'seed' (first at line 1)"));
}

TEST(ConfigDocument, AppliesOverridesParsedAsYaml) {
  const ConfigDocument doc = ConfigDocument::Parse(
      "mission: {max_time_s: 10}\n", "exp.yaml",
      {"mission.start=[1, 2, 1.5, 0.5]", "mission.max_time_s=30", "metrics.max_incidence_deg=45"});
  Registry registry;
  const Experiment experiment = CheckExperiment(doc, registry, false);
  EXPECT_EQ(experiment.mission.start, (std::vector<double>{1, 2, 1.5, 0.5}));
  EXPECT_EQ(experiment.mission.max_time_s, 30.0);
  EXPECT_EQ(experiment.metrics.max_incidence_deg, 45.0);  // block created by the override
}

TEST(ConfigDocument, NamesTheOverrideInErrors) {
  EXPECT_THAT(Problems("", {"mission.max_time_s=-3"}),
              HasSubstr("--set mission.max_time_s=-3: mission.max_time_s: expected a number > 0, got '-3'"));
  EXPECT_THAT(Problems("", {"mission.max_tme_s=3"}), HasSubstr("did you mean 'max_time_s'?"));
  EXPECT_THAT(Problems("seed: 3\n", {"seed.x=1"}), HasSubstr("cannot set a key under 'seed', which is '3', not a map"));
  EXPECT_THAT(Problems("", {"missionstart"}), HasSubstr("expected KEY.PATH=VALUE"));
  EXPECT_THAT(Problems("", {"mission.start=[0, 0"}), HasSubstr("the value is not valid YAML"));
}

TEST(CheckExperiment, RejectsUnknownTopLevelKeysButIgnoresUnderscored) {
  const std::string text = Problems("_defaults: &d {a: 1}\nmision: {}\n");
  EXPECT_THAT(text, HasSubstr("exp.yaml:2:1: mision: unknown key 'mision'"));
  EXPECT_THAT(text, HasSubstr("did you mean 'mission'?"));
  EXPECT_THAT(text, Not(HasSubstr("_defaults")));
}

TEST(CheckExperiment, NamesUnknownPluginsWithTheRegisteredOnes) {
  EXPECT_THAT(Problems("map: {type: octree}\n"),
              HasSubstr("exp.yaml:1:13: map.type: no map plugin 'octree'; registered: (none)"));
  EXPECT_THAT(Problems("map: {resolution_m: 0.1}\n"), HasSubstr("map.type: missing required key 'type'"));
  EXPECT_THAT(Problems("map: octree\n"), HasSubstr("map: expected a map {type: PLUGIN, ...}, got 'octree'"));
}

TEST(CheckExperiment, ChecksHostBlocks) {
  const std::string text = Problems(
      "seed: -1\nworld: {name: apartment, file: w.yaml}\nmission: {start: [0, 0, 1], sampling_z_m: [2, 1]}\n"
      "metrics: {max_incidence_deg: 100}\nplugin_paths: [/nonexistent/plugins]\n");
  EXPECT_THAT(text, HasSubstr("seed: expected an integer >= 0, got '-1'"));
  EXPECT_THAT(text, HasSubstr("world.file: give name or file, not both"));
  EXPECT_THAT(text, ::testing::MatchesRegex(".*world.file: '[^']*/w.yaml' does not exist.*"));
  EXPECT_THAT(text, HasSubstr("mission.start: expected a list of numbers with 4 elements"));
  EXPECT_THAT(text, HasSubstr("metrics.max_incidence_deg: expected a number in [0, 90], got '100'"));
  EXPECT_THAT(text, HasSubstr("plugin_paths: folder '/nonexistent/plugins' does not exist"));
  EXPECT_THAT(Problems("world: {}\n"), HasSubstr("world.name: give either name (a shipped world) or file"));
  EXPECT_THAT(Problems("mission: {sampling_z_m: [2, 1]}\n"),
              HasSubstr("mission.sampling_z_m: expected [min, max] with min < max"));
}

TEST(CheckExperiment, ReadsAValidConfigAndSaysWhatARunStillNeeds) {
  Registry registry;
  const Experiment experiment = CheckExperiment(
      ConfigDocument::Parse("seed: 42\nworld: {name: apartment, bounds_m: {min: [-5, -10, 0], max: [5, 10, 3]}}\n",
                            "e.yaml"),
      registry, false);
  EXPECT_EQ(experiment.seed, 42);
  ASSERT_TRUE(experiment.world && experiment.world->bounds_m);
  EXPECT_EQ(experiment.world->bounds_m->max, Eigen::Vector3d(5, 10, 3));
  EXPECT_EQ(experiment.MissingForRun(),
            (std::vector<std::string>{"map", "sensor", "vehicle", "path_planner", "goal_selector"}));
  const std::string yaml = experiment.EffectiveYaml(registry);
  EXPECT_THAT(yaml, HasSubstr("seed: 42\n"));
  EXPECT_THAT(yaml, HasSubstr("max_time_s: 600.0  # default"));
  // The effective config is itself a valid config with the same values.
  const Experiment again = CheckExperiment(ConfigDocument::Parse(yaml, "effective.yaml"), registry, false);
  EXPECT_EQ(again.seed, 42);
  EXPECT_EQ(again.world->bounds_m->min, experiment.world->bounds_m->min);
  EXPECT_EQ(again.mission.start, experiment.mission.start);
}

TEST(CheckExperiment, ResolvesRelativePathsAgainstTheConfigFile) {
  const auto dir = std::filesystem::temp_directory_path() / "mavex_experiment_test";
  std::filesystem::create_directories(dir / "plugins");
  std::ofstream(dir / "world.yaml") << "format: mav-worlds/v1\n";
  std::ofstream(dir / "exp.yaml") << "plugin_paths: [plugins]\nworld: {file: world.yaml}\n";
  Registry registry;
  const Experiment experiment = CheckExperiment(ConfigDocument::Load(dir / "exp.yaml"), registry, false);
  ASSERT_EQ(experiment.plugin_paths.size(), 1u);
  EXPECT_EQ(experiment.plugin_paths[0], (dir / "plugins").lexically_normal());
  EXPECT_EQ(experiment.document.Resolve("world.yaml"), dir / "world.yaml");
}

}  // namespace
}  // namespace mavex
