#include "mavex/sim/mission.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <utility>

#include "mavex/core/errors.h"
#include "mavex/core/goal_selector.h"
#include "mavex/core/map.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "mavex/core/vehicle.h"
#include "mavex/core/version.h"
#include "mavex/sim/files.h"
#include "mavex/sim/ground_truth.h"
#include "mavex/sim/loaded_world.h"
#include "mavex/sim/path_check.h"
#include "mavex/sim/replay.h"

namespace mavex::sim {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

double MsSince(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

ConfigError StartError(const ConfigDocument& document, const std::string& message) {
  const YAML::Node node = Lookup(Lookup(document.root(), "mission"), "start");
  const std::string where = node ? document.source().Where("mission.start", node.Mark()) : document.source().file.string();
  return ConfigError({Diagnostic{where, "mission.start", message}});
}

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << "[" << FormatNumber(v.x()) << ", " << FormatNumber(v.y()) << ", " << FormatNumber(v.z()) << "]";
  return out.str();
}

// The parts of a run, built in Context order and destroyed in reverse.
struct Parts {
  LoadedWorld world;
  Aabb bounds_W;
  double sampling_min_z = 0.0, sampling_max_z = 0.0;
  Handle<Map> map;
  Handle<Sensor> sensor;
  Handle<Vehicle> vehicle;
  std::vector<Handle<Utility>> utility_handles;
  std::map<std::string, Utility*> utilities;
  Handle<PathPlanner> planner;
  Handle<GoalSelector> selector;
};

void BuildParts(const Experiment& experiment, const Registry& registry, StderrLogger& logger, Parts& parts) {
  parts.world = LoadWorld(*experiment.world, &experiment.document);
  parts.bounds_W = parts.world.bounds_W;
  parts.sampling_min_z = parts.bounds_W.min_W.z();
  parts.sampling_max_z = parts.bounds_W.max_W.z();
  if (experiment.mission.sampling_z_m) {
    parts.sampling_min_z = (*experiment.mission.sampling_z_m)[0];
    parts.sampling_max_z = (*experiment.mission.sampling_z_m)[1];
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
    context.sampling_min_z_m = parts.sampling_min_z;
    context.sampling_max_z_m = parts.sampling_max_z;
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
    parts.planner = registry.Create<PathPlanner>(planner->second.type, block_of(planner->second), context_for(planner->second));
  }
  const PluginBlock& selector = experiment.plugins.at(Role::kGoalSelector);
  parts.selector = registry.Create<GoalSelector>(selector.type, block_of(selector), context_for(selector));
}

// The judge's clearance: distance from the vehicle centre to the mesh along every flown segment,
// sampled at most 2 cm apart; a collision is an entry into distance < body radius.
class ClearanceJudge {
 public:
  ClearanceJudge(const MeshWorld& world, double body_radius_m) : world_(world), body_radius_m_(body_radius_m) {}

  void Point(const Eigen::Vector3d& p_W, double t_s) {
    const double d = world_.DistanceToSurface(p_W, kHorizonM);
    min_clearance_m_ = std::min(min_clearance_m_, d);
    const bool colliding = d < body_radius_m_;
    if (colliding && !colliding_) events_.push_back(Json{{"t_s", t_s}, {"position_m", {p_W.x(), p_W.y(), p_W.z()}}, {"clearance_m", d}});
    colliding_ = colliding;
  }
  void Segment(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double t0_s, double t1_s) {
    const int n = std::max(1, static_cast<int>(std::ceil((b_W - a_W).norm() / kStepM)));
    for (int i = 1; i <= n; ++i) {
      const double s = static_cast<double>(i) / n;
      Point(a_W + s * (b_W - a_W), t0_s + s * (t1_s - t0_s));
    }
  }
  double min_clearance_m() const { return min_clearance_m_; }
  const Json& events() const { return events_; }

