// What a run directory promises (docs/reliability.md): nothing in it claims more than it holds.
// A write that fails ends the run as an error naming the file; a directory another run is
// writing, or one that holds a finished run, is not written over without --force.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "cli_support.h"
#include "mavex/experiments/sweep.h"

namespace {

using ::testing::HasSubstr;
using namespace mavex_test;

// The disk fills mid-run: `ulimit -f` (512-byte blocks in Debian's sh) lets the files grow to
// 16 KiB, then every write past it fails (EFBIG). The run ends `error`, exit 3, naming the file;
// its summary vouches only for the rows written whole, and a sweep or report takes it for no
// result.
TEST(CliReliability, ADiskThatFillsMidRunEndsItAsAnErrorNamingTheFile) {
  const fs::path dir = FreshDir("disk_full");
  const Outcome o = Shell("ulimit -f 32; MAVEX_PLUGIN_PATH= " MAVEX_EXE " run " + kSmallRun + " --out " + dir.string());
  EXPECT_EQ(o.code, 3) << o.output;
  EXPECT_THAT(o.output, HasSubstr(": cannot write (File too large)"));
  const nlohmann::json s = ReadJson(dir / "summary.json");
  EXPECT_EQ(s["termination"], "error");
  EXPECT_THAT(s["termination_detail"].get<std::string>(), HasSubstr("cannot write (File too large)"));
  EXPECT_EQ(mavex::experiments::StateOf(dir), mavex::experiments::RunState::kFailed);
  for (const char* name : {"timeseries.csv", "trajectory.tum", "iterations.csv"}) {
    const std::int64_t rows = s["files"][name]["rows"];
    EXPECT_LE(rows + 1, static_cast<std::int64_t>(Lines(dir / name).size())) << name;
    EXPECT_LE(s["files"][name]["bytes"].get<std::int64_t>(), static_cast<std::int64_t>(fs::file_size(dir / name)));
  }
  const Outcome report = Mavex("report " + dir.string() + " --out " + FreshDir("disk_full_report").string());
  EXPECT_NE(report.code, 0);
  EXPECT_THAT(report.output, HasSubstr("failed"));
}

TEST(CliReliability, AFinishedRunIsReplacedOnlyWithForce) {
  const fs::path dir = FreshDir("force");
  ASSERT_EQ(Mavex("run " + kSmallRun + " --set mission.max_time_s=2 --out " + dir.string()).code, 0);
  const std::string before = ReadJson(dir / "summary.json").dump();
  const Outcome again = Mavex("run " + kSmallRun + " --set mission.max_time_s=3 --out " + dir.string());
  EXPECT_EQ(again.code, 2) << again.output;
  EXPECT_THAT(again.output, HasSubstr(dir.string() + " holds a finished run (summary.json)"));
  EXPECT_THAT(again.output, HasSubstr("--force"));
  EXPECT_EQ(ReadJson(dir / "summary.json").dump(), before);  // nothing written over
  const Outcome forced = Mavex("run " + kSmallRun + " --set mission.max_time_s=3 --out " + dir.string() + " --force");
  ASSERT_EQ(forced.code, 0) << forced.output;
  EXPECT_DOUBLE_EQ(ReadJson(dir / "summary.json")["sim_time_s"].get<double>(), 3.0);
}

// Two runs into one --out: the second is refused while the first holds the directory's lock
// (the test holds it as a run would).
TEST(CliReliability, ARunDirectoryAnotherRunIsWritingIsRefused) {
  const fs::path dir = FreshDir("locked");
  fs::create_directories(dir);
  const int fd = ::open((dir / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const Outcome o = Mavex("run " + kSmallRun + " --set mission.max_time_s=2 --out " + dir.string());
  ::close(fd);
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("another mavex run is writing this run directory"));
  EXPECT_FALSE(fs::exists(dir / "timeseries.csv"));
  EXPECT_EQ(Mavex("run " + kSmallRun + " --set mission.max_time_s=2 --out " + dir.string()).code, 0);
}

// A free sphere that would free walls, or a safety radius that blows it up (2 x 100 m at 0.2 m
// voxels: 4.4 GB after 10 minutes), is a config error naming the setting, before anything runs.
TEST(CliReliability, AStartSphereThatWouldFreeSolidSpaceIsRefused) {
  const fs::path dir = FreshDir("free_sphere");
  Outcome o = Mavex("run " + kSmallRun + " --set mission.start_free_radius_m=10 --out " + dir.string());
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("mission.start_free_radius_m"));
  EXPECT_THAT(o.output, HasSubstr("10.0 m reaches past the nearest surface"));
  EXPECT_FALSE(fs::exists(dir));
  o = Mavex("run " + kSmallRun + " --set vehicle.safety_radius_m=100 --out " + dir.string());
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("vehicle.safety_radius_m"));
  EXPECT_FALSE(fs::exists(dir));
  // Within the clearance it is allowed.
  o = Mavex("run " + kSmallRun + " --set mission.start_free_radius_m=0.5 --set mission.max_time_s=1 --out " +
            dir.string());
  EXPECT_EQ(o.code, 0) << o.output;
}

