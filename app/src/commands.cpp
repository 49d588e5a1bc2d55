#include "commands.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "mavex/core/errors.h"
#include "mavex/core/registry.h"
#include "mavex/core/version.h"
#include "mavex/sim/catalog.h"
#include "mavex/sim/experiment.h"
#include "mavex/sim/ground_truth.h"
#include "mavex/sim/mission.h"
#include "mavex/sim/mission/assembly.h"

namespace mavex::cli {
namespace fs = std::filesystem;

Experiment LoadExperiment(const ConfigArgs& args, Registry& registry) {
  ConfigDocument document = ConfigDocument::Load(args.config, args.overrides, args.unsets);
  for (const std::string& note : document.notes()) std::cerr << "note: " << note << "\n";
  Experiment experiment = CheckExperiment(std::move(document), registry);
  if (experiment.world && !experiment.world->name.empty()) {
    try {
      sim::ShippedWorldFile(experiment.world->name);
    } catch (const ConfigError& e) {
      const YAML::Node name = Lookup(Lookup(experiment.document.root(), "world"), "name");
      throw ConfigError(
          {Diagnostic{experiment.document.source().Where("world.name", name.Mark()), "world.name", e.what()}});
    }
  }
  return experiment;
}

std::string PreflightCheck(const Experiment& experiment, const Registry& registry) {
  StderrLogger logger(LogLevel::kWarning);
  sim::AssembledRun parts;
  sim::Preflight(experiment, registry, logger, parts);
  const double r = sim::MetricsResolutionM(experiment, parts);
  std::ostringstream line;
  line << "world " << parts.world.file.name << " loaded (" << parts.world.world->mesh().triangles.size()
       << " triangles), start clear, ground truth " << std::setprecision(3)
       << sim::GroundTruthVoxels(parts.bounds_W, r) / 1e6 << " million voxels at " << FormatNumber(r) << " m";
  return line.str();
}

namespace {

// A parameter's default as JSON, typed as the parameter is.
nlohmann::ordered_json DefaultJson(const ParamInfo& param) {
  if (param.type == "string" || param.type == "utility name") {
    const YAML::Node node = YAML::Load(param.default_value);
    return node.IsScalar() ? nlohmann::ordered_json(node.Scalar()) : nlohmann::ordered_json(nullptr);
  }
  std::function<nlohmann::ordered_json(const YAML::Node&)> convert =
      [&](const YAML::Node& node) -> nlohmann::ordered_json {
    if (node.IsSequence()) {
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      for (const auto& item : node) list.push_back(convert(item));
      return list;
    }
    if (!node.IsScalar()) return nullptr;
    bool b = false;
    long long i = 0;
    double d = 0.0;
    if (YAML::convert<long long>::decode(node, i) && node.Scalar().find_first_of(".eE") == std::string::npos) return i;
    if (YAML::convert<double>::decode(node, d)) return d;
    if (YAML::convert<bool>::decode(node, b)) return b;
    return node.Scalar();
  };
  return convert(YAML::Load(param.default_value));
}

}  // namespace

namespace {

std::atomic<bool> g_interrupt{false};
extern "C" void OnInterrupt(int) { g_interrupt.store(true); }

// output.dir/<world>-<goal selector>-seed<N>-<UTC time>, made unique with a counter; the '/' of a
// vendor/name plugin becomes '+', so the run directory is one folder.
fs::path NewRunDir(const Experiment& experiment) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::gmtime(&now));
  const std::string world =
      experiment.world->name.empty() ? fs::path(experiment.world->file).stem().string() : experiment.world->name;
  std::string selector = experiment.plugins.at(Role::kGoalSelector).type;
  std::replace(selector.begin(), selector.end(), '/', '+');
  const std::string base = world + "-" + selector + "-seed" + std::to_string(experiment.seed) + "-" + stamp;
  fs::path dir = fs::path(experiment.output.dir) / base;
  for (int i = 2; fs::exists(dir); ++i) dir = fs::path(experiment.output.dir) / (base + "-" + std::to_string(i));
  return dir;
}

std::string Number(const nlohmann::ordered_json& value, int precision, double scale = 1.0) {
  if (value.is_null()) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(precision) << value.get<double>() * scale;
  return out.str();
}

}  // namespace

namespace {

// A run as `mavex run` makes it.
struct FinishedRun {
  nlohmann::ordered_json summary;
  fs::path run_dir;
  bool recorded = false;  // a replay was written
};
FinishedRun RunMission(const RunArgs& args) {
  std::signal(SIGINT, OnInterrupt);  // first: a Ctrl-C while loading still ends in a summary
  std::signal(SIGTERM, OnInterrupt);
  std::signal(SIGHUP, OnInterrupt);  // a closed terminal or ssh session
  Registry registry;
  const Experiment experiment = LoadExperiment(args.config, registry);
  const std::vector<std::string> missing = experiment.MissingForRun();
  if (!missing.empty()) {
    throw ConfigError(args.config.config.string() + ": a run needs the blocks " + JoinNames(missing) +
                      ", which the config does not give (see configs/default.yaml)");
  }
  sim::MissionOptions options;
  options.run_dir = args.out_dir.empty() ? NewRunDir(experiment) : fs::path(args.out_dir);
  options.replace_finished = args.force;
  options.interrupt = &g_interrupt;
  options.progress = isatty(STDERR_FILENO) != 0;
  return FinishedRun{sim::RunMission(experiment, registry, options), options.run_dir, experiment.output.recording};
}

}  // namespace

