#include "mavex/experiments/report.h"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "mavex/core/errors.h"
#include "mavex/core/version.h"
#include "mavex/experiments/runner.h"
#include "mavex/experiments/sweep.h"

extern char** environ;

namespace mavex::experiments {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Every numeric leaf of the summary, dotted ("planning_ms.median"); null as NaN (not reached).
void Flatten(const nlohmann::json& json, const std::string& prefix, std::vector<std::pair<std::string, double>>& out) {
  for (const auto& [key, value] : json.items()) {
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    if (value.is_object()) {
      Flatten(value, name, out);
    } else if (value.is_number()) {
      out.emplace_back(name, value.get<double>());
    } else if (value.is_null()) {
      out.emplace_back(name, kNaN);
    }
  }
}

std::vector<std::pair<std::string, double>> Metrics(const ReportRun& run) {
  std::vector<std::pair<std::string, double>> metrics;
  Flatten(run.summary, "", metrics);
  return metrics;
}

std::string Fixed(double value, int precision) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << value;
  return out.str();
}

std::string CsvNumber(double value) {
  if (!std::isfinite(value)) return "";
  std::ostringstream out;
  out << std::setprecision(10) << value;
  return out.str();
}

std::string CsvCell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// "mean ± std", with "(k/n)" when only k of the group's n runs have the value.
std::string Cell(const Stats& s, int runs, double scale, int precision) {
  if (s.n == 0) return "—";
  std::string text = Fixed(s.mean * scale, precision);
  if (s.n > 1) text += " ± " + Fixed(s.std * scale, precision);
  if (s.n < runs) text += " (" + std::to_string(s.n) + "/" + std::to_string(runs) + ")";
  return text;
}

std::vector<double> Values(const Group& group, const std::string& metric) {
  std::vector<double> values;
  for (const ReportRun* run : group.runs) {
    double value = kNaN;
    for (const auto& [name, v] : Metrics(*run)) {
      if (name == metric) value = v;
    }
    values.push_back(value);
  }
  return values;
}

// The median over every run of the group, a run that never got there counting as +infinity
// ("—" when the median run did not get there).
std::string MedianOverRuns(std::vector<double> values) {
  for (double& v : values) {
    if (!std::isfinite(v)) v = std::numeric_limits<double>::infinity();
  }
  if (values.empty()) return "—";
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  const double median = n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  return std::isfinite(median) ? Fixed(median, 1) : "—";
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

std::string AxisValue(const Group& group, const std::string& name) {
  for (const auto& axis : group.axes) {
    if (axis.first == name) return axis.second;
  }
  return "";
}

void WriteFile(const fs::path& file, const std::string& text, ReportResult& result) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!(out << text) || !out.flush()) throw RuntimeError(file.string() + ": cannot write");
  result.files.push_back(file);
}

std::string RunsCsv(const std::vector<Group>& groups) {
  const std::vector<std::string> axes = AxisNames(groups);
  std::vector<std::string> metrics;
  for (const Group& group : groups) {
    for (const ReportRun* run : group.runs) {
      for (const auto& [name, value] : Metrics(*run)) {
        if (std::find(metrics.begin(), metrics.end(), name) == metrics.end()) metrics.push_back(name);
      }
    }
  }
  std::string text = "run_dir,group";
  for (const std::string& a : axes) text += "," + CsvCell(a);
  text += ",termination";
  for (const std::string& m : metrics) text += "," + m;
  text += "\n";
  for (const Group& group : groups) {
    for (const ReportRun* run : group.runs) {
      text += CsvCell(run->dir.string()) + "," + CsvCell(group.label);
      for (const std::string& a : axes) text += "," + CsvCell(AxisValue(group, a));
      text += "," + run->summary.value("termination", std::string());
      const auto values = Metrics(*run);
      for (const std::string& m : metrics) {
        double value = kNaN;
        for (const auto& [name, v] : values) {
          if (name == m) value = v;
        }
        text += "," + CsvNumber(value);
      }
      text += "\n";
    }
  }
  return text;
}

std::string SummaryCsv(const std::vector<Group>& groups) {
  const std::vector<std::string> axes = AxisNames(groups);
  std::string text = "group";
  for (const std::string& a : axes) text += "," + CsvCell(a);
  text += ",metric,n,mean,std,median,min,max\n";
  for (const Group& group : groups) {
    std::vector<std::string> metrics;
    for (const ReportRun* run : group.runs) {
      for (const auto& [name, value] : Metrics(*run)) {
        if (std::find(metrics.begin(), metrics.end(), name) == metrics.end()) metrics.push_back(name);
      }
    }
    auto row = [&](const std::string& metric, const Stats& s) {
      text += CsvCell(group.label);
      for (const std::string& a : axes) text += "," + CsvCell(AxisValue(group, a));
      text += "," + metric + "," + std::to_string(s.n) + "," + CsvNumber(s.mean) + "," + CsvNumber(s.std) + "," +
              CsvNumber(s.median) + "," + CsvNumber(s.min) + "," + CsvNumber(s.max) + "\n";
    };
    for (const std::string& metric : metrics) row(metric, Describe(Values(group, metric)));
    row("planning_ms_per_iteration", Describe(PooledPlanningMs(group)));
  }
  return text;
}

