#include "nearest_frontier.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mavex::nearest_frontier {

std::vector<FrontierTarget> FrontierTargets(const Map& map, const GoalRequest& request, const SamplingRegion& area,
                                            int per_block,
                                            const std::function<bool(const Eigen::Vector3d& voxel_W)>& skip) {
  const Eigen::Vector3d& p = request.current_W.position_W;
  std::vector<FrontierTarget> targets;
  struct Voxel {
    Eigen::Vector3d centre_W, look_W;
    double spread = 0.0;  // squared distance to the nearest one taken so far
  };
  std::vector<Voxel> voxels;
  for (const FrontierBlock* block : UsableFrontierBlocks(map, request)) {
    voxels.clear();
    for (const Eigen::Vector3d& voxel : map.FrontierVoxels(*block)) {
      if ((area.bounds_W.IsValid() && !area.bounds_W.Contains(voxel)) || (skip && skip(voxel))) continue;
      const std::optional<Eigen::Vector3d> unknown = UnknownNeighbourInBounds(map, voxel, area.bounds_W);
      if (unknown) voxels.push_back({voxel, 0.5 * (voxel + *unknown), (voxel - p).squaredNorm()});
    }
    // The voxel nearest to the vehicle first, then each one farthest from those taken (ties: the
    // map's order), so a block's targets spread over its frontier. Taken ones have spread -1.
    for (int taken = 0; taken < per_block && taken < static_cast<int>(voxels.size()); ++taken) {
      const auto by_spread = [](const Voxel& a, const Voxel& b) { return a.spread < b.spread; };
      Voxel& pick = *(taken == 0 ? std::min_element(voxels.begin(), voxels.end(), by_spread)
                                 : std::max_element(voxels.begin(), voxels.end(), by_spread));
      FrontierTarget target;
      target.block = block->morton;
      target.frontier_voxels = block->frontier_voxels;
      target.voxel_W = pick.centre_W;
      target.look_W = pick.look_W;
      target.goal_W = target.voxel_W;
      target.goal_W.z() = std::clamp(target.goal_W.z(), area.min_z_m, area.max_z_m);
      target.distance_m = (target.goal_W - p).norm();
      targets.push_back(target);
      pick.spread = -1.0;
      for (Voxel& v : voxels) {
        const double d = (v.centre_W - target.voxel_W).squaredNorm();
        if (v.spread >= 0.0) v.spread = taken == 0 ? d : std::min(v.spread, d);
      }
    }
  }
  std::stable_sort(targets.begin(), targets.end(), [](const FrontierTarget& a, const FrontierTarget& b) {
    return a.distance_m < b.distance_m || (a.distance_m == b.distance_m && a.block < b.block);
  });
  return targets;
}

using lattice::PackKey;

std::uint64_t TriedVoxels::Key(const Eigen::Vector3d& voxel_W) const {
  return PackKey((voxel_W / resolution_m_).array().floor().cast<int>());
}

bool TriedVoxels::At(const Pose& current_W, const Pose& viewpoint_W) const {
  return (current_W.position_W - viewpoint_W.position_W).norm() <= resolution_m_ &&
         YawDistance(current_W.yaw_rad, viewpoint_W.yaw_rad) <= 0.2;
}

void TriedVoxels::Update(const Map& map, const Pose& current_W, const Aabb& bounds_W) {
  if (!last_) return;
  const Last last = *last_;
  last_.reset();
  if (At(current_W, last.goal_W) && map.State(last.voxel_W) == VoxelState::kFree &&
      FacesUnknownInBounds(map, last.voxel_W, bounds_W)) {
    Add(last.voxel_W);
  }
}

void TriedVoxels::Add(const Eigen::Vector3d& voxel_W) {
  const std::uint64_t key = Key(voxel_W);
  const auto it = std::lower_bound(tried_.begin(), tried_.end(), key);
  if (it == tried_.end() || *it != key) tried_.insert(it, key);
}

bool TriedVoxels::Contains(const Eigen::Vector3d& voxel_W) const {
  return std::binary_search(tried_.begin(), tried_.end(), Key(voxel_W));
}

