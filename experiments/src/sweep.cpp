#include "mavex/experiments/sweep.h"

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "mavex/core/config.h"
#include "mavex/core/errors.h"
#include "mavex/sim/experiment.h"
#include "mavex/sim/files.h"

namespace mavex::experiments {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

const std::vector<std::string> kSweepKeys{"name", "base", "set", "axes"};
const std::vector<std::string> kVariantKeys{"base", "set"};
constexpr long long kMaxRuns = 100000;  // a sweep's runs (the product of its axes' values)

bool IsKeyPath(const std::string& text) {
  static const std::regex pattern("[A-Za-z_][A-Za-z0-9_]*(\\.[A-Za-z_][A-Za-z0-9_]*)*");
  return std::regex_match(text, pattern);
}

bool IsFolderWord(const std::string& text) {
  static const std::regex pattern("[A-Za-z0-9_+.][A-Za-z0-9_+.-]*");
  return std::regex_match(text, pattern) && text != "." && text != "..";
}

// Characters that are not safe in a folder name become '_'.
std::string FolderWord(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                      c == '_' || c == '+' || c == '-';
    if (safe) {
      out += c;
    } else if (out.empty() || out.back() != '_') {
      out += '_';
    }
  }
  return out.empty() ? "_" : out;
}

// "1..10" in a key axis: the integers 1 to 10.
bool IntegerRange(const YAML::Node& node, long long& first, long long& last) {
  // At most 15 digits a bound: within long long, and beyond any range of 100000 values.
  static const std::regex pattern("\\s*(-?[0-9]{1,15})\\s*\\.\\.\\s*(-?[0-9]{1,15})\\s*");
  std::smatch match;
  if (!node.IsScalar() || !std::regex_match(node.Scalar(), match, pattern)) return false;
  first = std::stoll(match[1]);
  last = std::stoll(match[2]);
  return true;
}

bool IsStringScalar(const YAML::Node& node) {
  double d = 0.0;
  bool b = false;
  return node.IsScalar() && !YAML::convert<double>::decode(node, d) && !YAML::convert<bool>::decode(node, b);
}

class SweepReader {
 public:
  explicit SweepReader(const ConfigDocument& document) : document_(document) {
    for (const Diagnostic& d : document.problems().items()) diagnostics_.Add(d.where, d.key_path, d.message);
  }

  Sweep Read(const fs::path& file) {
    Sweep sweep;
    sweep.file = fs::absolute(file).lexically_normal();
    sweep.name = file.stem().string();
    const YAML::Node& root = document_.root();
    for (const auto& item : root) {
      if (!item.first.IsScalar()) continue;  // reported as a duplicate-key problem
      const std::string key = item.first.Scalar();
      if (std::find(kSweepKeys.begin(), kSweepKeys.end(), key) == kSweepKeys.end())
        Unknown(key, "", item.first, kSweepKeys);
    }
    if (const YAML::Node name = Lookup(root, "name")) {
      if (!name.IsScalar() || !IsFolderWord(name.Scalar())) {
        Error("name", name,
              "expected a word of letters, digits and _ + . - (it names the output folder), got '" + NodeText(name) +
                  "'");
      } else {
        sweep.name = name.Scalar();
      }
    }
    if (const YAML::Node base = Lookup(root, "base")) sweep.base = BaseFile("base", base);
    if (const YAML::Node set = Lookup(root, "set")) sweep.set = Overrides("set", set);
    const YAML::Node axes = Lookup(root, "axes");
    if (axes && !axes.IsNull()) {
      if (!axes.IsMap()) {
        Error("axes", axes,
              "expected a map of axes (`seed: [1..5]`, `map.type: [octree, block]`, or named variants), got '" +
                  NodeText(axes) + "'");
      } else {
        for (const auto& item : axes) {
          if (item.first.IsScalar()) sweep.axes.push_back(ReadAxis(item.first.Scalar(), item.second));
        }
      }
    }
    long long runs = 1;  // up to the first product over the limit
    for (const Axis& axis : sweep.axes)
      if (runs <= kMaxRuns) runs *= std::max<long long>(static_cast<long long>(axis.values.size()), 1);
    if (runs > kMaxRuns) {
      diagnostics_.Add(document_.source().Where("axes", axes.Mark()), "axes",
                       "the axes make over " + std::to_string(kMaxRuns) +
                           " runs, the most a sweep holds; split it into several sweeps");
    }
    if (sweep.base.empty() && !diagnostics_.size()) {
      const bool every_variant_has_one = std::any_of(sweep.axes.begin(), sweep.axes.end(), [](const Axis& axis) {
        return std::all_of(axis.values.begin(), axis.values.end(), [](const AxisValue& v) { return !v.base.empty(); });
      });
      if (!every_variant_has_one) {
        diagnostics_.Add(document_.source().Where("", root.Mark()), "base",
                         "missing: give the base experiment config (`base: ../default.yaml`), or a `base` in every "
                         "variant of one axis");
      }
    }
    diagnostics_.ThrowIfAny();
    return sweep;
  }

