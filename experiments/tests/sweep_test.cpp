// Sweep files, expansion, manifests, run states, job files and the process pool.
#include "mavex/experiments/sweep.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "mavex/core/errors.h"
#include "mavex/experiments/runner.h"

namespace mavex::experiments {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::ThrowsMessage;
namespace fs = std::filesystem;

// Per process: ctest runs each test as its own process, two at a time, and two tests sharing a
// folder removed each other's files.
fs::path Fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mavex_sweep_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

fs::path WriteFile(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
  return file;
}

// A folder with two base configs and a sweep over them.
struct SweepFolder {
  fs::path dir = Fresh("sweep_folder");
  fs::path a = WriteFile(dir / "configs" / "a.yaml", "seed: 1\n");
  fs::path b = WriteFile(dir / "configs" / "b.yaml", "seed: 1\n");
  fs::path sweep = WriteFile(dir / "sweeps" / "grid.yaml",
                             "name: grid\n"
                             "base: ../configs/a.yaml\n"
                             "set: {mission.max_time_s: 60, mission.start: [0, 0, 1, 0]}\n"
                             "axes:\n"
                             "  world:\n"
                             "    first: {set: {world.name: apartment}}\n"
                             "    second: {base: ../configs/b.yaml, set: {world.name: maze}}\n"
                             "  map.type: [octree, block]\n"
                             "  seed: [1..3]\n");
};

TEST(Sweep, ExpandsTheProductOfItsAxesFirstAxisSlowest) {
  SweepFolder folder;
  const Sweep sweep = LoadSweep(folder.sweep);
  EXPECT_EQ(sweep.name, "grid");
  ASSERT_EQ(sweep.axes.size(), 3u);
  const std::vector<RunSpec> runs = Expand(sweep, folder.dir / "out");
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(runs[0].id, "first-octree-seed1");
  EXPECT_EQ(runs[1].id, "first-octree-seed2");
  EXPECT_EQ(runs[3].id, "first-block-seed1");
  EXPECT_EQ(runs[11].id, "second-block-seed3");
  EXPECT_EQ(runs[0].config, fs::absolute(folder.a).lexically_normal());
  EXPECT_EQ(runs[6].config, fs::absolute(folder.b).lexically_normal());  // the variant's own base
  // The sweep's set first, then the axes in order.
  EXPECT_THAT(runs[11].overrides, ElementsAre("mission.max_time_s=60", "mission.start=[0, 0, 1, 0]", "world.name=maze",
                                              "map.type=block", "seed=3"));
  EXPECT_THAT(runs[11].axes, ElementsAre(std::pair<std::string, std::string>("world", "second"),
                                         std::pair<std::string, std::string>("map.type", "block"),
                                         std::pair<std::string, std::string>("seed", "3")));
  EXPECT_EQ(runs[11].run_dir, fs::absolute(folder.dir / "out" / "runs" / "second-block-seed3").lexically_normal());
}

TEST(Sweep, ASweepWithoutAxesIsOneRunNamedAfterIt) {
  const fs::path dir = Fresh("no_axes");
  WriteFile(dir / "base.yaml", "seed: 1\n");
  const std::vector<RunSpec> runs = Expand(LoadSweep(WriteFile(dir / "single.yaml", "base: base.yaml\n")), dir);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].id, "single");
  EXPECT_TRUE(runs[0].overrides.empty());
}

TEST(Sweep, NumbersAndListsAreLabelledWithTheirKey) {
  const fs::path dir = Fresh("labels");
  WriteFile(dir / "base.yaml", "seed: 1\n");
  const std::vector<RunSpec> runs = Expand(
      LoadSweep(WriteFile(dir / "s.yaml",
                          "base: base.yaml\naxes:\n  map.resolution_m: [0.1, 0.4]\n  mission.start: [[0, 0, 1, 0]]\n")),
      dir);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].id, "resolution_m0.1-start_0_0_1_0_");
  EXPECT_EQ(runs[0].axes[0].second, "0.1");
  EXPECT_EQ(runs[0].overrides[1], "mission.start=[0, 0, 1, 0]");
}