std::string Terminations(const Group& group) {
  std::map<std::string, int> counts;
  for (const ReportRun* run : group.runs) ++counts[run->summary.value("termination", std::string("?"))];
  std::string text;
  for (const auto& [name, count] : counts) text += (text.empty() ? "" : ", ") + std::to_string(count) + " " + name;
  return text;
}

std::string MarkdownReport(const std::vector<fs::path>& folders, const std::vector<Group>& groups, const CollectedRuns& collected,
                           bool plots) {
  std::ostringstream md;
  md << "# mavex report\n\n"
     << collected.runs.size() << " runs in " << groups.size() << " groups, from";
  for (const fs::path& f : folders) md << " `" << f.string() << "`";
  md << " (mavex " << Version() << ").\n\n";
  if (!collected.skipped.empty()) {
    md << "Not complete, left out (" << collected.skipped.size() << "):";
    for (const std::string& s : collected.skipped) md << " `" << s << "`;";
    md << "\n\n";
  }
  const std::vector<std::string> axes = AxisNames(groups);
  md << "|";
  for (const std::string& a : axes) md << " " << a << " |";
  md << " runs | termination | explored % | 90 % at (s) | 95 % at (s) | 95 % at, median of all runs (s) | coverage % |"
        " of the observable % | path (m) | planning per iteration (ms) | collisions | wall (s) |\n|";
  for (std::size_t i = 0; i < axes.size() + 12; ++i) md << (i < axes.size() + 2 ? "---|" : "---:|");
  md << "\n";
  for (const Group& group : groups) {
    const int n = static_cast<int>(group.runs.size());
    md << "|";
    for (const std::string& a : axes) md << " " << AxisValue(group, a) << " |";
    const Stats t95 = Describe(Values(group, "time_to_95_s"));
    const Stats planning = Describe(PooledPlanningMs(group));
    md << " " << n << " | " << Terminations(group) << " | " << Cell(Describe(Values(group, "explored_fraction")), n, 100.0, 1) << " | "
       << Cell(Describe(Values(group, "time_to_90_s")), n, 1.0, 1) << " | " << Cell(t95, n, 1.0, 1) << " | "
       << MedianOverRuns(Values(group, "time_to_95_s")) << " | "
       << Cell(Describe(Values(group, "coverage_fraction")), n, 100.0, 1) << " | "
       << Cell(Describe(Values(group, "coverage_observable_fraction")), n, 100.0, 1) << " | "
       << Cell(Describe(Values(group, "path_length_m")), n, 1.0, 1) << " | "
       << Cell(planning, planning.n, 1.0, 1) << (planning.n > 0 ? " (median " + Fixed(planning.median, 1) + ")" : std::string())
       << " | " << Cell(Describe(Values(group, "collisions")), n, 1.0, 1) << " | "
       << Cell(Describe(Values(group, "wall_time_s")), n, 1.0, 1) << " |\n";
  }
  md << "\nMean ± sample standard deviation over the runs of a group (simulated seconds unless marked wall). "
        "Coverage: the surface faces observed, of all and of the observable ones (DESIGN §6). "
        "Times to 90 / 95 % are over the runs that reached them, `(k/n)` when only k of n did; the median "
        "counts a run that never reached 95 % as never (— when the median run did not). Planning per "
        "iteration: mean ± std over every planning iteration of every run of the group, as seed 001's Table II. "
        "Every metric of summary.json with median and extremes: `summary.csv`; one row per run: `runs.csv`.\n";
  if (plots) {
    md << "\n## Explored volume over time\n\nMean ± std band over the seeds of each group, runs aligned by simulated time "
          "(linear interpolation; a run that ended keeps its final volume).\n\n![explored volume](explored_volume.png)\n"
       << "\n## Surface coverage over time\n\n![coverage](coverage.png)\n"
       << "\n## Planning time per iteration\n\n![planning time](planning_time.png)\n"
       << "\n## Final maps, top down\n\nOne run per group (its first seed): the final map sliced through the sampling "
          "height band (occupied black, free light grey, unknown white) and the flown path, coloured by time, from "
          "the green circle to the red square.\n\n"
          "![top-down maps](topdown.png)\n";
  }
  return md.str();
}

}  // namespace

