// `mavex sweep` and `mavex report` end to end (docs/experiments.md): a killed sweep resumes,
// GNU parallel runs the same manifest to the same summaries, the report writes every table and plot.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <map>
#include <sstream>
#include <thread>

#include "cli_support.h"

namespace {

using ::testing::HasSubstr;
using namespace mavex_test;

const std::string kTwoWorlds = MAVEX_SOURCE_DIR "/tests/data/sweeps/two_worlds.yaml";

std::string ReadText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

bool Complete(const fs::path& run_dir) {
  std::ifstream in(run_dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
  if (s.is_discarded() || !s.contains("termination")) return false;
  const std::string t = s["termination"];
  return t == "no_frontiers" || t == "time_limit" || t == "stuck";
}

std::vector<fs::path> RunDirs(const fs::path& out) {
  std::vector<fs::path> dirs;
  if (!fs::exists(out / "runs")) return dirs;
  for (const auto& item : fs::directory_iterator(out / "runs")) dirs.push_back(item.path());
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

int CountComplete(const fs::path& out) {
  int n = 0;
  for (const fs::path& dir : RunDirs(out)) n += Complete(dir);
  return n;
}

// `mavex sweep ...` in the background; returns its pid.
pid_t StartSweep(const std::vector<std::string>& args) {
  std::vector<std::string> all{MAVEX_EXE, "sweep"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);  // its own process group with its runs, so the test can freeze them all
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    setenv("MAVEX_PLUGIN_PATH", "", 1);
    execv(argv[0], argv.data());
    _exit(127);
  }
  if (pid > 0) setpgid(pid, pid);  // also here: the child may not have run yet
  return pid;
}

// The processes of process group `group` that are not stopped, from /proc/<pid>/stat
// ("pid (comm) state ppid pgrp ...").
int RunningInGroup(pid_t group) {
  int running = 0;
  for (const auto& item : fs::directory_iterator("/proc")) {
    const std::string name = item.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(item.path() / "stat");
    const std::string stat((std::istreambuf_iterator<char>(in)), {});
    const size_t paren = stat.rfind(')');
    if (paren == std::string::npos) continue;
    std::istringstream rest(stat.substr(paren + 1));
    char state = 0;
    pid_t ppid = 0, pgrp = 0;
    rest >> state >> ppid >> pgrp;
    running += pgrp == group && state != 'T' && state != 't' && state != 'Z';
  }
  return running;
}

// SIGSTOP to the whole group, returning once every member has stopped.
void Freeze(pid_t group) {
  killpg(group, SIGSTOP);
  while (RunningInGroup(group) > 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

// Waits until `done(out)` holds, up to 120 s.
template <class F>
bool WaitFor(F done) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

TEST(CliSweep, AKilledSweepFinishesOnASecondCallWithoutRedoingFinishedRuns) {
  // Killed while a run is in its mission loop (its folder exists, without a map, which is written
  // after the loop). The sweep and its runs are frozen before the look, so that none moves on
  // between the look and the kill. A run frozen just past its loop still finishes despite the
  // SIGTERM, so the test tries again, in a fresh folder, when no run was caught in its loop.
  fs::path out;
  std::map<fs::path, std::pair<std::string, fs::file_time_type>> finished;
  std::vector<fs::path> unfinished;
  for (int attempt = 0; attempt < 3 && unfinished.empty(); ++attempt) {
    out = FreshDir("sweep_resume");
    const pid_t sweep = StartSweep({kTwoWorlds, "--out", out.string(), "--jobs", "2"});
    ASSERT_GT(sweep, 0);
    const auto under_way = [&] {
      if (CountComplete(out) < 3) return false;
      for (const fs::path& dir : RunDirs(out)) {
        if (!Complete(dir) && !fs::exists(dir / "map.bt") && !fs::exists(dir / "map.ply")) return true;
      }
      return false;
    };
    ASSERT_TRUE(WaitFor([&] {
      if (!under_way()) return false;
      Freeze(sweep);
      if (under_way()) return true;
      killpg(sweep, SIGCONT);
      return false;
    }));
    kill(sweep, SIGKILL);  // a crash: no chance to clean up
    int status = 0;
    waitpid(sweep, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    killpg(sweep, SIGCONT);  // its runs go on, to the SIGTERM the kernel sent them when it died
    // They end as `interrupted` and hold the folder's lock until then.
    {
      const int lock = open((out / ".sweep.lock").c_str(), O_RDWR);
      ASSERT_GE(lock, 0);
      ASSERT_EQ(flock(lock, LOCK_EX), 0);
      close(lock);
    }
    finished.clear();
    for (const fs::path& dir : RunDirs(out)) {
      if (Complete(dir)) {
        finished[dir] = {ReadText(dir / "summary.json"), fs::last_write_time(dir / "summary.json")};
      } else {
        unfinished.push_back(dir);
      }
    }
  }
  const int before = static_cast<int>(finished.size());
  ASSERT_GE(before, 3);
  ASSERT_LT(before, 12) << "the sweep ended before it was killed";
  ASSERT_FALSE(unfinished.empty()) << "in three tries, no run was in its loop when the sweep was killed";
  for (const fs::path& dir : unfinished) {
    if (fs::exists(dir / "summary.json")) {
      EXPECT_EQ(ReadJson(dir / "summary.json")["termination"], "interrupted") << dir;
    }
  }

  const Outcome second = Mavex("sweep " + kTwoWorlds + " --out " + out.string() + " --jobs 2");
  ASSERT_EQ(second.code, 0) << second.output;
  EXPECT_THAT(second.output, HasSubstr("12 runs (" + std::to_string(before) + " complete, " +
                                       std::to_string(12 - before) + " to run)"));
  EXPECT_THAT(second.output, HasSubstr("12 of 12 runs complete"));
  EXPECT_EQ(CountComplete(out), 12);
  for (const auto& [dir, kept] : finished) {
    EXPECT_EQ(ReadText(dir / "summary.json"), kept.first) << dir;
    EXPECT_EQ(fs::last_write_time(dir / "summary.json"), kept.second) << dir << " was run again";
    EXPECT_THAT(second.output, ::testing::Not(HasSubstr(dir.filename().string() + " ")));
  }
  for (const fs::path& dir : unfinished) EXPECT_TRUE(Complete(dir)) << dir;
  // The manifest lists every run with its axes.
  const std::vector<std::string> manifest = Lines(out / "manifest.jsonl");
  ASSERT_EQ(manifest.size(), 12u);
  const nlohmann::json first = nlohmann::json::parse(manifest[0]);
  EXPECT_EQ(first["id"], "two_rooms-octree-seed1");
  EXPECT_EQ(first["run_dir"], "runs/two_rooms-octree-seed1");
  EXPECT_EQ(first["axes"]["seed"], "1");
  // Nothing left to do.
  const Outcome third = Mavex("sweep " + kTwoWorlds + " --out " + out.string());
  EXPECT_EQ(third.code, 0) << third.output;
  EXPECT_THAT(third.output, HasSubstr("12 runs (12 complete, 0 to run)"));
}

TEST(CliSweep, SigtermStopsTheRunsAndExits130) {
  const fs::path out = FreshDir("sweep_sigterm");
  const pid_t sweep = StartSweep({kTwoWorlds, "--out", out.string(), "--jobs", "2"});
  ASSERT_TRUE(WaitFor([&] { return CountComplete(out) >= 1; }));
  kill(sweep, SIGTERM);
  int status = 0;
  waitpid(sweep, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_LT(CountComplete(out), 12);
  // When it returns, none of its runs is still going: the lock is free at once.
  const int lock = open((out / ".sweep.lock").c_str(), O_RDWR);
  EXPECT_EQ(flock(lock, LOCK_EX | LOCK_NB), 0);
  close(lock);
}

fs::path WriteSweep(const std::string& name, const std::string& yaml) {
  const fs::path file = fs::temp_directory_path() / "mavex_cli_test" / name;
  fs::create_directories(file.parent_path());
  std::ofstream(file) << yaml;
  return file;
}

bool IsPng(const fs::path& file) { return ReadText(file).rfind("\x89PNG\r\n\x1a\n", 0) == 0; }

TEST(CliSweep, GnuParallelRunsTheSameManifestToTheSameSummariesAndTheReportHasEveryPlot) {
  ASSERT_EQ(std::system("command -v parallel > /dev/null"), 0)
      << "GNU parallel is not installed (scripts/setup.sh installs it)";
  const fs::path sweep =
      WriteSweep("backends.yaml", "name: backends\nbase: " + kSmallRun + "\naxes:\n  map.type: [octree, block]\n");
  const fs::path direct = FreshDir("sweep_direct"), gnu = FreshDir("sweep_gnu");
  const Outcome a = Mavex("sweep " + sweep.string() + " --out " + direct.string() + " --jobs 2");
  ASSERT_EQ(a.code, 0) << a.output;
  const Outcome emit = Mavex("sweep " + sweep.string() + " --out " + gnu.string() + " --emit gnu-parallel --jobs 2");
  ASSERT_EQ(emit.code, 0) << emit.output;
  EXPECT_THAT(emit.output, HasSubstr("parallel --jobs 2"));
  EXPECT_EQ(Lines(gnu / "jobs.txt").size(), 2u);
  EXPECT_FALSE(fs::exists(gnu / "runs" / "octree" / "summary.json"));  // emitting runs nothing
  ASSERT_EQ(std::system(("MAVEX_PLUGIN_PATH= parallel --will-cite --jobs 2 < " + (gnu / "jobs.txt").string()).c_str()),
            0);
  for (const char* id : {"octree", "block"}) {
    ASSERT_TRUE(Complete(gnu / "runs" / id)) << ReadText(gnu / "runs" / id / "run.log");
    EXPECT_EQ(WithoutWallTimes(ReadJson(direct / "runs" / id / "summary.json")),
              WithoutWallTimes(ReadJson(gnu / "runs" / id / "summary.json")))
        << id;
  }
  const Outcome resume = Mavex("sweep " + sweep.string() + " --out " + gnu.string());
  EXPECT_THAT(resume.output, HasSubstr("2 runs (2 complete, 0 to run)"));
  // A finished run whose config.yaml is not today's effective config (as when a plugin's default
  // changed) is run again.
  std::ofstream(gnu / "runs" / "block" / "config.yaml", std::ios::app) << "# edited\n";
  const Outcome stale = Mavex("sweep " + sweep.string() + " --out " + gnu.string() + " --dry-run");
  EXPECT_THAT(stale.output, HasSubstr("2 runs (1 complete, 1 to run, of which 1 stale"));
  EXPECT_THAT(stale.output, HasSubstr("  stale       block"));
  // So is one made by other code: its config.yaml names another source id.
  const fs::path octree_config = gnu / "runs" / "octree" / "config.yaml";
  std::string text = ReadText(octree_config);
  const std::size_t at = text.find("(source ");
  ASSERT_NE(at, std::string::npos) << text.substr(0, 200);
  text.replace(at, text.find(')', at) - at, "(source other-code");
  std::ofstream(octree_config, std::ios::trunc) << text;
  const Outcome other_code = Mavex("sweep " + sweep.string() + " --out " + gnu.string() + " --dry-run");
  EXPECT_THAT(other_code.output, HasSubstr("2 runs (0 complete, 2 to run, of which 2 stale"));

  // Both folders in one report: the same axes, so two groups of two runs.
  const fs::path report = FreshDir("sweep_report");
  const Outcome r = Mavex("report " + direct.string() + " " + gnu.string() + " --out " + report.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("4 runs in 2 groups"));
  const std::string md = ReadText(report / "report.md");
  EXPECT_THAT(md, HasSubstr("| map.type | runs |"));
  EXPECT_THAT(md, HasSubstr("| octree | 2 | 2 no_frontiers |"));
  for (const char* plot : {"explored_volume", "coverage", "planning_time", "topdown"}) {
    EXPECT_TRUE(IsPng(report / (std::string(plot) + ".png"))) << plot;
    EXPECT_THAT(ReadText(report / (std::string(plot) + ".svg")), HasSubstr("<svg")) << plot;
    EXPECT_THAT(md, HasSubstr(std::string(plot) + ".png"));
  }
  EXPECT_THAT(ReadText(report / "summary.csv"), HasSubstr("octree,octree,explored_fraction,2,"));
}

TEST(CliSweep, BadSweepsAndChangedRunsAreConfigErrorsAndRunNothing) {
  const fs::path out = FreshDir("sweep_bad");
  const fs::path typo = WriteSweep("typo.yaml", "base: " + kSmallRun + "\naxes:\n  map.tpye: [octree]\n");
  const Outcome bad = Mavex("sweep " + typo.string() + " --out " + out.string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("typo.yaml: run 'octree'"));
  EXPECT_THAT(bad.output, HasSubstr("--set map.tpye=octree"));
  EXPECT_FALSE(fs::exists(out));
  const Outcome syntax =
      Mavex("sweep " + WriteSweep("syntax.yaml", "base: " + kSmallRun + "\naxes: {seed: 3}\n").string());
  EXPECT_EQ(syntax.code, 2);
  EXPECT_THAT(syntax.output, HasSubstr("syntax.yaml:2:14: axes.seed: an axis is a list of values"));
  EXPECT_EQ(Mavex("sweep /nonexistent.yaml").code, 2);
  EXPECT_EQ(Mavex("sweep " + typo.string() + " --emit condor").code, 2);

  // A folder whose manifest made the same id differently.
  const fs::path one = WriteSweep("one.yaml", "name: s\nbase: " + kSmallRun + "\naxes:\n  map.type: [block]\n");
  const fs::path two = WriteSweep(
      "two.yaml", "name: s\nbase: " + kSmallRun + "\nset: {mission.max_time_s: 30}\naxes:\n  map.type: [block]\n");
  ASSERT_EQ(Mavex("sweep " + one.string() + " --out " + out.string() + " --dry-run").code, 0);
  const Outcome changed = Mavex("sweep " + two.string() + " --out " + out.string());
  EXPECT_EQ(changed.code, 2) << changed.output;
  EXPECT_THAT(changed.output, HasSubstr("run 'block' was"));
  EXPECT_FALSE(fs::exists(out / "runs" / "block" / "summary.json"));
}

TEST(CliSweep, EveryShippedSweepIsValid) {
  int checked = 0;
  for (const auto& item : fs::directory_iterator(MAVEX_SOURCE_DIR "/configs/sweeps")) {
    if (item.path().extension() != ".yaml") continue;
    const fs::path out = FreshDir("shipped_" + item.path().stem().string());
    const Outcome o = Mavex("sweep " + item.path().string() + " --out " + out.string() + " --dry-run");
    EXPECT_EQ(o.code, 0) << item.path() << "\n" << o.output;
    EXPECT_THAT(o.output, HasSubstr("missing")) << item.path();  // every run listed, none run
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

TEST(CliReport, MissingFoldersAndFoldersWithoutRunsAreErrors) {
  EXPECT_EQ(Mavex("report /nonexistent").code, 2);
  const fs::path empty = FreshDir("report_empty");
  fs::create_directories(empty);
  const Outcome o = Mavex("report " + empty.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_THAT(o.output, HasSubstr("holds no sweep (manifest.jsonl) and no run directory (summary.json)"));
}

}  // namespace
