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

namespace {

// The lattice of sphere centres both searches walk: its points, the cells holding a point, and
// whether a point's sphere is free, checked the first time it is asked (from `verdicts` when
// given: a flood of the same lattice that keeps them), at most `max_nodes`.
class SphereLattice {
 public:
  // Indices as SphereFlood's for `lattice` (body-centred: doubled, the cell centres odd), so a
  // flood of the same lattice can answer for it (`verdicts`).
  SphereLattice(const SphereCollision& collision, const Aabb& bounds_W, std::int64_t max_nodes,
                SphereFlood* verdicts = nullptr, SphereFlood::Lattice lattice = SphereFlood::Lattice::kCubic)
      : collision_(collision),
        verdicts_(verdicts),
        bounds_W_(bounds_W),
        lattice_(lattice),
        h_(SphereLatticeStepM(collision.resolution_m(), collision.radius_m())),
        index_step_(lattice == SphereFlood::Lattice::kBodyCentred ? 0.5 * h_ : h_),
        origin_W_(Eigen::Vector3d::Constant(0.5 * collision.resolution_m())),  // a voxel centre
        max_nodes_(max_nodes) {
    free_.reserve(static_cast<std::size_t>(std::min<std::int64_t>(max_nodes, 1 << 16)));
  }
  Eigen::Vector3d Point(const Eigen::Vector3i& i) const { return origin_W_ + index_step_ * i.cast<double>(); }
  Eigen::Vector3d Point(lattice::LatticeKey k) const { return Point(lattice::KeyIndex(k)); }
  /// The corners of the (cubic) lattice cell holding p: how a point off the lattice joins it.
  std::vector<Eigen::Vector3i> Corners(const Eigen::Vector3d& p) const {
    const Eigen::Vector3i base = ((p - origin_W_) / h_).array().floor().cast<int>();
    std::vector<Eigen::Vector3i> c;
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3i corner = base + Eigen::Vector3i(k & 1, (k >> 1) & 1, (k >> 2) & 1);
      c.push_back(lattice_ == SphereFlood::Lattice::kBodyCentred ? Eigen::Vector3i(2 * corner) : corner);
    }
    return c;
  }
  bool IsFree(const Eigen::Vector3i& i) {
    const auto [it, inserted] = free_.try_emplace(lattice::PackKey(i), false);
    if (inserted) {
      if (nodes_ >= max_nodes_) {
        out_of_nodes_ = true;
        return false;
      }
      ++nodes_;
      const Eigen::Vector3d p = Point(i);
      it->second = bounds_W_.Contains(p) && (verdicts_ ? verdicts_->IsFree(i) : collision_.IsPointFree(p));
    }
    return it->second;
  }
  /// The free neighbours of a point and their distances: 6 at the spacing (body-centred: and 8
  /// diagonal ones at (sqrt(3)/2) of it).
  template <class Emit>
  void Neighbours(lattice::LatticeKey key, const Emit& emit) {
    const Eigen::Vector3i i = lattice::KeyIndex(key);
    for (const Eigen::Vector3i& step : SphereFlood::NeighbourSteps(lattice_)) {
      const bool diagonal = (step.array() != 0).all();
      if (IsFree(i + step)) emit(lattice::PackKey(i + step), diagonal ? kVoxelHalfDiagonal * h_ : h_);
    }
  }
  std::int64_t nodes() const { return nodes_; }
  bool out_of_nodes() const { return out_of_nodes_; }

 private:
  const SphereCollision& collision_;
  SphereFlood* verdicts_;
  Aabb bounds_W_;
  SphereFlood::Lattice lattice_;
  double h_;           // the lattice step
  double index_step_;  // of the indices: h, half of it when body-centred
  Eigen::Vector3d origin_W_;
  std::int64_t max_nodes_;
  std::unordered_map<lattice::LatticeKey, bool> free_;
  std::int64_t nodes_ = 0;
  bool out_of_nodes_ = false;
};

}  // namespace

LatticeOutcome LatticeSearch(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& start_W,
                             const Eigen::Vector3d& goal_W, std::int64_t max_nodes, const StopCondition& stop,
                             SphereFlood* verdicts, SphereFlood::Lattice lattice) {
  using lattice::LatticeKey;
  using lattice::PackKey;
  LatticeOutcome out;
  SphereLattice grid(collision, bounds_W, max_nodes, verdicts, lattice);
  lattice::BestFirstSearch search([&](LatticeKey k) { return kHeuristicWeight * (grid.Point(k) - goal_W).norm(); });
  // The start and goal join the lattice through the corners of the cell holding them.
  for (const Eigen::Vector3i& i : grid.Corners(start_W)) {
    if (!grid.IsFree(i) || !collision.IsSegmentFree(start_W, grid.Point(i))) continue;
    search.AddStart(PackKey(i), (grid.Point(i) - start_W).norm());
  }
  std::unordered_set<LatticeKey> goal_corners;
  for (const Eigen::Vector3i& i : grid.Corners(goal_W)) goal_corners.insert(PackKey(i));
  const auto neighbours = [&](LatticeKey key, const auto& emit) { grid.Neighbours(key, emit); };
  std::optional<LatticeKey> reached;
  while (!grid.out_of_nodes()) {
    const std::optional<lattice::BestFirstSearch::Settled> s = search.Pop();
    if (!s) break;
    if (goal_corners.count(s->key) && collision.IsSegmentFree(grid.Point(s->key), goal_W)) {
      reached = s->key;
      break;
    }
    if ((grid.nodes() & 255) == 0 && stop.ShouldStop(0)) break;
    search.Expand(*s, neighbours);
  }
  out.nodes = grid.nodes();
  if (!reached) return out;
  std::vector<Eigen::Vector3d> path{start_W};
  for (const LatticeKey k : search.PathTo(*reached)) path.push_back(grid.Point(k));
  path.push_back(goal_W);
  out.points_W = lattice::ShortcutPath(
      path, [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return collision.IsSegmentFree(a, b); });
  return out;
}

