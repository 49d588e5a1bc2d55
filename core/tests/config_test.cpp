#include "mavex/core/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace mavex {
namespace {

using ::testing::HasSubstr;
using ::testing::SizeIs;

struct Inner {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Ones();
  template <class V>
  void Visit(V& v) {
    v("min", min, "lower corner").Required();
    v("max", max, "upper corner");
  }
  void Validate(Rules& rules) const { rules.Check((min.array() < max.array()).all(), "max", "must be above min"); }
};

struct TestConfig {
  int max_iterations = 5000;
  double goal_bias = 0.05;
  bool verbose = false;
  std::string mode = "fast";
  std::vector<double> band{1.0, 2.0};
  std::optional<double> limit;
  Inner box;
  std::optional<Inner> extra;
  UtilityRef utility{"entropy"};
  template <class V>
  void Visit(V& v) {
    v("max_iterations", max_iterations, "tree expansions").AtLeast(1);
    v("goal_bias", goal_bias, "probability of sampling the goal").Within(0.0, 1.0);
    v("verbose", verbose, "log more");
    v("mode", mode, "search mode").OneOf({"fast", "exact"});
    v("band", band, "height band, m").Size(2).Positive();
    v("limit", limit, "optional cap").Positive();
    v("box", box, "a nested block");
    v("extra", extra, "an optional nested block");
    v("utility", utility, "utility to score with");
  }
};

struct Read {
  TestConfig config;
  Diagnostics diagnostics;
  std::vector<ReadVisitor::Reference> refs;
};

Read ReadText(const std::string& yaml) {
  static ConfigSource source{"test.yaml", {}};
  Read read;
  const YAML::Node node = YAML::Load(yaml);
  read.config = ReadConfig<TestConfig>(ConfigBlock{node, "planner", &source, {"type"}}, read.diagnostics, &read.refs);
  return read;
}

std::string AllText(const Diagnostics& d) {
  std::string text;
  for (const auto& item : d.items()) text += item.ToString() + "\n";
  return text;
}

TEST(ReadConfig, KeepsDefaultsForAbsentKeys) {
  const Read r = ReadText("type: x\nbox: {min: [0, 0, 0]}");
  EXPECT_TRUE(r.diagnostics.empty()) << AllText(r.diagnostics);
  EXPECT_EQ(r.config.max_iterations, 5000);
  EXPECT_EQ(r.config.mode, "fast");
  EXPECT_FALSE(r.config.limit.has_value());
  EXPECT_FALSE(r.config.extra.has_value());
}

TEST(ReadConfig, ReadsEveryFieldType) {
  const Read r = ReadText(
      "max_iterations: 7\ngoal_bias: 0.5\nverbose: true\nmode: exact\nband: [0.5, 3]\nlimit: 2.5\n"
      "box: {min: [1, 2, 3], max: [4, 5, 6]}\nextra: {min: [0, 0, 0]}\nutility: coverage\n");
  EXPECT_TRUE(r.diagnostics.empty()) << AllText(r.diagnostics);
  EXPECT_EQ(r.config.max_iterations, 7);
  EXPECT_DOUBLE_EQ(r.config.goal_bias, 0.5);
  EXPECT_TRUE(r.config.verbose);
  EXPECT_EQ(r.config.mode, "exact");
  EXPECT_EQ(r.config.band, (std::vector<double>{0.5, 3.0}));
  EXPECT_EQ(r.config.limit, 2.5);
  EXPECT_EQ(r.config.box.max, Eigen::Vector3d(4, 5, 6));
  ASSERT_TRUE(r.config.extra.has_value());
  EXPECT_EQ(r.config.utility.name, "coverage");
  ASSERT_THAT(r.refs, SizeIs(1));
  EXPECT_EQ(r.refs[0].key_path, "planner.utility");
}

TEST(ReadConfig, RejectsUnknownKeyWithDidYouMean) {
  const Read r = ReadText("box: {min: [0, 0, 0]}\nmax_iteration: 10\n");
  ASSERT_EQ(r.diagnostics.size(), 1u);
  const std::string text = r.diagnostics.items()[0].ToString();
  EXPECT_THAT(text, HasSubstr("test.yaml:2:1: planner.max_iteration: unknown key 'max_iteration'"));
  EXPECT_THAT(text,
              HasSubstr("known: band, box, extra, goal_bias, limit, max_iterations, mode, type, utility, verbose"));
  EXPECT_THAT(text, HasSubstr("did you mean 'max_iterations'?"));
}

TEST(ReadConfig, RejectsWrongTypes) {
  const Read r = ReadText("box: {min: [0, 0, 0]}\nmax_iterations: 1.5\ngoal_bias: high\nverbose: 3\nband: 4\n");
  const std::string text = AllText(r.diagnostics);
  EXPECT_THAT(text, HasSubstr("test.yaml:2:17: planner.max_iterations: expected an integer, got '1.5'"));
  EXPECT_THAT(text, HasSubstr("test.yaml:3:12: planner.goal_bias: expected a number, got 'high'"));
  EXPECT_THAT(text, HasSubstr("planner.verbose: expected a boolean (true or false), got '3'"));
  EXPECT_THAT(text, HasSubstr("planner.band: expected a list of numbers, got '4'"));
  EXPECT_EQ(r.diagnostics.size(), 4u);
}

TEST(ReadConfig, RejectsValuesOutOfRange) {
  const Read r =
      ReadText("box: {min: [0, 0, 0]}\ngoal_bias: 1.5\nmax_iterations: 0\nmode: slow\nband: [1, 2, 3]\nlimit: -1\n");
  const std::string text = AllText(r.diagnostics);
  EXPECT_THAT(text, HasSubstr("test.yaml:2:12: planner.goal_bias: expected a number in [0, 1], got '1.5'"));
  EXPECT_THAT(text, HasSubstr("planner.max_iterations: expected an integer >= 1, got '0'"));
  EXPECT_THAT(text, HasSubstr("planner.mode: expected a string one of: fast, exact, got 'slow'"));
  EXPECT_THAT(text, HasSubstr("planner.band: expected a list of numbers with 2 elements, got '[1, 2, 3]'"));
  EXPECT_THAT(text, HasSubstr("planner.limit: expected a number (or null) > 0, got '-1'"));
}

TEST(ReadConfig, RejectsNonFiniteNumbers) {
  const Read r = ReadText("box: {min: [0, 0, 0]}\ngoal_bias: .nan\nlimit: .inf\n");
  EXPECT_EQ(r.diagnostics.size(), 2u) << AllText(r.diagnostics);
}

TEST(ReadConfig, ReportsMissingRequiredKeyOfNestedBlock) {
  const Read r = ReadText("box: {max: [1, 1, 1]}\n");
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_THAT(r.diagnostics.items()[0].ToString(),
              HasSubstr("planner.box.min: missing required key 'min' (a list of 3 numbers [x, y, z])"));
}

TEST(ReadConfig, ChecksNestedKeysAndRules) {
  const Read r = ReadText("box: {min: [2, 2, 2], max: [1, 1, 1], mx: 3}\n");
  const std::string text = AllText(r.diagnostics);
  EXPECT_THAT(text, HasSubstr("planner.box.mx: unknown key 'mx'; known: max, min; did you mean 'max'?"));
  // The cross-field rule runs only once the fields themselves are fine.
  EXPECT_THAT(text, ::testing::Not(HasSubstr("must be above min")));
  const Read fields_ok = ReadText("box: {min: [2, 2, 2], max: [1, 1, 1]}\n");
  EXPECT_THAT(AllText(fields_ok.diagnostics), HasSubstr("test.yaml:1:28: planner.box.max: must be above min"));
}

TEST(ReadConfig, ReportsEveryProblemOfTheBlockAtOnce) {
  const Read r = ReadText("goal_bias: 2\nmax_iterations: x\nbogus: 1\nmode: 5x\n");
  EXPECT_EQ(r.diagnostics.size(), 4u) << AllText(r.diagnostics);
}

TEST(ReadConfig, RejectsABlockThatIsNotAMap) {
  const Read r = ReadText("[1, 2]");
  EXPECT_THAT(AllText(r.diagnostics), HasSubstr("planner: expected a map of parameters, got '[1, 2]'"));
}

TEST(ReadConfig, ThrowsConfigErrorWithEveryDiagnostic) {
  ConfigSource source{"t.yaml", {}};
  const YAML::Node node = YAML::Load("goal_bias: 2\nbogus: 1\n");
  try {
    ReadConfigOrThrow<TestConfig>(ConfigBlock{node, "planner", &source, {}});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.diagnostics().size(), 2u);
    EXPECT_THAT(e.what(), HasSubstr("unknown key 'bogus'"));
  }
}