 private:
  static constexpr double kStepM = 0.02;
  static constexpr double kHorizonM = 1e3;
  const MeshWorld& world_;
  double body_radius_m_;
  double min_clearance_m_ = std::numeric_limits<double>::infinity();
  bool colliding_ = false;
  Json events_ = Json::array();
};

// Rows of the run directory, flushed as they are written so an interrupted run keeps them.
class RunFiles {
 public:
  explicit RunFiles(const fs::path& dir) : dir_(dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) throw RuntimeError(dir.string() + ": cannot create the run directory (" + ec.message() + ")");
    fs::remove(dir / "summary.json", ec);  // a stale summary never stands for this run
    Open(timeseries_, "timeseries.csv") << "t_s,explored_volume_m3,explored_fraction,coverage_fraction,path_length_m,coverage_observable_fraction,map_faces_observed\n";
    Open(iterations_, "iterations.csv") << "iteration,t_s,planning_ms,candidates,goal_x,goal_y,goal_z,goal_yaw,utility,"
                                           "path_length_m,status,plan_outcomes,path_planning_ms\n";
    Open(trajectory_, "trajectory.tum") << "# t x y z qx qy qz qw\n";
  }
  void WriteText(const std::string& name, const std::string& text) const { WriteFileAtomically(dir_ / name, text); }
  std::ofstream& timeseries() { return timeseries_; }
  std::ofstream& iterations() { return iterations_; }
  std::ofstream& trajectory() { return trajectory_; }
  const fs::path& dir() const { return dir_; }

 private:
  std::ofstream& Open(std::ofstream& out, const std::string& name) {
    out.open(dir_ / name);
    if (!out) throw RuntimeError((dir_ / name).string() + ": cannot write");
    out << std::setprecision(10);
    return out;
  }
  fs::path dir_;
  std::ofstream timeseries_, iterations_, trajectory_;
};

Json Stats(std::vector<double> values) {
  if (values.empty()) return Json{{"mean", nullptr}, {"median", nullptr}, {"p95", nullptr}, {"max", nullptr}};
  std::sort(values.begin(), values.end());
  double sum = 0.0;
  for (const double v : values) sum += v;
  auto quantile = [&](double q) { return values[static_cast<std::size_t>(std::ceil(q * values.size())) - 1]; };
  const std::size_t n = values.size();
  const double median = n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  return Json{{"mean", sum / n}, {"median", median}, {"p95", quantile(0.95)}, {"max", values.back()}};
}