bool InKnownFreeSight(const Map& map, const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) {
  const double short_m = 0.25 * map.specs().resolution_m, gap = (to_W - from_W).norm();
  // Points every quarter voxel: each voxel's own state, so a point on a voxel face counts too.
  const int n = static_cast<int>(std::ceil((gap - short_m) / short_m));
  for (int k = 0; k <= n; ++k) {
    if (map.State(from_W + (to_W - from_W) * (k * (gap - short_m) / (std::max(n, 1) * gap))) != VoxelState::kFree)
      return false;
  }
  return true;
}

Wavefront::Wavefront(const Map& map, const Eigen::Vector3d& origin_W, const std::vector<Eigen::Vector3d>& targets_W,
                     const WavefrontOptions& o)
    : costs_(targets_W.size(), std::numeric_limits<double>::infinity()),
      viewpoint_cells_(targets_W.size(), Eigen::Vector3i::Zero()),
      start_W_(origin_W),
      // The lattice on the map's grid of voxel centres and faces (multiples of half a voxel):
      // the point midway between two free voxels, the only one a sphere may pass through where
      // an opening is barely wider than the vehicle, is then on it.
      step_m_(std::max(1.0, std::round(o.step_m / (0.5 * map.specs().resolution_m))) * 0.5 * map.specs().resolution_m),
      anchor_W_((origin_W / (0.5 * map.specs().resolution_m)).array().round().matrix() *
                (0.5 * map.specs().resolution_m)) {
  const double step_m = step_m_;
  const Eigen::Vector3d& anchor_W = anchor_W_;
  const Aabb& bounds_W = o.bounds_W;
  const std::size_t wanted = o.wanted;
  // Targets bucketed in cells of the reach, so a lattice point finds the ones it may view.
  auto bucket_of = [&](const Eigen::Vector3d& p) {
    return PackKey(((p - anchor_W) / o.reach_m).array().floor().cast<int>());
  };
  std::unordered_multimap<std::uint64_t, std::uint32_t> buckets;
  for (std::uint32_t t = 0; t < targets_W.size(); ++t) buckets.emplace(bucket_of(targets_W[t]), t);
  const double max_slope = std::tan(o.max_elevation_rad);
  // A viewpoint: in the band, within reach, the target no steeper above or below than allowed.
  auto view = [&](const Eigen::Vector3d& p, std::uint32_t t, double* gap) {
    const Eigen::Vector3d d = targets_W[t] - p;
    *gap = d.norm();
    if (*gap > o.reach_m) return false;
    const double horizontal = d.head<2>().norm();
    return horizontal >= o.min_view_distance_m && std::abs(d.z()) <= max_slope * horizontal;
  };
  // The origin is entered whatever its state (the vehicle is there); every other point must have
  // a free safety sphere, tested once.
  std::unordered_map<std::uint64_t, bool> valid;
  auto is_valid = [&](const Eigen::Vector3i& i) {
    const auto [it, inserted] = valid.emplace(PackKey(i), false);
    if (inserted) {
      const Eigen::Vector3d p = anchor_W + step_m * i.cast<double>();
      it->second = (!bounds_W.IsValid() || bounds_W.Contains(p)) &&
                   (!o.lattice_in_band || (p.z() >= o.min_z_m - step_m && p.z() <= o.max_z_m + step_m)) &&
                   map.IsSphereFree(p, o.radius_m, UnknownSpace::kBlocked);
    }
    return it->second;
  };
  const auto neighbours = [&](lattice::LatticeKey key, const auto& emit) {
    const Eigen::Vector3i i = lattice::KeyIndex(key);
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy && !dz) continue;
          const Eigen::Vector3i j = i + Eigen::Vector3i(dx, dy, dz);
          if (is_valid(j)) emit(PackKey(j), step_m * std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)));
        }
      }
    }
  };
  search_.AddStart(PackKey(Eigen::Vector3i::Zero()), (anchor_W - origin_W).norm());
  // A vehicle whose own sphere is no longer free (the map grew around it) also starts from the
  // nearest free points within two radii that it can leave its voxel to, as the path planners
  // escape (the hop to them is flown unchecked: the shortest one).
  if (!map.IsSphereFree(origin_W, o.radius_m, UnknownSpace::kBlocked)) {
    const int n = static_cast<int>(std::ceil(2.0 * o.radius_m / step_m));
    const double half_voxel = 0.5 * map.specs().resolution_m;
    std::vector<std::pair<double, Eigen::Vector3i>> escapes;
    for (int z = -n; z <= n; ++z) {
      for (int y = -n; y <= n; ++y) {
        for (int x = -n; x <= n; ++x) {
          const Eigen::Vector3i i(x, y, z);
          const Eigen::Vector3d p = anchor_W + step_m * i.cast<double>();
          const double d = (p - origin_W).norm();
          if (d > 2.0 * o.radius_m || i.isZero() || (!escapes.empty() && d > escapes.front().first + 1e-9) ||
              !is_valid(i))
            continue;
          if (!map.IsSweptSphereFree(LeavingVoxel(origin_W, p, map.specs().resolution_m), p, half_voxel,
                                     UnknownSpace::kFree))
            continue;
          if (!escapes.empty() && d < escapes.front().first - 1e-9) escapes.clear();
          escapes.emplace_back(d, i);
        }
      }
    }
    for (const auto& [d, i] : escapes) search_.AddStart(PackKey(i), d);
  }
  std::vector<std::uint32_t> touched;  // targets with a cost
  while (true) {
    if (o.max_expanded > 0 && expanded_ >= o.max_expanded) break;
    const auto settled = search_.Pop();
    if (!settled) {
      exhausted_ = true;
      break;
    }
    const double d = settled->cost;
    const Eigen::Vector3i i = lattice::KeyIndex(settled->key);
    // Done when `wanted` targets cost no more than anything still to come (>= d).
    std::size_t done = 0;
    for (const std::uint32_t t : touched) done += costs_[t] <= d;
    if (wanted > 0 && done >= wanted) break;
    ++expanded_;
    searched_m_ = d;
    const Eigen::Vector3d p = anchor_W + step_m * i.cast<double>();
    if (p.z() >= o.min_z_m && p.z() <= o.max_z_m) {
      const Eigen::Vector3i b = ((p - anchor_W) / o.reach_m).array().floor().cast<int>();
      for (int bz = -1; bz <= 1; ++bz) {
        for (int by = -1; by <= 1; ++by) {
          for (int bx = -1; bx <= 1; ++bx) {
            const auto [lo, hi] = buckets.equal_range(PackKey(b + Eigen::Vector3i(bx, by, bz)));
            for (auto it = lo; it != hi; ++it) {
              const std::uint32_t t = it->second;
              double gap = 0.0;
              if (!view(p, t, &gap) || d + gap >= costs_[t] || !InKnownFreeSight(map, p, targets_W[t])) continue;
              if (!std::isfinite(costs_[t])) touched.push_back(t);
              costs_[t] = d + gap;
              viewpoint_cells_[t] = i;
            }
          }
        }
      }
    }
    search_.Expand(*settled, neighbours);
  }
}

