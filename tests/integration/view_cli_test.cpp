// `mavex view` end to end: a run's replay, its page, and the page in a real browser (Debian's
// headless Chromium, software WebGL) through scripts/view_in_chromium.sh.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <regex>

#include "cli_support.h"

namespace {

using namespace mavex_test;
using ::testing::HasSubstr;

// Occupied voxels of a saved map.bt, pruned leaves counted by the voxels they stand for.
std::int64_t OccupiedVoxels(const fs::path& file) {
  octomap::OcTree tree(0.1);
  if (!tree.readBinary(file.string())) return -1;
  std::int64_t count = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (tree.isNodeOccupied(*it)) count += std::llround(std::pow(it.getSize() / tree.getResolution(), 3));
  }
  return count;
}

TEST(CliView, ARunsPageOpensInChromiumAndShowsWhatTheRunRecorded) {
  const fs::path dir = FreshDir("view_run");
  const Outcome run = Mavex("run " + kSmallRun + " --out " + dir.string());
  ASSERT_EQ(run.code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("replay            mavex view " + dir.string()));  // the run says how to see it
  for (const char* file : {"meta.json", "map_changes.bin", "iterations.jsonl"})
    EXPECT_TRUE(fs::is_regular_file(dir / "replay" / file)) << file;
  const Outcome view = Mavex("view " + dir.string());
  ASSERT_EQ(view.code, 0) << view.output;
  const fs::path page = dir / "replay.html";
  ASSERT_TRUE(fs::is_regular_file(page));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(view.output, m, std::regex("([0-9]+) occupied voxels at the end"))) << view.output;
  const std::int64_t occupied = std::stoll(m[1]);
  EXPECT_EQ(occupied, OccupiedVoxels(dir / "map.bt"));  // the replay ends on the saved map

  const Outcome check = Shell(MAVEX_SOURCE_DIR "/scripts/view_in_chromium.sh selftest " + page.string());
  ASSERT_EQ(check.code, 0) << check.output;
  const nlohmann::json self = nlohmann::json::parse(check.output);
  const nlohmann::json summary = ReadJson(dir / "summary.json");
  EXPECT_EQ(self["frames"][0], summary["frames"]);
  EXPECT_EQ(self["iterations"][0], summary["planning_iterations"]);
  // At the last frame the page shows the saved map's occupied voxels.
  EXPECT_EQ(self["last"][0]["frame"].get<long>() + 1, summary["frames"].get<long>());
  EXPECT_EQ(self["last"][0]["occupied"].get<std::int64_t>(), occupied);
  // Stepped to an iteration's frame, it shows that iteration and its candidates.
  const std::vector<std::string> iterations = Lines(dir / "replay" / "iterations.jsonl");
  const std::size_t k = self["stepped"]["index"].get<std::size_t>();
  ASSERT_LT(k, iterations.size());
  const nlohmann::json it = nlohmann::json::parse(iterations[k]);
  const nlohmann::json& shown = self["stepped"]["state"][0];
  EXPECT_EQ(shown["iteration"], it["iteration"]);
  EXPECT_EQ(shown["candidates"].get<std::size_t>(), it["candidates"].size());
  EXPECT_EQ(shown["frame"], it["frame"]);
  if (k + 1 < iterations.size()) {
    EXPECT_EQ(self["next"][0]["iteration"], nlohmann::json::parse(iterations[k + 1])["iteration"]);
  }
  // The canvas is drawn on: more than 2 % of its pixels differ from the background.
  EXPECT_GT(self["litPixels"].get<double>(), 0.02 * self["pixels"].get<double>());

  const fs::path shot = dir / "replay.png";
  const Outcome screenshot =
      Shell(MAVEX_SOURCE_DIR "/scripts/view_in_chromium.sh screenshot " + page.string() + " " + shot.string());
  ASSERT_EQ(screenshot.code, 0) << screenshot.output;
  std::ifstream png(shot, std::ios::binary);
  char magic[8] = {};
  png.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_GT(fs::file_size(shot), 20'000u);  // one flat colour compresses to a few kB
}

TEST(CliView, RecordingChangesNothingOfTheRunAndCanBeSwitchedOff) {
  const fs::path on = FreshDir("view_on"), off = FreshDir("view_off");
  ASSERT_EQ(Mavex("run " + kSmallRun + " --out " + on.string()).code, 0);
  ASSERT_EQ(Mavex("run " + kSmallRun + " --out " + off.string() + " --set output.recording=false").code, 0);
  EXPECT_TRUE(fs::is_directory(on / "replay"));
  EXPECT_FALSE(fs::exists(off / "replay"));
  EXPECT_EQ(Lines(on / "trajectory.tum"), Lines(off / "trajectory.tum"));
  const Outcome view = Mavex("view " + off.string());
  EXPECT_EQ(view.code, 3);
  EXPECT_THAT(view.output, HasSubstr(off.string() + ": no replay/ folder"));
  EXPECT_THAT(view.output, HasSubstr("output.recording"));
  EXPECT_FALSE(fs::exists(off / "replay.html"));
  const Outcome missing = Mavex("view " + (off / "nowhere").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_THAT(missing.output, HasSubstr("nowhere"));
}

}  // namespace
