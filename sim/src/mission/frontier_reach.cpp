#include "mavex/sim/mission/frontier_reach.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "mavex/core/goal_selector.h"
#include "mavex/core/sphere_flood.h"

namespace mavex::sim {
namespace {

// Boxes of more voxels than this are not searched (the answer is incomplete).
constexpr std::int64_t kMaxBoxVoxels = std::int64_t{1} << 31;

// The voxels of the flyable lattice points connected to those within radius_m of the start;
// none when the flood is incomplete.
std::vector<Eigen::Vector3i> FlyableVoxels(const Map& map, const Eigen::Vector3d& start_W, const Aabb& bounds_W,
                                           const ReachOptions& o, ReachResult& result) {
  const SphereFlood::Lattice lattice = SphereFlood::Lattice::kBodyCentred;
  SphereFlood flood(map, bounds_W, o.radius_m, UnknownSpace::kBlocked, lattice);
  std::vector<Eigen::Vector3i> seeds;
  const int n = static_cast<int>(std::ceil(o.radius_m / flood.step_m()));
  const Eigen::Vector3i centre = flood.Nearest(start_W);
  for (int x = -n; x <= n; ++x)
    for (int y = -n; y <= n; ++y)
      for (int z = -n; z <= n; ++z) {
        const Eigen::Vector3i i = centre + Eigen::Vector3i(x, y, z);
        if (SphereFlood::OnLattice(i, lattice) && (flood.Point(i) - start_W).norm() <= o.radius_m) seeds.push_back(i);
      }
  if (!flood.Flood(seeds, o.max_points, StopCondition::Never())) return {};
  result.complete = true;
  result.flyable_points = static_cast<std::int64_t>(flood.reached().size());
  const double r = map.specs().resolution_m;
  std::vector<Eigen::Vector3i> voxels;
  voxels.reserve(flood.reached().size());
  for (const Eigen::Vector3i& i : flood.reached()) voxels.push_back((flood.Point(i) / r).array().floor().cast<int>());
  return voxels;
}

}  // namespace

ReachResult FrontierReach(const Map& map, const std::vector<const FrontierBlock*>& blocks,
                          const Eigen::Vector3d& start_W, const Aabb& bounds_W, const ReachOptions& options) {
  ReachResult result;
  const std::vector<Eigen::Vector3i> flyable_voxels = FlyableVoxels(map, start_W, bounds_W, options, result);
  if (!result.complete) return result;
  // The voxels the bounds meet (voxel v is the cube [v r, (v + 1) r)) and their states.
  const double r = map.specs().resolution_m;
  const Eigen::Vector3i first = (bounds_W.min_W / r).array().floor().cast<int>();
  const Eigen::Vector3i last = (bounds_W.max_W / r).array().floor().cast<int>();
  const IndexBox grid{first, last - first + Eigen::Vector3i::Ones()};
  if (grid.count() > kMaxBoxVoxels) {
    result.complete = false;
    return result;
  }
  std::vector<VoxelState> states(static_cast<std::size_t>(grid.count()));
  map.StatesInBox(grid.lo, grid.size, states.data());
  // Each voxel's steps from a flyable point (kFar: beyond reach).
  constexpr std::uint8_t kFar = std::numeric_limits<std::uint8_t>::max();
  const int max_steps = std::min<int>(kFar - 1, static_cast<int>(std::floor(options.reach_m / r + 1e-9)));
  std::vector<std::uint8_t> steps(states.size(), kFar);
  std::vector<std::size_t> layer;
  for (const Eigen::Vector3i& v : flyable_voxels) {
    if (!grid.Contains(v)) continue;
    const std::size_t k = grid.Index(v);
    if (steps[k] == kFar) steps[k] = 0, layer.push_back(k);
  }
  for (int d = 1; d <= max_steps && !layer.empty(); ++d) {
    std::vector<std::size_t> next;
    for (const std::size_t k : layer) {
      const Eigen::Vector3i c = grid.Point(k);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const Eigen::Vector3i m = c + Eigen::Vector3i(dx, dy, dz);
            if (!grid.Contains(m)) continue;
            const std::size_t j = grid.Index(m);
            if (steps[j] != kFar || states[j] == VoxelState::kOccupied) continue;
            steps[j] = static_cast<std::uint8_t>(d);
            next.push_back(j);
          }
    }
    layer.swap(next);
  }
  for (const FrontierBlock* block : blocks) {
    bool near = false;
    for (const Eigen::Vector3d& p : map.FrontierVoxels(*block)) {
      const Eigen::Vector3i v = (p / r).array().floor().cast<int>();
      if (bounds_W.Contains(p) && grid.Contains(v) && steps[grid.Index(v)] != kFar) {
        near = true;
        break;
      }
    }
    (near ? result.within_reach : result.out_of_reach).push_back(block->morton);
  }
  return result;
}

ReachVerdict GiveUpFrontierOutOfReach(const Map& map, FrontierLedger& ledger, int min_frontier_voxels,
                                      const Eigen::Vector3d& start_W, const Aabb& bounds_W,
                                      const ReachOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const ReachResult reach = FrontierReach(map, UsableFrontierBlocks(map, min_frontier_voxels, ledger.blacklist()),
                                          start_W, bounds_W, options);
  ReachVerdict verdict;
  if (reach.complete) {
    verdict.given_up = ledger.GiveUp(reach.out_of_reach);
    verdict.note = "; " + std::to_string(reach.within_reach.size()) + " frontier blocks lie within " +
                   std::to_string(options.reach_m) + " m of the " + std::to_string(reach.flyable_points) +
                   " points the vehicle can fly to";
  } else {
    verdict.note = "; the space the vehicle can fly to was not searched whole";
  }
  verdict.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return verdict;
}

}  // namespace mavex::sim
