#pragma once
// The experiment config of DESIGN §3: one YAML file with host blocks (seed, world, mission,
// metrics, output) and plugin blocks (map, sensor, vehicle, goal_selector, path_planner,
// utilities), checked strictly and as a whole.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mavex/core/config.h"
#include "mavex/core/export.h"
#include "mavex/core/plugin.h"

namespace mavex {

class Registry;

/// A config file as loaded: parsed, checked for duplicate keys, with --set overrides applied.
class ConfigDocument {
 public:
  /// Throws ConfigError naming the file when it cannot be read, is not YAML or not a map.
  /// Duplicate keys (yaml-cpp keeps the first silently) and malformed overrides are kept in
  /// problems(), which CheckExperiment() reports with everything else.
  /// `overrides` are "a.b.c=value" with the value parsed as YAML; intermediate maps are created.
  /// An override that changes a plugin block's type (`goal_selector.type=nearest_frontier`,
  /// `utilities.entropy.type=...`) drops the block's other keys from the file, which were the
  /// old plugin's (keys set by earlier overrides stay); notes() says which.
  /// `unsets` ("a.b.c", --unset) remove keys of the file before any override is applied; a key
  /// the file does not hold is a problem.
  static ConfigDocument Load(const std::filesystem::path& file, const std::vector<std::string>& overrides = {},
                             const std::vector<std::string>& unsets = {});
  /// The same from text; `name` stands in for the file name in messages, relative paths in the
  /// config resolve against the current directory.
  static ConfigDocument Parse(const std::string& yaml, const std::string& name,
                              const std::vector<std::string>& overrides = {},
                              const std::vector<std::string>& unsets = {});

  const YAML::Node& root() const { return root_; }
  const ConfigSource& source() const { return source_; }
  const Diagnostics& problems() const { return problems_; }
  /// What the overrides did beyond setting keys, one sentence each (the keys a type switch dropped).
  const std::vector<std::string>& notes() const { return notes_; }
  /// A path written in the config: absolute as is, relative to the config file's folder.
  std::filesystem::path Resolve(const std::string& path) const;

 private:
  ConfigDocument() = default;
  void ApplyUnsets(const std::vector<std::string>& unsets);
  void ApplyOverrides(const std::vector<std::string>& overrides);

