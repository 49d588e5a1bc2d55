#pragma once
// The mission's recorder: the rows of a run directory (DESIGN §5) as they happen, and the
// progress line. Every row is flushed as written, so an interrupted run keeps its rows, and
// checked: a write that fails (a full disk) throws, naming the file. Close() syncs the files and
// gives what summary.json vouches for (`files`: rows and bytes of each), which `mavex report`
// and `mavex sweep` check against the files (experiments::StateOf).
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mavex/core/context.h"
#include "mavex/core/goal_selector.h"
#include "mavex/core/map.h"
#include "mavex/core/types.h"

namespace mavex::sim {

/// One row of timeseries.csv: the judge's figures after a frame.
struct FrameRow {
  double t_s = 0.0;
  double explored_volume_m3 = 0.0;
  double explored_fraction = 0.0;
  double coverage_fraction = 0.0;
  double path_length_m = 0.0;
  double coverage_observable_fraction = 0.0;
  std::optional<std::int64_t> map_faces_observed;  // none: the map does not count faces (nan)
};

/// What the progress line shows.
struct ProgressRow {
  double t_s = 0.0, max_time_s = 0.0;
  double explored_fraction = 0.0, coverage_fraction = 0.0;
  std::size_t iterations = 0;
  double real_time_factor = 0.0;
};

class RunFiles {
 public:
  /// Creates `dir` (and parents), removes a stale summary.json and writes the CSV/TUM headers.
  /// Throws RuntimeError naming the file when it cannot. `progress`: draw the progress line on
  /// stderr.
  RunFiles(const std::filesystem::path& dir, bool progress);

  /// A whole file of the run directory, written atomically (config.yaml, summary.json).
  void WriteText(const std::string& name, const std::string& text) const;
  /// A frame: its row of timeseries.csv and its pose in trajectory.tum (yaw about z).
  void Frame(const FrameRow& row, const Pose& pose_W);
  /// A planning iteration's row of iterations.csv (`iteration` counts from 1).
  void Iteration(std::size_t iteration, double t_s, double planning_ms, double path_planning_ms,
                 const GoalResult& goal);
  /// The progress line, at most every 200 ms unless `final` (which ends the line).
  void Progress(const ProgressRow& row, bool final);
  /// Closes and syncs the row files; throws RuntimeError naming the first that fails. After an
  /// earlier write error it closes without throwing again.
  void Close();
  /// {"timeseries.csv": {"rows": N, "bytes": B}, ...}: the data rows (headers not counted) and
  /// bytes each file held after its last successful flush.
  nlohmann::ordered_json Record() const;

  const std::filesystem::path& dir() const { return dir_; }

 private:
  // A file of rows: its stream and what it held after its last checked flush.
  struct RowFile {
    explicit RowFile(const char* file_name) : name(file_name) {}
    std::string name;
    std::ofstream out;
    std::int64_t rows = -1;  // the header is not a row
    std::int64_t bytes = 0;
  };
  std::ostream& Open(RowFile& file);
  // Flushes a row just written (throws naming the file when it failed).
  void Written(RowFile& file);

  std::filesystem::path dir_;
  bool progress_;
  bool failed_ = false;
  RowFile timeseries_{"timeseries.csv"}, iterations_{"iterations.csv"}, trajectory_{"trajectory.tum"};
  std::chrono::steady_clock::time_point last_progress_{};
};

/// Throws ConfigError when `run_dir` holds a finished run (its summary.json) and it may not be
/// replaced (`mavex run --force`).
void CheckReplaceable(const std::filesystem::path& run_dir, bool replace_finished);

/// mean, median, p95 (nearest rank) and max of `values`; nulls when there are none.
nlohmann::ordered_json Stats(std::vector<double> values);

/// Writes the final map into `dir`: OctoMap's map.bt where the backend writes it, else PLY of
/// the occupied voxels. Returns the file's name, or null (logged) when the backend writes
/// neither; a write that fails throws.
nlohmann::ordered_json SaveMap(const Map& map, const std::filesystem::path& dir, Logger& logger);

}  // namespace mavex::sim