// The reproduction: a plugin library cut short crashed every command (Bus error, 135).
TEST(CliReliability, ATruncatedPluginLibraryIsAPluginErrorNotACrash) {
  const fs::path dir = FreshDir("truncated_plugin");
  fs::create_directories(dir);
  const fs::path probe = fs::path(MAVEX_PROBE_DIR) / "probe_good" / "libprobe_good.so";
  ASSERT_EQ(Shell("head -c 20000 " + probe.string() + " > " + (dir / "libx.so").string()).code, 0);
  const Outcome o = Shell("MAVEX_PLUGIN_PATH=" + dir.string() + " " MAVEX_EXE " plugins");
  EXPECT_EQ(o.code, 3) << o.output;
  EXPECT_THAT(o.output, HasSubstr((dir / "libx.so").string() + ": not a shared library of this machine: truncated"));
}

// `validate` (and a sweep's pre-check) checks what `run` will: the world file and its meshes,
// the start, the ground truth's size. Each used to pass as valid, and the sweep ran and failed
// every run (exit 3).
TEST(CliReliability, ValidateAndASweepsPreCheckOpenTheWorld) {
  const fs::path world =
      Write("negative_box.yaml",
            "format: mav-worlds/v1\nname: bad\nexploration_bounds_m: {min: [-3, -3, 0], max: [3, 3, 2]}\n"
            "elements:\n  - {id: b, type: box, pose: [0, 0, 1, 0, 0, 0], size: [1, -1, 1]}\n");
  const fs::path missing_mesh = Write(
      "missing_mesh.yaml", "format: mav-worlds/v1\nname: bad\nelements:\n  - {id: m, type: mesh, file: nowhere.obj}\n");
  for (const fs::path& bad : {world, missing_mesh}) {
    const Outcome o = Mavex("validate " + kSmallRun + " --set world.file=" + bad.string());
    EXPECT_EQ(o.code, 2) << bad << ": " << o.output;
    EXPECT_THAT(o.output, HasSubstr(bad.filename().string())) << o.output;
  }
  Outcome o = Mavex("validate " + kSmallRun + " --set 'mission.start=[-2.95,0,1.2,0]'");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("closer than vehicle.body_radius_m"));
  o = Mavex("validate " + kSmallRun + " --set map.resolution_m=0.005");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("map.resolution_m 0.005 m makes the ground truth"));
  o = Mavex("validate " + kSmallRun);
  EXPECT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("world two_rooms loaded (108 triangles), start clear, ground truth"));
  // A sweep with one such run runs nothing and exits 2.
  const fs::path sweep =
      Write("bad_world_sweep.yaml", "name: bad_world\nbase: " + kSmallRun + "\naxes:\n  world.file: [" +
                                        fs::path(MAVEX_SOURCE_DIR "/tests/data/worlds/two_rooms.yaml").string() + ", " +
                                        world.string() + "]\n");
  const fs::path out = FreshDir("bad_world_sweep");
  o = Mavex("sweep " + sweep.string() + " --out " + out.string());
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("negative_box.yaml"));
  EXPECT_FALSE(fs::exists(out / "runs"));
}

