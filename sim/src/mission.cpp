#include "mavex/sim/mission.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <utility>

#include "mavex/core/errors.h"
#include "mavex/core/version.h"
#include "mavex/sim/files.h"
#include "mavex/sim/ground_truth.h"
#include "mavex/sim/mission/assembly.h"
#include "mavex/sim/mission/frames_ahead.h"
#include "mavex/sim/mission/frontier_ledger.h"
#include "mavex/sim/mission/frontier_reach.h"
#include "mavex/sim/mission/judge.h"
#include "mavex/sim/mission/run_files.h"
#include "mavex/sim/mission/watchdog.h"
#include "mavex/sim/path_check.h"
#include "mavex/sim/replay.h"

namespace mavex::sim {
namespace {
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The loop of seed 001 §IV: select a goal among the frontier's candidates, fly the path to it
// at the sensor rate (each frame rendered, integrated into the map and judged), until no
// frontier is left, the time cap, `stuck`, or an interrupt. The parts it drives: AssembledRun (the
// plugins, each long call made under the Watchdog), Judge (the ground truth's view),
// FrontierLedger (blocks given up on), RunFiles and ReplayRecorder (the run directory).
class Mission {
 public:
  Mission(const Experiment& experiment, AssembledRun& parts, const GroundTruth& truth, RunFiles& files,
          Watchdog& watchdog, const MissionOptions& options)
      : experiment_(experiment),
        config_(experiment.mission),
        parts_(parts),
        map_(*parts.map),
        sensor_(*parts.sensor),
        vehicle_(*parts.vehicle),
        selector_(*parts.selector),
        files_(files),
        watchdog_(watchdog),
        options_(options),
        judge_(truth, *parts.world.world, sensor_.specs(), vehicle_.specs(), map_.specs().resolution_m,
               experiment.metrics,
               JudgeSetup{parts.sampling_min_z_m, parts.sampling_max_z_m,
                          vehicle_.specs().PlanningRadiusM(map_.specs().resolution_m), options.interrupt}),
        ledger_(config_.blacklist_after_failures),
        dt_s_(1.0 / sensor_.specs().rate_hz),
        ahead_(sensor_, watchdog_, config_.overlap) {
    if (experiment.output.recording) {
      replay_.emplace(files.dir(), map_, sensor_.specs(), parts.bounds_W,
                      ReplayOptions{experiment.output.replay_map_period_s});
    }
  }

  void Run(const Pose& start) {
    wall_start_ = Clock::now();
    vehicle_.Reset(start);
    const double free_radius = StartFreeRadiusM(experiment_, parts_);
    if (free_radius > 0.0) {
      watchdog_.Call(&map_, "MarkFree", [&] { map_.MarkFree(start.position_W, free_radius); });
      if (replay_) replay_->Touch(Aabb{start.position_W.array() - free_radius, start.position_W.array() + free_radius});
    }
    judge_.Start(start.position_W);
    Capture(vehicle_.pose(), false);
    if (config_.initial_turn && !Fly(TurnInPlace(vehicle_.pose()), nullptr)) return;
    while (termination_.empty()) Iterate();
    ahead_.Drop();  // waits for a frame still being rendered ahead
  }

  // One planning iteration: select, record, act on the selection's status.
  void Iterate() {
    if (MustEnd()) return;
    const GoalResult goal = Select();
    ledger_.Judge(goal);  // the selector's verdicts on its candidates
    switch (goal.status) {
      case GoalResult::Status::kExhausted:
        // Confirmed after one look around from where the vehicle stands.
        if (!looked_around_) {
          looked_around_ = true;
          Fly(TurnInPlace(vehicle_.pose()), nullptr);
          return;
        }
        End("no_frontiers", goal.message);
        return;
      case GoalResult::Status::kFound: {
        failed_streak_ = 0;
        looked_around_ = false;
        const FrontierLedger::Visit visit = ledger_.StartVisit(map_, goal, vehicle_.pose());
        if (!Fly(goal.path_W, &goal)) return;
        if (vehicle_.idle()) ledger_.EndVisit(map_, visit, vehicle_.pose());
        return;
      }
      case GoalResult::Status::kNoReachable:
      case GoalResult::Status::kStopped:
        if (Interrupted()) return;  // the next call ends the run
        if (++failed_streak_ >= config_.stuck_after_failures) {
          if (GiveUpOutOfReach()) return;  // the next selections see only the frontier within reach
          End("stuck", std::to_string(failed_streak_) +
                           " planning iterations in a row without a path: " + goal.message + reach_note_);
          return;
        }
        if (failed_streak_ == 1) Fly(TurnInPlace(vehicle_.pose()), nullptr);  // look around once before trying again
        return;
    }
  }