bool LexicographicLess(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

// The frontier voxels of the block with this Morton code, sorted (none: not a frontier block).
std::vector<Eigen::Vector3d> SortedFrontierVoxels(const Map& map, std::uint64_t morton) {
  const auto& blocks = map.FrontierBlocks();
  const auto it = std::lower_bound(blocks.begin(), blocks.end(), morton, [](const FrontierBlock& b, std::uint64_t key) { return b.morton < key; });
  if (it == blocks.end() || it->morton != morton) return {};
  std::vector<Eigen::Vector3d> voxels = map.FrontierVoxels(*it);
  std::sort(voxels.begin(), voxels.end(), LexicographicLess);
  return voxels;
}

// The loop and its bookkeeping.
class Mission {
 public:
  Mission(const Experiment& experiment, Parts& parts, const GroundTruth& truth, RunFiles& files, const MissionOptions& options)
      : experiment_(experiment),
        config_(experiment.mission),
        parts_(parts),
        map_(*parts.map),
        sensor_(*parts.sensor),
        vehicle_(*parts.vehicle),
        selector_(*parts.selector),
        truth_(truth),
        files_(files),
        options_(options),
        explored_(truth, 3.0 * map_.specs().resolution_m),
        faces_(truth, *parts.world.world,
               CameraModel{sensor_.specs().intrinsics, sensor_.specs().min_range_m, sensor_.specs().max_range_m},
               FaceObservationOptions{experiment.metrics.max_incidence_deg, static_cast<double>(experiment.metrics.min_face_pixels)}),
        clearance_(*parts.world.world, vehicle_.specs().body_radius_m),
        dt_s_(1.0 / sensor_.specs().rate_hz) {
    if (experiment.output.recording) {
      replay_.emplace(files.dir(), map_, sensor_.specs(), parts.bounds_W, ReplayOptions{experiment.output.replay_map_period_s});
    }
    ObservableOptions poses;
    poses.min_z_m = parts.sampling_min_z;
    poses.max_z_m = parts.sampling_max_z;
    poses.planning_radius_m = vehicle_.specs().PlanningRadiusM(map_.specs().resolution_m);
    poses.stride_m = experiment.metrics.observable_stride_m;
    poses.yaws = experiment.metrics.observable_yaws;
    poses.X_BS = sensor_.specs().X_BS;
    observable_ = FindObservableFaces(truth, *parts.world.world, faces_.camera(), faces_.options(), poses);
    faces_.SetObservable(observable_.observable);
  }

  void Run(const Pose& start) {
    wall_start_ = Clock::now();
    vehicle_.Reset(start);
    const double free_radius = config_.start_free_radius_m.value_or(2.0 * vehicle_.specs().safety_radius_m + 2.0 * map_.specs().resolution_m);
    if (free_radius > 0.0) {
      map_.MarkFree(start.position_W, free_radius);
      if (replay_) replay_->Touch(Aabb{start.position_W.array() - free_radius, start.position_W.array() + free_radius});
    }
    clearance_.Point(start.position_W, 0.0);
    Capture(vehicle_.pose());
    if (config_.initial_turn && !Fly(TurnInPlace(), nullptr)) return;
    while (termination_.empty()) Iterate();
  }

  Json Summary(const std::string& mavex_version) {
    Json s;
    const double res3 = std::pow(truth_.resolution_m(), 3);
    const std::int64_t explored = explored_.explored();
    s["mavex_version"] = mavex_version;
    s["source_id"] = SourceId();
    s["seed"] = experiment_.seed;
    s["world"] = parts_.world.file.name;
    s["map"] = experiment_.plugins.at(Role::kMap).type;
    s["goal_selector"] = experiment_.plugins.at(Role::kGoalSelector).type;
    s["path_planner"] = experiment_.plugins.count(Role::kPathPlanner) ? experiment_.plugins.at(Role::kPathPlanner).type : "none";  // nbvp needs none
    s["termination"] = termination_.empty() ? "error" : termination_;
    s["sim_time_s"] = flight_s_;
    s["mission_time_with_planning_s"] = flight_s_ + planning_s_;
    s["wall_time_s"] = MsSince(wall_start_) / 1e3;
    s["path_length_m"] = path_length_m_;
    s["explorable_volume_m3"] = truth_.explorable_volume_m3();
    s["explored_volume_m3"] = static_cast<double>(explored) * res3;
    s["explored_fraction"] = Fraction();
    s["time_to_90_s"] = time_to_90_ ? Json(*time_to_90_) : Json(nullptr);
    s["time_to_95_s"] = time_to_95_ ? Json(*time_to_95_) : Json(nullptr);
    s["surface_faces_total"] = faces_.total();
    s["surface_faces_observed"] = faces_.observed();
    s["coverage_fraction"] = faces_.coverage_fraction();
    s["surface_faces_observable"] = faces_.all().observable;
    s["coverage_observable_fraction"] = faces_.coverage_observable_fraction();
    for (const auto& [name, c] : {std::pair{"wall", faces_.walls()}, std::pair{"floor_ceiling", faces_.floors_ceilings()}}) {
      const std::string k = std::string("surface_faces_") + name;
      s[k + "_total"] = c.total;
      s[k + "_observed"] = c.observed;
      s[k + "_observable"] = c.observable;
      s[k + "_observed_observable"] = c.observed_observable;
    }
    s["observable_positions"] = observable_.positions;
    s["map_faces_observed"] = map_.specs().observed_faces ? Json(map_.ObservedFaceCount()) : Json(nullptr);
    s["planning_iterations"] = planning_ms_.size();
    s["planning_ms"] = Stats(planning_ms_);
    s["path_planning_ms"] = Stats(path_planning_ms_);  // the path planner's part of it
    s["collisions"] = clearance_.events().size();
    s["min_clearance_m"] = std::isfinite(clearance_.min_clearance_m()) ? Json(clearance_.min_clearance_m()) : Json(nullptr);
    s["frames"] = frames_;
    // Extras.
    s["termination_detail"] = detail_;
    s["real_time_factor"] = flight_s_ / std::max(1e-9, MsSince(wall_start_) / 1e3);
    s["metrics_resolution_m"] = truth_.resolution_m();
    s["explorable_voxels"] = truth_.explorable_voxels();
    s["explored_voxels"] = explored;
    s["explored_voxels_recount"] = explored_.Recount(map_);
    s["collision_events"] = clearance_.events();
    s["blacklisted_blocks"] = blacklist_.size();
    s["frontier_blocks_left"] = UsableFrontierBlocks(map_, config_.min_frontier_voxels, blacklist_).size();
    s["replans"] = Json{{"path_blocked", replans_blocked_}, {"blocked_as_given", replans_blocked_as_given_}, {"utility_dropped", replans_utility_}};
    s["wall_ms"] = Json{{"render", render_ms_}, {"integrate", integrate_ms_}, {"judge", judge_ms_}, {"planning", planning_s_ * 1e3},
                      {"observable_faces", observable_.ms}, {"replay", replay_ ? replay_->wall_ms() : 0.0}};
    return s;
  }

  void SetError(const std::string& message) {
    termination_ = "error";
    detail_ = message;
  }
  // The map's last changes into the replay (an error run's replay stops where the error struck).
  void FinishReplay() {
    if (replay_) replay_->Finish(map_);
  }
  void Finish() { Progress(true); }

 private:
  double Now() const { return flight_s_ + (config_.charge_planning_time ? planning_s_ : 0.0); }
  double Fraction() const {
    return truth_.explorable_voxels() ? static_cast<double>(explored_.explored()) / truth_.explorable_voxels() : 0.0;
  }

  Path TurnInPlace() const {
    Path path;
    const Pose p = vehicle_.pose();
    for (int i = 0; i <= 3; ++i) path.waypoints_W.emplace_back(p.position_W, p.yaw_rad + i * 2.0 * M_PI / 3.0);
    return path;
  }

  // One frame at the vehicle's pose: render, integrate, judge, write the rows.
  void Capture(const Pose& pose) {
    const double t = Now();
    auto start = Clock::now();
    const DepthFrame frame = sensor_.Render(pose, t);
    render_ms_ += MsSince(start);
    start = Clock::now();
    map_.Integrate(frame);
    integrate_ms_ += MsSince(start);
    if (replay_) replay_->Frame(map_, frame, static_cast<std::uint32_t>(frames_));
    start = Clock::now();
    explored_.Update(map_, frame);
    faces_.Observe(frame.X_WS);
    judge_ms_ += MsSince(start);
    ++frames_;
    const double fraction = Fraction();
    if (!time_to_90_ && fraction >= 0.90) time_to_90_ = t;
    if (!time_to_95_ && fraction >= 0.95) time_to_95_ = t;
    files_.timeseries() << t << ',' << explored_.explored() * std::pow(truth_.resolution_m(), 3) << ',' << fraction << ','
                        << faces_.coverage_fraction() << ',' << path_length_m_ << ',' << faces_.coverage_observable_fraction() << ','
                        << (map_.specs().observed_faces ? std::to_string(map_.ObservedFaceCount()) : std::string("nan")) << '\n';
    const Eigen::Quaterniond q(Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ()));
    files_.trajectory() << t << ' ' << pose.position_W.x() << ' ' << pose.position_W.y() << ' ' << pose.position_W.z() << ' ' << q.x()
                        << ' ' << q.y() << ' ' << q.z() << ' ' << q.w() << '\n';
    files_.timeseries().flush();
    files_.trajectory().flush();
    Progress(false);
  }

  void Progress(bool final) {
    if (!options_.progress) return;
    const auto now = Clock::now();
    if (!final && now - last_progress_ < std::chrono::milliseconds(200)) return;
    last_progress_ = now;
    const double wall_s = MsSince(wall_start_) / 1e3;
    const int width = 24;
    const int filled = static_cast<int>(std::clamp(Now() / config_.max_time_s, 0.0, 1.0) * width);
    std::fprintf(stderr, "\r[%s%s] t %6.1f / %.0f s | explored %5.1f %% | coverage %5.1f %% | iteration %zu | %.1fx real time ",
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), Now(), config_.max_time_s, 100.0 * Fraction(),
                 100.0 * faces_.coverage_fraction(), planning_ms_.size(), flight_s_ / std::max(wall_s, 1e-9));
    if (final) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

  bool Interrupted() const { return options_.interrupt && options_.interrupt->load(); }

  // An interrupt or the time cap ends the mission (recorded as its termination).
  bool MustEnd() {
    if (Interrupted()) {
      termination_ = "interrupted";
      detail_ = "interrupted by a signal";
    } else if (Now() >= config_.max_time_s) {
      termination_ = "time_limit";
      detail_ = "mission.max_time_s reached";
    }
    return !termination_.empty();
  }

  // The remaining path (from the vehicle on) meets an occupied voxel, within sensor range of it,
  // at the radius it was planned with.
  double PathRadiusM(const Path& path) const {
    return path.radius_m > 0.0 ? path.radius_m : vehicle_.specs().PlanningRadiusM(map_.specs().resolution_m);
  }
  bool RemainingPathBlocked(const Path& path, bool leaving) const {
    const double radius = PathRadiusM(path);
    return PathAheadBlocked(map_, path, vehicle_.next_waypoint(), vehicle_.pose().position_W, radius, sensor_.specs().max_range_m + radius,
                            leaving);
  }

  // Flies a path at the sensor rate; false when the mission must end (time cap, interrupt).
  bool Fly(const Path& path, const GoalResult* goal) {
    // A path that starts where the vehicle's own sphere is not free leaves it (PathAheadBlocked).
    const bool leaving = !map_.IsSphereFree(vehicle_.pose().position_W, PathRadiusM(path), UnknownSpace::kFree);
    vehicle_.Follow(path);
    // A path that fails this check as the selector gives it (its planner tested it otherwise: a
    // lattice step it did not sweep, a start a step off its lattice point) is dropped after one
    // step. When that step got the vehicle nowhere (a turn in place), the same path may come back
    // the next frame, and so on (nbvp at 0.4 m, seed 8: a replan every frame for 435 s, 3243
    // times): each such drop to the same block as the one before counts against the block, which
    // is given up after blacklist_after_failures. A single one is no livelock and counts nothing
    // (counting every drop, even those that moved the vehicle, fired 3-13 times a run in the
    // seed-001 sweep and moved most of its runs).
    const bool blocked_as_given = goal && RemainingPathBlocked(path, leaving);
    const std::uint64_t stalled_before = goal ? std::exchange(stalled_block_, 0) : 0;
    for (int steps = 1;; ++steps) {
      if (MustEnd()) return false;
      const Pose before = vehicle_.pose();
      const VehicleStep step = vehicle_.Advance(dt_s_);
      clearance_.Segment(before.position_W, step.pose_W.position_W, Now(), Now() + step.elapsed_s);
      path_length_m_ += step.distance_m;
      flight_s_ = static_cast<double>(++steps_) * dt_s_;  // the sensor's clock; an idle vehicle hovers
      Capture(step.pose_W);
      if (step.path_done) return true;
      if (RemainingPathBlocked(path, leaving)) {
        ++replans_blocked_;
        if (blocked_as_given && steps == 1 && step.distance_m < 0.25 * map_.specs().resolution_m) {
          ++replans_blocked_as_given_;
          if (stalled_before == goal->target_block) Fail(goal->target_block);
          stalled_block_ = goal->target_block;
        }
        return true;
      }
      if (goal && config_.replan_utility_fraction > 0.0 &&
          selector_.CurrentUtility(*goal) < config_.replan_utility_fraction * goal->utility) {
        ++replans_utility_;
        return true;
      }
    }
  }

  void Fail(std::uint64_t block, int count = 1) {
    if (block == 0) return;
    if ((failures_[block] += count) >= config_.blacklist_after_failures) {
      const auto it = std::lower_bound(blacklist_.begin(), blacklist_.end(), block);
      if (it == blacklist_.end() || *it != block) blacklist_.insert(it, block);
    }
  }

  void Iterate() {
    if (MustEnd()) return;
    GoalRequest request;
    request.current_W = vehicle_.pose();
    request.time_s = Now();
    request.blacklisted_blocks = blacklist_;
    request.min_frontier_voxels = config_.min_frontier_voxels;
    StopCondition stop;
    if (options_.interrupt) stop.WithCancelFlag(options_.interrupt);
    if (config_.planning_budget_s) stop.WithWallTime(*config_.planning_budget_s);
    const auto start = Clock::now();
    const double planner_before_s = parts_.planner ? parts_.planner->busy_s() : 0.0;
    const GoalResult goal = selector_.Select(request, stop);
    const double ms = MsSince(start);
    const double planner_ms = parts_.planner ? (parts_.planner->busy_s() - planner_before_s) * 1e3 : 0.0;
    path_planning_ms_.push_back(planner_ms);
    const double t = Now();
    planning_ms_.push_back(ms);
    planning_s_ += ms / 1e3;

    std::string outcomes;
    for (const GoalCandidate& c : goal.candidates) {
      if (!outcomes.empty()) outcomes += ' ';
      outcomes += ToString(c.plan_status);
      if (c.CountsAgainstBlock()) Fail(c.block);  // the selector's verdict (GoalCandidate)
    }
    const bool found = goal.status == GoalResult::Status::kFound;
    const Pose& g = goal.goal_W;
    files_.iterations() << planning_ms_.size() << ',' << t << ',' << ms << ',' << goal.candidates.size() << ',';
    if (found) {
      files_.iterations() << g.position_W.x() << ',' << g.position_W.y() << ',' << g.position_W.z() << ',' << g.yaw_rad << ','
                          << goal.utility << ',' << goal.path_W.LengthM();
    } else {
      files_.iterations() << ",,,,,";
    }
    files_.iterations() << ',' << ToString(goal.status) << ',' << outcomes << ',' << planner_ms << '\n';
    files_.iterations().flush();
    if (replay_) replay_->Iteration(planning_ms_.size(), t, static_cast<std::uint32_t>(frames_ - 1), goal, map_);

    switch (goal.status) {
      case GoalResult::Status::kExhausted:
        // Confirmed after one look around from where the vehicle stands.
        if (!looked_around_) {
          looked_around_ = true;
          Fly(TurnInPlace(), nullptr);
          return;
        }
        termination_ = "no_frontiers";
        detail_ = goal.message;
        return;
      case GoalResult::Status::kFound: {
        failed_streak_ = 0;
        looked_around_ = false;
        const std::vector<Eigen::Vector3d> before = SortedFrontierVoxels(map_, goal.target_block);
        const double known_before_m3 = map_.KnownVolumeM3();
        const Pose from = vehicle_.pose();
        if (!Fly(goal.path_W, &goal)) return;
        // A visit whose block is still there, that taught the map less than the block's frontier
        // is worth and cleared none of the block's frontier voxels counts against the block; a
        // "visit" to where the vehicle already was, facing as it was, shows it cannot be cleared
        // from there.
        const double learned_m3 = map_.KnownVolumeM3() - known_before_m3;
        const std::vector<Eigen::Vector3d> after = SortedFrontierVoxels(map_, goal.target_block);
        const bool useless = learned_m3 < before.size() * std::pow(map_.specs().resolution_m, 3) &&
                             std::includes(after.begin(), after.end(), before.begin(), before.end(), LexicographicLess);  // none cleared
        if (goal.target_block != 0 && vehicle_.idle() && !after.empty() && useless) {
          const bool stayed = (vehicle_.pose().position_W - from.position_W).norm() < map_.specs().resolution_m &&
                              YawDistance(from.yaw_rad, vehicle_.pose().yaw_rad) < 0.2;
          Fail(goal.target_block, stayed ? config_.blacklist_after_failures : 1);
        }
        return;
      }
      case GoalResult::Status::kNoReachable:
      case GoalResult::Status::kStopped:
        if (Interrupted()) return;  // the next call ends the run
        if (++failed_streak_ >= config_.stuck_after_failures) {
          termination_ = "stuck";
          detail_ = std::to_string(failed_streak_) + " planning iterations in a row without a path: " + goal.message;
          return;
        }
        if (failed_streak_ == 1) Fly(TurnInPlace(), nullptr);  // look around once before trying again
        return;
    }
  }

  const Experiment& experiment_;
  const MissionConfig& config_;
  Parts& parts_;
  Map& map_;
  Sensor& sensor_;
  Vehicle& vehicle_;
  GoalSelector& selector_;
  const GroundTruth& truth_;
  RunFiles& files_;
  const MissionOptions& options_;
  ExploredCounter explored_;
  FaceObserver faces_;
  ObservableFaces observable_;
  ClearanceJudge clearance_;
  double dt_s_;
  std::optional<ReplayRecorder> replay_;

  std::string termination_, detail_;
  double flight_s_ = 0.0, planning_s_ = 0.0, path_length_m_ = 0.0;
  double render_ms_ = 0.0, integrate_ms_ = 0.0, judge_ms_ = 0.0;
  std::int64_t frames_ = 0, steps_ = 0;
  std::optional<double> time_to_90_, time_to_95_;
  std::vector<double> planning_ms_;
  std::vector<double> path_planning_ms_;  // per iteration, the path planner's part of planning_ms_
  std::map<std::uint64_t, int> failures_;
  std::vector<std::uint64_t> blacklist_;  // sorted
  int failed_streak_ = 0;
  bool looked_around_ = false;  // since the last flight to a goal
  int replans_blocked_ = 0, replans_blocked_as_given_ = 0, replans_utility_ = 0;
  std::uint64_t stalled_block_ = 0;  // the block of the last goal path, if it was dropped as given without moving (0: none)
  Clock::time_point wall_start_ = Clock::now(), last_progress_{};
};