// A plugin that misbehaves mid-run: one that hangs (deaf to its stop condition) is ended by the
// watchdog after mission.plugin_timeout_s, or 0.5 s after Ctrl-C; one that gives a NaN path by
// the interface's post-conditions. Each run ends with a summary that names the plugin and
// vouches for what its files hold.
TEST(CliReliability, APluginThatHangsOrGivesGarbageEndsTheRunNamingIt) {
  const std::string probes = std::string(MAVEX_PROBE_DIR) + "/probe_failing_selector";
  const std::string selector =
      " --set plugin_paths=[" + probes + "] --set 'goal_selector={type: probe_misbehaving_selector";
  const std::string named = "goal_selector (probe_misbehaving_selector, " + probes + "/libprobe_failing_selector.so)";
  const fs::path log_dir = FreshDir("misbehaving_log");
  fs::create_directories(log_dir);
  const std::string log = (log_dir / "stderr").string();
  struct Case {
    std::string name, set, shell_tail, termination, says;
    int code;
  };
  const std::vector<Case> cases = {
      {"hang", selector + ", behaviour: hang}' --set mission.plugin_timeout_s=1", "", "error",
       named + " Select did not return within 1.0 s (mission.plugin_timeout_s)", 3},
      {"hang_interrupted", selector + ", behaviour: hang}' 2> " + log,  // Ctrl-C once it hangs
       " & pid=$!; i=0; until grep -q 'hangs now' " + log + " || [ $i -ge 1200 ]; do sleep 0.1; i=$((i+1)); done; " +
           "kill -INT $pid; wait $pid; rc=$?; cat " + log + "; (exit $rc)",
       "interrupted", "interrupted by a signal; " + named + " Select had not returned 0.5 s later", 130},
      {"nan_path", selector + ", behaviour: nan_path}'", "", "error",
       named + ": GoalSelector::Select: the plugin broke its contract: found goal's path: a waypoint is not finite", 3},
  };
  for (const Case& c : cases) {
    const fs::path dir = FreshDir("misbehaving_" + c.name);
    const auto start = std::chrono::steady_clock::now();
    const Outcome o = Shell("(MAVEX_PLUGIN_PATH= " MAVEX_EXE " run " + kSmallRun + c.set + " --out " + dir.string() +
                            c.shell_tail + "; echo \"rc=$?\")");
    const double s_taken = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_THAT(o.output, HasSubstr("rc=" + std::to_string(c.code))) << c.name << ": " << o.output;
    EXPECT_THAT(o.output, HasSubstr(c.says)) << c.name;
    EXPECT_LT(s_taken, 20.0) << c.name;
    const nlohmann::json s = ReadJson(dir / "summary.json");
    EXPECT_EQ(s["termination"], c.termination) << c.name;
    EXPECT_THAT(s["termination_detail"].get<std::string>(), HasSubstr(c.says)) << c.name;
    EXPECT_EQ(s["planning_iterations"], 1) << c.name;  // the selection that returned well
    EXPECT_EQ(mavex::experiments::FilesDisagree(dir, s), "") << c.name;
  }
}

// The smaller cases: a seed too large for the command line (it was clamped to 2^63 - 1 there,
// and refused in a file), a folder given as the world file (it "did not exist").
TEST(CliReliability, ASeedOrAWorldFileOutOfRangeIsNamedAsInAFile) {
  Outcome o = Mavex("run " + kSmallRun + " --seed 99999999999999999999999 --out " + FreshDir("huge_seed").string());
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("seed: expected an integer, got '99999999999999999999999'"));
  o = Mavex("validate " + kSmallRun + " --set world.file=" + fs::temp_directory_path().string());
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("' is a folder, not a mav-worlds/v1 world file"));
}

