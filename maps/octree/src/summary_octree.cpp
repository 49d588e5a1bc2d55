#include "summary_octree.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mavex::maps {
namespace {

constexpr int kHalfSpan = 1 << (SummaryOctree::kLevels - 1);

inline Eigen::Vector3i ChildCorner(const Eigen::Vector3i& corner, int level, int child) {
  const int half = 1 << (level - 1);
  return corner + half * Eigen::Vector3i(child & 1, (child >> 1) & 1, (child >> 2) & 1);
}

}  // namespace

SummaryOctree::SummaryOctree(const BlockGrid& grid) : grid_(grid), nodes_(1) {}

SummaryOctree::Summary SummaryOctree::BlockSummary(const Block* b) const {
  if (!b) return Summary{};
  return Summary{b->max_log_odds, b->known_count > 0, b->known_count < kBlockVoxels};
}

void SummaryOctree::Recompute(std::int32_t index, int level, const Eigen::Vector3i& corner) {
  Summary s{-std::numeric_limits<float>::infinity(), false, false};
  for (int child = 0; child < 8; ++child) {
    Summary c;
    if (level == 1) {
      c = BlockSummary(
          LeafBlock(nodes_[index], child, ChildCorner(corner, level, child) - Eigen::Vector3i::Constant(kHalfSpan)));
    } else if (nodes_[index].children[child] >= 0) {
      const Node& n = nodes_[nodes_[index].children[child]];
      c = Summary{n.max_log_odds, n.has_known, n.has_unknown};
    }
    s.has_unknown = s.has_unknown || c.has_unknown;
    if (c.has_known) {
      s.has_known = true;
      s.max_log_odds = std::max(s.max_log_odds, c.max_log_odds);
    }
  }
  Node& node = nodes_[index];
  node.has_known = s.has_known;
  node.has_unknown = s.has_unknown;
  node.max_log_odds = s.has_known ? s.max_log_odds : 0.0f;
}

void SummaryOctree::Update(const std::vector<Eigen::Vector3i>& touched_blocks) {
  // Walk down to every touched block (creating nodes), listing each node once per update (its
  // stamp); then recompute the listed summaries level by level from the blocks up.
  std::vector<std::pair<std::int32_t, Eigen::Vector3i>> levels[kLevels + 1];
  ++generation_;
  for (const Eigen::Vector3i& block : touched_blocks) {
    const Eigen::Vector3i u = block + Eigen::Vector3i::Constant(kHalfSpan);     // in [0, 2^kLevels)
    if ((u.array() < 0).any() || (u.array() >= 2 * kHalfSpan).any()) continue;  // beyond the root (> 26 km at 0.1 m)
    std::int32_t index = 0;
    Eigen::Vector3i corner = Eigen::Vector3i::Zero();
    for (int level = kLevels; level >= 1; --level) {
      if (nodes_[index].stamp != generation_) {
        nodes_[index].stamp = generation_;
        levels[level].emplace_back(index, corner);
      }
      const int bit = level - 1;
      const int child = ((u.x() >> bit) & 1) | (((u.y() >> bit) & 1) << 1) | (((u.z() >> bit) & 1) << 2);
      if (level == 1) {
        if (nodes_[index].children[child] < 0) {
          const Block* leaf = grid_.FindBlock(block);
          if (leaf) {
            nodes_[index].children[child] = static_cast<std::int32_t>(leaves_.size());
            leaves_.push_back(leaf);
          }
        }
        break;
      }
      std::int32_t next = nodes_[index].children[child];
      if (next < 0) {
        next = static_cast<std::int32_t>(nodes_.size());
        nodes_.emplace_back();
        nodes_[index].children[child] = next;
      }
      corner = ChildCorner(corner, level, child);
      index = next;
    }
  }
  for (int level = 1; level <= kLevels; ++level) {
    for (const auto& [node, corner] : levels[level]) Recompute(node, level, corner);
  }
}