PlotStyle StyleOf(const std::string& goal_selector, const std::string& path_planner, const std::string& legend) {
  // The shipped planners keep their colours; others take one of the rest by a hash of their name.
  static const std::map<std::string, std::string> kShipped = {
      {"nearest_frontier+rrt_star", "#1f77b4"}, {"frontier_entropy+rrt_star", "#ff7f0e"},
      {"nbvp+rrt_star", "#2ca02c"},             {"lattice_gain+lattice_coverage", "#d62728"},
      {"lattice_gain+lattice_shortest", "#9467bd"}, {"frontier_tour+rrt_star", "#8c564b"}};
  static const char* const kOthers[] = {"#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  static const char* const kStyles[] = {"-", "--", ":", "-."};
  const auto fnv1a = [](const std::string& text) {
    std::uint64_t h = 1469598103934665603ull;
    for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
    return h;
  };
  const std::string planner = goal_selector + "+" + path_planner;
  const auto shipped = kShipped.find(planner);
  PlotStyle style;
  style.colour = shipped != kShipped.end() ? shipped->second : kOthers[fnv1a(planner) % 4];
  style.line_style = kStyles[fnv1a(legend) % 4];
  return style;
}

namespace {

// Per world, a band of explored volume and coverage per group on a shared time grid; top-down
// maps with one scale per world.
Json PlotData(const std::vector<Group>& groups) {
  Json data;
  data["mavex_version"] = Version();
  std::vector<std::string> worlds;  // panels: a world at one map resolution
  for (const Group& g : groups) {
    if (std::find(worlds.begin(), worlds.end(), g.panel) == worlds.end()) worlds.push_back(g.panel);
  }
  data["panels"] = Json::array();
  for (const std::string& world : worlds) {
    std::vector<const Group*> in_world;
    for (const Group& g : groups) {
      if (g.panel == world) in_world.push_back(&g);
    }
    // Legends name only what differs between the groups of a panel.
    std::vector<std::string> varying;
    for (const std::string& axis : AxisNames(groups)) {
      std::set<std::string> values;
      for (const Group* g : in_world) values.insert(AxisValue(*g, axis));
      if (values.size() > 1) varying.push_back(axis);
    }
    std::vector<std::vector<Series>> volume(in_world.size()), coverage(in_world.size());
    double t_end = 0.0;
    for (std::size_t i = 0; i < in_world.size(); ++i) {
      for (const ReportRun* run : in_world[i]->runs) {
        const fs::path csv = run->dir / "timeseries.csv";
        volume[i].push_back(ReadSeries(csv, "t_s", "explored_volume_m3"));
        coverage[i].push_back(ReadSeries(csv, "t_s", "coverage_fraction"));
        if (!volume[i].back().t.empty()) t_end = std::max(t_end, volume[i].back().t.back());
      }
    }
    constexpr int kPoints = 401;
    std::vector<double> grid(kPoints);
    for (int k = 0; k < kPoints; ++k) grid[k] = t_end * k / (kPoints - 1);
    Json panel{{"world", world}, {"explorable_volume_m3", in_world[0]->runs[0]->summary.value("explorable_volume_m3", 0.0)},
               {"t_s", grid}, {"groups", Json::array()}};
    for (std::size_t i = 0; i < in_world.size(); ++i) {
      std::string legend;
      for (const std::string& axis : varying) legend += (legend.empty() ? "" : ", ") + AxisValue(*in_world[i], axis);
      if (legend.empty()) legend = in_world[i]->label;
      const Band v = MeanBand(volume[i], grid);
      const Band c = MeanBand(coverage[i], grid);
      const nlohmann::json& summary = in_world[i]->runs[0]->summary;
      const PlotStyle style = StyleOf(summary.value("goal_selector", ""), summary.value("path_planner", ""), legend);
      panel["groups"].push_back({{"label", in_world[i]->label}, {"legend", legend}, {"runs", in_world[i]->runs.size()},
                                 {"colour", style.colour}, {"line_style", style.line_style},
                                 {"explored_mean", v.mean}, {"explored_std", v.std},
                                 {"coverage_mean", c.mean}, {"coverage_std", c.std},
                                 {"planning_ms", PooledPlanningMs(*in_world[i])}});
    }
    data["panels"].push_back(panel);
  }
  data["topdown"] = Json::array();
  for (const Group& g : groups) {
    Json entry{{"label", g.label}, {"world", g.world}, {"run_dir", g.runs[0]->dir.string()}};
    try {
      const TopDown top = TopDownOf(g.runs[0]->dir);
      std::string rows;
      for (const std::uint8_t c : top.cells) rows += static_cast<char>('0' + c);
      std::vector<std::vector<double>> track;
      for (const TopDown::TrackPoint& p : top.trajectory) track.push_back({p.t_s, p.x, p.y});
      entry.update(Json{{"resolution_m", top.resolution_m}, {"x0", top.x0}, {"y0", top.y0}, {"width", top.width},
                        {"height", top.height}, {"cells", rows}, {"z_band_m", {top.z_min, top.z_max}}, {"trajectory", track}});
    } catch (const RuntimeError& e) {
      entry["error"] = e.what();
    }
    data["topdown"].push_back(entry);
  }
  // One scale per world: every map of a world drawn over the same extent, its flights coloured
  // over the same time range.
  std::map<std::string, std::array<double, 5>> scale;  // x0, x1, y0, y1, t_max
  for (const Json& e : data["topdown"]) {
    if (!e.contains("width")) continue;
    const double r = e["resolution_m"], x0 = e["x0"], y0 = e["y0"];
    const double x1 = x0 + r * e["width"].get<double>(), y1 = y0 + r * e["height"].get<double>();
    const double t = e["trajectory"].empty() ? 0.0 : e["trajectory"].back()[0].get<double>();
    const auto [it, first] = scale.try_emplace(e["world"], std::array<double, 5>{x0, x1, y0, y1, t});
    if (!first) it->second = {std::min(it->second[0], x0), std::max(it->second[1], x1), std::min(it->second[2], y0),
                              std::max(it->second[3], y1), std::max(it->second[4], t)};
  }
  for (Json& e : data["topdown"]) {
    if (!e.contains("width")) continue;
    const std::array<double, 5>& w = scale.at(e["world"]);
    e["world_extent"] = {w[0], w[1], w[2], w[3]};
    e["world_t_max_s"] = w[4];
  }
  return data;
}

fs::path FindPlotScript() {
  std::vector<fs::path> candidates;
  try {
    candidates.push_back(SelfExecutable().parent_path().parent_path() / "share" / "mavex" / "plot_report.py");
  } catch (const RuntimeError&) {
  }
  candidates.emplace_back(MAVEX_SOURCE_PLOT_SCRIPT);
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c;
  }
  throw RuntimeError("cannot find plot_report.py (looked in " + candidates[0].string() + " and " + candidates[1].string() + ")");
}

int Spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

ReportResult WriteReport(const std::vector<fs::path>& folders, const ReportOptions& options) {
  const CollectedRuns collected = CollectRuns(folders);
  if (collected.runs.empty()) {
    std::string text = "no complete run found in the folders given";
    for (const std::string& s : collected.skipped) text += "\n  " + s;
    throw ConfigError(text);
  }
  const std::vector<Group> groups = GroupRuns(collected.runs);
  ReportResult result;
  result.runs = static_cast<int>(collected.runs.size());
  result.groups = static_cast<int>(groups.size());
  result.skipped = collected.skipped;
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) throw RuntimeError(options.out_dir.string() + ": cannot create the report folder (" + ec.message() + ")");
  WriteFile(options.out_dir / "report.md", MarkdownReport(folders, groups, collected, options.plots), result);
  WriteFile(options.out_dir / "summary.csv", SummaryCsv(groups), result);
  WriteFile(options.out_dir / "runs.csv", RunsCsv(groups), result);
  const fs::path plot_json = options.out_dir / "plots.json";
  WriteFile(plot_json, PlotData(groups).dump() + "\n", result);
  if (!options.plots) return result;

  std::string python = options.python;
  if (python.empty()) python = std::getenv("MAVEX_PYTHON") ? std::getenv("MAVEX_PYTHON") : "/usr/bin/python3";
  const fs::path script = options.plot_script.empty() ? FindPlotScript() : options.plot_script;
  const int code = Spawn({python, script.string(), plot_json.string(), options.out_dir.string()});
  if (code != 0) {
    throw RuntimeError("plotting failed (" + python + " " + script.string() + " exited with " + std::to_string(code) +
                       "); the tables are written in " + options.out_dir.string() +
                       ". The plots need matplotlib for that interpreter: apt-get install python3-matplotlib, or set "
                       "MAVEX_PYTHON to a python3 that has it");
  }
  for (const char* name : {"explored_volume", "coverage", "planning_time", "topdown"}) {
    for (const char* ext : {".png", ".svg"}) {
      const fs::path file = options.out_dir / (std::string(name) + ext);
      if (!fs::exists(file)) throw RuntimeError(file.string() + ": the plot script did not write it");
      result.files.push_back(file);
    }
  }
  return result;
}

}  // namespace mavex::experiments
