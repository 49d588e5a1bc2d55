#include "mavex/sim/mission/assembly.h"

#include <sstream>

#include "mavex/core/errors.h"
#include "mavex/sim/ground_truth.h"
#include "mavex/sim/replay.h"

namespace mavex::sim {

namespace {

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << "[" << FormatNumber(v.x()) << ", " << FormatNumber(v.y()) << ", " << FormatNumber(v.z()) << "]";
  return out.str();
}

// A run is refused above this many frames (1000 Hz for almost 3 hours).
constexpr double kMaxFrames = 10e6;

Context ContextFor(const Experiment& experiment, const AssembledRun& parts, const PluginBlock& block, Logger& logger) {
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
}

template <class T>
Handle<T> Create(const Experiment& experiment, const Registry& registry, const AssembledRun& parts,
                 const PluginBlock& block, Logger& logger, const World* world = nullptr) {
  Context context = ContextFor(experiment, parts, block, logger);
  context.world_ptr = world;
  return registry.Create<T>(block.type,
                            ConfigBlock{block.node, block.key_path, &experiment.document.source(), {"type"}}, context);
}

}  // namespace

void AssembleBody(const Experiment& experiment, const Registry& registry, Logger& logger, AssembledRun& parts) {
  parts.world = LoadWorld(*experiment.world, &experiment.document);
  parts.bounds_W = parts.world.bounds_W;
  parts.sampling_min_z_m = parts.bounds_W.min_W.z();
  parts.sampling_max_z_m = parts.bounds_W.max_W.z();
  if (experiment.mission.sampling_z_m) {
    parts.sampling_min_z_m = (*experiment.mission.sampling_z_m)[0];
    parts.sampling_max_z_m = (*experiment.mission.sampling_z_m)[1];
  }
  parts.map = Create<Map>(experiment, registry, parts, experiment.plugins.at(Role::kMap), logger);
  // The sensor is the only part that sees the ground truth.
  parts.sensor = Create<Sensor>(experiment, registry, parts, experiment.plugins.at(Role::kSensor), logger,
                                parts.world.world.get());
  parts.vehicle = Create<Vehicle>(experiment, registry, parts, experiment.plugins.at(Role::kVehicle), logger);
}

void AssembleRun(const Experiment& experiment, const Registry& registry, Logger& logger, AssembledRun& parts) {
  AssembleBody(experiment, registry, logger, parts);
  AssemblePlanning(experiment, registry, logger, parts);
}