std::vector<Eigen::Vector3d> Wavefront::PathTo(std::size_t target) const {
  std::vector<Eigen::Vector3d> path{start_W_};
  for (const lattice::LatticeKey k : search_.PathTo(PackKey(viewpoint_cells_[target]))) {
    const Eigen::Vector3d p = anchor_W_ + step_m_ * lattice::KeyIndex(k).cast<double>();
    if ((p - path.back()).norm() > 1e-9) path.push_back(p);
  }
  return path;
}

std::vector<Eigen::Vector3d> FlyablePath(const Map& map, const Wavefront& wavefront, std::size_t target,
                                         double radius_m) {
  return lattice::ShortcutPath(
      wavefront.PathTo(target),
      [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
        return map.IsSweptSphereFree(a, b, radius_m, UnknownSpace::kBlocked);
      },
      16, true);
}

std::vector<GoalCandidate> UnviewableBlocks(const Map& map, const GoalRequest& request) {
  std::vector<GoalCandidate> candidates;
  for (const FrontierBlock* block : UsableFrontierBlocks(map, request)) {
    GoalCandidate c;
    c.pose_W = Pose(block->centre_W, 0.0);
    c.plan_status = PlanResult::Status::kGoalBlocked;
    c.block = block->morton;
    c.gain = block->frontier_voxels;
    c.counts_against_block = true;
    candidates.push_back(c);
  }
  return candidates;
}