 private:
  void Error(const std::string& key_path, const YAML::Node& node, const std::string& message) {
    diagnostics_.Add(document_.source().Where(key_path, node.Mark()), key_path, message);
  }

  void Unknown(const std::string& key, const std::string& path, const YAML::Node& node,
               const std::vector<std::string>& allowed) {
    std::string message = "unknown key '" + key + "'";
    if (const auto close = DidYouMean(key, allowed)) message += " (did you mean '" + *close + "'?)";
    Error(path.empty() ? key : path + "." + key, node, message + "; allowed: " + JoinNames(allowed));
  }

  fs::path BaseFile(const std::string& key_path, const YAML::Node& node) {
    if (!node.IsScalar() || node.Scalar().empty()) {
      Error(key_path, node,
            "expected the path of an experiment config, relative to this file, got '" + NodeText(node) + "'");
      return {};
    }
    const fs::path file = document_.Resolve(node.Scalar()).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) Error(key_path, node, "no such config file: " + file.string());
    return file;
  }

  std::vector<std::string> Overrides(const std::string& key_path, const YAML::Node& node) {
    std::vector<std::string> out;
    if (node.IsNull()) return out;
    if (!node.IsMap()) {
      Error(key_path, node,
            "expected a map of config key paths to values (`mission.max_time_s: 300`), got '" + NodeText(node) + "'");
      return out;
    }
    for (const auto& item : node) {
      if (!item.first.IsScalar()) continue;
      const std::string key = item.first.Scalar();
      if (!IsKeyPath(key)) {
        Error(key_path + "." + key, item.first,
              "expected a config key path such as mission.max_time_s, got '" + key + "'");
        continue;
      }
      out.push_back(key + "=" + NodeText(item.second));
    }
    return out;
  }

  Axis ReadAxis(const std::string& name, const YAML::Node& node) {
    Axis axis{name, {}};
    const std::string path = "axes." + name;
    if (node.IsSequence()) {
      if (!IsKeyPath(name)) {
        Error(path, node,
              "an axis given as a list of values needs a config key path for its name (`map.type`, `seed`), got '" +
                  name + "'");
        return axis;
      }
      const std::string leaf = name.substr(name.rfind('.') + 1);
      for (std::size_t i = 0; i < node.size(); ++i) {
        const YAML::Node value = node[i];
        long long first = 0, last = 0;
        if (IntegerRange(value, first, last)) {
          if (last < first || last - first >= kMaxRuns) {
            Error(path, value,
                  "a range A..B needs A <= B and at most " + std::to_string(kMaxRuns) + " values, got '" +
                      value.Scalar() + "'");
            continue;
          }
          for (long long k = first; k <= last; ++k) {
            const std::string text = std::to_string(k);
            axis.values.push_back({leaf + text, text, {}, {name + "=" + text}});
          }
          continue;
        }
        const std::string text = NodeText(value);
        const std::string label = IsStringScalar(value) ? FolderWord(value.Scalar()) : FolderWord(leaf + text);
        axis.values.push_back({label, value.IsScalar() ? value.Scalar() : text, {}, {name + "=" + text}});
      }
    } else if (node.IsMap()) {
      for (const auto& item : node) {
        if (!item.first.IsScalar()) continue;
        const std::string variant = item.first.Scalar();
        const std::string variant_path = path + "." + variant;
        if (!IsFolderWord(variant)) {
          Error(variant_path, item.first,
                "a variant's name goes into folder names: letters, digits and _ + . - only, got '" + variant + "'");
          continue;
        }
        AxisValue value{variant, variant, {}, {}};
        const YAML::Node body = item.second;
        if (!body.IsNull() && !body.IsMap()) {
          Error(variant_path, body,
                "expected a map with `base` (a config) and/or `set` (overrides), got '" + NodeText(body) + "'");
          continue;
        }
        for (const auto& entry : body) {
          if (!entry.first.IsScalar()) continue;
          const std::string key = entry.first.Scalar();
          if (std::find(kVariantKeys.begin(), kVariantKeys.end(), key) == kVariantKeys.end()) {
            Unknown(key, variant_path, entry.first, kVariantKeys);
          }
        }
        if (const YAML::Node base = Lookup(body, "base")) value.base = BaseFile(variant_path + ".base", base);
        if (const YAML::Node set = Lookup(body, "set")) value.overrides = Overrides(variant_path + ".set", set);
        axis.values.push_back(std::move(value));
      }
    } else {
      Error(
          path, node,
          "an axis is a list of values of a config key (`map.type: [octree, block]`, `seed: [1..5]`) or a map of named "
          "variants (`world: {apartment: {base: ../missions/apartment.yaml}}`), got '" +
              NodeText(node) + "'");
      return axis;
    }
    if (axis.values.empty()) Error(path, node, "an axis needs at least one value");
    std::set<std::string> labels;
    for (const AxisValue& value : axis.values) {
      if (!labels.insert(value.label).second)
        Error(path, node, "two values of the axis have the label '" + value.label + "'; each needs its own");
    }
    return axis;
  }

  const ConfigDocument& document_;
  Diagnostics diagnostics_;
};