  /// `read_map` false: the fields that ask the map are null (the watchdog's last words, spoken
  /// while a plugin may still be inside it).
  Json Summary(bool read_map = true) const;

  void SetError(const std::string& message) { End("error", message); }
  void End(const std::string& termination, const std::string& detail) {
    termination_ = termination;
    detail_ = detail;
  }
  // The map's last changes into the replay (an error run's replay stops where the error struck).
  void FinishReplay() {
    if (replay_) replay_->Finish(map_);
  }
  void Finish() { files_.Progress(ProgressNow(), true); }

 private:
  double Now() const { return ClockAt(flight_s_); }
  // The mission clock when the sensor's clock reads flight_s (RenderAhead predicts Now() with it).
  double ClockAt(double flight_s) const { return flight_s + (config_.charge_planning_time ? planning_s_ : 0.0); }
  double WallS() const { return MsSince(wall_start_) / 1e3; }
  bool Interrupted() const { return options_.interrupt && options_.interrupt->load(); }
  // An interrupt or the time cap ends the mission (recorded as its termination).
  bool MustEnd() {
    if (Interrupted()) {
      End("interrupted", "interrupted by a signal");
    } else if (Now() >= config_.max_time_s) {
      End("time_limit", "mission.max_time_s reached");
    }
    return !termination_.empty();
  }

  // The goal selector's answer, timed and recorded.
  GoalResult Select() {
    GoalRequest request;
    request.current_W = vehicle_.pose();
    request.velocity_W = vehicle_.velocity_W();
    request.time_s = Now();
    request.blacklisted_blocks = ledger_.blacklist();
    request.min_frontier_voxels = config_.min_frontier_voxels;
    StopCondition stop;
    if (options_.interrupt) stop.WithCancelFlag(options_.interrupt);
    if (config_.planning_budget_s) stop.WithWallTime(*config_.planning_budget_s);
    const auto start = Clock::now();
    const double planner_before_s = parts_.planner ? parts_.planner->busy_s() : 0.0;
    GoalResult goal = watchdog_.Call(&selector_, "Select", [&] { return selector_.Select(request, stop); });
    const double ms = MsSince(start);
    const double planner_ms = parts_.planner ? (parts_.planner->busy_s() - planner_before_s) * 1e3 : 0.0;
    path_planning_ms_.push_back(planner_ms);
    const double t = Now();
    planning_ms_.push_back(ms);
    planning_s_ += ms / 1e3;
    files_.Iteration(planning_ms_.size(), t, ms, planner_ms, goal);
    if (replay_) replay_->Iteration(planning_ms_.size(), t, static_cast<std::uint32_t>(frames_ - 1), goal, map_);
    return goal;
  }

  // One frame at the vehicle's pose: render (or take it rendered ahead), integrate, judge, write
  // the rows. With mission.overlap a worker judges its faces and renders the next beside Integrate.
  void Capture(const Pose& pose, bool more_to_fly) {
    const double t = Now();
    auto start = Clock::now();
    const DepthFrame frame = ahead_.Take(pose, t);
    render_ms_ += MsSince(start);
    judge_.ObserveFaces(frame, config_.overlap);
    if (more_to_fly) RenderAhead();
    start = Clock::now();
    watchdog_.Call(&map_, "Integrate", [&] { map_.Integrate(frame); });
    integrate_ms_ += MsSince(start);
    if (replay_) replay_->Frame(map_, frame, static_cast<std::uint32_t>(frames_));
    start = Clock::now();
    judge_.Frame(map_, frame, t);
    judge_loop_ms_ += MsSince(start);
    ++frames_;
    const auto map_faces = map_.specs().observed_faces ? std::optional(map_.ObservedFaceCount()) : std::nullopt;
    files_.Frame(
        FrameRow{t, judge_.explored_volume_m3(), judge_.explored_fraction(), judge_.faces().coverage_fraction(),
                 path_length_m_, judge_.faces().coverage_observable_fraction(), map_faces},
        pose);
    files_.Progress(ProgressNow(), false);
  }

