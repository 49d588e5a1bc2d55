// Out-of-line destructors (they pin each interface's vtable and typeinfo in libmavex_core, so
// dynamic_cast and catch work across plugins) and the checks of the non-virtual public calls.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "input_checks.h"
#include "mavex/core/errors.h"
#include "mavex/core/goal_selector.h"
#include "mavex/core/map.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "mavex/core/vehicle.h"
#include "mavex/core/world.h"
#include "postconditions.h"

namespace mavex {
namespace {

using input_checks::RequireFinite;
using input_checks::RequireRadius;

bool IsFree(RegionState state, UnknownSpace unknown) {
  return state == VoxelState::kFree || (state == VoxelState::kUnknown && unknown == UnknownSpace::kFree);
}

}  // namespace

World::~World() = default;

// ---- Map -------------------------------------------------------------------------------------

Map::~Map() = default;

namespace {

// The change log's bounds: about as many revisions as a minute of frames and the blocks they change.
constexpr std::size_t kMaxLoggedChanges = 4096;
constexpr std::size_t kMaxLoggedBlocks = std::size_t{1} << 20;

}  // namespace

void Map::Changed() {
  ++revision_;
  changes_.push_back(Change{revision_, true, {}});
  while (changes_.size() > kMaxLoggedChanges || logged_blocks_ > kMaxLoggedBlocks) {
    logged_blocks_ -= changes_.front().blocks.size();
    changes_.pop_front();
  }
}

void Map::StatesChangedOnlyIn(const std::vector<Eigen::Vector3i>& blocks) {
  Change& change = changes_.back();  // Changed() made it before the backend's hook ran
  logged_blocks_ -= change.blocks.size();
  change.anywhere = false;
  change.blocks = blocks;
  std::sort(change.blocks.begin(), change.blocks.end(), BlockIndexLess);
  change.blocks.erase(std::unique(change.blocks.begin(), change.blocks.end()), change.blocks.end());
  logged_blocks_ += change.blocks.size();
}

bool Map::ChangedBlocksSince(std::uint64_t revision, std::vector<Eigen::Vector3i>& blocks) const {
  blocks.clear();
  if (revision > revision_) return false;
  if (revision == revision_) return true;
  if (changes_.empty() || changes_.front().revision > revision + 1) return false;  // forgotten
  for (auto it = changes_.begin() + static_cast<std::ptrdiff_t>(revision + 1 - changes_.front().revision);
       it != changes_.end(); ++it) {
    if (it->anywhere) return false;
    blocks.insert(blocks.end(), it->blocks.begin(), it->blocks.end());
  }
  std::sort(blocks.begin(), blocks.end(), BlockIndexLess);
  blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  return true;
}

IntegrationStats Map::Integrate(const DepthFrame& frame) {
  if (!frame.X_WS.matrix().allFinite()) throw UsageError("Map::Integrate: the frame's pose is not finite");
  if (!frame.intrinsics.IsValid()) throw UsageError("Map::Integrate: the frame's intrinsics are not valid");
  const auto expected = static_cast<std::size_t>(frame.intrinsics.width_px) * frame.intrinsics.height_px;
  if (frame.depth_m.size() != expected) {
    throw UsageError("Map::Integrate: depth image has " + std::to_string(frame.depth_m.size()) +
                     " pixels, intrinsics say " + std::to_string(frame.intrinsics.width_px) + "x" +
                     std::to_string(frame.intrinsics.height_px));
  }
  if (!std::isfinite(frame.max_range_m) || !(frame.max_range_m > frame.min_range_m) || frame.min_range_m < 0.0) {
    throw UsageError("Map::Integrate: frame range must satisfy 0 <= min < max, finite");
  }
  Changed();
  return Guarded([&] { return DoIntegrate(frame); });
}

VoxelState Map::State(const Eigen::Vector3d& p_W) const {
  RequireFinite(p_W, "Map::State", "point");
  return Guarded([&] { return DoState(p_W); });
}

double Map::OccupancyProbability(const Eigen::Vector3d& p_W) const {
  RequireFinite(p_W, "Map::OccupancyProbability", "point");
  return Guarded([&] { return DoOccupancyProbability(p_W); });
}

double Map::EntropyBits(const Eigen::Vector3d& p_W) const {
  const double p = OccupancyProbability(p_W);
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -(p * std::log2(p) + (1.0 - p) * std::log2(1.0 - p));
}

void Map::States(const Eigen::Vector3d* points_W, std::size_t count, VoxelState* states) const {
  for (std::size_t i = 0; i < count; ++i) RequireFinite(points_W[i], "Map::States", "point");
  Guarded([&] { DoStates(points_W, count, states); });
}

VoxelState Map::DoState(const Eigen::Vector3d& p_W) const {
  const double p = DoOccupancyProbability(p_W);
  if (p > specs_.occupied_probability) return VoxelState::kOccupied;
  if (p < specs_.free_probability) return VoxelState::kFree;
  return VoxelState::kUnknown;
}

void Map::DoStates(const Eigen::Vector3d* points_W, std::size_t count, VoxelState* states) const {
  for (std::size_t i = 0; i < count; ++i) states[i] = DoState(points_W[i]);
}

void Map::StatesInBox(const Eigen::Vector3i& first_voxel, const Eigen::Vector3i& size, VoxelState* states) const {
  if ((size.array() < 0).any()) throw UsageError("Map::StatesInBox: the box size must not be negative");
  if ((size.array() == 0).any()) return;
  Guarded([&] { DoStatesInBox(first_voxel, size, states); });
}

void Map::DoStatesInBox(const Eigen::Vector3i& first_voxel, const Eigen::Vector3i& size, VoxelState* states) const {
  const double r = specs_.resolution_m;
  std::vector<Eigen::Vector3d> row(static_cast<std::size_t>(size.x()));
  for (int z = 0; z < size.z(); ++z) {
    for (int y = 0; y < size.y(); ++y) {
      for (int x = 0; x < size.x(); ++x) {
        row[x] = ((first_voxel + Eigen::Vector3i(x, y, z)).cast<double>().array() + 0.5).matrix() * r;
      }
      DoStates(row.data(), row.size(), states + (static_cast<std::size_t>(z) * size.y() + y) * size.x());
    }
  }
}

void Map::ObservedFacesInBox(const Eigen::Vector3i& first_voxel, const Eigen::Vector3i& size,
                             std::uint8_t* masks) const {
  if ((size.array() < 0).any()) throw UsageError("Map::ObservedFacesInBox: the box size must not be negative");
  if (!specs_.observed_faces)
    throw UsageError(
        "Map::ObservedFacesInBox: this map backend does not record observed faces (MapSpecs::observed_faces)");
  if ((size.array() == 0).any()) return;
  Guarded([&] { DoObservedFacesInBox(first_voxel, size, masks); });
}

void Map::DoObservedFacesInBox(const Eigen::Vector3i&, const Eigen::Vector3i&, std::uint8_t*) const {
  // Reached only by a backend that sets MapSpecs::observed_faces without overriding this.
  throw UsageError(
      "Map::ObservedFacesInBox: the backend sets MapSpecs::observed_faces but does not override DoObservedFacesInBox");
}

RegionState Map::SphereState(const Eigen::Vector3d& centre_W, double radius_m) const {
  RequireFinite(centre_W, "Map::SphereState", "centre");
  RequireRadius(radius_m, "Map::SphereState");
  return Guarded([&] { return DoSphereState(centre_W, radius_m); });
}

RegionState Map::SweptSphereState(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius_m) const {
  RequireFinite(a_W, "Map::SweptSphereState", "start");
  RequireFinite(b_W, "Map::SweptSphereState", "end");
  RequireRadius(radius_m, "Map::SweptSphereState");
  return Guarded([&] { return DoSweptSphereState(a_W, b_W, radius_m); });
}

bool Map::IsSphereFree(const Eigen::Vector3d& centre_W, double radius_m, UnknownSpace unknown) const {
  RequireFinite(centre_W, "Map::IsSphereFree", "centre");
  RequireRadius(radius_m, "Map::IsSphereFree");
  return Guarded([&] { return DoIsSphereFree(centre_W, radius_m, unknown); });
}

bool Map::IsSweptSphereFree(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius_m,
                            UnknownSpace unknown) const {
  RequireFinite(a_W, "Map::IsSweptSphereFree", "start");
  RequireFinite(b_W, "Map::IsSweptSphereFree", "end");
  RequireRadius(radius_m, "Map::IsSweptSphereFree");
  return Guarded([&] { return DoIsSweptSphereFree(a_W, b_W, radius_m, unknown); });
}

bool Map::DoIsSphereFree(const Eigen::Vector3d& centre_W, double radius_m, UnknownSpace unknown) const {
  return IsFree(DoSphereState(centre_W, radius_m), unknown);
}

bool Map::DoIsSweptSphereFree(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius_m,
                              UnknownSpace unknown) const {
  return IsFree(DoSweptSphereState(a_W, b_W, radius_m), unknown);
}

RaycastResult Map::Raycast(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                           double max_range_m) const {
  RequireFinite(origin_W, "Map::Raycast", "origin");
  RequireFinite(direction_W, "Map::Raycast", "direction");
  if (std::abs(direction_W.norm() - 1.0) > 1e-6) throw UsageError("Map::Raycast: direction must be a unit vector");
  if (!std::isfinite(max_range_m) || max_range_m < 0.0)
    throw UsageError("Map::Raycast: max range must be finite and >= 0");
  return Guarded([&] { return DoRaycast(origin_W, direction_W, max_range_m); });
}

void Map::MarkFree(const Eigen::Vector3d& centre_W, double radius_m) {
  RequireFinite(centre_W, "Map::MarkFree", "centre");
  RequireRadius(radius_m, "Map::MarkFree");
  Changed();
  Guarded([&] { DoMarkFree(centre_W, radius_m); });
}

int Map::FrontierVoxelsIn(std::uint64_t morton) const {
  const auto& blocks = FrontierBlocks();
  const auto it = std::lower_bound(blocks.begin(), blocks.end(), morton,
                                   [](const FrontierBlock& b, std::uint64_t key) { return b.morton < key; });
  return it != blocks.end() && it->morton == morton ? it->frontier_voxels : 0;
}

std::vector<Eigen::Vector3d> Map::FrontierVoxels(const FrontierBlock& block) const {
  return Guarded([&] { return DoFrontierVoxels(block); });
}

void Map::Save(const std::filesystem::path& file) const {
  if (file.empty()) throw UsageError("Map::Save: empty file name");
  Guarded([&] { DoSave(file); });
}

void Map::Load(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw RuntimeError("Map::Load: " + file.string() + ": no such file");
  Changed();
  Guarded([&] { DoLoad(file); });
}

void Map::DoLoad(const std::filesystem::path& file) {
  throw UsageError("Map::Load: this map backend cannot read " + file.string());
}

// ---- Sensor ----------------------------------------------------------------------------------

Sensor::~Sensor() = default;

DepthFrame Sensor::Render(const Pose& X_WB, double time_s) {
  RequireFinite(X_WB, "Sensor::Render", "pose");
  if (!std::isfinite(time_s)) throw UsageError("Sensor::Render: time is not finite");
  DepthFrame frame;
  frame.time_s = time_s;
  frame.X_WS = X_WB.ToIsometry() * specs_.X_BS;
  frame.intrinsics = specs_.intrinsics;
  frame.min_range_m = specs_.min_range_m;
  frame.max_range_m = specs_.max_range_m;
  frame.depth_m.assign(static_cast<std::size_t>(specs_.intrinsics.width_px) * specs_.intrinsics.height_px,
                       std::numeric_limits<float>::quiet_NaN());
  Guarded([&] { DoRender(frame); });
  postconditions::CheckFrame(*this, frame);
  return frame;
}

// ---- PathPlanner -----------------------------------------------------------------------------

PathPlanner::~PathPlanner() = default;

const char* ToString(PlanResult::Status status) {
  switch (status) {
    case PlanResult::Status::kFound:
      return "found";
    case PlanResult::Status::kPartial:
      return "partial";
    case PlanResult::Status::kNoPath:
      return "no_path";
    case PlanResult::Status::kStartBlocked:
      return "start_blocked";
    case PlanResult::Status::kGoalBlocked:
      return "goal_blocked";
    case PlanResult::Status::kStopped:
      return "stopped";
  }
  return "invalid";
}

PlanResult PathPlanner::Plan(const PlanRequest& request, const StopCondition& stop) {
  RequireFinite(request.start_W, "PathPlanner::Plan", "start");
  RequireFinite(request.goal_W, "PathPlanner::Plan", "goal");
  if (!(request.length_budget_m > 0.0)) {
    throw UsageError("PathPlanner::Plan: length budget must be > 0, got " + std::to_string(request.length_budget_m));
  }
  if (request.objective && !specs_.uses_objective) {
    throw UsageError("PathPlanner::Plan: this planner does not use an objective (specs().uses_objective is false)");
  }
  const auto start = std::chrono::steady_clock::now();
  PlanResult result = Guarded([&] { return DoPlan(request, stop); });
  busy_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  postconditions::CheckPlan(*this, "PathPlanner::Plan", result, request.start_W,
                            request.objective ? nullptr : &request.goal_W);
  result.length_m = result.path_W.LengthM();
  return result;
}

std::vector<PlanResult> PathPlanner::PlanMany(const Pose& start_W, const std::vector<Pose>& goals_W,
                                              const StopCondition& stop) {
  RequireFinite(start_W, "PathPlanner::PlanMany", "start");
  for (const Pose& goal : goals_W) RequireFinite(goal, "PathPlanner::PlanMany", "goal");
  const auto start = std::chrono::steady_clock::now();
  std::vector<PlanResult> results = Guarded([&] { return DoPlanMany(start_W, goals_W, stop); });
  busy_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (results.size() != goals_W.size()) {
    throw RuntimeError((origin().empty() ? "" : origin() + ": ") + "PathPlanner::PlanMany: the plugin returned " +
                       std::to_string(results.size()) + " results for " + std::to_string(goals_W.size()) + " goals");
  }
  for (std::size_t i = 0; i < results.size(); ++i) {
    postconditions::CheckPlan(*this, "PathPlanner::PlanMany", results[i], start_W, &goals_W[i]);
    results[i].length_m = results[i].path_W.LengthM();
  }
  return results;
}

std::vector<PlanResult> PathPlanner::DoPlanMany(const Pose& start_W, const std::vector<Pose>& goals_W,
                                                const StopCondition& stop) {
  std::vector<PlanResult> results;
  results.reserve(goals_W.size());
  for (const Pose& goal : goals_W) {
    PlanRequest request;
    request.start_W = start_W;
    request.goal_W = goal;
    results.push_back(DoPlan(request, stop));
  }
  return results;
}

// ---- GoalSelector ----------------------------------------------------------------------------

GoalSelector::~GoalSelector() = default;

const char* ToString(GoalResult::Status status) {
  switch (status) {
    case GoalResult::Status::kFound:
      return "found";
    case GoalResult::Status::kExhausted:
      return "exhausted";
    case GoalResult::Status::kNoReachable:
      return "no_reachable";
    case GoalResult::Status::kStopped:
      return "stopped";
  }
  return "invalid";
}

GoalResult GoalSelector::Select(const GoalRequest& request, const StopCondition& stop) {
  RequireFinite(request.current_W, "GoalSelector::Select", "current pose");
  if (!std::isfinite(request.time_s)) throw UsageError("GoalSelector::Select: time is not finite");
  GoalResult result = Guarded([&] { return DoSelect(request, stop); });
  postconditions::CheckSelection(*this, result, request.current_W);
  return result;
}

std::vector<const FrontierBlock*> UsableFrontierBlocks(const Map& map, int min_voxels,
                                                       const std::vector<std::uint64_t>& blacklisted) {
  std::vector<const FrontierBlock*> usable;
  for (const FrontierBlock& block : map.FrontierBlocks()) {
    if (block.frontier_voxels >= min_voxels &&
        !std::binary_search(blacklisted.begin(), blacklisted.end(), block.morton)) {
      usable.push_back(&block);
    }
  }
  return usable;
}

bool FacesUnknownInBounds(const Map& map, const Eigen::Vector3d& voxel_W, const Aabb& bounds_W) {
  return UnknownNeighbourInBounds(map, voxel_W, bounds_W).has_value();
}

std::optional<Eigen::Vector3d> UnknownNeighbourInBounds(const Map& map, const Eigen::Vector3d& voxel_W,
                                                        const Aabb& bounds_W) {
  const double r = map.specs().resolution_m;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double d : {r, -r}) {
      Eigen::Vector3d n = voxel_W;
      n[axis] += d;
      if ((!bounds_W.IsValid() || bounds_W.Contains(n)) && map.State(n) == VoxelState::kUnknown) return n;
    }
  }
  return std::nullopt;
}

// ---- Utility ---------------------------------------------------------------------------------

Utility::~Utility() = default;

UtilityResult Utility::Evaluate(const UtilityRequest& request) {
  RequireFinite(request.view_W, "Utility::Evaluate", "view");
  if (request.optimise_yaw && !specs_.optimises_yaw) {
    throw UsageError("Utility::Evaluate: optimise_yaw asked of a utility that does not optimise yaw");
  }
  if (!(request.max_turn_rad >= 0.0)) {  // also NaN
    throw UsageError("Utility::Evaluate: max_turn_rad must be >= 0, got " + std::to_string(request.max_turn_rad));
  }
  if (request.given_W && !specs_.marginal) {
    throw UsageError("Utility::Evaluate: given views passed to a utility that is not marginal");
  }
  UtilityResult result = Guarded([&] { return DoEvaluate(request); });
  postconditions::CheckUtility(*this, result);
  return result;
}

void Utility::Observed(const Pose& view_W) {
  RequireFinite(view_W, "Utility::Observed", "view");
  Guarded([&] { DoObserved(view_W); });
}

}  // namespace mavex
