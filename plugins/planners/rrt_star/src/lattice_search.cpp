#include "lattice_search.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "rrt_star.h"

namespace mavex::rrt_star {
namespace {

constexpr std::int64_t kOffset = std::int64_t{1} << 20;  // lattice indices in (-2^20, 2^20)
constexpr std::uint64_t kStart = ~std::uint64_t{0};      // the parent of the start's corners
// Weighted A*: the heuristic counts twice. Paths are then at most twice the shortest through the
// lattice (straightening takes most of that back), and a search through a maze checks 5 to 20
// times fewer points than with weight 1 (10 to 45 ms against 28 to 110 ms on the maze at 0.2 m).
constexpr double kHeuristicWeight = 2.0;

std::uint64_t Key(const Eigen::Vector3i& i) {
  return static_cast<std::uint64_t>(i.x() + kOffset) | static_cast<std::uint64_t>(i.y() + kOffset) << 21 |
         static_cast<std::uint64_t>(i.z() + kOffset) << 42;
}

Eigen::Vector3i Index(std::uint64_t key) {
  const auto field = [&](int shift) { return static_cast<int>(static_cast<std::int64_t>((key >> shift) & 0x1fffff) - kOffset); };
  return {field(0), field(21), field(42)};
}

struct Node {
  double cost = INFINITY;  // path length from the start, m
  std::uint64_t parent = kStart;
  bool free = false;
  bool closed = false;
};

// From each kept point, the farthest point of the run ahead that it sees (a free segment).
std::vector<Eigen::Vector3d> Straighten(const SphereCollision& collision, const std::vector<Eigen::Vector3d>& points_W) {
  std::vector<Eigen::Vector3d> kept{points_W.front()};
  std::size_t i = 0;
  while (i + 1 < points_W.size()) {
    std::size_t j = i + 1;
    while (j + 1 < points_W.size() && collision.IsSegmentFree(points_W[i], points_W[j + 1])) ++j;
    kept.push_back(points_W[j]);
    i = j;
  }
  return kept;
}

}  // namespace

LatticeOutcome LatticeSearch(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& start_W,
                             const Eigen::Vector3d& goal_W, std::int64_t max_nodes, const StopCondition& stop) {
  LatticeOutcome out;
  const double r = collision.resolution_m();
  const double h = r / std::ceil(r / collision.segment_step_m() - 1e-9);
  const Eigen::Vector3d origin_W = Eigen::Vector3d::Constant(0.5 * r);  // a voxel centre
  const auto point = [&](const Eigen::Vector3i& i) -> Eigen::Vector3d { return origin_W + h * i.cast<double>(); };
  const auto cell = [&](const Eigen::Vector3d& p) -> Eigen::Vector3i {
    return ((p - origin_W) / h).array().floor().cast<int>().matrix();
  };

  std::unordered_map<std::uint64_t, Node> nodes;
  nodes.reserve(static_cast<std::size_t>(std::min<std::int64_t>(max_nodes, 1 << 16)));
  bool out_of_nodes = false;
  // The node of a lattice point, its sphere checked the first time it is met.
  const auto node = [&](const Eigen::Vector3i& i) -> Node* {
    const auto [it, inserted] = nodes.try_emplace(Key(i));
    if (inserted) {
      if (out.nodes >= max_nodes) {
        out_of_nodes = true;
        return nullptr;
      }
      ++out.nodes;
      const Eigen::Vector3d p = point(i);
      it->second.free = bounds_W.Contains(p) && collision.IsPointFree(p);
    }
    return &it->second;
  };

  using Entry = std::pair<double, std::uint64_t>;  // (cost + weighted distance to the goal, key)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const auto corners = [&](const Eigen::Vector3d& p) {
    std::vector<Eigen::Vector3i> c;
    const Eigen::Vector3i base = cell(p);
    for (int k = 0; k < 8; ++k) c.push_back(base + Eigen::Vector3i(k & 1, (k >> 1) & 1, (k >> 2) & 1));
    return c;
  };
  for (const Eigen::Vector3i& i : corners(start_W)) {
    Node* n = node(i);
    if (!n || !n->free || !collision.IsSegmentFree(start_W, point(i))) continue;
    n->cost = (point(i) - start_W).norm();
    open.emplace(n->cost + kHeuristicWeight * (point(i) - goal_W).norm(), Key(i));
  }
  std::unordered_set<std::uint64_t> goal_corners;
  for (const Eigen::Vector3i& i : corners(goal_W)) goal_corners.insert(Key(i));

  static const Eigen::Vector3i kSteps[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::uint64_t reached = kStart;
  while (!open.empty() && !out_of_nodes) {
    const std::uint64_t key = open.top().second;
    open.pop();
    Node& current = nodes.at(key);
    if (current.closed) continue;
    current.closed = true;
    const Eigen::Vector3i i = Index(key);
    if (goal_corners.count(key) && collision.IsSegmentFree(point(i), goal_W)) {
      reached = key;
      break;
    }
    if ((out.nodes & 255) == 0 && stop.ShouldStop(0)) break;
    const double cost = current.cost;
    for (const Eigen::Vector3i& step : kSteps) {
      Node* n = node(i + step);
      if (!n || !n->free || n->closed || cost + h >= n->cost) continue;
      n->cost = cost + h;
      n->parent = key;
      open.emplace(n->cost + kHeuristicWeight * (point(i + step) - goal_W).norm(), Key(i + step));
    }
  }
  if (reached == kStart) return out;
  std::vector<Eigen::Vector3d> path{goal_W};
  for (std::uint64_t k = reached; k != kStart; k = nodes.at(k).parent) path.push_back(point(Index(k)));
  path.push_back(start_W);
  std::reverse(path.begin(), path.end());
  out.points_W = Straighten(collision, path);
  return out;
}

}  // namespace mavex::rrt_star
