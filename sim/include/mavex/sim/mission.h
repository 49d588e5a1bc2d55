#pragma once
// The closed loop of DESIGN §1: a run from a checked experiment config to a run directory
// (DESIGN §5), judged against the ground truth (DESIGN §6).
#include <atomic>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "mavex/core/registry.h"
#include "mavex/sim/experiment.h"

namespace mavex::sim {

struct MissionOptions {
  std::filesystem::path run_dir;                 // created if missing; locked while the run writes it
  bool replace_finished = false;                 // a run_dir holding a summary.json is replaced (--force)
  const std::atomic<bool>* interrupt = nullptr;  // set (Ctrl-C) to end the run as `interrupted`
  bool progress = false;                         // progress line on stderr
};

/// Flies the experiment: builds world, ground truth, map, sensor, vehicle, utilities, path
/// planner and goal selector (in that order), then loops — plan, fly at the sensor rate with
/// one integrated and judged frame per step — until no frontier is left, the time cap, `stuck`,
/// or an interrupt. Writes config.yaml first, the CSV/TUM rows as they happen, the map and
/// summary.json (atomically, after the rows are synced; its `files` vouches for their rows and
/// bytes) at the end, also when the run ends in an error (then rethrown): a failed write of any
/// file is such an error. Throws ConfigError before writing anything for a bad start (outside the
/// bounds, in or too near an obstacle), a run_dir another run holds, or one holding a finished
/// run without `replace_finished`; RuntimeError for I/O. Returns the summary.
nlohmann::ordered_json RunMission(const Experiment& experiment, const Registry& registry,
                                  const MissionOptions& options);

}  // namespace mavex::sim