void AssemblePlanning(const Experiment& experiment, const Registry& registry, Logger& logger, AssembledRun& parts) {
  for (const PluginBlock& utility : experiment.utilities) {
    parts.utility_handles.push_back(Create<Utility>(experiment, registry, parts, utility, logger));
    parts.utilities[utility.key_path.substr(utility.key_path.find('.') + 1)] = parts.utility_handles.back().get();
  }
  if (const auto planner = experiment.plugins.find(Role::kPathPlanner); planner != experiment.plugins.end())
    parts.planner = Create<PathPlanner>(experiment, registry, parts, planner->second, logger);
  parts.selector =
      Create<GoalSelector>(experiment, registry, parts, experiment.plugins.at(Role::kGoalSelector), logger);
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

double MetricsResolutionM(const Experiment& experiment, const AssembledRun& parts) {
  return experiment.metrics.resolution_m.value_or(parts.map->specs().resolution_m);
}

Pose Preflight(const Experiment& experiment, const Registry& registry, Logger& logger, AssembledRun& parts) {
  AssembleBody(experiment, registry, logger, parts);
  const Pose start = CheckedStart(experiment, parts);
  const double resolution_m = MetricsResolutionM(experiment, parts);
  const double voxels = GroundTruthVoxels(parts.bounds_W, resolution_m);
  if (voxels > kMaxGroundTruthVoxels) {
    const std::string key = experiment.metrics.resolution_m ? "metrics.resolution_m" : "map.resolution_m";
    throw ConfigError(experiment.document.source().file.string() + ": " + key + " " + FormatNumber(resolution_m) +
                      " m makes the ground truth " + FormatNumber(voxels / 1e6) + " million voxels over the bounds (" +
                      FormatNumber(parts.bounds_W.VolumeM3()) + " m^3), above its limit of " +
                      FormatNumber(kMaxGroundTruthVoxels / 1e6) +
                      " million; use a coarser metrics.resolution_m (the map may stay finer) or smaller bounds");
  }
  // Frames: the run's length and every per-frame file grow with them.
  const double rate_hz = parts.sensor->specs().rate_hz, max_time_s = experiment.mission.max_time_s;
  if (max_time_s * rate_hz > kMaxFrames || 1.0 / rate_hz > max_time_s) {
    throw ConfigError(experiment.document.source().file.string() + ": mission.max_time_s " + FormatNumber(max_time_s) +
                      " s at sensor.rate_hz " + FormatNumber(rate_hz) + " makes " + FormatNumber(max_time_s * rate_hz) +
                      " frames; a run needs at least 1 and at most " + FormatNumber(kMaxFrames / 1e6) + " million");
  }
  // The replay's grid: the bounds grown by the camera's pyramid (a 179 deg field of view at 5 m
  // reaches 570 m sideways: 24 billion voxels, std::bad_alloc).
  if (experiment.output.recording) {
    const Eigen::Vector3d dims =
        ReplayRecorder::GridFor(parts.map->specs().resolution_m, parts.sensor->specs(), parts.bounds_W)
            .dims.cast<double>();
    const double replay_voxels = dims.prod();
    if (replay_voxels > kMaxGroundTruthVoxels) {
      throw ConfigError(experiment.document.source().file.string() + ": the replay's grid (the bounds grown by the " +
                        "camera's field of view at sensor.range_m) would be " + FormatNumber(replay_voxels / 1e6) +
                        " million voxels, above its limit of " + FormatNumber(kMaxGroundTruthVoxels / 1e6) +
                        " million; narrow the field of view, shorten the range, or set output.recording: false");
    }
  }
  // A camera too coarse for the map: neighbouring rays pass more than a voxel apart at range.
  const double pixel_m = parts.sensor->specs().max_range_m / parts.sensor->specs().intrinsics.fx_px;
  const double map_m = parts.map->specs().resolution_m;
  if (pixel_m > map_m) {
    logger.Log(LogLevel::kWarning,
               "sensor: a pixel at the image centre spans " + FormatNumber(pixel_m) + " m at the camera's range (" +
                   FormatNumber(parts.sensor->specs().max_range_m) + " m), more than map.resolution_m (" +
                   FormatNumber(map_m) +
                   " m): voxels between neighbouring rays are missed, and projective integration may hold solid "
                   "voxels free (summary.json false_free_voxels); use more pixels, a shorter range or coarser voxels");
  }
  return start;
}

GroundTruth JudgedTruth(const Experiment& experiment, const AssembledRun& parts, const Pose& start,
                        const std::atomic<bool>* interrupt) {
  const double resolution = MetricsResolutionM(experiment, parts);
  GroundTruth truth(*parts.world.world, GroundTruthOptions{resolution, parts.bounds_W, start.position_W,
                                                           experiment.metrics.explorable == "enclosed", interrupt});
  const double safety = parts.vehicle->specs().safety_radius_m;
  if (!ExplorableSpaceHolds(truth, *parts.world.world, safety)) {
    throw StartError(experiment.document,
                     "the free space the start " + Vec(start.position_W) + " reaches (" +
                         FormatNumber(truth.explorable_volume_m3()) +
                         " m^3) has no room for the vehicle's "
                         "safety sphere (vehicle.safety_radius_m " +
                         FormatNumber(safety) +
                         "): the start is inside a solid (an open pillar, say) or a small sealed pocket");
  }
  return truth;
}

}  // namespace mavex::sim