TEST(DescribeConfig, ListsNameTypeDefaultRangeAndDoc) {
  const std::vector<ParamInfo> params = DescribeConfig<TestConfig>();
  ASSERT_GE(params.size(), 9u);
  EXPECT_EQ(params[0].name, "max_iterations");
  EXPECT_EQ(params[0].type, "int");
  EXPECT_EQ(params[0].default_value, "5000");
  EXPECT_EQ(params[0].range, ">= 1");
  EXPECT_EQ(params[0].doc, "tree expansions");
  EXPECT_EQ(params[1].range, "in [0, 1]");
  EXPECT_EQ(params[4].type, "list of number");
  EXPECT_EQ(params[4].range, "with 2 elements; > 0");
  const auto min = std::find_if(params.begin(), params.end(), [](const ParamInfo& p) { return p.name == "box.min"; });
  ASSERT_NE(min, params.end());
  EXPECT_TRUE(min->required);
  EXPECT_EQ(min->default_value, "[0.0, 0.0, 0.0]");
}

TEST(EmitConfig, WritesEffectiveValuesAndMarksDefaults) {
  const YAML::Node given = YAML::Load("goal_bias: 0.25\nbox: {min: [0, 0, 0]}\n");
  ConfigSource source{"t.yaml", {}};
  const TestConfig config = ReadConfigOrThrow<TestConfig>(ConfigBlock{given, "p", &source, {}});
  YAML::Emitter out;
  out << YAML::BeginMap;
  EmitConfig(out, config, given);
  out << YAML::EndMap;
  const std::string text = out.c_str();
  EXPECT_THAT(text, HasSubstr("goal_bias: 0.25\n"));
  EXPECT_THAT(text, HasSubstr("max_iterations: 5000  # default"));
  // What is written reads back to the same config.
  const YAML::Node again = YAML::Load(text);
  const TestConfig reread = ReadConfigOrThrow<TestConfig>(ConfigBlock{again, "p", &source, {}});
  EXPECT_EQ(reread.goal_bias, config.goal_bias);
  EXPECT_EQ(reread.band, config.band);
  EXPECT_EQ(reread.box.max, config.box.max);
  EXPECT_EQ(reread.utility, config.utility);
}