// A start the judge would fault at once is a config error, found before anything is written.
Pose CheckedStart(const Experiment& experiment, const Parts& parts) {
  const std::vector<double>& s = experiment.mission.start;
  const Pose start(Eigen::Vector3d(s[0], s[1], s[2]), s[3]);
  const std::string problem = StartProblem(*parts.world.world, parts.bounds_W, start.position_W, parts.vehicle->specs().body_radius_m);
  if (!problem.empty()) throw StartError(experiment.document, problem);
  return start;
}

}  // namespace

Json RunMission(const Experiment& experiment, const Registry& registry, const MissionOptions& options) {
  const std::vector<std::string> missing = experiment.MissingForRun();
  if (!missing.empty()) throw ConfigError(experiment.document.source().file.string() + ": a run needs the blocks " + JoinNames(missing));
  StderrLogger logger(LogLevel::kWarning);
  Parts parts;
  BuildParts(experiment, registry, logger, parts);
  const Pose start = CheckedStart(experiment, parts);
  const double metrics_resolution = experiment.metrics.resolution_m.value_or(parts.map->specs().resolution_m);
  const GroundTruth truth(*parts.world.world, GroundTruthOptions{metrics_resolution, parts.bounds_W, start.position_W,
                                                                        experiment.metrics.explorable == "enclosed"});
  for (const std::string& warning : truth.warnings()) logger.Log(LogLevel::kWarning, warning);
  const double safety = parts.vehicle->specs().safety_radius_m;
  if (!ExplorableSpaceHolds(truth, *parts.world.world, safety)) {
    throw StartError(experiment.document, "the free space the start " + Vec(start.position_W) + " reaches (" +
                                              FormatNumber(truth.explorable_volume_m3()) + " m^3) has no room for the vehicle's "
                                              "safety sphere (vehicle.safety_radius_m " + FormatNumber(safety) +
                                              "): the start is inside a solid (an open pillar, say) or a small sealed pocket");
  }

  RunFiles files(options.run_dir);
  files.WriteText("config.yaml", experiment.EffectiveYaml(registry));
  Mission mission(experiment, parts, truth, files, options);
  std::exception_ptr failure;
  try {
    mission.Run(start);
    mission.FinishReplay();
  } catch (const std::exception& e) {
    mission.SetError(e.what());
    failure = std::current_exception();
  }
  mission.Finish();
  // The map: OctoMap's .bt where the backend writes it, else PLY of the occupied voxels.
  Json map_file = "map.bt";
  try {
    try {
      parts.map->Save(options.run_dir / "map.bt");
    } catch (const UsageError&) {
      map_file = "map.ply";
      parts.map->Save(options.run_dir / "map.ply");
    }
  } catch (const std::exception& e) {
    logger.Log(LogLevel::kError, std::string("the final map was not written: ") + e.what());
    map_file = nullptr;
  }
  Json summary = mission.Summary(Version());
  summary["map_file"] = map_file;
  files.WriteText("summary.json", summary.dump(2) + "\n");
  if (failure) std::rethrow_exception(failure);
  return summary;
}

}  // namespace mavex::sim