int Run(const RunArgs& args) {
  const FinishedRun run = RunMission(args);
  const nlohmann::ordered_json& s = run.summary;
  const fs::path& run_dir = run.run_dir;
  const auto& p = s["planning_ms"];
  std::cout << "mavex run: " << s["world"].get<std::string>() << " with " << s["goal_selector"].get<std::string>()
            << " + " << s["path_planner"].get<std::string>() << " on " << s["map"].get<std::string>() << ", seed "
            << s["seed"] << "\n"
            << "  termination       " << s["termination"].get<std::string>() << " ("
            << s["termination_detail"].get<std::string>() << ")\n"
            << "  simulated time    " << Number(s["sim_time_s"], 1) << " s in " << Number(s["wall_time_s"], 1)
            << " s wall (" << Number(s["real_time_factor"], 1) << "x real time), " << s["frames"] << " frames\n"
            << "  explored          " << Number(s["explored_fraction"], 1, 100.0) << " % of "
            << Number(s["explorable_volume_m3"], 1) << " m^3 (90 % at " << Number(s["time_to_90_s"], 1)
            << " s, 95 % at " << Number(s["time_to_95_s"], 1) << " s)\n"
            << "  surface coverage  " << Number(s["coverage_fraction"], 1, 100.0) << " % of "
            << s["surface_faces_total"] << " faces, " << Number(s["coverage_observable_fraction"], 1, 100.0)
            << " % of the " << s["surface_faces_observable"] << " observable\n"
            << "  path length       " << Number(s["path_length_m"], 1) << " m\n"
            << "  planning          " << s["planning_iterations"] << " iterations, median " << Number(p["median"], 1)
            << " ms, p95 " << Number(p["p95"], 1) << " ms, max " << Number(p["max"], 1) << " ms\n"
            << "  collisions        " << s["collisions"] << " (min clearance " << Number(s["min_clearance_m"], 3)
            << " m)\n"
            << "  run directory     " << run_dir.string() << "\n";
  if (run.recorded) std::cout << "  replay            mavex view " << run_dir.string() << "\n";
  return s["termination"] == "interrupted" ? 130 : 0;
}

int BenchRun(const BenchRunArgs& args) {
  const FinishedRun run = RunMission(args.run);
  const nlohmann::ordered_json& s = run.summary;
  const fs::path& run_dir = run.run_dir;
  // The stages of the frame loop as the summary's wall_ms counts them, and what they leave of
  // the loop's wall time. The observable faces are found before the loop (shown, not a share).
  const double wall_ms = 1000.0 * s["wall_time_s"].get<double>();
  const double frames = std::max(1.0, s["frames"].get<double>());
  nlohmann::ordered_json stages;
  double counted_ms = 0.0;
  const auto add = [&](const std::string& name, double ms) {
    stages[name] = {{"total_ms", ms}, {"per_frame_ms", ms / frames}, {"share", ms / wall_ms}};
  };
  for (const auto& [key, name] : {std::pair{"render", "render"},
                                  {"integrate", "integrate"},
                                  {"judge", "judge"},
                                  {"planning", "plan"},
                                  {"replay", "record"}}) {
    const double ms = s["wall_ms"].value(key, 0.0);
    counted_ms += ms;
    add(name, ms);
  }
  add("other", std::max(0.0, wall_ms - counted_ms));
  const double observable_ms = s["wall_ms"].value("observable_faces", 0.0);
  nlohmann::ordered_json out;
  out["run_directory"] = run_dir.string();
  for (const char* key :
       {"world", "goal_selector", "path_planner", "map", "seed", "termination", "sim_time_s", "wall_time_s",
        "real_time_factor", "frames", "time_to_95_s", "planning_iterations", "planning_ms"})
    out[key] = s[key];
  out["stages"] = stages;
  out["observable_faces_ms"] = observable_ms;
  // Beside the loop (mission.overlap): frames rendered and faces judged on a worker while the map integrated.
  const double ahead_ms = s["wall_ms"].value("render_ahead", 0.0),
               judge_beside_ms = s["wall_ms"].value("judge_beside", 0.0);
  out["render_ahead_ms"] = ahead_ms;
  out["judge_beside_ms"] = judge_beside_ms;
  out["frames_rendered_ahead"] = s.value("frames_rendered_ahead", nlohmann::ordered_json::object());
  if (args.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << "mavex bench run: " << s["world"].get<std::string>() << " with "
              << s["goal_selector"].get<std::string>() << ", " << Number(s["sim_time_s"], 1) << " s simulated in "
              << Number(s["wall_time_s"], 1) << " s wall (" << Number(s["real_time_factor"], 1) << "x real time), "
              << s["frames"] << " frames\n"
              << "  stage              total s   ms/frame   share of the wall time\n";
    for (const auto& [name, stage] : stages.items()) {
      std::cout << "  " << std::left << std::setw(17) << name << std::right << std::setw(9)
                << Number(stage["total_ms"], 2, 1e-3) << std::setw(11) << Number(stage["per_frame_ms"], 2)
                << std::setw(7) << Number(stage["share"], 0, 100.0) << " %\n";
    }
    const auto& p = s["planning_ms"];
    const auto& ahead = out["frames_rendered_ahead"];
    if (ahead.value("used", 0) + ahead.value("dropped", 0) > 0) {
      std::cout << "  beside the loop: " << ahead.value("used", 0) << " frames rendered ahead on a worker and used, "
                << ahead.value("dropped", 0) << " dropped, " << Number(ahead_ms, 2, 1e-3) << " s; faces judged "
                << Number(judge_beside_ms, 2, 1e-3) << " s\n";
    }
    std::cout << "  before the loop: the ground truth's observable faces, " << Number(observable_ms, 2, 1e-3) << " s\n"
              << "  planning per iteration: median " << Number(p["median"], 1) << " ms, p95 " << Number(p["p95"], 1)
              << " ms, max " << Number(p["max"], 1) << " ms over " << s["planning_iterations"] << " iterations\n"
              << "  run directory " << run_dir.string() << "\n";
  }
  return s["termination"] == "interrupted" ? 130 : 0;
}