  // Before a run is called stuck, the frontier blocks the vehicle cannot come near are given up;
  // true when any were (the count of failures starts over).
  bool GiveUpOutOfReach() {
    if (config_.frontier_reach_m <= 0.0) return false;
    const ReachVerdict verdict = GiveUpFrontierOutOfReach(
        map_, ledger_, config_.min_frontier_voxels, vehicle_.pose().position_W, parts_.bounds_W,
        ReachOptions{vehicle_.specs().PlanningRadiusM(map_.specs().resolution_m), config_.frontier_reach_m});
    reach_ms_ += verdict.ms, reach_note_ = verdict.note, out_of_reach_ += verdict.given_up;
    if (verdict.given_up > 0) failed_streak_ = 0;
    return verdict.given_up > 0;
  }

  // Renders ahead the frame of the pose and time (Now() then) of the vehicle's next step, if it flies on.
  void RenderAhead() {
    if (!ahead_.enabled()) return;
    const std::optional<Pose> next = watchdog_.Call(&vehicle_, "PoseAfter", [&] { return vehicle_.PoseAfter(dt_s_); });
    if (next) ahead_.Start(*next, ClockAt(static_cast<double>(steps_ + 1) * dt_s_));
  }

  ProgressRow ProgressNow() const {
    return ProgressRow{Now(),
                       config_.max_time_s,
                       judge_.explored_fraction(),
                       judge_.faces().coverage_fraction(),
                       planning_ms_.size(),
                       flight_s_ / std::max(WallS(), 1e-9)};
  }

  // The remaining path (from the vehicle on) meets an occupied voxel, within sensor range of it,
  // at the radius it was planned with (within the plan's corridor for a vehicle off its plan).
  double PathRadiusM(const Path& path) const {
    return path.radius_m > 0.0 ? path.radius_m : vehicle_.specs().PlanningRadiusM(map_.specs().resolution_m);
  }
  bool RemainingPathBlocked(const Path& path, std::optional<double> leaving) const {
    const double radius = PathRadiusM(path), body_m = vehicle_.specs().body_radius_m;
    return PathAheadBlocked(map_, path, vehicle_.next_waypoint(), vehicle_.pose().position_W, radius,
                            sensor_.specs().max_range_m + radius, leaving,
                            CorridorRadiusM(radius, vehicle_.tracking_error_m(), body_m, map_.specs().resolution_m));
  }

  // Flies a path at the sensor rate; false when the mission must end (time cap, interrupt).
  bool Fly(const Path& path, const GoalResult* goal) {
    // A path that starts where the vehicle's own sphere is not free leaves it (PathAheadBlocked).
    const std::optional<double> leaving = LeavingRadiusM(map_, vehicle_.pose().position_W, PathRadiusM(path));
    vehicle_.Follow(path);
    // A path that fails this check as the selector gives it is dropped after one step; when that
    // step got the vehicle nowhere, FrontierLedger::Stalled.
    const bool blocked_as_given = goal && RemainingPathBlocked(path, leaving);
    const std::uint64_t stalled_before = goal ? ledger_.TakeStalled() : 0;
    for (int steps = 1;; ++steps) {
      if (MustEnd()) return false;
      const Pose before = vehicle_.pose();
      const VehicleStep step = watchdog_.Call(&vehicle_, "Advance", [&] { return vehicle_.Advance(dt_s_); });
      judge_.Flown(before.position_W, step.pose_W.position_W, Now(), Now() + step.elapsed_s);
      path_length_m_ += step.distance_m;
      flight_s_ = static_cast<double>(++steps_) * dt_s_;  // the sensor's clock; an idle vehicle hovers
      Capture(step.pose_W, !step.path_done);
      if (step.path_done) return true;
      if (RemainingPathBlocked(path, leaving)) {
        ++replans_blocked_;
        if (blocked_as_given && steps == 1 && step.distance_m < 0.25 * map_.specs().resolution_m) {
          ++replans_blocked_as_given_;
          ledger_.Stalled(goal->target_block, stalled_before);
        }
        return true;
      }
      if (goal && config_.replan_utility_fraction > 0.0) {
        const double utility =
            watchdog_.Call(&selector_, "CurrentUtility", [&] { return selector_.CurrentUtility(*goal); });
        if (utility < config_.replan_utility_fraction * goal->utility) {
          ++replans_utility_;
          return true;
        }
      }
    }
  }

  const Experiment& experiment_;
  const MissionConfig& config_;
  AssembledRun& parts_;
  Map& map_;
  Sensor& sensor_;
  Vehicle& vehicle_;
  GoalSelector& selector_;
  RunFiles& files_;
  Watchdog& watchdog_;
  const MissionOptions& options_;
  Judge judge_;
  FrontierLedger ledger_;
  std::optional<ReplayRecorder> replay_;
  double dt_s_;
  FramesAhead ahead_;

