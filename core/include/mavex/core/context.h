#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

#include "mavex/core/export.h"
#include "mavex/core/types.h"

namespace mavex {

class Map;
class Sensor;
class Vehicle;
class PathPlanner;
class Utility;
class World;

enum class LogLevel { kDebug, kInfo, kWarning, kError };

/// Where plugins report. The host's logger writes to stderr; tests capture.
class MAVEX_API Logger {
 public:
  virtual ~Logger();
  virtual void Log(LogLevel level, std::string_view message) = 0;
};

/// Writes "mavex: warning: message" lines to stderr, at or above a level.
class MAVEX_API StderrLogger final : public Logger {
 public:
  explicit StderrLogger(LogLevel min_level = LogLevel::kInfo) : min_level_(min_level) {}
  void Log(LogLevel level, std::string_view message) override;

 private:
  LogLevel min_level_;
};

/// What the host lends a plugin at construction: non-owning references that outlive the plugin.
/// A plugin takes what it needs in its constructor through the accessors, which throw
/// UsageError naming the block when the host has not provided that part.
/// Construction order of the host: world, map, sensor, vehicle, utilities, path planner, goal
/// selector; each sees the parts built before it.
struct MAVEX_API Context {
  std::string block;       // config key path of the plugin's block ("path_planner", "utilities.entropy")
  std::uint64_t seed = 0;  // run seed; derive the plugin's own generator from it and `block`
  Logger* logger = nullptr;
  const World* world_ptr = nullptr;  // ground truth: sensors and metrics only
  const Map* map_ptr = nullptr;
  const Sensor* sensor_ptr = nullptr;
  const Vehicle* vehicle_ptr = nullptr;
  PathPlanner* path_planner_ptr = nullptr;                         // for goal selectors
  const std::map<std::string, Utility*>* utilities_ptr = nullptr;  // the config's `utilities:`
  Aabb exploration_bounds_W;                                       // where the mission explores (invalid: not set)
  double sampling_min_z_m = -1e9;                                  // band in which goals are sampled
  double sampling_max_z_m = 1e9;
  SamplingRegion sampling_region() const { return {exploration_bounds_W, sampling_min_z_m, sampling_max_z_m}; }

  const World& world() const;
  const Map& map() const;
  const Sensor& sensor() const;
  const Vehicle& vehicle() const;
  PathPlanner& path_planner() const;
  /// The utility the config defines under `utilities: {name: ...}`.
  /// Throws ConfigError listing the defined names when there is none of that name.
  Utility& utility(const std::string& name) const;
  Logger& log() const;
  /// A seed for this plugin's generator: the run seed mixed with the block path, so two plugins
  /// of one run draw independent streams and a plugin's stream does not depend on the others.
  std::uint64_t PluginSeed() const;
};

}  // namespace mavex
