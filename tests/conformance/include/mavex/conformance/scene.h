#pragma once
// What the contract suites test plugins in: a plugin named by its type and parameters, an
// analytic ground-truth world (two rooms joined by a door), and a scene of shipped plugins built
// around it as the host builds a run (docs/architecture.md): map, sensor, vehicle, utilities,
// path planner, each with its Context. A suite creates the plugin under test into the scene.
//
// The plugins are found where mavex finds them (Registry::SearchPath(): MAVEX_PLUGIN_PATH, then
// the folder beside libmavex_core), so an installed out-of-tree plugin is found by its name.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "mavex/core/config.h"
#include "mavex/core/context.h"
#include "mavex/core/map.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/registry.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "mavex/core/vehicle.h"
#include "mavex/core/world.h"

namespace mavex::conformance {

/// The plugin a suite tests: its registered type, its block's parameters (a YAML map, `type`
/// left out) and, for planners, goal selectors and utilities, the scene's blocks to change (a
/// YAML map of role keys as in an experiment config: `map`, `sensor`, `vehicle`, `path_planner`
/// (null: none), `utilities`). Every suite takes one as its parameter:
///   INSTANTIATE_TEST_SUITE_P(Acme, PathPlannerConformance,
///                            ::testing::Values(PluginUnderTest{"acme/straight_line"}), PluginTestName);
struct PluginUnderTest {
  std::string type;
  std::string params = "{}";
  std::string scene = "{}";
};
void PrintTo(const PluginUnderTest& plugin, std::ostream* out);
/// Letters and digits kept, everything else '_' ("acme/straight_line" -> "acme_straight_line").
std::string FileSafe(std::string text);
/// A test name from the type and the parameter's index ("acme_straight_line_0").
std::string PluginTestName(const ::testing::TestParamInfo<PluginUnderTest>& info);

/// Axis-aligned solid boxes, ray cast exactly: the suites' ground truth.
class BoxWorld final : public World {
 public:
  explicit BoxWorld(std::vector<Aabb> solids_W);
  /// Two rooms, 8 x 6 x 3 m inside ([0, 8] x [0, 6] x [0, 3]) with 0.2 m walls, floor and
  /// ceiling, split at x = 4 by a wall with a door 1.2 m wide (y in [2.4, 3.6]) and 2.2 m high.
  static BoxWorld TwoRooms();

  const std::string& name() const override { return name_; }
  Aabb bounding_box_W() const override;
  void CastRays(const Eigen::Vector3f* origins_W, const Eigen::Vector3f* directions_W, std::size_t count,
                float min_range_m, float max_range_m, float* range_m) const override;
  /// Distance along a unit ray to the first solid within [min, max], else +infinity.
  double Cast(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W, double min_range_m,
              double max_range_m) const;
  bool InSolid(const Eigen::Vector3d& p_W) const;
  const std::vector<Aabb>& solids() const { return solids_; }

 private:
  std::string name_ = "two_rooms";
  std::vector<Aabb> solids_;
};

/// The shipped plugins a scene is made of, unless PluginUnderTest::scene says otherwise.
std::string DefaultSceneYaml();

/// The parts of a run around the plugin under test, in the host's construction order.
class Scene {
 public:
  /// Loads the plugins of Registry::SearchPath() and builds the scene's blocks: `overrides` (a
  /// YAML map by role key) replaces whole blocks of DefaultSceneYaml(). Throws what the registry
  /// and the plugins throw.
  explicit Scene(const std::string& overrides = "{}", std::uint64_t seed = 1);
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  /// A Context for a plugin of block `block`, lending every part built so far.
  Context ContextFor(const std::string& block) const;
  /// Creates a plugin of this scene's registry from a type and a YAML map of parameters.
  template <class Role>
  Handle<Role> Create(const PluginUnderTest& plugin, const std::string& block) {
    return registry_.Create<Role>(plugin.type, Block(plugin, block), ContextFor(block));
  }
  ConfigBlock Block(const PluginUnderTest& plugin, const std::string& block);

  /// Renders and integrates frames from `from`, turning through `yaws` yaws evenly around; the
  /// sphere of `free_radius_m` around it is marked free first (as the mission's start).
  void LookAround(const Pose& from, int yaws = 8, double free_radius_m = 0.6);

  /// The start the suites fly from (room A, 1 m up) and a goal in known free space after
  /// LookAround(start()).
  static Pose Start() { return Pose(Eigen::Vector3d(1.5, 3.0, 1.0), 0.0); }
  static Pose NearGoal() { return Pose(Eigen::Vector3d(2.5, 2.2, 1.0), -0.5); }

  Registry& registry() { return registry_; }
  const BoxWorld& world() const { return world_; }
  Map& map() { return *map_; }
  Sensor& sensor() { return *sensor_; }
  Vehicle& vehicle() { return *vehicle_; }
  PathPlanner* planner() { return planner_.get(); }
  const Aabb& bounds() const { return bounds_W_; }
  StderrLogger& logger() { return logger_; }

 private:
  Registry registry_;
  BoxWorld world_;
  YAML::Node blocks_;
  std::uint64_t seed_;
  Aabb bounds_W_;
  StderrLogger logger_{LogLevel::kWarning};
  Handle<Map> map_;
  Handle<Sensor> sensor_;
  Handle<Vehicle> vehicle_;
  std::vector<Handle<Utility>> utility_handles_;
  std::map<std::string, Utility*> utilities_;
  Handle<PathPlanner> planner_;
  std::vector<std::unique_ptr<ConfigSource>> sources_;
};

// Sanitizer builds (AddressSanitizer, which every sanitizer build of mavex has) run several
// times slower: their slack is larger by as much.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kSanitizerSlowdown = 4.0;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr double kSanitizerSlowdown = 4.0;
#else
constexpr double kSanitizerSlowdown = 1.0;
#endif
#else
constexpr double kSanitizerSlowdown = 1.0;
#endif

/// The largest time a stop condition may be overrun by (a poll at least this often), s.
constexpr double kStopSlackS = 0.25 * kSanitizerSlowdown;

}  // namespace mavex::conformance