TEST(FormatNumber, IsShortestAndReadsBack) {
  EXPECT_EQ(FormatNumber(0.1), "0.1");
  EXPECT_EQ(FormatNumber(1.0), "1.0");
  EXPECT_EQ(FormatNumber(-2.5e-7), "-2.5e-07");
  EXPECT_EQ(std::stod(FormatNumber(1.0 / 3.0)), 1.0 / 3.0);
}

TEST(DidYouMean, SuggestsOnlyCloseNames) {
  EXPECT_EQ(DidYouMean("octre", {"block", "octree"}), "octree");
  EXPECT_EQ(DidYouMean("rrtstar", {"rrt_star", "lattice_shortest"}), "rrt_star");
  EXPECT_EQ(DidYouMean("max_speed_msp", {"max_speed_mps"}), "max_speed_mps");  // transposition
  EXPECT_FALSE(DidYouMean("zbuffer", {"octree", "block"}).has_value());
}

TEST(ConfigSource, NamesOverridesInsteadOfPositions) {
  ConfigSource source{"a.yaml", {{"mission.start", "--set mission.start=[0,0,1,0]"}}};
  EXPECT_EQ(source.Where("mission.start", YAML::Mark()), "--set mission.start=[0,0,1,0]");
  EXPECT_EQ(source.Where("mission.starting", YAML::Mark::null_mark()), "a.yaml");
}

}  // namespace
}  // namespace mavex
