#include "lattice_search.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "grid_search.h"
#include "rrt_star.h"

namespace mavex::rrt_star {
namespace {

// Weighted A*: the heuristic counts twice. Paths are then at most twice the shortest through the
// lattice (shortcutting takes most of that back), and a search through a maze checks 5 to 20
// times fewer points than with weight 1 (10 to 45 ms against 28 to 110 ms on the maze at 0.2 m).
constexpr double kHeuristicWeight = 2.0;

}  // namespace

LatticeOutcome LatticeSearch(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& start_W,
                             const Eigen::Vector3d& goal_W, std::int64_t max_nodes, const StopCondition& stop) {
  using lattice::KeyIndex;
  using lattice::LatticeKey;
  using lattice::PackKey;
  LatticeOutcome out;
  const double r = collision.resolution_m();
  const double h = r / std::ceil(r / collision.segment_step_m() - 1e-9);
  const Eigen::Vector3d origin_W = Eigen::Vector3d::Constant(0.5 * r);  // a voxel centre
  const auto point = [&](const Eigen::Vector3i& i) -> Eigen::Vector3d { return origin_W + h * i.cast<double>(); };
  const auto cell = [&](const Eigen::Vector3d& p) -> Eigen::Vector3i {
    return ((p - origin_W) / h).array().floor().cast<int>();
  };

  // Whether a lattice point's sphere is free, checked the first time it is met, at most max_nodes.
  std::unordered_map<LatticeKey, bool> free;
  free.reserve(static_cast<std::size_t>(std::min<std::int64_t>(max_nodes, 1 << 16)));
  bool out_of_nodes = false;
  const auto is_free = [&](const Eigen::Vector3i& i) {
    const auto [it, inserted] = free.try_emplace(PackKey(i), false);
    if (inserted) {
      if (out.nodes >= max_nodes) {
        out_of_nodes = true;
        return false;
      }
      ++out.nodes;
      const Eigen::Vector3d p = point(i);
      it->second = bounds_W.Contains(p) && collision.IsPointFree(p);
    }
    return it->second;
  };
  lattice::BestFirstSearch search([&](LatticeKey k) { return kHeuristicWeight * (point(KeyIndex(k)) - goal_W).norm(); });
  // The start and goal join the lattice through the corners of the cell holding them.
  const auto corners = [&](const Eigen::Vector3d& p) {
    std::vector<Eigen::Vector3i> c;
    const Eigen::Vector3i base = cell(p);
    for (int k = 0; k < 8; ++k) c.push_back(base + Eigen::Vector3i(k & 1, (k >> 1) & 1, (k >> 2) & 1));
    return c;
  };
  for (const Eigen::Vector3i& i : corners(start_W)) {
    if (!is_free(i) || !collision.IsSegmentFree(start_W, point(i))) continue;
    search.AddStart(PackKey(i), (point(i) - start_W).norm());
  }
  std::unordered_set<LatticeKey> goal_corners;
  for (const Eigen::Vector3i& i : corners(goal_W)) goal_corners.insert(PackKey(i));

  static const Eigen::Vector3i kSteps[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const auto neighbours = [&](LatticeKey key, const auto& emit) {
    const Eigen::Vector3i i = KeyIndex(key);
    for (const Eigen::Vector3i& step : kSteps) {
      if (is_free(i + step)) emit(PackKey(i + step), h);
    }
  };
  std::optional<LatticeKey> reached;
  while (!out_of_nodes) {
    const std::optional<lattice::BestFirstSearch::Settled> s = search.Pop();
    if (!s) break;
    if (goal_corners.count(s->key) && collision.IsSegmentFree(point(KeyIndex(s->key)), goal_W)) {
      reached = s->key;
      break;
    }
    if ((out.nodes & 255) == 0 && stop.ShouldStop(0)) break;
    search.Expand(*s, neighbours);
  }
  if (!reached) return out;
  std::vector<Eigen::Vector3d> path{start_W};
  for (const LatticeKey k : search.PathTo(*reached)) path.push_back(point(KeyIndex(k)));
  path.push_back(goal_W);
  out.points_W = lattice::ShortcutPath(path, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return collision.IsSegmentFree(a, b); });
  return out;
}

}  // namespace mavex::rrt_star
