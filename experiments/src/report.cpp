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
      for (const std::string& a : axes) text += "," + CsvCell(ValueOfAxis(group, a));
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
      for (const std::string& a : axes) text += "," + CsvCell(ValueOfAxis(group, a));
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

std::string MarkdownReport(const std::vector<fs::path>& folders, const std::vector<Group>& groups,
                           const CollectedRuns& collected, bool plots) {
  std::ostringstream md;
  md << "# mavex report\n\n" << collected.runs.size() << " runs in " << groups.size() << " groups, from";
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
    for (const std::string& a : axes) md << " " << ValueOfAxis(group, a) << " |";
    const Stats t95 = Describe(Values(group, "time_to_95_s"));
    const Stats planning = Describe(PooledPlanningMs(group));
    md << " " << n << " | " << Terminations(group) << " | "
       << Cell(Describe(Values(group, "explored_fraction")), n, 100.0, 1) << " | "
       << Cell(Describe(Values(group, "time_to_90_s")), n, 1.0, 1) << " | " << Cell(t95, n, 1.0, 1) << " | "
       << MedianOverRuns(Values(group, "time_to_95_s")) << " | "
       << Cell(Describe(Values(group, "coverage_fraction")), n, 100.0, 1) << " | "
       << Cell(Describe(Values(group, "coverage_observable_fraction")), n, 100.0, 1) << " | "
       << Cell(Describe(Values(group, "path_length_m")), n, 1.0, 1) << " | " << Cell(planning, planning.n, 1.0, 1)
       << (planning.n > 0 ? " (median " + Fixed(planning.median, 1) + ")" : std::string()) << " | "
       << Cell(Describe(Values(group, "collisions")), n, 1.0, 1) << " | "
       << Cell(Describe(Values(group, "wall_time_s")), n, 1.0, 1) << " |\n";
  }
  md << "\nMean ± sample standard deviation over the runs of a group (simulated seconds unless marked wall). "
        "Coverage: the surface faces observed, of all and of the observable ones (DESIGN §6). "
        "Times to 90 / 95 % are over the runs that reached them, `(k/n)` when only k of n did; the median "
        "counts a run that never reached 95 % as never (— when the median run did not). Planning per "
        "iteration: mean ± std over every planning iteration of every run of the group, as seed 001's Table II. "
        "Every metric of summary.json with median and extremes: `summary.csv`; one row per run: `runs.csv`.\n";
  if (plots) {
    md << "\n## Explored volume over time\n\nMean ± std band over the seeds of each group, runs aligned by simulated "
          "time "
          "(linear interpolation; a run that ended keeps its final volume).\n\n![explored "
          "volume](explored_volume.png)\n"
       << "\n## Surface coverage over time\n\n![coverage](coverage.png)\n"
       << "\n## Planning time per iteration\n\n![planning time](planning_time.png)\n"
       << "\n## Final maps, top down\n\nOne run per group (its first seed): the final map sliced through the sampling "
          "height band (occupied black, free light grey, unknown white) and the flown path, coloured by time, from "
          "the green circle to the red square.\n\n"
          "![top-down maps](topdown.png)\n";
  }
  return md.str();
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
  throw RuntimeError("cannot find plot_report.py (looked in " + candidates[0].string() + " and " +
                     candidates[1].string() + ")");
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