std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string JobLines(const std::vector<RunSpec>& runs, const fs::path& mavex) {
  std::string text;
  for (const RunSpec& run : runs) text += RunShellCommand(run, mavex) + "\n";
  return text;
}

}  // namespace

Sweep LoadSweep(const fs::path& file) {
  const ConfigDocument document = ConfigDocument::Load(file);
  return SweepReader(document).Read(file);
}

Json RunSpec::ToJson(const fs::path& out_dir) const {
  Json axes_json = Json::object();
  for (const auto& [name, value] : axes) axes_json[name] = value;
  const fs::path relative = run_dir.lexically_relative(fs::absolute(out_dir).lexically_normal());
  const bool inside = !relative.empty() && *relative.begin() != "..";
  return Json{{"id", id},
              {"config", config.string()},
              {"overrides", overrides},
              {"axes", axes_json},
              {"run_dir", (inside ? relative : run_dir).string()}};
}

RunSpec RunSpec::FromJson(const Json& json, const fs::path& out_dir) {
  RunSpec run;
  run.id = json.at("id").get<std::string>();
  run.config = json.at("config").get<std::string>();
  run.overrides = json.at("overrides").get<std::vector<std::string>>();
  for (const auto& [name, value] : json.at("axes").items()) run.axes.emplace_back(name, value.get<std::string>());
  const fs::path dir = json.at("run_dir").get<std::string>();
  run.run_dir = (dir.is_absolute() ? dir : fs::absolute(out_dir) / dir).lexically_normal();
  return run;
}

std::vector<RunSpec> Expand(const Sweep& sweep, const fs::path& out_dir) {
  const fs::path root = fs::absolute(out_dir).lexically_normal();
  std::vector<RunSpec> runs;
  std::vector<std::size_t> index(sweep.axes.size(), 0);
  std::map<std::string, std::size_t> ids;
  while (true) {
    RunSpec run;
    run.config = sweep.base;
    run.overrides = sweep.set;
    std::string id;
    for (std::size_t a = 0; a < sweep.axes.size(); ++a) {
      const AxisValue& value = sweep.axes[a].values[index[a]];
      if (!value.base.empty()) run.config = value.base;
      run.overrides.insert(run.overrides.end(), value.overrides.begin(), value.overrides.end());
      run.axes.emplace_back(sweep.axes[a].name, value.text);
      id += (id.empty() ? "" : "-") + value.label;
    }
    run.id = id.empty() ? sweep.name : id;
    run.run_dir = root / "runs" / run.id;
    if (run.config.empty()) {
      throw ConfigError(sweep.file.string() + ": run '" + run.id +
                        "' has no base config: give `base:` or a `base` in its variants");
    }
    const auto [it, inserted] = ids.emplace(run.id, runs.size());
    if (!inserted) {
      throw ConfigError(sweep.file.string() + ": runs " + std::to_string(it->second + 1) + " and " +
                        std::to_string(runs.size() + 1) + " would both be '" + run.id +
                        "'; give the values of the axes distinct labels");
    }
    runs.push_back(std::move(run));
    // Odometer: the last axis turns fastest.
    std::size_t a = sweep.axes.size();
    while (a > 0 && ++index[a - 1] == sweep.axes[a - 1].values.size()) index[--a] = 0;
    if (a == 0) break;
  }
  return runs;
}

fs::path ManifestPath(const fs::path& out_dir) { return out_dir / "manifest.jsonl"; }

void WriteManifest(const fs::path& out_dir, const std::vector<RunSpec>& runs) {
  std::string text;
  for (const RunSpec& run : runs) text += run.ToJson(out_dir).dump() + "\n";
  sim::WriteFileAtomically(ManifestPath(out_dir), text);
}

