#pragma once
// `mavex report`: aggregates run directories (DESIGN §5) into tables and plots, grouped by the
// axes of the sweeps they came from (docs/experiments.md).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace mavex::experiments {

using AxisValues = std::vector<std::pair<std::string, std::string>>;  // (axis, value), in axis order

/// One complete run found.
struct ReportRun {
  std::filesystem::path dir;
  AxisValues axes;         // what it is grouped by: its sweep's axes but the seed; else
                           // world, goal_selector, path_planner, map, map.resolution_m
  nlohmann::json summary;  // its summary.json
};

struct CollectedRuns {
  std::vector<ReportRun> runs;       // complete runs, in manifest (else path) order, no repeats
  std::vector<std::string> skipped;  // "DIR: interrupted", for runs found but not complete
};

/// Finds the runs under each folder: a sweep folder (manifest.jsonl: its runs), a run directory
/// (summary.json), or any folder holding such folders. Throws ConfigError for a folder that is
/// missing or holds neither.
CollectedRuns CollectRuns(const std::vector<std::filesystem::path>& folders);

struct Group {
  AxisValues axes;
  std::string label;                   // the values, " / "-joined
  std::string world;                   // summary `world` of its first run
  std::string panel;                   // the plots' panel: world and map resolution ("maze, r = 0.2 m")
  std::vector<const ReportRun*> runs;  // seed order as found
};
/// Groups by equal axis values, in order of first appearance.
std::vector<Group> GroupRuns(const std::vector<ReportRun>& runs);
/// Every axis name of the groups, in order of first appearance.
std::vector<std::string> AxisNames(const std::vector<Group>& groups);
/// The group's value of an axis ("" when it has none).
std::string ValueOfAxis(const Group& group, const std::string& name);
/// Every planning time of the group's runs (iterations.csv), ms.
std::vector<double> PooledPlanningMs(const Group& group);

/// n, mean, sample standard deviation (0 for n < 2), median, min, max of the finite values.
struct Stats {
  int n = 0;
  double mean = 0.0, std = 0.0, median = 0.0, min = 0.0, max = 0.0;
};
Stats Describe(std::vector<double> values);

/// One column of a CSV of a run (timeseries.csv, iterations.csv) against another. Throws
/// RuntimeError naming the file when it or a column is missing.
struct Series {
  std::vector<double> t, value;
};
Series ReadSeries(const std::filesystem::path& csv, const std::string& t_column, const std::string& value_column);
std::vector<double> ReadColumn(const std::filesystem::path& csv, const std::string& column);

/// Mean and standard deviation over runs at each time of `grid`: each series is interpolated
/// linearly between its rows (times are aligned, not row indices), held at its first value before
/// it starts and at its last after it ends (a finished run keeps what it explored).
struct Band {
  std::vector<double> t, mean, std;
};
Band MeanBand(const std::vector<Series>& series, const std::vector<double>& grid);

/// A top-down picture of a run: the final map sliced through a height band (every known voxel
/// whose cube meets the band; occupied beats free), and the flown trajectory.
/// How a group is drawn in every report: its colour by its planner (goal selector and path
/// planner; the shipped ones fixed, others by a hash of the names), its line style by a hash of
/// its legend, so neither depends on the order or number of groups.
struct PlotStyle {
  std::string colour;      // "#rrggbb"
  std::string line_style;  // matplotlib's "-", "--", ":", "-."
};
PlotStyle StyleOf(const std::string& goal_selector, const std::string& path_planner, const std::string& legend);

/// What plot_report.py draws (plot_data.json): per world at one map resolution, the groups' mean
/// explored volume and coverage with their spread on a shared time grid, their line styles, and
/// top-down maps with one scale per world.
nlohmann::ordered_json PlotData(const std::vector<Group>& groups);

struct TopDown {
  double resolution_m = 0.0;
  double x0 = 0.0, y0 = 0.0;        // world position of cell (0, 0)'s lower corner
  int width = 0, height = 0;        // cells along x and y
  std::vector<std::uint8_t> cells;  // row-major from y0: 0 unknown, 1 free, 2 occupied
  double z_min = 0.0, z_max = 0.0;  // the band, m
  struct TrackPoint {
    double t_s, x, y;
  };
  std::vector<TrackPoint> trajectory;  // the flown path, at most ~4000 points
};
/// From <run_dir>/map.bt and trajectory.tum; the band is the config's mission.sampling_z_m, else
/// the flown heights; the picture covers the map's known extent, clipped to world.bounds_m if the
/// config gives them. Throws RuntimeError when the map is missing or not an OctoMap file.
TopDown TopDownOf(const std::filesystem::path& run_dir, int max_cells = 1 << 21);

struct ReportOptions {
  std::filesystem::path out_dir;
  bool plots = true;
  std::string python;                 // empty: $MAVEX_PYTHON, else /usr/bin/python3
  std::filesystem::path plot_script;  // empty: found beside the install or in the source tree
};
struct ReportResult {
  std::vector<std::filesystem::path> files;  // written, in order
  int runs = 0, groups = 0;
  std::vector<std::string> skipped;
};
/// Writes report.md, summary.csv (per group and metric: n, mean, std, median, min, max),
/// runs.csv (one row per run), plots.json (the plotted data) and, with plots, explored_volume,
/// coverage, planning_time and topdown as PNG and SVG (matplotlib). Tables are written before the
/// plots, so a plotting failure (RuntimeError) loses nothing.
ReportResult WriteReport(const std::vector<std::filesystem::path>& folders, const ReportOptions& options);

}  // namespace mavex::experiments
