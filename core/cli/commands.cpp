#include "commands.h"

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "mavex/core/errors.h"
#include "mavex/core/experiment.h"
#include "mavex/core/registry.h"
#include "mavex/core/version.h"
#include "mavex/sim/catalog.h"

namespace mavex::cli {
namespace fs = std::filesystem;

namespace {

// Checks the config, then that a named world is shipped (the core does not know the catalog).
Experiment LoadExperiment(const ConfigArgs& args, Registry& registry) {
  Experiment experiment = CheckExperiment(ConfigDocument::Load(args.config, args.overrides), registry);
  if (experiment.world && !experiment.world->name.empty()) {
    try {
      sim::ShippedWorldFile(experiment.world->name);
    } catch (const ConfigError& e) {
      const YAML::Node name = Lookup(Lookup(experiment.document.root(), "world"), "name");
      throw ConfigError({Diagnostic{experiment.document.source().Where("world.name", name.Mark()), "world.name", e.what()}});
    }
  }
  return experiment;
}

// A parameter's default as JSON, typed as the parameter is.
nlohmann::ordered_json DefaultJson(const ParamInfo& param) {
  if (param.type == "string" || param.type == "utility name") {
    const YAML::Node node = YAML::Load(param.default_value);
    return node.IsScalar() ? nlohmann::ordered_json(node.Scalar()) : nlohmann::ordered_json(nullptr);
  }
  std::function<nlohmann::ordered_json(const YAML::Node&)> convert = [&](const YAML::Node& node) -> nlohmann::ordered_json {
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

int Run(const RunArgs& args) {
  Registry registry;
  const Experiment experiment = LoadExperiment(args.config, registry);
  const std::vector<std::string> missing = experiment.MissingForRun();
  if (!missing.empty()) {
    throw ConfigError(args.config.config.string() + ": a run needs the blocks " + JoinNames(missing) +
                      ", which the config does not give (see configs/default.yaml)");
  }
  // Honest about what this build can do: the world loader, the simulated sensor and the
  // mission loop are not part of it yet, so nothing is flown and no run directory is written.
  throw RuntimeError(args.config.config.string() +
                     ": the config is valid and its plugins load, but this build of mavex " + Version() +
                     " has no mission loop yet (world loading, the simulated depth camera and the closed "
                     "loop come with their issues); nothing was run");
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
  std::cerr << args.config.config.string() << ": valid (" << registry.List().size() << " plugins from "
            << registry.libraries().size() << " libraries)\n";
  const std::vector<std::string> missing = experiment.MissingForRun();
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
      nlohmann::ordered_json plugin{{"name", info->name}, {"role", ToString(info->role)}, {"library", info->library},
                            {"doc", info->doc}, {"parameters", nlohmann::ordered_json::array()}};
      for (const ParamInfo& param : info->parameters) {
        plugin["parameters"].push_back({{"name", param.name}, {"type", param.type}, {"default", DefaultJson(param)},
                                        {"range", param.range}, {"required", param.required}, {"doc", param.doc}});
      }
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
