#pragma once
// Assembling a run: the world and the plugins of an experiment, each handed its Context, in
// the order of docs/architecture.md (world, map, sensor, vehicle, utilities, path planner, goal
// selector), destroyed in reverse; and the start pose checked against them.
#include <atomic>
#include <map>
#include <string>
#include <vector>

#include "mavex/core/context.h"
#include "mavex/core/goal_selector.h"
#include "mavex/core/map.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/registry.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "mavex/core/vehicle.h"
#include "mavex/sim/experiment.h"
#include "mavex/sim/ground_truth.h"
#include "mavex/sim/loaded_world.h"

namespace mavex::sim {

struct AssembledRun {
  LoadedWorld world;
  Aabb bounds_W;                                          // the exploration bounds
  double sampling_min_z_m = 0.0, sampling_max_z_m = 0.0;  // mission.sampling_z_m, else the bounds' z
  Handle<Map> map;
  Handle<Sensor> sensor;
  Handle<Vehicle> vehicle;
  std::vector<Handle<Utility>> utility_handles;
  std::map<std::string, Utility*> utilities;  // by name (the key under `utilities`)
  Handle<PathPlanner> planner;                // null when the goal selector needs none
  Handle<GoalSelector> selector;
};

/// AssembleRun in two steps: the world, map, sensor and vehicle (the body), then the
/// utilities, path planner and goal selector (the planning parts, which see the body).
void AssembleBody(const Experiment& experiment, const Registry& registry, Logger& logger, AssembledRun& parts);
void AssemblePlanning(const Experiment& experiment, const Registry& registry, Logger& logger, AssembledRun& parts);

/// Loads the world and creates every plugin of the experiment into `parts` (each sees in its
/// Context what was built before it; only the sensor sees the world). Errors are those of
/// LoadWorld and Registry::Create (a plugin's, naming its block).
void AssembleRun(const Experiment& experiment, const Registry& registry, Logger& logger, AssembledRun& parts);

/// mission.start as a pose; throws ConfigError (at mission.start) for a start outside the
/// bounds, in a solid or nearer a surface than the vehicle's body radius, and (at
/// mission.start_free_radius_m) for a free sphere set larger than its default that reaches past
/// the nearest surface: it would mark solid space free and count it explored.
Pose CheckedStart(const Experiment& experiment, const AssembledRun& parts);

/// What a run checks before it writes anything, and `mavex validate` and a sweep's pre-check
/// with it: the world loads (its file and meshes), the start passes CheckedStart, and the ground
/// truth's grid fits kMaxGroundTruthVoxels. Builds the world, map, sensor and vehicle
/// (AssembleBody) into `parts`; throws ConfigError naming the setting. Returns the start.
Pose Preflight(const Experiment& experiment, const Registry& registry, Logger& logger, AssembledRun& parts);

/// The run's ground truth at MetricsResolutionM: the explorable set the start's flood fill
/// reaches, which must leave the vehicle's safety sphere room to move (else ConfigError, as
/// StartError). Polls `interrupt` (GroundTruthOptions::cancel).
GroundTruth JudgedTruth(const Experiment& experiment, const AssembledRun& parts, const Pose& start,
                        const std::atomic<bool>* interrupt);

/// The ground truth's resolution: metrics.resolution_m, else the map's.
double MetricsResolutionM(const Experiment& experiment, const AssembledRun& parts);

/// The radius of the sphere the map marks free around the start, m: mission.start_free_radius_m,
/// else twice the safety radius + 2 voxels (so the safety sphere can leave the start).
double StartFreeRadiusM(const Experiment& experiment, const AssembledRun& parts);

/// A ConfigError at mission.KEY of the experiment's file.
ConfigError StartError(const ConfigDocument& document, const std::string& message, const std::string& key = "start");

}  // namespace mavex::sim
