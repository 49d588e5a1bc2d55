#pragma once
// The mission's recorder: the rows of a run directory (DESIGN §5) as they happen, and the
// progress line. Every row is flushed as written, so an interrupted run keeps its rows.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mavex/core/goal_selector.h"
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
  /// Throws RuntimeError when it cannot. `progress`: draw the progress line on stderr.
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

  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::ofstream& Open(std::ofstream& out, const std::string& name);

  std::filesystem::path dir_;
  bool progress_;
  std::ofstream timeseries_, iterations_, trajectory_;
  std::chrono::steady_clock::time_point last_progress_{};
};

/// mean, median, p95 (nearest rank) and max of `values`; nulls when there are none.
nlohmann::ordered_json Stats(std::vector<double> values);

}  // namespace mavex::sim