TEST(Sweep, ReportsEveryProblemOfTheFileWithLineAndKey) {
  const fs::path dir = Fresh("bad");
  const fs::path file = WriteFile(dir / "bad.yaml",
                                  "base: missing.yaml\n"              // 1
                                  "axis: {}\n"                        // 2
                                  "set: [1, 2]\n"                     // 3
                                  "axes:\n"                           // 4
                                  "  seed: [5..1]\n"                  // 5
                                  "  map.type: []\n"                  // 6
                                  "  sensor.rate_hz: 10\n"            // 7
                                  "  world:\n"                        // 8
                                  "    a/b: {}\n"                     // 9
                                  "    c: {bsae: x.yaml}\n"           // 10
                                  "  mission.max_time_s: [1, 1]\n");  // 11
  try {
    LoadSweep(file);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string text = e.what();
    EXPECT_THAT(text, HasSubstr("bad.yaml:1:7: base: no such config file"));
    EXPECT_THAT(text, HasSubstr("bad.yaml:2:1: axis: unknown key 'axis' (did you mean 'axes'?)"));
    EXPECT_THAT(text, HasSubstr("bad.yaml:3:6: set: expected a map of config key paths"));
    EXPECT_THAT(text, HasSubstr("axes.seed: a range A..B needs A <= B"));
    EXPECT_THAT(text, HasSubstr("axes.map.type: an axis needs at least one value"));
    EXPECT_THAT(text, HasSubstr("bad.yaml:7:19: axes.sensor.rate_hz: an axis is a list of values"));
    EXPECT_THAT(text, HasSubstr("axes.world.a/b: a variant's name goes into folder names"));
    EXPECT_THAT(text, HasSubstr("axes.world.c.bsae: unknown key 'bsae' (did you mean 'base'?)"));
    EXPECT_THAT(text, HasSubstr("axes.mission.max_time_s: two values of the axis have the label 'max_time_s1'"));
  }
}

TEST(Sweep, LimitsItsRunsAndTheDigitsOfARange) {
  const fs::path dir = Fresh("limits");
  WriteFile(dir / "base.yaml", "seed: 1\n");
  // 1000 x 1000 runs: Expand would have made them all, a million RunSpecs.
  EXPECT_THAT(
      [&] { LoadSweep(WriteFile(dir / "big.yaml", "base: base.yaml\naxes: {seed: [1..1000], a.b: [1..1000]}\n")); },
      ThrowsMessage<ConfigError>(HasSubstr("big.yaml:2:7: axes: the axes make over 100000 runs")));
  // A bound past long long threw std::out_of_range (no file, no key); now it is a plain value.
  const Sweep sweep =
      LoadSweep(WriteFile(dir / "digits.yaml", "base: base.yaml\naxes: {seed: [99999999999999999999..1]}\n"));
  ASSERT_EQ(sweep.axes.at(0).values.size(), 1u);
  EXPECT_EQ(sweep.axes[0].values[0].overrides.at(0), "seed=99999999999999999999..1");
}

TEST(Sweep, DuplicateKeysAndAMissingFileAreErrors) {
  const fs::path dir = Fresh("dup");
  WriteFile(dir / "base.yaml", "seed: 1\n");
  try {
    LoadSweep(WriteFile(dir / "dup.yaml", "base: base.yaml\naxes:\n  seed: [1]\n  seed: [2]\n"));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("dup.yaml:4:3: axes.seed: duplicate key 'seed'"));
  }
  EXPECT_THROW(LoadSweep(dir / "nope.yaml"), ConfigError);
  // No base anywhere.
  try {
    LoadSweep(WriteFile(dir / "nobase.yaml", "axes: {seed: [1, 2]}\n"));
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("base: missing"));
  }
}

TEST(Manifest, RoundTripsWithRunDirectoriesRelativeToItsFolder) {
  SweepFolder folder;
  const fs::path out = folder.dir / "out";
  fs::create_directories(out);
  const std::vector<RunSpec> runs = Expand(LoadSweep(folder.sweep), out);
  WriteManifest(out, runs);
  std::ifstream in(ManifestPath(out));
  std::string first;
  std::getline(in, first);
  EXPECT_THAT(first, HasSubstr("\"run_dir\":\"runs/first-octree-seed1\""));
  const std::vector<RunSpec> back = ReadManifest(ManifestPath(out));
  ASSERT_EQ(back.size(), runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(back[i].id, runs[i].id);
    EXPECT_TRUE(back[i].SameRun(runs[i]));
    EXPECT_EQ(back[i].axes, runs[i].axes);
    EXPECT_EQ(back[i].run_dir, runs[i].run_dir);
  }
  // A moved sweep folder still finds its runs.
  const fs::path moved = folder.dir / "moved";
  fs::rename(out, moved);
  EXPECT_EQ(ReadManifest(ManifestPath(moved))[0].run_dir,
            fs::absolute(moved / "runs" / "first-octree-seed1").lexically_normal());
  EXPECT_TRUE(ReadManifest(folder.dir / "none.jsonl").empty());
  WriteFile(folder.dir / "broken.jsonl", "{\"id\": 1}\n");
  EXPECT_THROW(ReadManifest(folder.dir / "broken.jsonl"), RuntimeError);
}

