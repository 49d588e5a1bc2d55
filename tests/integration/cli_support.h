#pragma once
// Helpers of the CLI tests: run the mavex executable as a user does, read what it wrote.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mavex_test {

namespace fs = std::filesystem;

/// The closed-loop config small enough for tests (two rooms at 0.2 m).
inline const std::string kSmallRun = MAVEX_SOURCE_DIR "/tests/data/configs/two_rooms_run.yaml";

struct Outcome {
  int code = -1;
  std::string output;  // stdout and stderr
};

/// A shell command, its stdout and stderr together.
inline Outcome Shell(const std::string& command_line) {
  const std::string command = command_line + " 2>&1";
  Outcome outcome;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return outcome;
  char buffer[4096];
  while (const std::size_t n = fread(buffer, 1, sizeof(buffer), pipe)) outcome.output.append(buffer, n);
  const int status = pclose(pipe);
  outcome.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return outcome;
}

/// `mavex ARGS` through the shell, with no extra plugin folders.
inline Outcome Mavex(const std::string& args) { return Shell("MAVEX_PLUGIN_PATH= " MAVEX_EXE " " + args); }

inline nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

inline std::vector<std::string> Lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// An empty scratch folder path (removed if it exists; not created).
inline fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "mavex_cli_test" / name;
  fs::remove_all(dir);
  return dir;
}

/// `yaml` written to a file of the tests' scratch folder.
inline fs::path Write(const std::string& name, const std::string& yaml) {
  const fs::path dir = fs::temp_directory_path() / "mavex_cli_test";
  fs::create_directories(dir);
  std::ofstream(dir / name) << yaml;
  return dir / name;
}

/// A summary without the fields that hold wall-clock times (`files`: iterations.csv holds wall
/// times, so its bytes vary).
inline nlohmann::json WithoutWallTimes(nlohmann::json summary) {
  for (const char* wall : {"wall_time_s", "mission_time_with_planning_s", "planning_ms", "path_planning_ms",
                           "real_time_factor", "wall_ms", "files"}) {
    summary.erase(wall);
  }
  return summary;
}

}  // namespace mavex_test