std::vector<RunSpec> ReadManifest(const fs::path& manifest) {
  std::vector<RunSpec> runs;
  std::ifstream in(manifest);
  if (!in) return runs;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    try {
      runs.push_back(RunSpec::FromJson(Json::parse(line), manifest.parent_path()));
    } catch (const nlohmann::json::exception& e) {
      throw RuntimeError(manifest.string() + ":" + std::to_string(number) + ": not a manifest line (" + e.what() + ")");
    }
  }
  return runs;
}

void CheckCompatible(const std::vector<RunSpec>& previous, const std::vector<RunSpec>& runs, const fs::path& manifest) {
  std::map<std::string, const RunSpec*> by_id;
  for (const RunSpec& run : previous) by_id[run.id] = &run;
  for (const RunSpec& run : runs) {
    const auto it = by_id.find(run.id);
    if (it == by_id.end() || it->second->SameRun(run)) continue;
    auto describe = [](const RunSpec& r) {
      std::string text = r.config.string();
      for (const std::string& o : r.overrides) text += " --set " + o;
      return text;
    };
    throw ConfigError(manifest.string() + ": run '" + run.id + "' was " + describe(*it->second) +
                      ", the sweep now makes it " + describe(run) +
                      "; its results would be mistaken for the new run's. Use another --out folder, or "
                      "delete " +
                      manifest.string() + " and the runs that changed");
  }
}

std::vector<std::string> RunArgv(const RunSpec& run, const fs::path& mavex) {
  // --force: the sweep runs only what it has to redo (missing, failed, interrupted, stale), and
  // a redone run replaces its directory's old summary.
  std::vector<std::string> argv{mavex.string(), "run", run.config.string(), "--out", run.run_dir.string(), "--force"};
  for (const std::string& o : run.overrides) {
    argv.push_back("--set");
    argv.push_back(o);
  }
  return argv;
}

std::string RunShellCommand(const RunSpec& run, const fs::path& mavex) {
  const std::vector<std::string> argv = RunArgv(run, mavex);
  // The executable can be swapped without editing the job list: MAVEX=/other/mavex.
  const bool plain = argv[0].find_first_of("\"$`\\") == std::string::npos;
  std::string command = "mkdir -p " + ShellQuote(run.run_dir.string()) + " && " +
                        (plain ? "\"${MAVEX:-" + argv[0] + "}\"" : ShellQuote(argv[0]));
  for (std::size_t i = 1; i < argv.size(); ++i) command += " " + ShellQuote(argv[i]);
  return command + " > " + ShellQuote((run.run_dir / "run.log").string()) + " 2>&1";
}

fs::path EmitGnuParallel(const std::vector<RunSpec>& runs, const fs::path& out_dir, const fs::path& mavex) {
  const fs::path jobs = out_dir / "jobs.txt";
  sim::WriteFileAtomically(jobs, JobLines(runs, mavex));
  return jobs;
}

fs::path EmitSlurm(const std::vector<RunSpec>& runs, const fs::path& out_dir, const fs::path& mavex,
                   const std::string& job_name, int max_parallel) {
  const fs::path root = fs::absolute(out_dir).lexically_normal();
  const fs::path jobs = EmitGnuParallel(runs, root, mavex);
  fs::create_directories(root / "slurm");
  std::ostringstream script;
  script << "#!/bin/bash\n"
         << "# Written by `mavex sweep --emit slurm`: one array task per line of jobs.txt (" << runs.size()
         << " runs).\n"
         << "# Submit with `sbatch " << (root / "slurm.sbatch").string() << "`; each task writes its run directory\n"
         << "# under " << (root / "runs").string()
         << "/. Set MAVEX=/path/to/mavex if it lives elsewhere on the nodes.\n"
         << "#SBATCH --job-name=" << FolderWord(job_name) << "\n"
         << "#SBATCH --array=1-" << runs.size() << (max_parallel > 0 ? "%" + std::to_string(max_parallel) : "") << "\n"
         << "#SBATCH --ntasks=1\n"
         << "#SBATCH --cpus-per-task=2\n"
         << "#SBATCH --output=" << (root / "slurm" / "%A_%a.out").string() << "\n"
         << "set -eu\n"
         << "line=$(sed -n \"${SLURM_ARRAY_TASK_ID:?not inside a Slurm array task}p\" " << ShellQuote(jobs.string())
         << ")\n"
         << "if [ -z \"$line\" ]; then echo \"no line $SLURM_ARRAY_TASK_ID in " << jobs.string()
         << "\" >&2; exit 2; fi\n"
         << "exec bash -c \"$line\"\n";
  const fs::path file = root / "slurm.sbatch";
  sim::WriteFileAtomically(file, script.str());
  fs::permissions(file, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add);
  return file;
}

}  // namespace mavex::experiments