// A region that is all solid: `mavex world` reported 70.4 m^3 explorable, the inside of the solid.
TEST(CliReliability, AnAllSolidRegionHasNothingToExplore) {
  const fs::path solid = Write("all_solid.yaml",
                               "format: mav-worlds/v1\nname: solid\nexploration_bounds_m: {min: [-3, -3, 0], max: [3, "
                               "3, 2.5]}\nelements:\n  - {id: block, type: box, pose: [0, 0, 1.25, 0, 0, 0], size: "
                               "[8, 8, 4]}\n");
  Outcome o = Mavex("world " + solid.string());
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("no point of the exploration bounds tried is in free space"));
  o = Mavex("world " + solid.string() + " --start 0 0 1.2");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("--start: the start [0.0, 0.0, 1.2] is inside a solid of the world"));
  o = Mavex("validate " + kSmallRun + " --set world.file=" + solid.string() + " --set 'mission.start=[0,0,1.2,0]'");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_THAT(o.output, HasSubstr("is inside a solid of the world"));
}

// In-range values that gave misleading results: each is refused naming the setting, or warned of.
TEST(CliReliability, SensorValuesThatMisleadAreRefusedOrWarnedOf) {
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"sensor.rate_hz=1e-9", "sensor.rate_hz: expected a number in [0.1, 1000]"},  // reported 1e9 s simulated
      {"sensor.fx_px=1e-300 --set sensor.fy_px=1", "sensor.fx_px: gives a field of view of 180.0 deg"},
      {"sensor.width_px=16384 --set sensor.height_px=16384", "at most 16.777216 million (4096 x 4096)"},  // bad_alloc
      {"mission.max_time_s=1e9", "makes 5e+09 frames; a run needs at least 1 and at most 10.0 million"},
      // Its replay grid reached 570 m sideways at 5 m: std::bad_alloc, exit 3.
      {"sensor.hfov_deg=179", "the replay's grid (the bounds grown by the camera's field of view at sensor.range_m)"},
  };
  for (const auto& [set, says] : refused) {
    const Outcome o = Mavex("validate " + kSmallRun + " --set " + set);
    EXPECT_EQ(o.code, 2) << set << ": " << o.output;
    EXPECT_THAT(o.output, HasSubstr(says)) << set;
  }
  // A 1 x 1 camera "explored" 100 % faster than a 64 x 48 one: projective integration freed walls.
  const fs::path coarse = FreshDir("one_pixel"), fine = FreshDir("one_pixel_anchor");
  const Outcome o =
      Mavex("run " + kSmallRun + " --set sensor.width_px=1 --set sensor.height_px=1 --out " + coarse.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_THAT(o.output, HasSubstr("warning: sensor: a pixel at the image centre spans"));
  ASSERT_EQ(Mavex("run " + kSmallRun + " --out " + fine.string()).code, 0);
  const nlohmann::json a = ReadJson(fine / "summary.json"), b = ReadJson(coarse / "summary.json");
  EXPECT_GT(b["false_free_voxels"].get<double>(), 2.0 * a["false_free_voxels"].get<double>());
  EXPECT_GT(b["false_occupied_voxels"].get<double>(), a["false_occupied_voxels"].get<double>());
}

// Ctrl-C during a long phase before the first frame (a ground truth of 60 million voxels takes a
// minute here) ends the run within a second, with nothing left that claims a result.
TEST(CliReliability, CtrlCDuringTheGroundTruthEndsTheRunWithinASecond) {
  const fs::path dir = FreshDir("interrupt_ground_truth");
  const Outcome o = Shell("(MAVEX_PLUGIN_PATH= " MAVEX_EXE " run " + kSmallRun +
                          " --set metrics.resolution_m=0.012 --out " + dir.string() +
                          " & pid=$!; sleep 1.5; kill -INT $pid; t=$(date +%s%N); wait $pid; rc=$?; "
                          "echo \"rc=$rc ms=$(( ($(date +%s%N) - t) / 1000000 ))\")");
  EXPECT_THAT(o.output, HasSubstr("interrupted by a signal while building the ground truth")) << o.output;
  EXPECT_THAT(o.output, HasSubstr("rc=3 ")) << o.output;
  const std::size_t at = o.output.find("ms=");
  ASSERT_NE(at, std::string::npos) << o.output;
  EXPECT_LT(std::stoi(o.output.substr(at + 3)), 1000) << o.output;
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

}  // namespace