void SummaryOctree::Visit(std::int32_t index, int level, const Eigen::Vector3i& corner, const Query& q,
                          RegionState& worst) const {
  const Eigen::Vector3d& c = q.centre_W;
  const double r = q.radius_m;
  const double block_m = kBlockEdge * grid_.resolution_m();
  const Eigen::Vector3d lo = (corner - Eigen::Vector3i::Constant(kHalfSpan)).cast<double>() * block_m;
  const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant((1 << level) * block_m);
  const double voxel_m = grid_.resolution_m();
  if (!SphereMayCoverBox(c, r, lo, hi, voxel_m)) return;  // no voxel of the node is covered
  if (index < 0) {                                        // nothing ever observed there
    Worsen(worst, VoxelState::kUnknown);
    return;
  }
  const Node& node = nodes_[index];
  if (!node.has_known) {
    Worsen(worst, VoxelState::kUnknown);
    return;
  }
  if (!node.has_unknown && node.max_log_odds < 0.0f) return;  // all free
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * voxel_m);
  const Eigen::Vector3d far_centre = (c - lo - half).cwiseAbs().cwiseMax((c - hi + half).cwiseAbs());
  if (far_centre.norm() <= r) {  // every voxel centre of the node is in the sphere: its summary answers
    Worsen(worst, node.max_log_odds > 0.0f ? VoxelState::kOccupied : VoxelState::kUnknown);
    return;
  }
  // Children beyond the blocks within reach would fail the box test: integers say it sooner.
  const int span = 1 << (level - 1);
  bool half_ok[3][2];  // per axis: may the lower (0) and the upper (1) half hold blocks within reach?
  for (int axis = 0; axis < 3; ++axis) {
    const int middle = corner[axis] + span;
    half_ok[axis][0] = q.lo[axis] < middle && corner[axis] <= q.hi[axis];
    half_ok[axis][1] = q.lo[axis] < middle + span && middle <= q.hi[axis];
  }
  for (int child = 0; child < 8 && Rank(worst) < Rank(q.enough); ++child) {
    if (!half_ok[0][child & 1] || !half_ok[1][(child >> 1) & 1] || !half_ok[2][(child >> 2) & 1]) continue;
    const Eigen::Vector3i child_corner = ChildCorner(corner, level, child);
    if (level > 1) {
      Visit(node.children[child], level - 1, child_corner, q, worst);
      continue;
    }
    const Eigen::Vector3i block = child_corner - Eigen::Vector3i::Constant(kHalfSpan);
    const Eigen::Vector3d b_lo = block.cast<double>() * block_m;
    if (!SphereMayCoverBox(c, r, b_lo, b_lo + Eigen::Vector3d::Constant(block_m), voxel_m)) continue;
    const Block* b = LeafBlock(node, child, block);
    if (!b) {
      Worsen(worst, VoxelState::kUnknown);
    } else if (!b->AllFree()) {
      Worsen(worst, grid_.BlockSphereState(*b, c, r, q.enough));
    }
  }
}

RegionState SummaryOctree::SphereState(const Eigen::Vector3d& centre_W, double radius_m, VoxelState enough) const {
  // Every node that may hold a covered voxel lies in the blocks within reach of the centre (one
  // voxel more for rounding). The search starts at the nodes of the least level L whose span
  // (2^L blocks) holds that range, at most two a side, each reached by its index bits: the nodes
  // above them would only pass the query down (and a range across a high-level boundary, such as
  // the origin's planes, would start at the root). The answer does not depend on where the
  // search starts: every summary answers as its subtree would.
  const double voxel_m = grid_.resolution_m();
  const double reach = std::max(radius_m, kVoxelHalfDiagonal * voxel_m) + voxel_m;
  const double block_m = kBlockEdge * voxel_m;
  const Eigen::Array3d lo_blocks = ((centre_W.array() - reach) / block_m).floor() + kHalfSpan;
  const Eigen::Array3d hi_blocks = ((centre_W.array() + reach) / block_m).floor() + kHalfSpan;
  RegionState worst = VoxelState::kFree;
  constexpr double kLimit = 2.0 * kHalfSpan;
  const Query q{centre_W, radius_m, enough, lo_blocks.max(-1.0).min(kLimit).cast<int>(),
                hi_blocks.max(-1.0).min(kLimit).cast<int>()};
  if ((lo_blocks < 0.0).any() || (hi_blocks >= kLimit).any()) {  // beyond the root: search it all
    Visit(0, kLevels, Eigen::Vector3i::Zero(), q, worst);
    return worst;
  }
  const int width = (q.hi - q.lo).maxCoeff() + 1;
  int level = 0;
  while ((1 << level) < width) ++level;
  level = std::max(level, 1);  // level-1 nodes are the least that Visit takes
  const Eigen::Vector3i first = q.lo.unaryExpr([level](int v) { return v >> level; });
  const Eigen::Vector3i last = q.hi.unaryExpr([level](int v) { return v >> level; });
  for (int z = first.z(); z <= last.z(); ++z) {
    for (int y = first.y(); y <= last.y(); ++y) {
      for (int x = first.x(); x <= last.x(); ++x) {
        const Eigen::Vector3i corner = Eigen::Vector3i(x, y, z) * (1 << level);
        std::int32_t index = 0;  // down from the root by the corner's index bits
        for (int l = kLevels; l > level && index >= 0; --l) {
          const int bit = l - 1;
          index = nodes_[index].children[((corner.x() >> bit) & 1) | (((corner.y() >> bit) & 1) << 1) |
                                         (((corner.z() >> bit) & 1) << 2)];
        }
        Visit(index, level, corner, q, worst);  // a missing node holds only unknown voxels: Visit says so
        if (Rank(worst) >= Rank(enough)) return worst;
      }
    }
  }
  return worst;
}

}  // namespace mavex::maps
