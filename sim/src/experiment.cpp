#include "mavex/sim/experiment.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "experiment_keys.h"
#include "mavex/core/registry.h"

namespace mavex {
namespace fs = std::filesystem;
using namespace experiment_keys;

namespace {

/// seed and plugin_paths: the scalar keys of the root.
struct RootConfig {
  std::int64_t seed = 1;
  std::vector<std::string> plugin_paths;
  template <class V>
  void Visit(V& v) {
    v("seed", seed, "seed of every random draw of the run (plugins derive their own streams)").NonNegative();
    v("plugin_paths", plugin_paths, "extra folders searched first for plugin libraries, relative to this config");
  }
};

bool IsSnakeName(const std::string& name) {
  return !name.empty() && name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos &&
         !(name[0] >= '0' && name[0] <= '9');
}

}  // namespace

// ---- Host blocks -----------------------------------------------------------------------------

void BoundsConfig::Validate(Rules& rules) const {
  rules.Check((min.array() < max.array()).all(), "max", "every coordinate of max must be above min's");
}

void WorldConfig::Validate(Rules& rules) const {
  rules.Check(!(name.empty() && file.empty()), "name", "give either name (a shipped world) or file");
  rules.Check(name.empty() || file.empty(), "file", "give name or file, not both");
}

void MissionConfig::Validate(Rules& rules) const {
  if (sampling_z_m && sampling_z_m->size() == 2) {
    rules.Check((*sampling_z_m)[0] < (*sampling_z_m)[1], "sampling_z_m", "expected [min, max] with min < max");
  }
}

const std::vector<std::string>& ExperimentKeys() {
  static const std::vector<std::string> keys{"seed",          "plugin_paths", "world",     "map",
                                             "sensor",        "vehicle",      "utilities", "path_planner",
                                             "goal_selector", "mission",      "metrics",   "output"};
  return keys;
}

std::vector<std::string> Experiment::MissingForRun() const {
  std::vector<std::string> missing;
  if (!world) missing.push_back("world");
  for (const Role role : BlockRoles()) {
    if (!plugins.count(role) && (role != Role::kPathPlanner || selector_uses_path_planner))
      missing.push_back(ToString(role));
  }
  return missing;
}

namespace {

// Checks one plugin block: `type:` names a plugin of the role; its parameters are the plugin's.
std::optional<PluginBlock> CheckPluginBlock(Role role, const std::string& key_path, const YAML::Node& node,
                                            const ConfigSource& source, const Registry& registry,
                                            Diagnostics& diagnostics, std::vector<ReadVisitor::Reference>& refs) {
  const std::vector<std::string> names = registry.Names(role);
  if (!node.IsMap()) {
    diagnostics.Add(source.Where(key_path, node.Mark()), key_path,
                    std::string("expected a map {type: PLUGIN, ...}, got '") + NodeText(node) + "'; " + ToString(role) +
                        " plugins: " + JoinNames(names));
    return std::nullopt;
  }
  const YAML::Node type = Lookup(node, kTypeKey);
  const std::string type_path = key_path + "." + kTypeKey;
  if (!type || !type.IsScalar() || type.Scalar().empty()) {
    diagnostics.Add(
        source.Where(type_path, type ? type.Mark() : node.Mark()), type_path,
        std::string(type ? "expected a plugin name, got '" + NodeText(type) + "'" : "missing required key 'type'") +
            "; " + ToString(role) + " plugins: " + JoinNames(names));
    return std::nullopt;
  }
  const std::string name = type.Scalar();
  const PluginEntry* entry = registry.Find(role, name);
  if (!entry) {
    std::string message =
        std::string("no ") + ToString(role) + " plugin '" + name + "'; registered: " + JoinNames(names);
    const std::vector<Role> elsewhere = registry.RolesOf(name);
    if (!elsewhere.empty()) {
      message += std::string(" ('") + name + "' is a " + ToString(elsewhere.front()) + " plugin)";
    } else if (auto guess = DidYouMean(name, names)) {
      message += "; did you mean '" + *guess + "'?";
    }
    diagnostics.Add(source.Where(type_path, type.Mark()), type_path, message);
    return std::nullopt;
  }
  entry->check(ConfigBlock{node, key_path, &source, {kTypeKey}}, diagnostics, &refs, nullptr);
  return PluginBlock{role, key_path, name, node};
}

template <class C>
C ReadHostBlock(const YAML::Node& root, const char* key, const ConfigSource& source, Diagnostics& diagnostics) {
  const YAML::Node node = Lookup(root, key);
  if (!node || node.IsNull()) return C{};
  return ReadConfig<C>(ConfigBlock{node, key, &source, {}}, diagnostics);
}

template <class C>
void EmitHostBlock(YAML::Emitter& out, const std::string& key, const C& config, const YAML::Node& root) {
  out << YAML::Key << key << YAML::Value << YAML::BeginMap;
  EmitConfig(out, config, Lookup(root, key));
  out << YAML::EndMap;
}

}  // namespace

HostBlocks ReadHostBlocks(const ConfigDocument& document, Diagnostics& diagnostics) {
  const YAML::Node& root = document.root();
  const ConfigSource& source = document.source();
  HostBlocks host;
  if (const YAML::Node world = Lookup(root, "world")) {
    host.world = ReadConfig<WorldConfig>(ConfigBlock{world, "world", &source, {}}, diagnostics);
    if (!host.world->file.empty()) {
      const fs::path file = document.Resolve(host.world->file);
      std::error_code ec;
      if (!fs::is_regular_file(file, ec)) {
        diagnostics.Add(
            source.Where("world.file", Lookup(world, "file").Mark()), "world.file",
            "'" + file.string() +
                (fs::is_directory(file, ec) ? "' is a folder, not a mav-worlds/v1 world file" : "' does not exist"));
      }
    }
  }
  host.mission = ReadHostBlock<MissionConfig>(root, "mission", source, diagnostics);
  host.metrics = ReadHostBlock<MetricsConfig>(root, "metrics", source, diagnostics);
  host.output = ReadHostBlock<OutputConfig>(root, "output", source, diagnostics);
  return host;
}

Experiment CheckExperiment(ConfigDocument document, Registry& registry, bool load_plugins) {
  const YAML::Node& root = document.root();
  const ConfigSource& source = document.source();
  Diagnostics diagnostics = document.problems();

  std::vector<std::string> reserved;
  for (const std::string& key : ExperimentKeys()) {
    if (key != "seed" && key != "plugin_paths") reserved.push_back(key);
  }
  const RootConfig top = ReadConfig<RootConfig>(ConfigBlock{root, "", &source, reserved}, diagnostics);

  Experiment experiment(document);
  experiment.seed = top.seed;
  for (std::size_t i = 0; i < top.plugin_paths.size(); ++i) {
    const fs::path folder = document.Resolve(top.plugin_paths[i]);
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) {
      diagnostics.Add(source.Where("plugin_paths", Lookup(root, "plugin_paths")[i].Mark()), "plugin_paths",
                      "folder '" + folder.string() + "' does not exist");
    }
    experiment.plugin_paths.push_back(folder);
  }
  if (load_plugins) registry.LoadFolders(Registry::SearchPath(experiment.plugin_paths));