TEST(Manifest, ARunThatChangedUnderTheSameIdIsAnError) {
  SweepFolder folder;
  std::vector<RunSpec> runs = Expand(LoadSweep(folder.sweep), folder.dir);
  std::vector<RunSpec> grown = runs;
  grown.push_back(runs[0]);
  grown.back().id = "new-run";
  EXPECT_NO_THROW(CheckCompatible(runs, grown, "m.jsonl"));  // more runs: fine
  EXPECT_NO_THROW(CheckCompatible(grown, runs, "m.jsonl"));  // fewer: fine
  std::vector<RunSpec> changed = runs;
  changed[2].overrides.back() = "seed=9";
  try {
    CheckCompatible(runs, changed, "m.jsonl");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("run 'first-octree-seed3' was"));
    EXPECT_THAT(e.what(), HasSubstr("--set seed=9"));
  }
}

TEST(RunStates, AreReadFromTheSummary) {
  const fs::path dir = Fresh("states");
  EXPECT_EQ(StateOf(dir), RunState::kMissing);
  WriteFile(dir / "summary.json", "{\"termination\": ");
  EXPECT_EQ(StateOf(dir), RunState::kUnreadable);
  WriteFile(dir / "summary.json", "{\"termination\": \"interrupted\"}");
  EXPECT_EQ(StateOf(dir), RunState::kInterrupted);
  WriteFile(dir / "summary.json", "{\"termination\": \"error\"}");
  EXPECT_EQ(StateOf(dir), RunState::kFailed);
  for (const char* done : {"no_frontiers", "time_limit", "stuck"}) {
    WriteFile(dir / "summary.json", std::string("{\"termination\": \"") + done + "\"}");
    EXPECT_EQ(StateOf(dir), RunState::kComplete) << done;
  }
}