FrontierPath PathToNearestFrontier(const Map& map, const GoalRequest& request, const SamplingRegion& area,
                                   WavefrontOptions options, int per_block,
                                   const std::function<bool(const Eigen::Vector3d& voxel_W)>& skip) {
  FrontierPath out;
  const std::vector<FrontierTarget> targets = FrontierTargets(map, request, area, per_block, skip);
  out.targets = targets.size();
  if (targets.empty()) {  // every voxel left was tried: no search can find a view (and it would search everything)
    out.unviewable = UnviewableBlocks(map, request);
    return out;
  }
  std::vector<Eigen::Vector3d> looks;
  for (const FrontierTarget& t : targets) looks.push_back(t.look_W);
  options.wanted = 1;
  const Wavefront wavefront(map, request.current_W.position_W, looks, options);
  const auto& costs = wavefront.costs();
  const auto best = std::min_element(costs.begin(), costs.end());
  if (best == costs.end() || !std::isfinite(*best)) {
    if (wavefront.exhausted()) out.unviewable = UnviewableBlocks(map, request);
    return out;
  }
  const std::size_t t = static_cast<std::size_t>(best - costs.begin());
  std::vector<Eigen::Vector3d> points = FlyablePath(map, wavefront, t, options.radius_m);
  // The viewpoint is where the vehicle stands: a turn in place to face the target (once done
  // without clearing it, the caller's TriedVoxels leaves it out).
  if (points.size() < 2) points = {request.current_W.position_W, request.current_W.position_W};
  for (const Eigen::Vector3d& p : points) out.path_W.waypoints_W.emplace_back(p, request.current_W.yaw_rad);
  lattice::AssignTravelYaws(out.path_W, targets[t].look_W);
  out.block = targets[t].block;
  out.voxel_W = targets[t].voxel_W;
  return out;
}

GoalResult SelectNearest(const std::vector<FrontierTarget>& targets, const Wavefront& wavefront,
                         const GoalRequest& request, PathPlanner& planner, const Vehicle& vehicle, int max_plans,
                         const StopCondition& stop,
                         const std::function<std::vector<Eigen::Vector3d>(std::size_t target)>& fallback,
                         TriedVoxels* tried) {
  GoalResult result;
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    if (!std::isfinite(wavefront.costs()[t])) continue;
    // Flight time as the vehicle model counts it, from the lattice path and the final turn to
    // face the voxel: max(length / v_max, |yaw change| / w_max).
    const Eigen::Vector3d look = targets[t].look_W - wavefront.Viewpoint(t);
    const double yaw = look.head<2>().norm() > 1e-6 ? std::atan2(look.y(), look.x()) : request.current_W.yaw_rad;
    if (tried && tried->At(request.current_W, Pose(wavefront.Viewpoint(t), yaw))) {  // seen from here already
      tried->Add(targets[t].voxel_W);
      continue;
    }
    const double time_s = std::max(wavefront.costs()[t] / vehicle.specs().max_speed_mps,
                                   YawDistance(request.current_W.yaw_rad, yaw) / vehicle.specs().max_yaw_rate_radps);
    ranked.emplace_back(time_s, t);
  }
  if (ranked.empty()) {  // what is left cannot be reached through known free space (or was seen)
    result.status = GoalResult::Status::kExhausted;
    result.message = "none of the " + std::to_string(targets.size()) +
                     " frontier targets is reachable through known free space (" +
                     std::to_string(wavefront.expanded()) + " lattice points searched)";
    return result;
  }
  std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  int plans = 0;
  for (const auto& [cost, t] : ranked) {
    if (plans >= max_plans || stop.ShouldStop(plans)) break;
    const FrontierTarget* target = &targets[t];
    PlanRequest plan_request;
    plan_request.start_W = request.current_W;
    plan_request.start_velocity_W = request.velocity_W;
    plan_request.goal_W = Pose(wavefront.Viewpoint(t), request.current_W.yaw_rad);
    plan_request.allow_partial = true;
    PlanResult plan = planner.Plan(plan_request, stop);
    ++plans;
    GoalCandidate candidate;
    candidate.pose_W = plan_request.goal_W;
    candidate.plan_status = plan.status;
    candidate.block = target->block;
    candidate.gain = target->frontier_voxels;
    if (!plan.ok() && fallback) {
      const std::vector<Eigen::Vector3d> points = fallback(t);
      if (points.size() >= 2) {
        plan.message = std::string("wavefront path (the planner: ") + ToString(plan.status) + ")";
        plan.status = PlanResult::Status::kFound;
        plan.path_W.waypoints_W.clear();
        for (const Eigen::Vector3d& p : points) plan.path_W.waypoints_W.emplace_back(p, request.current_W.yaw_rad);
        candidate.plan_status = plan.status;
      }
    }
    if (!plan.ok()) {
      result.candidates.push_back(candidate);
      continue;
    }
    lattice::AssignTravelYaws(plan.path_W, target->look_W);
    plan.cost_s = vehicle.PathTimeS(plan.path_W, request.velocity_W);
    candidate.pose_W = plan.path_W.waypoints_W.back();
    candidate.cost_s = plan.cost_s;
    candidate.utility = 1.0 / (1.0 + plan.cost_s);
    result.candidates.push_back(candidate);
    result.status = GoalResult::Status::kFound;
    result.path_W = plan.path_W;
    result.goal_W = plan.path_W.waypoints_W.back();
    result.utility = candidate.utility;
    result.target_block = target->block;
    if (tried) tried->Went(result.goal_W, target->voxel_W);
    result.message = (plan.message.rfind("wavefront", 0) == 0 ? plan.message : std::string(ToString(plan.status))) +
                     " path to frontier block " + std::to_string(target->block) + " (wavefront " +
                     std::to_string(cost) + " s)";
    return result;
  }
  result.status = stop.ShouldStop(plans) ? GoalResult::Status::kStopped : GoalResult::Status::kNoReachable;
  result.message = "no path to the " + std::to_string(plans) + " nearest frontier targets";
  return result;
}