  YAML::Node root_;
  Diagnostics problems_;
  std::vector<std::string> notes_;
  ConfigSource source_;
  std::filesystem::path base_dir_;
};

/// Exploration bounds in the world frame, m.
struct BoundsConfig {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  template <class V>
  void Visit(V& v) {
    v("min", min, "lower corner [x, y, z], m").Required();
    v("max", max, "upper corner [x, y, z], m").Required();
  }
  void Validate(Rules& rules) const;
};

struct WorldConfig {
  std::string name;  // a shipped world
  std::string file;  // or any mav-worlds/v1 file, relative to the config's folder
  std::optional<BoundsConfig> bounds_m;
  bool include_optional = false;
  template <class V>
  void Visit(V& v) {
    v("name", name, "shipped world to load (apartment, maze, powerplant, ...)");
    v("file", file, "mav-worlds/v1 YAML file, relative to this config (instead of name)");
    v("bounds_m", bounds_m, "exploration bounds {min, max} where the world file has none");
    v("include_optional", include_optional,
      "also load the world's optional elements (enclosures, floor/ceiling slabs)");
  }
  void Validate(Rules& rules) const;
};

struct MissionConfig {
  std::vector<double> start{0.0, 0.0, 1.0, 0.0};
  double max_time_s = 600.0;
  std::optional<std::vector<double>> sampling_z_m;
  bool charge_planning_time = false;
  std::optional<double> start_free_radius_m;
  bool initial_turn = true;
  int min_frontier_voxels = 4;
  int blacklist_after_failures = 3;
  int stuck_after_failures = 10;
  double frontier_reach_m = 1.5;
  double replan_utility_fraction = 0.5;
  std::optional<double> planning_budget_s;
  std::optional<double> plugin_timeout_s = 600.0;
  bool overlap = true;
  template <class V>
  void Visit(V& v) {
    v("start", start, "start pose [x, y, z, yaw], world frame, m and rad").Size(4);
    v("max_time_s", max_time_s, "simulated time cap, s").Positive();
    v("sampling_z_m", sampling_z_m, "[min, max] height band for goal sampling, m (null: the bounds)").Size(2);
    v("charge_planning_time", charge_planning_time, "advance the mission clock by planning wall time");
    v("start_free_radius_m", start_free_radius_m,
      "the map marks unknown space this close to the start free, m (null: twice the safety radius + 2 voxels, so the "
      "safety sphere can leave the start; 0: off)")
        .NonNegative();
    v("initial_turn", initial_turn, "turn a full circle in place before the first plan");
    v("min_frontier_voxels", min_frontier_voxels,
      "frontier blocks with fewer frontier voxels are ignored (and do not keep the mission going)")
        .AtLeast(1);
    v("blacklist_after_failures", blacklist_after_failures,
      "a frontier block is given up after this many failed plans, visits that left it, taught the map less than its "
      "frontier and cleared none of its frontier voxels, or paths to it that the mission's path check blocked as they "
      "were given and that got the vehicle nowhere, twice in a row")
        .AtLeast(1);
    v("stuck_after_failures", stuck_after_failures,
      "consecutive planning iterations without a path before termination `stuck`")
        .AtLeast(1);
    v("frontier_reach_m", frontier_reach_m,
      "before a run ends `stuck`, the frontier blocks farther than this from every point the vehicle can fly to are "
      "given up, m; with none left the run ends `no_frontiers` (0: off)")
        .NonNegative();
    v("replan_utility_fraction", replan_utility_fraction,
      "replan when the goal's utility falls below this fraction of its value at selection (0: never)")
        .Within(0.0, 1.0);
    v("planning_budget_s", planning_budget_s,
      "wall-clock budget per planning iteration, s (null: none; when hit, results depend on the machine)")
        .Positive();
    v("plugin_timeout_s", plugin_timeout_s,
      "a plugin call (select, render, integrate, advance, save) still running after this much wall time ends the run "
      "as `error` naming it, s (null: never)")
        .Positive();
    v("overlap", overlap,
      "while the map integrates a frame, judge its faces and render the next frame on another core (the next only "
      "where the sensor is stateless and the vehicle can tell its next pose); the same run either way");
  }
  void Validate(Rules& rules) const;
};

struct MetricsConfig {
  std::optional<double> resolution_m;
  double max_incidence_deg = 60.0;
  int min_face_pixels = 25;
  double observable_stride_m = 0.5;
  int observable_yaws = 16;
  std::string explorable = "flood_fill";
  template <class V>
  void Visit(V& v) {
    v("resolution_m", resolution_m, "ground-truth voxel edge, m (null: map.resolution_m)").Positive();
    v("max_incidence_deg", max_incidence_deg, "largest view/normal angle at which a face counts as seen")
        .Within(0.0, 90.0);
    v("min_face_pixels", min_face_pixels, "smallest projected area of a seen face, pixels").NonNegative();
    v("observable_stride_m", observable_stride_m,
      "observable faces: camera positions every this much in x and y (and levels through the sampling band every 0.2 "
      "m), m")
        .Within(0.05, 5.0);
    v("observable_yaws", observable_yaws, "observable faces: yaws per camera position, evenly around").Within(1, 360);
    v("explorable", explorable,
      "explorable set: every free voxel the start's flood fill reaches in the bounds, or only those "
      "the world encloses (12 of 16 horizontal rays meet a surface: for open meshes, walls only, mines)")
        .OneOf({"flood_fill", "enclosed"});
  }
};

struct OutputConfig {
  std::string dir = "runs";
  bool recording = true;
  double replay_map_period_s = 0.5;
  template <class V>
  void Visit(V& v) {
    v("dir", dir, "folder under which run directories are made (relative to the working directory)");
    v("recording", recording,
      "write the run's replay (replay/ in the run directory: map changes, candidates, paths) for `mavex view`");
    v("replay_map_period_s", replay_map_period_s,
      "the replay records the map's changes at most this often, simulated s (0: every frame)")
        .Within(0.0, 60.0);
  }
};

/// A plugin block of the config: `type:` and that plugin's parameters.
struct PluginBlock {
  Role role = Role::kMap;
  std::string key_path;  // "map", "utilities.entropy"
  std::string type;      // registered plugin name
  YAML::Node node;
};

/// A checked experiment config: every block read, every plugin found, every reference resolved.
struct Experiment {
  explicit Experiment(ConfigDocument checked) : document(std::move(checked)) {}

  ConfigDocument document;
  std::int64_t seed = 1;
  std::vector<std::filesystem::path> plugin_paths;  // resolved
  std::optional<WorldConfig> world;
  MissionConfig mission;
  MetricsConfig metrics;
  OutputConfig output;
  std::map<Role, PluginBlock> plugins;  // the role blocks present
  std::vector<PluginBlock> utilities;   // in file order
  /// The goal selector calls the path planner (GoalSelectorSpecs): then a run needs path_planner.
  bool selector_uses_path_planner = true;

  /// Blocks of the roles the mission loop needs that the config does not give (path_planner not
  /// when the goal selector does without one).
  std::vector<std::string> MissingForRun() const;
  /// The effective config: every block with its defaults filled in and marked `# default`.
  std::string EffectiveYaml(const Registry& registry) const;
};

/// The host blocks alone, for commands that need no plugin (`mavex world CONFIG`).
struct HostBlocks {
  std::optional<WorldConfig> world;
  MissionConfig mission;
  MetricsConfig metrics;
  OutputConfig output;
};
/// Reads world, mission, metrics and output strictly into `diagnostics` (checking that a
/// world.file exists); plugin blocks are not looked at.
HostBlocks ReadHostBlocks(const ConfigDocument& document, Diagnostics& diagnostics);

/// Top-level keys of an experiment config (DESIGN §3), in the order they are written out.
const std::vector<std::string>& ExperimentKeys();

/// Reads and checks a whole config. Loads the plugin libraries of the search path (the config's
/// plugin_paths first) into `registry` unless `load_plugins` is false. Throws ConfigError with
/// every problem of the file at once, PluginLoadError for a library that cannot be used.
Experiment CheckExperiment(ConfigDocument document, Registry& registry, bool load_plugins = true);

}  // namespace mavex