namespace {

// The lattice points a path from or to `p_W` may join at: the free corners of its cell in free sight.
std::vector<lattice::LatticeKey> EndPoints(SphereLattice& grid, const SphereCollision& collision,
                                           const Eigen::Vector3d& p_W) {
  std::vector<lattice::LatticeKey> ends;
  for (const Eigen::Vector3i& i : grid.Corners(p_W)) {
    if (grid.IsFree(i) && collision.IsSegmentFree(grid.Point(i), p_W)) ends.push_back(lattice::PackKey(i));
  }
  return ends;
}

}  // namespace

bool JoinsLattice(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& p_W) {
  SphereLattice grid(collision, bounds_W, 8);
  return !EndPoints(grid, collision, p_W).empty();
}

void SealedPockets::Keep(std::uint64_t map_revision, const Eigen::Vector3d& start_W) {
  if (revision_ == map_revision && start_W_ == start_W) return;
  revision_ = map_revision;
  start_W_ = start_W;
  sealed_.clear();
}

bool SealedPockets::Holds(const SphereCollision& collision, const Aabb& bounds_W, const Eigen::Vector3d& goal_W) const {
  if (sealed_.empty()) return false;
  SphereLattice grid(collision, bounds_W, 8, nullptr, lattice_);
  const std::vector<lattice::LatticeKey> ends = EndPoints(grid, collision, goal_W);
  return !ends.empty() &&
         std::all_of(ends.begin(), ends.end(), [&](lattice::LatticeKey k) { return sealed_.count(k) > 0; });
}

SealedPockets::Seal SealedPockets::Flood(const SphereCollision& collision, const Aabb& bounds_W,
                                         const Eigen::Vector3d& goal_W, std::int64_t max_nodes, SphereFlood* verdicts) {
  using lattice::LatticeKey;
  SphereLattice grid(collision, bounds_W, max_nodes, verdicts, lattice_);
  std::unordered_set<LatticeKey> start_corners;
  for (const Eigen::Vector3i& i : grid.Corners(start_W_)) start_corners.insert(lattice::PackKey(i));
  std::vector<LatticeKey> open = EndPoints(grid, collision, goal_W);
  std::unordered_set<LatticeKey> pocket(open.begin(), open.end());
  while (!open.empty()) {
    const LatticeKey key = open.back();
    open.pop_back();
    if (start_corners.count(key)) return Seal::kMeetsStart;
    grid.Neighbours(key, [&](LatticeKey next, double) {
      if (pocket.insert(next).second) open.push_back(next);
    });
    if (grid.out_of_nodes()) return Seal::kTooLarge;
  }
  sealed_.insert(pocket.begin(), pocket.end());
  return Seal::kSealed;
}

void ReachableLattice::Keep(std::uint64_t map_revision, const Eigen::Vector3d& start_W) {
  if (revision_ == map_revision && start_W_ == start_W) return;
  revision_ = map_revision;
  start_W_ = start_W;
  flooded_ = false;
}

void ReachableLattice::Flood(const Map& map, const SphereCollision& collision, const Aabb& bounds_W,
                             std::int64_t max_nodes, const StopCondition& stop) {
  SphereLattice grid(collision, bounds_W, 8, nullptr, lattice_);
  std::vector<Eigen::Vector3i> seeds;
  for (const lattice::LatticeKey k : EndPoints(grid, collision, start_W_)) seeds.push_back(lattice::KeyIndex(k));
  Verdicts(map, collision, bounds_W).Flood(seeds, max_nodes, stop);
  flooded_ = true;
}

SphereFlood& ReachableLattice::Verdicts(const Map& map, const SphereCollision& collision, const Aabb& bounds_W) {
  if (!flood_) flood_.emplace(map, bounds_W, collision.radius_m(), collision.unknown(), lattice_);
  return *flood_;
}

bool ReachableLattice::Excludes(const SphereCollision& collision, const Aabb& bounds_W,
                                const Eigen::Vector3d& goal_W) const {
  return flooded_ && LastExcludes(collision, bounds_W, goal_W);
}

bool ReachableLattice::Reaches(const SphereCollision& collision, const Aabb& bounds_W,
                               const Eigen::Vector3d& goal_W) const {
  return flooded_ && EndsReached(collision, bounds_W, goal_W).second > 0;
}

bool ReachableLattice::LastExcludes(const SphereCollision& collision, const Aabb& bounds_W,
                                    const Eigen::Vector3d& goal_W) const {
  if (!flood_ || !flood_->complete()) return false;
  const auto [ends, reached] = EndsReached(collision, bounds_W, goal_W);
  return ends > 0 && reached == 0;
}

std::pair<std::size_t, std::size_t> ReachableLattice::EndsReached(const SphereCollision& collision,
                                                                  const Aabb& bounds_W,
                                                                  const Eigen::Vector3d& goal_W) const {
  SphereLattice grid(collision, bounds_W, 8, nullptr, lattice_);
  const std::vector<lattice::LatticeKey> ends = EndPoints(grid, collision, goal_W);
  const auto reached = std::count_if(ends.begin(), ends.end(),
                                     [&](lattice::LatticeKey k) { return flood_->Reached(lattice::KeyIndex(k)); });
  return {ends.size(), static_cast<std::size_t>(reached)};
}

}  // namespace mavex::rrt_star