GoalResult SelectNearestFrontier(const Map& map, const GoalRequest& request, const SamplingRegion& area,
                                 const NearestFrontierConfig& config, const WavefrontOptions& options,
                                 PathPlanner& planner, const Vehicle& vehicle, const StopCondition& stop,
                                 TriedVoxels& tried) {
  WavefrontOptions o = options;
  o.wanted = static_cast<std::size_t>(config.max_plans);
  while (true) {
    const std::vector<FrontierTarget> targets = FrontierTargets(
        map, request, area, config.targets_per_block, [&](const Eigen::Vector3d& v) { return tried.Contains(v); });
    if (targets.empty()) {  // blocks may be left whose voxels were all tried or face no unknown in the bounds
      GoalResult result;
      result.candidates = UnviewableBlocks(map, request);
      result.status = result.candidates.empty() ? GoalResult::Status::kExhausted : GoalResult::Status::kNoReachable;
      result.message = result.candidates.empty() ? "no usable frontier" : "no frontier target left untried";
      return result;
    }
    std::vector<Eigen::Vector3d> looks;
    for (const FrontierTarget& t : targets) looks.push_back(t.look_W);
    const Wavefront wavefront(map, request.current_W.position_W, looks, o);
    auto fallback = [&](std::size_t t) { return FlyablePath(map, wavefront, t, o.radius_m); };
    const std::size_t tried_before = tried.size();
    GoalResult result = SelectNearest(
        targets, wavefront, request, planner, vehicle, config.max_plans, stop,
        config.wavefront_fallback ? std::function<std::vector<Eigen::Vector3d>(std::size_t)>(fallback) : nullptr,
        &tried);
    if (result.status != GoalResult::Status::kExhausted) return result;
    if (tried.size() > tried_before) continue;
    // A lattice coarser than the map's voxels can miss a passage a sphere only just fits (a 1.2 m
    // corridor at 0.1 m: centres within 0.05 m of its axis): once more at a voxel's spacing.
    if (wavefront.exhausted() && o.step_m > map.specs().resolution_m) {
      o.step_m = map.specs().resolution_m;
      continue;
    }
    // Frontier is left, and no point the vehicle can reach sees it: not the end of exploration.
    result.status = GoalResult::Status::kNoReachable;
    if (wavefront.exhausted()) result.candidates = UnviewableBlocks(map, request);
    return result;
  }
}

}  // namespace mavex::nearest_frontier