  HostBlocks host = ReadHostBlocks(document, diagnostics);
  experiment.world = std::move(host.world);
  experiment.mission = host.mission;
  experiment.metrics = host.metrics;
  experiment.output = host.output;

  std::vector<ReadVisitor::Reference> refs;
  for (const Role role : BlockRoles()) {
    const YAML::Node node = Lookup(root, ToString(role));
    if (!node) continue;
    if (auto block = CheckPluginBlock(role, ToString(role), node, source, registry, diagnostics, refs)) {
      if (role == Role::kGoalSelector) {
        if (const PluginEntry* entry = registry.Find(role, block->type)) {
          experiment.selector_uses_path_planner = entry->info.goal_selector.uses_path_planner;
        }
      }
      experiment.plugins.emplace(role, std::move(*block));
    }
  }
  std::vector<std::string> utility_names;
  if (const YAML::Node utilities = Lookup(root, "utilities")) {
    if (!utilities.IsMap()) {
      diagnostics.Add(
          source.Where("utilities", utilities.Mark()), "utilities",
          "expected a map of named utility blocks {NAME: {type: PLUGIN, ...}}, got '" + NodeText(utilities) + "'");
    } else {
      for (const auto& item : utilities) {
        const std::string name = item.first.Scalar();
        const std::string key_path = "utilities." + name;
        utility_names.push_back(name);
        if (!IsSnakeName(name)) {
          diagnostics.Add(source.Where(key_path, item.first.Mark()), key_path,
                          "utility names are snake_case words (a-z, 0-9, _), got '" + name + "'");
        }
        if (auto block = CheckPluginBlock(Role::kUtility, key_path, item.second, source, registry, diagnostics, refs)) {
          experiment.utilities.push_back(std::move(*block));
        }
      }
    }
  }
  for (const ReadVisitor::Reference& ref : refs) {
    if (std::find(utility_names.begin(), utility_names.end(), ref.name) != utility_names.end()) continue;
    std::string message = "no utility '" + ref.name + "' under utilities:; defined: " + JoinNames(utility_names);
    if (auto guess = DidYouMean(ref.name, utility_names)) message += "; did you mean '" + *guess + "'?";
    diagnostics.Add(ref.where, ref.key_path, message);
  }
  diagnostics.ThrowIfAny();
  return experiment;
}

