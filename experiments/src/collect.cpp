// Reading run directories for a report: collecting the runs of sweep folders and run folders,
// grouping them by every axis but the seed, their time series and statistics.
#include <yaml-cpp/yaml.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "mavex/core/config.h"
#include "mavex/core/errors.h"
#include "mavex/experiments/report.h"
#include "mavex/experiments/runner.h"
#include "mavex/experiments/sweep.h"

namespace mavex::experiments {
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* const kSeedAxis = "seed";

nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  const nlohmann::json json = nlohmann::json::parse(in, nullptr, false);
  if (json.is_discarded()) throw RuntimeError(file.string() + ": not valid JSON");
  return json;
}

// world, goal selector, planner, map and resolution: what tells runs apart without a manifest.
AxisValues DerivedAxes(const fs::path& run_dir, const nlohmann::json& summary) {
  AxisValues axes;
  for (const char* key : {"world", "goal_selector", "path_planner", "map"}) {
    if (summary.contains(key) && summary[key].is_string()) axes.emplace_back(key, summary[key].get<std::string>());
  }
  try {
    const YAML::Node config = YAML::LoadFile((run_dir / "config.yaml").string());
    const YAML::Node resolution = Lookup(Lookup(config, "map"), "resolution_m");
    if (resolution.IsScalar()) axes.emplace_back("map.resolution_m", resolution.Scalar());
  } catch (const YAML::Exception&) {
    // no readable config.yaml: the other axes still group the run
  }
  return axes;
}

// ", r = 0.1 m" from the run's config.yaml: explored volumes compare only at one resolution.
std::string PanelResolution(const fs::path& run_dir) {
  try {
    const YAML::Node r = Lookup(Lookup(YAML::LoadFile((run_dir / "config.yaml").string()), "map"), "resolution_m");
    if (r.IsScalar()) return ", r = " + r.Scalar() + " m";
  } catch (const YAML::Exception&) {
  }
  return "";
}

void AddRunDir(const fs::path& dir, const AxisValues* sweep_axes, CollectedRuns& out, std::set<fs::path>& seen) {
  const fs::path key = fs::weakly_canonical(dir);
  if (!seen.insert(key).second) return;
  const RunState state = StateOf(dir);
  if (state != RunState::kComplete) {
    out.skipped.push_back(dir.string() + ": " + ToString(state));
    return;
  }
  ReportRun run;
  run.dir = dir;
  run.summary = ReadJson(dir / "summary.json");
  if (sweep_axes) {
    for (const auto& axis : *sweep_axes) {
      if (axis.first != kSeedAxis) run.axes.push_back(axis);
    }
  } else {
    run.axes = DerivedAxes(dir, run.summary);
  }
  out.runs.push_back(std::move(run));
}

void AddSweep(const fs::path& folder, CollectedRuns& out, std::set<fs::path>& seen) {
  for (const RunSpec& spec : ReadManifest(ManifestPath(folder))) AddRunDir(spec.run_dir, &spec.axes, out, seen);
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

double ParseNumber(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  return end == text.c_str() ? kNaN : value;
}

}  // namespace

CollectedRuns CollectRuns(const std::vector<fs::path>& folders) {
  CollectedRuns out;
  std::set<fs::path> seen;
  for (const fs::path& folder : folders) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec))
      throw ConfigError(folder.string() + ": no such folder (give sweep folders or run directories)");
    const std::size_t before = out.runs.size() + out.skipped.size();
    if (fs::exists(ManifestPath(folder))) {
      AddSweep(folder, out, seen);
    } else if (fs::exists(folder / "summary.json")) {
      AddRunDir(folder, nullptr, out, seen);
    } else {
      std::vector<fs::path> sweeps, runs;
      for (auto it = fs::recursive_directory_iterator(folder, fs::directory_options::skip_permission_denied, ec);
           it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (ec) break;
        if (!it->is_directory()) continue;
        if (fs::exists(ManifestPath(it->path()))) {
          sweeps.push_back(it->path());
          it.disable_recursion_pending();
        } else if (fs::exists(it->path() / "summary.json")) {
          runs.push_back(it->path());
          it.disable_recursion_pending();
        }
      }
      std::sort(sweeps.begin(), sweeps.end());
      std::sort(runs.begin(), runs.end());
      for (const fs::path& s : sweeps) AddSweep(s, out, seen);
      for (const fs::path& r : runs) AddRunDir(r, nullptr, out, seen);
    }
    if (out.runs.size() + out.skipped.size() == before) {
      throw ConfigError(folder.string() + ": holds no sweep (manifest.jsonl) and no run directory (summary.json)");
    }
  }
  return out;
}

