// Aggregation of run directories: statistics, time alignment, grouping, tables, top-down maps.
#include "mavex/experiments/report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "mavex/core/errors.h"
#include "mavex/experiments/sweep.h"

namespace mavex::experiments {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
namespace fs = std::filesystem;

fs::path Fresh(const std::string& name) {
  // One folder a process: ctest runs the tests of this file in parallel, several on FakeSweep().
  const fs::path dir = fs::temp_directory_path() / ("mavex_report_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void WriteFile(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(Describe, GivesMeanSampleStdMedianAndExtremesOfTheFiniteValues) {
  const Stats s = Describe({4.0, 1.0, NAN, 3.0, 2.0});
  EXPECT_EQ(s.n, 4);
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.median, 2.5);
  EXPECT_DOUBLE_EQ(s.min, 1.0);
  EXPECT_DOUBLE_EQ(s.max, 4.0);
  EXPECT_DOUBLE_EQ(Describe({7.0}).std, 0.0);
  EXPECT_DOUBLE_EQ(Describe({3.0, 1.0, 2.0}).median, 2.0);
  EXPECT_EQ(Describe({}).n, 0);
}

TEST(MeanBand, AlignsRunsByTimeNotByRowAndHoldsTheLastValueOfAFinishedRun) {
  const Series a{{0, 2, 4}, {0, 2, 4}};
  const Series b{{0, 1, 3}, {0, 2, 6}};  // other times, and it ends at 3 s
  const Band band = MeanBand({a, b}, {0, 1, 2, 3, 4});
  ASSERT_EQ(band.mean.size(), 5u);
  const std::vector<double> mean{0, 1.5, 3, 4.5, 5};  // b: 0 2 4 6 6
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(band.mean[i], mean[i]) << i;
  EXPECT_DOUBLE_EQ(band.std[2], std::sqrt(2.0));  // a 2, b 4
  EXPECT_DOUBLE_EQ(band.std[0], 0.0);
}

TEST(ReadSeries, NamesTheFileAndTheMissingColumn) {
  const fs::path dir = Fresh("series");
  WriteFile(dir / "t.csv", "t_s,x,status\n0,1,ok\n0.5,2,ok\n1,,ok\n");
  const Series s = ReadSeries(dir / "t.csv", "t_s", "x");
  EXPECT_EQ(s.t, (std::vector<double>{0, 0.5}));  // the row without a value is left out
  EXPECT_EQ(s.value, (std::vector<double>{1, 2}));
  try {
    ReadSeries(dir / "t.csv", "t_s", "y");
    FAIL() << "no error";
  } catch (const RuntimeError& e) {
    EXPECT_THAT(e.what(), HasSubstr("t.csv: no column 'y'"));
  }
  EXPECT_THROW(ReadSeries(dir / "none.csv", "t_s", "x"), RuntimeError);
}

// A complete run directory with the files a report reads.
void FakeRun(const fs::path& dir, const std::string& world, int seed, double explored, std::optional<double> t95,
             const std::vector<double>& planning_ms, const std::string& termination = "no_frontiers") {
  nlohmann::json summary{{"seed", seed},
                         {"world", world},
                         {"map", "octree"},
                         {"goal_selector", "nearest_frontier"},
                         {"path_planner", "rrt_star"},
                         {"termination", termination},
                         {"explored_fraction", explored},
                         {"time_to_90_s", 10.0 * seed},
                         {"coverage_fraction", 0.5},
                         {"path_length_m", 20.0 + seed},
                         {"collisions", 0},
                         {"wall_time_s", 1.0},
                         {"planning_ms", {{"mean", 5.0}, {"median", 4.0}}},
                         {"explorable_volume_m3", 100.0},
                         {"coverage_observable_fraction", 0.8}};
  summary["time_to_95_s"] = t95 ? nlohmann::json(*t95) : nlohmann::json(nullptr);
  WriteFile(dir / "summary.json", summary.dump());
  WriteFile(dir / "timeseries.csv",
            "t_s,explored_volume_m3,explored_fraction,coverage_fraction,path_length_m\n0,0,0,0,0\n" +
                std::to_string(seed) + "," + std::to_string(100 * explored) + "," + std::to_string(explored) +
                ",0.5,3\n");
  std::string iterations =
      "iteration,t_s,planning_ms,candidates,goal_x,goal_y,goal_z,goal_yaw,utility,path_length_m,status\n";
  for (std::size_t i = 0; i < planning_ms.size(); ++i)
    iterations += std::to_string(i) + ",0," + std::to_string(planning_ms[i]) + ",1,0,0,0,0,0,0,found\n";
  WriteFile(dir / "iterations.csv", iterations);
  WriteFile(dir / "config.yaml", "map: {resolution_m: 0.2}\n");
}

// A sweep folder: two map backends x two seeds, plus one interrupted run.
fs::path FakeSweep() {
  const fs::path out = Fresh("sweep");
  std::vector<RunSpec> runs;
  for (const char* map : {"octree", "block"}) {
    for (int seed : {1, 2, 3}) {
      RunSpec run;
      run.id = std::string(map) + "-seed" + std::to_string(seed);
      run.config = "/c.yaml";
      run.axes = {{"map.type", map}, {"seed", std::to_string(seed)}};
      run.run_dir = out / "runs" / run.id;
      runs.push_back(run);
      const bool octree = std::string(map) == "octree";
      FakeRun(run.run_dir, "apartment", seed, octree ? 0.9 + 0.02 * seed : 0.8,
              octree ? std::optional<double>(100.0 * seed) : std::nullopt, {1.0, 2.0, 3.0},
              seed == 3 ? "interrupted" : "no_frontiers");
    }
  }
  WriteManifest(out, runs);
  return out;
}

TEST(CollectRuns, TakesTheSweepsAxesButTheSeedAndLeavesOutIncompleteRuns) {
  const fs::path out = FakeSweep();
  const CollectedRuns collected = CollectRuns({out});
  ASSERT_EQ(collected.runs.size(), 4u);
  ASSERT_EQ(collected.skipped.size(), 2u);
  EXPECT_THAT(collected.skipped[0], HasSubstr("octree-seed3: interrupted"));
  const std::vector<Group> groups = GroupRuns(collected.runs);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].label, "octree");
  EXPECT_EQ(groups[0].runs.size(), 2u);
  EXPECT_EQ(groups[0].world, "apartment");
  EXPECT_EQ(groups[0].panel, "apartment, r = 0.2 m");  // plots compare explored volumes at one resolution
  // A folder holding run directories (no manifest): grouped by what the summaries say.
  const fs::path loose = Fresh("loose");
  FakeRun(loose / "a" / "x", "maze", 1, 0.5, std::nullopt, {1.0});
  FakeRun(loose / "b", "maze", 2, 0.7, std::nullopt, {1.0});
  const CollectedRuns found = CollectRuns({loose});
  ASSERT_EQ(found.runs.size(), 2u);
  const std::vector<Group> derived = GroupRuns(found.runs);
  ASSERT_EQ(derived.size(), 1u);
  EXPECT_EQ(derived[0].label, "maze / nearest_frontier / rrt_star / octree / 0.2");
  EXPECT_THROW(CollectRuns({Fresh("empty")}), ConfigError);
  EXPECT_THROW(CollectRuns({loose / "nothing"}), ConfigError);
}