std::string Experiment::EffectiveYaml(const Registry& registry) const {
  const YAML::Node& root = document.root();
  const ConfigSource& source = document.source();
  YAML::Emitter out;
  out << YAML::Comment("effective config written by mavex " + std::string(Version()) + " (source " + SourceId() +
                       "); '# default' marks values the config did not set");
  out << YAML::BeginMap;
  RootConfig top;
  top.seed = seed;
  for (const fs::path& p : plugin_paths) top.plugin_paths.push_back(p.string());
  EmitConfig(out, top, root);
  Diagnostics ignored;  // the blocks were checked when the Experiment was made
  auto emit_plugin = [&](const PluginBlock& block) {
    const PluginEntry* entry = registry.Find(block.role, block.type);
    out << YAML::BeginMap << YAML::Key << kTypeKey << YAML::Value << block.type;
    if (entry) entry->check(ConfigBlock{block.node, block.key_path, &source, {kTypeKey}}, ignored, nullptr, &out);
    out << YAML::EndMap;
  };
  for (const std::string& key : ExperimentKeys()) {
    const auto role =
        std::find_if(BlockRoles().begin(), BlockRoles().end(), [&](Role r) { return key == ToString(r); });
    if (role != BlockRoles().end()) {
      const auto it = plugins.find(*role);
      if (it == plugins.end()) continue;
      out << YAML::Key << key << YAML::Value;
      emit_plugin(it->second);
    } else if (key == "utilities" && !utilities.empty()) {
      out << YAML::Key << key << YAML::Value << YAML::BeginMap;
      for (const PluginBlock& block : utilities) {
        out << YAML::Key << block.key_path.substr(std::string("utilities.").size()) << YAML::Value;
        emit_plugin(block);
      }
      out << YAML::EndMap;
    } else if (key == "world" && world) {
      WorldConfig resolved = *world;  // the effective config runs from any folder
      if (!resolved.file.empty())
        resolved.file = fs::absolute(document.Resolve(resolved.file)).lexically_normal().string();
      EmitHostBlock(out, key, resolved, root);
    } else if (key == "mission") {
      EmitHostBlock(out, key, mission, root);
    } else if (key == "metrics") {
      EmitHostBlock(out, key, metrics, root);
    } else if (key == "output") {
      EmitHostBlock(out, key, output, root);
    }
  }
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace mavex
