#pragma once
// The searches every lattice planner shares: one key for lattice indices (3D points, or 4D states
// whose fourth coordinate is a heading), one best-first search (Dijkstra, or A* with a heuristic)
// over a neighbourhood the caller supplies, stopped early by the caller, and one greedy shortcut
// of the paths they return. Header-only: the neighbourhood is a template, inlined in hot loops.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

namespace mavex::lattice {

/// A lattice index (x, y, z in (-2^19, 2^19), layer in [0, 64)) packed into 63 bits; the order of
/// keys is deterministic, so ties of equal costs break the same way on every run.
using LatticeKey = std::uint64_t;
constexpr int kKeyCoordinateBits = 19;
constexpr std::int64_t kKeyOffset = std::int64_t{1} << (kKeyCoordinateBits - 1);

inline LatticeKey PackKey(const Eigen::Vector3i& i, int layer = 0) {
  const auto field = [](int v) {
    return static_cast<std::uint64_t>(v + kKeyOffset) & ((std::uint64_t{1} << kKeyCoordinateBits) - 1);
  };
  return field(i.x()) | field(i.y()) << kKeyCoordinateBits | field(i.z()) << (2 * kKeyCoordinateBits) |
         static_cast<std::uint64_t>(layer) << (3 * kKeyCoordinateBits);
}
inline Eigen::Vector3i KeyIndex(LatticeKey key) {
  const auto field = [&](int n) {
    return static_cast<int>(
        static_cast<std::int64_t>((key >> (n * kKeyCoordinateBits)) & ((std::uint64_t{1} << kKeyCoordinateBits) - 1)) -
        kKeyOffset);
  };
  return {field(0), field(1), field(2)};
}
inline int KeyLayer(LatticeKey key) { return static_cast<int>(key >> (3 * kKeyCoordinateBits)); }
/// Whether every coordinate fits a key.
inline bool FitsKey(const Eigen::Vector3i& i) { return (i.array().abs() < kKeyOffset - 1).all(); }

/// Best-first search over lattice keys. Pop() settles the node of least cost (plus heuristic:
/// A*; Dijkstra without one), Expand() relaxes its edges through the caller's neighbourhood; the
/// caller decides when to stop (a goal settled, a bound reached, a node budget), before or after
/// expanding. Ties break on the key (z, then y, then x, then the layer), so a search is deterministic.
class BestFirstSearch {
 public:
  using Heuristic = std::function<double(LatticeKey)>;
  explicit BestFirstSearch(Heuristic heuristic = {}) : heuristic_(std::move(heuristic)) {}

  /// Adds a start node at `cost` (several starts make a multi-source search).
  void AddStart(LatticeKey key, double cost) { Relax(key, cost, kNone); }

  struct Settled {
    LatticeKey key;
    double cost;  // of the cheapest path from a start
  };
  /// Settles the open node of least priority (its cost is final); none when the open set is empty.
  std::optional<Settled> Pop() {
    while (!open_.empty()) {
      const LatticeKey key = open_.top().second;
      open_.pop();
      Node& node = nodes_.at(key);
      if (node.closed) continue;
      node.closed = true;
      ++settled_;
      return Settled{key, node.cost};
    }
    return std::nullopt;
  }
  /// Relaxes the edges of a settled node: `neighbours(key, emit)` calls emit(next_key, edge_cost).
  template <class Neighbours>
  void Expand(const Settled& settled, Neighbours&& neighbours) {
    neighbours(settled.key,
               [&](LatticeKey next, double edge_cost) { Relax(next, settled.cost + edge_cost, settled.key); });
  }
  /// Pop() then Expand(): the next node in order, expanded.
  template <class Neighbours>
  std::optional<Settled> Next(Neighbours&& neighbours) {
    const std::optional<Settled> s = Pop();
    if (s) Expand(*s, neighbours);
    return s;
  }

  /// Cost of the cheapest path found so far to `key` (infinity: not reached).
  double Cost(LatticeKey key) const {
    const auto it = nodes_.find(key);
    return it == nodes_.end() ? std::numeric_limits<double>::infinity() : it->second.cost;
  }
  bool IsSettled(LatticeKey key) const {
    const auto it = nodes_.find(key);
    return it != nodes_.end() && it->second.closed;
  }
  /// The keys from a start to `key` (a reached node), the start first.
  std::vector<LatticeKey> PathTo(LatticeKey key) const {
    std::vector<LatticeKey> path;
    for (LatticeKey k = key; k != kNone; k = nodes_.at(k).parent) path.push_back(k);
    return {path.rbegin(), path.rend()};
  }
  std::size_t settled() const { return settled_; }
  std::size_t reached() const { return nodes_.size(); }

 private:
  static constexpr LatticeKey kNone = ~LatticeKey{0};
  struct Node {
    double cost = std::numeric_limits<double>::infinity();
    LatticeKey parent = kNone;
    bool closed = false;
  };
  void Relax(LatticeKey key, double cost, LatticeKey parent) {
    Node& node = nodes_[key];
    if (node.closed || cost >= node.cost) return;
    node.cost = cost;
    node.parent = parent;
    open_.emplace(heuristic_ ? cost + heuristic_(key) : cost, key);
  }

  using Entry = std::pair<double, LatticeKey>;
  Heuristic heuristic_;
  std::unordered_map<LatticeKey, Node> nodes_;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open_;
  std::size_t settled_ = 0;
};

/// Greedy shortcutting: from each kept point, the farthest of the next `lookahead` points (0: all)
/// that `free(a, b)` connects, else the next one. With `keep_first_hop`, the first segment is kept
/// as searched (it leaves the vehicle's own position, which need not pass the check).
template <class Point, class Free>
std::vector<Point> ShortcutPath(const std::vector<Point>& points, Free&& free, std::size_t lookahead = 0,
                                bool keep_first_hop = false) {
  if (points.size() <= 2) return points;
  std::vector<Point> kept{points.front()};
  std::size_t i = 0;
  if (keep_first_hop) kept.push_back(points[i = 1]);
  while (i + 1 < points.size()) {
    std::size_t j = lookahead ? std::min(points.size() - 1, i + lookahead) : points.size() - 1;
    while (j > i + 1 && !free(points[i], points[j])) --j;
    kept.push_back(points[j]);
    i = j;
  }
  return kept;
}

}  // namespace mavex::lattice