// A run whose disk filled: its summary vouches for rows its files do not hold (fewer, more, or
// a garbled last row of the same count), so it is no result and the sweep redoes it.
TEST(RunStates, ARunWhoseFilesDisagreeWithItsSummaryIsInconsistent) {
  const fs::path dir = Fresh("inconsistent");
  const std::string rows = "t_s,x\n0.1,1\n0.2,2\n";
  WriteFile(dir / "timeseries.csv", rows);
  const auto summary = [&](int n, std::size_t bytes) {
    WriteFile(dir / "summary.json", "{\"termination\": \"time_limit\", \"files\": {\"timeseries.csv\": {\"rows\": " +
                                        std::to_string(n) + ", \"bytes\": " + std::to_string(bytes) + "}}}");
  };
  summary(2, rows.size());
  EXPECT_EQ(StateOf(dir), RunState::kComplete);
  summary(3, rows.size() + 6);
  EXPECT_EQ(StateOf(dir), RunState::kInconsistent);
  WriteFile(dir / "timeseries.csv", "t_s,x\n0.1,1\n0.2,2.0.2,2\n");  // a garbled row, counts equal
  summary(2, rows.size());
  EXPECT_EQ(StateOf(dir), RunState::kInconsistent);
  const nlohmann::json vouched = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  EXPECT_THAT(FilesDisagree(dir, vouched), HasSubstr("timeseries.csv holds 2 rows in 24 bytes; summary.json vouches "
                                                     "for 2 in 18"));
  fs::remove(dir / "timeseries.csv");
  EXPECT_THAT(FilesDisagree(dir, vouched), HasSubstr("timeseries.csv is missing"));
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

RunSpec Spec(const fs::path& dir, const std::string& id) {
  RunSpec run;
  run.id = id;
  run.config = "/configs/it's here.yaml";
  run.overrides = {"mission.start=[0, 0, 1, 0]", "world.name=a b'c"};
  run.run_dir = dir / "runs" / id;
  return run;
}

TEST(JobFiles, ShellLinesPassEveryArgumentIntact) {
  const fs::path dir = Fresh("shell");
  const RunSpec run = Spec(dir, "r1");
  // /bin/echo stands in for mavex: the log holds the arguments it received.
  ASSERT_EQ(std::system(("env -u MAVEX sh " + EmitGnuParallel({run}, dir, "/bin/echo").string()).c_str()), 0);
  const std::string expected = "run /configs/it's here.yaml --out " + run.run_dir.string() +
                               " --force --set mission.start=[0, 0, 1, 0] --set world.name=a b'c\n";
  EXPECT_EQ(ReadText(dir / "runs" / "r1" / "run.log"), expected);
  // MAVEX swaps the executable without editing the job list.
  fs::remove(dir / "runs" / "r1" / "run.log");
  ASSERT_EQ(std::system(("MAVEX=/bin/echo sh " + EmitGnuParallel({run}, dir, "/nonexistent/mavex").string()).c_str()),
            0);
  EXPECT_EQ(ReadText(dir / "runs" / "r1" / "run.log"), expected);
}

TEST(JobFiles, TheSlurmArrayTaskRunsItsLineOfTheJobList) {
  const fs::path dir = Fresh("slurm");
  const fs::path script = EmitSlurm({Spec(dir, "r1"), Spec(dir, "r2")}, dir, "/bin/echo", "mavex-test", 1);
  const std::string text = ReadText(script);
  EXPECT_THAT(text, HasSubstr("#SBATCH --array=1-2%1\n"));
  EXPECT_THAT(text, HasSubstr("#SBATCH --job-name=mavex-test\n"));
  ASSERT_EQ(std::system(("env -u MAVEX SLURM_ARRAY_TASK_ID=2 bash " + script.string()).c_str()), 0);
  EXPECT_FALSE(fs::exists(dir / "runs" / "r1" / "run.log"));
  EXPECT_THAT(ReadText(dir / "runs" / "r2" / "run.log"), HasSubstr("--out " + (dir / "runs" / "r2").string()));
  EXPECT_NE(std::system(("SLURM_ARRAY_TASK_ID=3 bash " + script.string() + " 2>/dev/null").c_str()),
            0);  // no such line
}

// A stand-in for `mavex run` that writes a summary into its --out folder (argv[4]).
fs::path FakeMavex(const fs::path& dir, const std::string& body) {
  const fs::path exe = WriteFile(dir / "fake_mavex.sh", "#!/bin/sh\nout=\"$4\"\n" + body + "\n");
  fs::permissions(exe, fs::perms::owner_all);
  return exe;
}

TEST(Runner, RunsEveryRunWithNWorkersAndReportsHowEachEnded) {
  const fs::path dir = Fresh("runner");
  const fs::path exe = FakeMavex(dir,
                                 "echo \"ran $*\"\n"
                                 "case \"$out\" in *bad*) exit 3;; esac\n"
                                 "echo '{\"termination\": \"no_frontiers\"}' > \"$out/summary.json\"");
  std::vector<RunSpec> runs;
  for (const char* id : {"a", "b", "bad", "c", "d"}) runs.push_back(Spec(dir, id));
  std::vector<std::string> seen;
  int failures = 0;
  RunnerOptions options;
  options.jobs = 2;
  options.mavex = exe;
  const RunnerResult result = RunAll(runs, options, [&](const RunOutcome& o) {
    seen.push_back(o.run->id);
    if (o.state != RunState::kComplete) {
      ++failures;
      EXPECT_EQ(o.exit_code, 3);
    }
  });
  EXPECT_EQ(result.finished, 5);
  EXPECT_EQ(result.complete, 4);
  EXPECT_EQ(failures, 1);
  EXPECT_EQ(seen.size(), 5u);
  EXPECT_THAT(ReadText(dir / "runs" / "c" / "run.log"), HasSubstr("ran run /configs/it's here.yaml --out"));
}

TEST(Runner, AnInterruptEndsTheRunningRunsAtOnce) {
  const fs::path dir = Fresh("runner_stop");
  const fs::path exe = FakeMavex(dir, "exec sleep 30");
  std::vector<RunSpec> runs;
  for (const char* id : {"a", "b", "c"}) runs.push_back(Spec(dir, id));
  std::atomic<bool> stop{false};
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop.store(true);
  });
  RunnerOptions options;
  options.jobs = 2;
  options.mavex = exe;
  options.interrupt = &stop;
  const auto start = std::chrono::steady_clock::now();
  int signalled = 0;
  const RunnerResult result = RunAll(runs, options, [&](const RunOutcome& o) { signalled += o.signal == SIGTERM; });
  stopper.join();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
  EXPECT_TRUE(result.interrupted);
  EXPECT_EQ(result.finished, 2);  // the third never started
  EXPECT_EQ(signalled, 2);
  EXPECT_FALSE(fs::exists(dir / "runs" / "c"));
}

}  // namespace
}  // namespace mavex::experiments