TEST(WriteReport, TablesHoldMeanStdAndCountsPerGroup) {
  const fs::path out = FakeSweep();
  ReportOptions options;
  options.out_dir = out / "report";
  options.plots = false;
  const ReportResult result = WriteReport({out}, options);
  EXPECT_EQ(result.runs, 4);
  EXPECT_EQ(result.groups, 2);
  const std::string md = ReadText(out / "report" / "report.md");
  // octree: explored 92 and 94 %, 95 % at 100 and 200 s; block: 80 %, never 95 %.
  EXPECT_THAT(md, HasSubstr("| map.type | runs | termination | explored % |"));
  EXPECT_THAT(
      md, HasSubstr("| octree | 2 | 2 no_frontiers | 93.0 ± 1.4 | 15.0 ± 7.1 | 150.0 ± 70.7 | 150.0 | 50.0 ± 0.0 |"));
  EXPECT_THAT(md, HasSubstr("| block | 2 | 2 no_frontiers | 80.0 ± 0.0 | 15.0 ± 7.1 | — | — |"));
  EXPECT_THAT(md, HasSubstr("| coverage % | of the observable % | path (m) |"));
  EXPECT_THAT(md, HasSubstr("| 50.0 ± 0.0 | 80.0 ± 0.0 | 21.5 ± 0.7 |"));  // coverage, of the observable, path
  EXPECT_THAT(md, HasSubstr("| 2.0 ± 0.9 (median 2.0) |"));                // planning: six iterations of 1, 2, 3 ms
  EXPECT_THAT(md, HasSubstr("octree-seed3: interrupted"));
  const std::string summary = ReadText(out / "report" / "summary.csv");
  EXPECT_THAT(summary, HasSubstr("group,map.type,metric,n,mean,std,median,min,max\n"));
  EXPECT_THAT(summary, HasSubstr("octree,octree,time_to_95_s,2,150,70.71067812,150,100,200\n"));
  EXPECT_THAT(summary, HasSubstr("block,block,time_to_95_s,0,"));
  EXPECT_THAT(summary, HasSubstr("octree,octree,planning_ms.median,2,4,0,4,4,4\n"));
  EXPECT_THAT(summary, HasSubstr("octree,octree,planning_ms_per_iteration,6,2,"));
  const std::string runs = ReadText(out / "report" / "runs.csv");
  EXPECT_EQ(std::count(runs.begin(), runs.end(), '\n'), 5);  // header + 4 runs
  EXPECT_TRUE(fs::exists(out / "report" / "plots.json"));
}

