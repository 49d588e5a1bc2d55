#pragma once
// What a plugin library includes to register its plugins. See docs/writing-a-plugin.md.
#include <boost/dll/alias.hpp>
#include <functional>
#include <string>
#include <vector>

#include "mavex/core/config.h"
#include "mavex/core/context.h"
#include "mavex/core/export.h"
#include "mavex/core/version.h"

namespace mavex {

class Map;
class Sensor;
class Vehicle;
class GoalSelector;
class PathPlanner;
class Utility;

/// The roles of DESIGN §2. ToString gives the config block key ("path_planner").
enum class Role { kMap, kSensor, kVehicle, kGoalSelector, kPathPlanner, kUtility };
MAVEX_API const char* ToString(Role role);
MAVEX_API const std::vector<Role>& AllRoles();

template <class Base>
struct RoleOf;
template <>
struct RoleOf<Map> {
  static constexpr Role value = Role::kMap;
};
template <>
struct RoleOf<Sensor> {
  static constexpr Role value = Role::kSensor;
};
template <>
struct RoleOf<Vehicle> {
  static constexpr Role value = Role::kVehicle;
};
template <>
struct RoleOf<GoalSelector> {
  static constexpr Role value = Role::kGoalSelector;
};
template <>
struct RoleOf<PathPlanner> {
  static constexpr Role value = Role::kPathPlanner;
};
template <>
struct RoleOf<Utility> {
  static constexpr Role value = Role::kUtility;
};

/// For plugins without parameters.
struct NoParams {
  template <class V>
  void Visit(V&) {}
};

/// A registered plugin as the host sees it.
/// What a goal selector needs of the host, declared when it is registered.
struct GoalSelectorSpecs {
  /// It calls Context::path_planner(). When false (a selector whose own search is the planner,
  /// as nbvp's tree), a config may leave out the path_planner block.
  bool uses_path_planner = true;
};

struct PluginInfo {
  std::string name;  // registered name, used as `type:` in configs
  Role role = Role::kMap;
  std::string doc;  // one line
  std::vector<ParamInfo> parameters;
  std::string library;              // file it was loaded from (set by the Registry)
  GoalSelectorSpecs goal_selector;  // goal selectors only
};

/// One plugin's factory. The functions are instantiated in the plugin library (so the config
/// struct's Visit() runs there) and are only called while that library is loaded.
struct PluginEntry {
  PluginInfo info;
  /// Reads and checks a block's parameters, reporting every problem; writes the parameters with
  /// defaults into `effective` (an open YAML map) when it is not null.
  std::function<void(const ConfigBlock& block, Diagnostics& diagnostics, std::vector<ReadVisitor::Reference>* refs,
                     YAML::Emitter* effective)>
      check;
  /// Builds the object from a block (throws ConfigError if the block is bad); returns the
  /// role's interface pointer (Map*, Sensor*, ...) as void*.
  std::function<void*(const ConfigBlock& block, const Context& context)> create;
};

/// Handed to a library's registration function, which adds its plugins:
///   registrar.AddPathPlanner<RrtStarPlanner, RrtStarConfig>("acme/rrt_star", "one-line doc");
/// T must be constructible as T(const C& config, const Context& context); C has a Visit().
class MAVEX_API Registrar {
 public:
  template <class T, class C>
  void AddMap(const std::string& name, const std::string& doc) {
    Add<Map, T, C>(name, doc);
  }
  template <class T, class C>
  void AddSensor(const std::string& name, const std::string& doc) {
    Add<Sensor, T, C>(name, doc);
  }
  template <class T, class C>
  void AddVehicle(const std::string& name, const std::string& doc) {
    Add<Vehicle, T, C>(name, doc);
  }
  template <class T, class C>
  void AddGoalSelector(const std::string& name, const std::string& doc, GoalSelectorSpecs specs = {}) {
    Add<GoalSelector, T, C>(name, doc);
    entries_.back().info.goal_selector = specs;
  }
  template <class T, class C>
  void AddPathPlanner(const std::string& name, const std::string& doc) {
    Add<PathPlanner, T, C>(name, doc);
  }
  template <class T, class C>
  void AddUtility(const std::string& name, const std::string& doc) {
    Add<Utility, T, C>(name, doc);
  }

  std::vector<PluginEntry>& entries() { return entries_; }

 private:
  template <class Base, class T, class C>
  void Add(const std::string& name, const std::string& doc) {
    static_assert(std::is_base_of_v<Base, T>, "the plugin class must implement the role's interface");
    PluginEntry entry;
    entry.info = PluginInfo{name, RoleOf<Base>::value, doc, DescribeConfig<C>(), "", {}};
    entry.check = [](const ConfigBlock& block, Diagnostics& diagnostics, std::vector<ReadVisitor::Reference>* refs,
                     YAML::Emitter* effective) {
      const C config = ReadConfig<C>(block, diagnostics, refs);
      if (effective) EmitConfig(*effective, config, block.node);
    };
    entry.create = [](const ConfigBlock& block, const Context& context) -> void* {
      const C config = ReadConfigOrThrow<C>(block);
      Base* object = new T(config, context);
      return object;
    };
    entries_.push_back(std::move(entry));
  }

  std::vector<PluginEntry> entries_;
};

}  // namespace mavex

/// Exports a plugin library's three entry points (its plugin API version, its build id, its
/// register function). Use exactly once per library, at global scope:
///   MAVEX_PLUGIN_LIBRARY(acme::RegisterPlugins)   // void RegisterPlugins(mavex::Registrar&)
#define MAVEX_PLUGIN_LIBRARY(register_function)                        \
  namespace mavex_plugin_library {                                     \
  const int api_version = MAVEX_PLUGIN_API_VERSION;                    \
  const char* const build_id = MAVEX_BUILD_ID;                         \
  }                                                                    \
  BOOST_DLL_ALIAS(mavex_plugin_library::api_version, mavex_plugin_api) \
  BOOST_DLL_ALIAS(mavex_plugin_library::build_id, mavex_plugin_build)  \
  BOOST_DLL_ALIAS(register_function, mavex_register_plugins)