std::vector<Group> GroupRuns(const std::vector<ReportRun>& runs) {
  std::vector<Group> groups;
  for (const ReportRun& run : runs) {
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return g.axes == run.axes; });
    if (it == groups.end()) {
      Group group;
      group.axes = run.axes;
      for (const auto& axis : run.axes) group.label += (group.label.empty() ? "" : " / ") + axis.second;
      if (group.label.empty()) group.label = "all runs";
      group.world = run.summary.value("world", std::string("?"));
      group.panel = group.world + PanelResolution(run.dir);
      groups.push_back(std::move(group));
      it = groups.end() - 1;
    }
    it->runs.push_back(&run);
  }
  return groups;
}

Stats Describe(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  Stats s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) return s;
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (const double v : values) sum += v;
  s.mean = sum / s.n;
  double squares = 0.0;
  for (const double v : values) squares += (v - s.mean) * (v - s.mean);
  s.std = s.n > 1 ? std::sqrt(squares / (s.n - 1)) : 0.0;
  s.median = s.n % 2 ? values[s.n / 2] : 0.5 * (values[s.n / 2 - 1] + values[s.n / 2]);
  s.min = values.front();
  s.max = values.back();
  return s;
}

Series ReadSeries(const fs::path& csv, const std::string& t_column, const std::string& value_column) {
  std::ifstream in(csv);
  if (!in) throw RuntimeError(csv.string() + ": cannot read");
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = SplitCsvLine(line);
  auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end())
      throw RuntimeError(csv.string() + ": no column '" + name + "' (the header is: " + line + ")");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t ti = column(t_column), vi = column(value_column);
  Series series;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = SplitCsvLine(line);
    if (cells.size() <= std::max(ti, vi)) continue;
    const double t = ParseNumber(cells[ti]), v = ParseNumber(cells[vi]);
    if (!std::isfinite(t) || !std::isfinite(v)) continue;
    series.t.push_back(t);
    series.value.push_back(v);
  }
  return series;
}

std::vector<double> ReadColumn(const fs::path& csv, const std::string& column) {
  return ReadSeries(csv, column, column).value;
}

Band MeanBand(const std::vector<Series>& series, const std::vector<double>& grid) {
  Band band;
  band.t = grid;
  std::vector<double> at(series.size());
  for (const double t : grid) {
    std::size_t n = 0;
    for (const Series& s : series) {
      if (s.t.empty()) continue;
      const auto upper = std::upper_bound(s.t.begin(), s.t.end(), t);
      double v;
      if (upper == s.t.begin()) {
        v = s.value.front();
      } else if (upper == s.t.end()) {
        v = s.value.back();
      } else {
        const std::size_t k = upper - s.t.begin();
        const double w = (t - s.t[k - 1]) / (s.t[k] - s.t[k - 1]);
        v = s.value[k - 1] + w * (s.value[k] - s.value[k - 1]);
      }
      at[n++] = v;
    }
    const Stats stats = Describe(std::vector<double>(at.begin(), at.begin() + n));
    band.mean.push_back(stats.n ? stats.mean : kNaN);
    band.std.push_back(stats.n ? stats.std : kNaN);
  }
  return band;
}

std::vector<double> PooledPlanningMs(const Group& group) {
  std::vector<double> all;
  for (const ReportRun* run : group.runs) {
    const std::vector<double> ms = ReadColumn(run->dir / "iterations.csv", "planning_ms");
    all.insert(all.end(), ms.begin(), ms.end());
  }
  return all;
}

std::vector<std::string> AxisNames(const std::vector<Group>& groups) {
  std::vector<std::string> names;
  for (const Group& group : groups) {
    for (const auto& axis : group.axes) {
      if (std::find(names.begin(), names.end(), axis.first) == names.end()) names.push_back(axis.first);
    }
  }
  return names;
}

std::string ValueOfAxis(const Group& group, const std::string& name) {
  for (const auto& axis : group.axes) {
    if (axis.first == name) return axis.second;
  }
  return "";
}

}  // namespace mavex::experiments