// Colours by planner and line styles by legend: neither depends on which groups a report has,
// nor their order (issue 20: a planner's colour changed between reports).
TEST(StyleOf, APlannersColourIsTheSameInEveryReport) {
  EXPECT_EQ(StyleOf("frontier_entropy", "rrt_star", "frontier_entropy").colour, "#ff7f0e");
  EXPECT_EQ(StyleOf("frontier_entropy", "rrt_star", "frontier_entropy, 0.4").colour, "#ff7f0e");
  EXPECT_NE(StyleOf("lattice_gain", "lattice_coverage", "x").colour,
            StyleOf("lattice_gain", "lattice_shortest", "x").colour);
  const PlotStyle other = StyleOf("my_selector", "my_planner", "mine");
  EXPECT_EQ(other.colour, StyleOf("my_selector", "my_planner", "theirs").colour);
  EXPECT_THAT((std::vector<std::string>{"#e377c2", "#7f7f7f", "#bcbd22", "#17becf"}),
              ::testing::Contains(other.colour));
  EXPECT_EQ(other.line_style, StyleOf("a", "b", "mine").line_style);

  const fs::path out = FakeSweep();
  ReportOptions options;
  options.out_dir = out / "report";
  options.plots = false;
  WriteReport({out}, options);
  std::ifstream in(out / "report" / "plots.json");
  const nlohmann::json plots = nlohmann::json::parse(in);
  ASSERT_EQ(plots["panels"][0]["groups"].size(), 2u);
  for (const nlohmann::json& g : plots["panels"][0]["groups"]) {
    EXPECT_EQ(g["colour"], "#1f77b4");  // both nearest_frontier + rrt_star
    EXPECT_EQ(g["line_style"], StyleOf("nearest_frontier", "rrt_star", g["legend"]).line_style);
  }
}

TEST(TopDown, SlicesTheMapThroughTheSamplingBand) {
  const fs::path run = Fresh("topdown");
  octomap::OcTree tree(0.5);
  tree.updateNode(octomap::point3d(0.25f, 0.25f, 1.25f), true);    // wall, in the band
  tree.updateNode(octomap::point3d(0.75f, 0.25f, 1.25f), false);   // free, in the band
  tree.updateNode(octomap::point3d(0.75f, 0.75f, 0.25f), true);    // floor, below the band
  tree.updateNode(octomap::point3d(-0.25f, 0.75f, 1.75f), false);  // free, in the band
  ASSERT_TRUE(tree.writeBinary((run / "map.bt").string()));
  WriteFile(run / "config.yaml", "mission: {sampling_z_m: [1.0, 2.0]}\n");
  WriteFile(run / "trajectory.tum", "# t x y z qx qy qz qw\n0 0 0 1 0 0 0 1\n1 0.5 0.5 1 0 0 0 1\n");
  const TopDown top = TopDownOf(run);
  EXPECT_DOUBLE_EQ(top.resolution_m, 0.5);
  EXPECT_DOUBLE_EQ(top.z_min, 1.0);
  EXPECT_DOUBLE_EQ(top.z_max, 2.0);
  EXPECT_DOUBLE_EQ(top.x0, -0.5);
  EXPECT_DOUBLE_EQ(top.y0, 0.0);
  ASSERT_EQ(top.width, 3);
  ASSERT_EQ(top.height, 2);
  // Rows from y = 0: x = -0.25, 0.25, 0.75.
  EXPECT_EQ(top.cells, (std::vector<std::uint8_t>{0, 2, 1, 1, 0, 0}));
  ASSERT_EQ(top.trajectory.size(), 2u);
  EXPECT_DOUBLE_EQ(top.trajectory[1].x, 0.5);
  EXPECT_DOUBLE_EQ(top.trajectory[1].t_s, 1.0);
  // Clipped to the config's bounds.
  WriteFile(run / "config.yaml",
            "world: {bounds_m: {min: [0, 0, 0], max: [1, 1, 3]}}\nmission: {sampling_z_m: [1.0, 2.0]}\n");
  const TopDown clipped = TopDownOf(run);
  EXPECT_DOUBLE_EQ(clipped.x0, 0.0);
  ASSERT_EQ(clipped.width, 2);
  EXPECT_EQ(clipped.cells, (std::vector<std::uint8_t>{2, 1, 0, 0}));
  EXPECT_THROW(TopDownOf(Fresh("no_map")), RuntimeError);
  const fs::path bad = Fresh("bad_map");
  WriteFile(bad / "map.bt", "not a tree");
  EXPECT_THAT([&] { TopDownOf(bad); }, ThrowsMessage<RuntimeError>(HasSubstr("bad_map/map.bt")));
  // A node stream of 0xff: OctoMap's reader recursed until the stack overflowed (SIGSEGV).
  const fs::path deep = Fresh("deep_map");
  WriteFile(deep / "map.bt",
            "# Octomap OcTree binary file\nid OcTree\nsize 100\nres 0.1\ndata\n" + std::string(1 << 20, '\xff'));
  EXPECT_THAT([&] { TopDownOf(deep); },
              ThrowsMessage<RuntimeError>(HasSubstr("deep_map/map.bt: not an OctoMap binary tree")));
}

}  // namespace
}  // namespace mavex::experiments