int Validate(const ValidateArgs& args) {
  Registry registry;
  const Experiment experiment = LoadExperiment(args.config, registry);
  if (!args.effective.empty()) {
    const std::string yaml = experiment.EffectiveYaml(registry);
    if (args.effective == "-") {
      std::cout << yaml;
    } else {
      std::ofstream out(args.effective);
      if (!(out << yaml)) throw RuntimeError(args.effective + ": cannot write the effective config");
    }
  }
  const std::vector<std::string> missing = experiment.MissingForRun();
  const std::string checked = missing.empty() ? "; " + PreflightCheck(experiment, registry) : "";
  std::cerr << args.config.config.string() << ": valid (" << registry.List().size() << " plugins from "
            << registry.libraries().size() << " libraries" << checked << ")\n";
  if (!missing.empty()) {
    std::cerr << "note: `mavex run` also needs the blocks " << JoinNames(missing) << "\n";
  }
  return 0;
}

int Plugins(const PluginsArgs& args) {
  Registry registry;
  std::vector<fs::path> extra(args.plugin_paths.begin(), args.plugin_paths.end());
  const std::vector<fs::path> search = Registry::SearchPath(extra);
  registry.LoadFolders(search);
  const auto list = registry.List();
  if (args.json) {
    nlohmann::ordered_json out;
    out["mavex_version"] = Version();
    out["plugin_api_version"] = PluginApiVersion();
    out["search_path"] = nlohmann::ordered_json::array();
    for (const fs::path& folder : search) out["search_path"].push_back(folder.string());
    out["plugins"] = nlohmann::ordered_json::array();
    for (const PluginInfo* info : list) {
      nlohmann::ordered_json plugin{{"name", info->name},
                                    {"role", ToString(info->role)},
                                    {"library", info->library},
                                    {"doc", info->doc},
                                    {"parameters", nlohmann::ordered_json::array()}};
      for (const ParamInfo& param : info->parameters) {
        plugin["parameters"].push_back({{"name", param.name},
                                        {"type", param.type},
                                        {"default", DefaultJson(param)},
                                        {"range", param.range},
                                        {"required", param.required},
                                        {"doc", param.doc}});
      }
      if (info->role == Role::kGoalSelector) plugin["uses_path_planner"] = info->goal_selector.uses_path_planner;
      out["plugins"].push_back(plugin);
    }
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  if (list.empty()) {
    std::cout << "no plugins found; searched:\n";
    for (const fs::path& folder : search) std::cout << "  " << folder.string() << "\n";
    return 0;
  }
  for (const PluginInfo* info : list) {
    std::cout << info->name << "  (" << ToString(info->role) << ")  " << info->doc << "\n"
              << "  library: " << info->library << "\n";
    if (info->role == Role::kGoalSelector && !info->goal_selector.uses_path_planner)
      std::cout << "  uses no path_planner\n";
    for (const ParamInfo& param : info->parameters) {
      std::cout << "  " << param.name << ": " << param.type << " = " << param.default_value;
      if (!param.range.empty()) std::cout << "  [" << param.range << "]";
      if (param.required) std::cout << "  (required)";
      std::cout << "  " << param.doc << "\n";
    }
  }
  return 0;
}

}  // namespace mavex::cli