  std::string termination_, detail_;
  double flight_s_ = 0.0, planning_s_ = 0.0, path_length_m_ = 0.0;
  double render_ms_ = 0.0, integrate_ms_ = 0.0, judge_loop_ms_ = 0.0;  // the loop's (renders and waits included)
  std::int64_t frames_ = 0, steps_ = 0;
  std::vector<double> planning_ms_, path_planning_ms_;  // per iteration; path_planning_ms_: the path planner's part
  int failed_streak_ = 0, out_of_reach_ = 0;            // out_of_reach_: blocks given up by GiveUpOutOfReach
  std::string reach_note_;
  double reach_ms_ = 0.0;
  bool looked_around_ = false;  // since the last flight to a goal
  int replans_blocked_ = 0, replans_blocked_as_given_ = 0, replans_utility_ = 0;
  Clock::time_point wall_start_ = Clock::now();
};

// summary.json (DESIGN §5): the run's figures in the contract's order, then the extras.
Json Mission::Summary(bool read_map) const {
  const GroundTruth& truth = judge_.truth();
  const FaceObserver& faces = judge_.faces();
  const ClearanceJudge& clearance = judge_.clearance();
  Json s;
  s["mavex_version"] = Version();
  s["source_id"] = SourceId();
  s["seed"] = experiment_.seed;
  s["world"] = parts_.world.file.name;
  s["map"] = experiment_.plugins.at(Role::kMap).type;
  s["goal_selector"] = experiment_.plugins.at(Role::kGoalSelector).type;
  s["path_planner"] = experiment_.plugins.count(Role::kPathPlanner) ? experiment_.plugins.at(Role::kPathPlanner).type
                                                                    : "none";  // nbvp needs none
  s["termination"] = termination_.empty() ? "error" : termination_;
  s["sim_time_s"] = flight_s_;
  s["mission_time_with_planning_s"] = flight_s_ + planning_s_;
  s["wall_time_s"] = WallS();
  s["path_length_m"] = path_length_m_;
  s["explorable_volume_m3"] = truth.explorable_volume_m3();
  s["explored_volume_m3"] = judge_.explored_volume_m3();
  s["explored_fraction"] = judge_.explored_fraction();
  s["time_to_90_s"] = judge_.time_to_90_s() ? Json(*judge_.time_to_90_s()) : Json(nullptr);
  s["time_to_95_s"] = judge_.time_to_95_s() ? Json(*judge_.time_to_95_s()) : Json(nullptr);
  s["surface_faces_total"] = faces.total();
  s["surface_faces_observed"] = faces.observed();
  s["coverage_fraction"] = faces.coverage_fraction();
  s["surface_faces_observable"] = faces.all().observable;
  s["coverage_observable_fraction"] = faces.coverage_observable_fraction();
  for (const auto& [name, c] :
       {std::pair{"wall", faces.walls()}, std::pair{"floor_ceiling", faces.floors_ceilings()}}) {
    const std::string k = std::string("surface_faces_") + name;
    s[k + "_total"] = c.total;
    s[k + "_observed"] = c.observed;
    s[k + "_observable"] = c.observable;
    s[k + "_observed_observable"] = c.observed_observable;
  }
  s["observable_positions"] = judge_.observable().positions;
  s["map_faces_observed"] = read_map && map_.specs().observed_faces ? Json(map_.ObservedFaceCount()) : Json(nullptr);
  s["planning_iterations"] = planning_ms_.size();
  s["planning_ms"] = Stats(planning_ms_);
  s["path_planning_ms"] = Stats(path_planning_ms_);  // the path planner's part of it
  s["collisions"] = clearance.events().size();
  s["min_clearance_m"] = std::isfinite(clearance.min_clearance_m()) ? Json(clearance.min_clearance_m()) : Json(nullptr);
  s["frames"] = frames_;
  // Extras.
  s["termination_detail"] = detail_;
  s["real_time_factor"] = flight_s_ / std::max(1e-9, WallS());
  s["metrics_resolution_m"] = truth.resolution_m();
  s["explorable_voxels"] = truth.explorable_voxels();
  s["explored_voxels"] = judge_.explored_voxels();
  s["explored_voxels_recount"] = read_map ? Json(judge_.Recount(map_)) : Json(nullptr);
  const std::optional<GroundTruth::MapErrors> wrong =
      read_map ? std::optional(truth.CountMapErrors(map_)) : std::nullopt;
  s["false_free_voxels"] = wrong ? Json(wrong->false_free) : Json(nullptr);          // explorable, solid, held free
  s["false_occupied_voxels"] = wrong ? Json(wrong->false_occupied) : Json(nullptr);  // explorable, free, held occupied
  s["collision_events"] = clearance.events();
  s["blacklisted_blocks"] = ledger_.blacklist().size();
  s["frontier_blocks_out_of_reach"] = out_of_reach_;
  s["frontier_blocks_left"] =
      read_map ? Json(UsableFrontierBlocks(map_, config_.min_frontier_voxels, ledger_.blacklist()).size())
               : Json(nullptr);
  s["replans"] = Json{{"path_blocked", replans_blocked_},
                      {"blocked_as_given", replans_blocked_as_given_},
                      {"utility_dropped", replans_utility_}};
  s["frames_rendered_ahead"] = Json{{"used", ahead_.used()}, {"dropped", ahead_.dropped()}};
  s["wall_ms"] = Json{{"render", render_ms_},  // the loop's: renders, and waits for frames rendered ahead
                      {"integrate", integrate_ms_},
                      {"judge", judge_loop_ms_},
                      {"planning", planning_s_ * 1e3},
                      {"render_ahead", ahead_.ms()},  // on a worker, beside the loop
                      {"judge_beside", std::max(0.0, judge_.wall_ms() - judge_loop_ms_)},  // faces, likewise
                      {"observable_faces", judge_.observable().ms},
                      {"frontier_reach", reach_ms_},
                      {"replay", replay_ ? replay_->wall_ms() : 0.0}};
  return s;
}

}  // namespace

Json RunMission(const Experiment& experiment, const Registry& registry, const MissionOptions& options) {
  const std::vector<std::string> missing = experiment.MissingForRun();
  if (!missing.empty())
    throw ConfigError(experiment.document.source().file.string() + ": a run needs the blocks " + JoinNames(missing));
  const RunDirLock lock(options.run_dir);
  CheckReplaceable(options.run_dir, options.replace_finished);
  StderrLogger logger(LogLevel::kWarning);
  Watchdog watchdog(experiment.mission.plugin_timeout_s, options.interrupt);
  AssembledRun parts;
  const Pose start = watchdog.Call(
      nullptr, "building the run's world and plugins",
      [&] {
        const Pose checked = Preflight(experiment, registry, logger, parts);
        AssemblePlanning(experiment, registry, logger, parts);
        return checked;
      },
      /*timed=*/false);
  const GroundTruth truth = JudgedTruth(experiment, parts, start, options.interrupt);

  RunFiles files(options.run_dir, options.progress);
  files.WriteText("config.yaml", experiment.EffectiveYaml(registry));
  Mission mission(experiment, parts, truth, files, watchdog, options);
  // A plugin that does not come back: the summary of what was recorded, then the end.
  watchdog.SetLastWords([&](const std::string& termination, const std::string& detail) {
    mission.End(termination, detail);
    mission.Finish();
    try {
      files.Close();
    } catch (const std::exception&) {  // the record vouches only for what was written whole
    }
    Json summary = mission.Summary(/*read_map=*/false);
    summary["map_file"] = nullptr;
    summary["files"] = files.Record();
    files.WriteText("summary.json", summary.dump(2) + "\n");
    return termination == "interrupted" ? 130 : 3;  // as `mavex run` exits
  });
  std::exception_ptr failure;
  try {
    mission.Run(start);
    mission.FinishReplay();
  } catch (const std::exception& e) {
    mission.SetError(e.what());
    failure = std::current_exception();
  }
  mission.Finish();
  // Whatever fails to be written ends the run as an error, naming the file.
  const auto or_error = [&](const auto& write) {
    try {
      write();
    } catch (const std::exception& e) {
      if (failure) return;
      mission.SetError(e.what());
      failure = std::current_exception();
    }
  };
  Json map_file = nullptr;
  or_error([&] {
    map_file = watchdog.Call(parts.map.get(), "Save", [&] { return SaveMap(*parts.map, options.run_dir, logger); });
  });
  or_error([&] { files.Close(); });
  Json summary = mission.Summary();
  summary["map_file"] = map_file;
  summary["files"] = files.Record();
  files.WriteText("summary.json", summary.dump(2) + "\n");
  if (failure) std::rethrow_exception(failure);
  return summary;
}

}  // namespace mavex::sim
