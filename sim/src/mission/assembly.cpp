#include "mavex/sim/mission/assembly.h"

#include "mavex/core/errors.h"

namespace mavex::sim {

void AssembleRun(const Experiment& experiment, const Registry& registry, Logger& logger, AssembledRun& parts) {
  parts.world = LoadWorld(*experiment.world, &experiment.document);
  parts.bounds_W = parts.world.bounds_W;
  parts.sampling_min_z_m = parts.bounds_W.min_W.z();
  parts.sampling_max_z_m = parts.bounds_W.max_W.z();
  if (experiment.mission.sampling_z_m) {
    parts.sampling_min_z_m = (*experiment.mission.sampling_z_m)[0];
    parts.sampling_max_z_m = (*experiment.mission.sampling_z_m)[1];
  }
  const ConfigSource& source = experiment.document.source();
  auto context_for = [&](const PluginBlock& block) {
    Context context;
    context.block = block.key_path;
    context.seed = static_cast<std::uint64_t>(experiment.seed);
    context.logger = &logger;
    context.map_ptr = parts.map.get();
    context.sensor_ptr = parts.sensor.get();
    context.vehicle_ptr = parts.vehicle.get();
    context.path_planner_ptr = parts.planner.get();
    context.utilities_ptr = &parts.utilities;
    context.exploration_bounds_W = parts.bounds_W;
    context.sampling_min_z_m = parts.sampling_min_z_m;
    context.sampling_max_z_m = parts.sampling_max_z_m;
    return context;
  };
  auto block_of = [&](const PluginBlock& block) { return ConfigBlock{block.node, block.key_path, &source, {"type"}}; };
  const PluginBlock& map = experiment.plugins.at(Role::kMap);
  parts.map = registry.Create<Map>(map.type, block_of(map), context_for(map));
  const PluginBlock& sensor = experiment.plugins.at(Role::kSensor);
  Context sensor_context = context_for(sensor);
  sensor_context.world_ptr = parts.world.world.get();  // the only part that sees the ground truth
  parts.sensor = registry.Create<Sensor>(sensor.type, block_of(sensor), sensor_context);
  const PluginBlock& vehicle = experiment.plugins.at(Role::kVehicle);
  parts.vehicle = registry.Create<Vehicle>(vehicle.type, block_of(vehicle), context_for(vehicle));
  for (const PluginBlock& utility : experiment.utilities) {
    parts.utility_handles.push_back(registry.Create<Utility>(utility.type, block_of(utility), context_for(utility)));
    parts.utilities[utility.key_path.substr(utility.key_path.find('.') + 1)] = parts.utility_handles.back().get();
  }
  if (const auto planner = experiment.plugins.find(Role::kPathPlanner); planner != experiment.plugins.end()) {
    parts.planner =
        registry.Create<PathPlanner>(planner->second.type, block_of(planner->second), context_for(planner->second));
  }
  const PluginBlock& selector = experiment.plugins.at(Role::kGoalSelector);
  parts.selector = registry.Create<GoalSelector>(selector.type, block_of(selector), context_for(selector));
}

ConfigError StartError(const ConfigDocument& document, const std::string& message, const std::string& key) {
  const YAML::Node node = Lookup(Lookup(document.root(), "mission"), key);
  const std::string where =
      node ? document.source().Where("mission." + key, node.Mark()) : document.source().file.string();
  return ConfigError({Diagnostic{where, "mission." + key, message}});
}

double StartFreeRadiusM(const Experiment& experiment, const AssembledRun& parts) {
  return experiment.mission.start_free_radius_m.value_or(2.0 * parts.vehicle->specs().safety_radius_m +
                                                         2.0 * parts.map->specs().resolution_m);
}

Pose CheckedStart(const Experiment& experiment, const AssembledRun& parts) {
  const std::vector<double>& s = experiment.mission.start;
  const Pose start(Eigen::Vector3d(s[0], s[1], s[2]), s[3]);
  const std::string problem =
      StartProblem(*parts.world.world, parts.bounds_W, start.position_W, parts.vehicle->specs().body_radius_m);
  if (!problem.empty()) throw StartError(experiment.document, problem);
  const std::optional<double> free_m = experiment.mission.start_free_radius_m;
  const double usual_m = 2.0 * parts.vehicle->specs().safety_radius_m + 2.0 * parts.map->specs().resolution_m;
  if (free_m && *free_m > usual_m) {
    const double clearance_m = parts.world.world->DistanceToSurface(start.position_W, *free_m);
    if (clearance_m < *free_m) {
      throw StartError(experiment.document,
                       FormatNumber(*free_m) + " m reaches past the nearest surface, " + FormatNumber(clearance_m) +
                           " m from the start: the map would mark solid space free and count it explored; at most " +
                           FormatNumber(std::max(usual_m, clearance_m)) +
                           " m here (the default, twice the safety radius + 2 voxels, is always allowed)",
                       "start_free_radius_m");
    }
  }
  return start;
}

}  // namespace mavex::sim
