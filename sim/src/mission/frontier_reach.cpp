#include "mavex/sim/mission/frontier_reach.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "mavex/core/goal_selector.h"

namespace mavex::sim {
namespace {

// An integer box of grid points p(i) = origin + step * i, i in [lo, lo + size), indexed x fastest
// (as Map::StatesInBox).
class GridBox {
 public:
  GridBox(const Eigen::Vector3i& lo, const Eigen::Vector3i& size, const Eigen::Vector3d& origin_W, double step_m)
      : lo_(lo), size_(size.cwiseMax(0)), origin_W_(origin_W), step_m_(step_m) {}
  /// The grid points inside the box.
  static GridBox Within(const Aabb& box_W, const Eigen::Vector3d& origin_W, double step_m) {
    const Eigen::Vector3i lo = ((box_W.min_W - origin_W) / step_m).array().ceil().cast<int>();
    const Eigen::Vector3i hi = ((box_W.max_W - origin_W) / step_m).array().floor().cast<int>();
    return GridBox(lo, hi - lo + Eigen::Vector3i::Ones(), origin_W, step_m);
  }
  std::int64_t count() const { return std::int64_t{size_.x()} * size_.y() * size_.z(); }
  bool Inside(const Eigen::Vector3i& i) const {
    const Eigen::Vector3i d = i - lo_;
    return (d.array() >= 0).all() && (d.array() < size_.array()).all();
  }
  std::size_t Index(const Eigen::Vector3i& i) const {
    const Eigen::Vector3i d = i - lo_;
    return static_cast<std::size_t>((std::int64_t{d.z()} * size_.y() + d.y()) * size_.x() + d.x());
  }
  Eigen::Vector3i Cell(std::size_t index) const {
    const int x = static_cast<int>(index % size_.x());
    index /= size_.x();
    return lo_ + Eigen::Vector3i(x, static_cast<int>(index % size_.y()), static_cast<int>(index / size_.y()));
  }
  Eigen::Vector3d Point(const Eigen::Vector3i& i) const { return origin_W_ + step_m_ * i.cast<double>(); }
  const Eigen::Vector3i& lo() const { return lo_; }
  const Eigen::Vector3i& size() const { return size_; }

 private:
  Eigen::Vector3i lo_, size_;
  Eigen::Vector3d origin_W_;
  double step_m_;
};

// Grids larger than this are not flooded (the answer is incomplete).
constexpr std::int64_t kMaxGridPoints = std::int64_t{1} << 31;

// The flyable lattice points connected to the start's, by their lattice cells; empty when the
// start has none or the flood ran out of checks (`complete` false).
std::vector<Eigen::Vector3i> FlyablePoints(const Map& map, const Eigen::Vector3d& start_W, const Aabb& bounds_W,
                                           const ReachOptions& o, ReachResult& result) {
  const double r = map.specs().resolution_m;
  const double step = r / std::ceil(r / std::max(0.5 * o.radius_m, 0.5 * r) - 1e-9);
  const GridBox lattice = GridBox::Within(bounds_W, Eigen::Vector3d::Constant(0.5 * r), step);
  if (lattice.count() == 0 || lattice.count() > kMaxGridPoints) return {};
  std::vector<bool> seen(static_cast<std::size_t>(lattice.count()), false);
  std::vector<Eigen::Vector3i> reached;
  std::int64_t checks = 0;
  const auto visit = [&](const Eigen::Vector3i& i) {
    if (!lattice.Inside(i)) return;
    const std::size_t k = lattice.Index(i);
    if (seen[k]) return;
    seen[k] = true;
    ++checks;
    if (map.IsSphereFree(lattice.Point(i), o.radius_m, UnknownSpace::kBlocked)) reached.push_back(i);
  };
  // The points within radius_m of the start.
  const int n = static_cast<int>(std::ceil(o.radius_m / step));
  const Eigen::Vector3i centre = ((start_W - Eigen::Vector3d::Constant(0.5 * r)) / step).array().round().cast<int>();
  for (int x = -n; x <= n; ++x) {
    for (int y = -n; y <= n; ++y) {
      for (int z = -n; z <= n; ++z) {
        const Eigen::Vector3i i = centre + Eigen::Vector3i(x, y, z);
        if ((lattice.Point(i) - start_W).norm() <= o.radius_m) visit(i);
      }
    }
  }
  static const Eigen::Vector3i kSteps[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (std::size_t head = 0; head < reached.size(); ++head) {
    if (checks > o.max_points) return {};
    for (const Eigen::Vector3i& s : kSteps) visit(reached[head] + s);
  }
  result.complete = !reached.empty();
  result.flyable_points = static_cast<std::int64_t>(reached.size());
  for (Eigen::Vector3i& i : reached) i = (lattice.Point(i) / r).array().floor().cast<int>();  // its voxel
  return reached;
}

}  // namespace

ReachResult FrontierReach(const Map& map, const std::vector<const FrontierBlock*>& blocks,
                          const Eigen::Vector3d& start_W, const Aabb& bounds_W, const ReachOptions& options) {
  ReachResult result;
  const std::vector<Eigen::Vector3i> flyable_voxels = FlyablePoints(map, start_W, bounds_W, options, result);
  if (!result.complete) return result;
  // The voxels the bounds meet (voxel v is the cube [v r, (v + 1) r)) and their states.
  const double r = map.specs().resolution_m;
  const Eigen::Vector3i first = (bounds_W.min_W / r).array().floor().cast<int>();
  const Eigen::Vector3i last = (bounds_W.max_W / r).array().floor().cast<int>();
  const GridBox grid(first, last - first + Eigen::Vector3i::Ones(), Eigen::Vector3d::Zero(), r);
  if (grid.count() > kMaxGridPoints) {
    result.complete = false;
    return result;
  }
  std::vector<VoxelState> states(static_cast<std::size_t>(grid.count()));
  map.StatesInBox(grid.lo(), grid.size(), states.data());
  // Each voxel's steps from a flyable point (kFar: beyond reach).
  constexpr std::uint8_t kFar = std::numeric_limits<std::uint8_t>::max();
  const int max_steps = std::min<int>(kFar - 1, static_cast<int>(std::floor(options.reach_m / r + 1e-9)));
  std::vector<std::uint8_t> steps(states.size(), kFar);
  std::vector<std::size_t> layer;
  for (const Eigen::Vector3i& v : flyable_voxels) {
    if (!grid.Inside(v)) continue;
    const std::size_t k = grid.Index(v);
    if (steps[k] == kFar) steps[k] = 0, layer.push_back(k);
  }
  for (int d = 1; d <= max_steps && !layer.empty(); ++d) {
    std::vector<std::size_t> next;
    for (const std::size_t k : layer) {
      const Eigen::Vector3i c = grid.Cell(k);
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dz = -1; dz <= 1; ++dz) {
            const Eigen::Vector3i m = c + Eigen::Vector3i(dx, dy, dz);
            if (!grid.Inside(m)) continue;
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
      if (bounds_W.Contains(p) && grid.Inside(v) && steps[grid.Index(v)] != kFar) {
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
