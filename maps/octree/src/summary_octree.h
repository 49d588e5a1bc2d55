#pragma once
// An octree over the 8^3 blocks of a BlockGrid (supereight-style: the blocks are its leaves).
// Every inner node keeps the maximum log-odds of the known voxels below it — seed 001's
// max-occupancy up-propagation — and whether anything below is unknown, so a free-space query
// for a sphere stops at the coarsest node that answers it.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "block_grid.h"

namespace mavex::maps {

class SummaryOctree {
 public:
  static constexpr int kLevels = 16;  // the root spans 2^16 blocks per axis, centred on the origin

  explicit SummaryOctree(const BlockGrid& grid);

  /// Forgets every node (after the grid was reloaded).
  void Clear() {
    nodes_.assign(1, Node{});
    leaves_.clear();
  }
  /// Up-propagation after the blocks changed: their ancestors' summaries are recomputed.
  void Update(const std::vector<Eigen::Vector3i>& touched_blocks);
  /// Worst state of the voxels the sphere covers, searched up to `enough` (as
  /// BlockGrid::SphereState), from the smallest node that holds the sphere.
  RegionState SphereState(const Eigen::Vector3d& centre_W, double radius_m,
                          VoxelState enough = VoxelState::kOccupied) const;

  std::size_t node_count() const { return nodes_.size(); }
  std::size_t MemoryBytes() const {
    return nodes_.capacity() * sizeof(Node) + leaves_.capacity() * sizeof(const Block*);
  }

 private:
  struct Node {
    // Inner children; a level-1 node's are its blocks, as indices into leaves_.
    std::int32_t children[8] = {-1, -1, -1, -1, -1, -1, -1, -1};
    float max_log_odds = 0.0f;  // over the known voxels below (0 when none)
    bool has_known = false;
    bool has_unknown = true;
    std::uint32_t stamp = 0;  // the Update() that last listed this node for recomputation
  };
  struct Summary {
    float max_log_odds = 0.0f;
    bool has_known = false;
    bool has_unknown = true;
  };
  Summary BlockSummary(const Block* block) const;
  /// Child `child` of a level-1 node: its block (kept since the Update that listed it; the grid
  /// never moves a block), else the grid's look-up.
  const Block* LeafBlock(const Node& node, int child, const Eigen::Vector3i& block) const {
    return node.children[child] >= 0 ? leaves_[node.children[child]] : grid_.FindBlock(block);
  }
  void Recompute(std::int32_t node, int level, const Eigen::Vector3i& corner);
  struct Query {
    Eigen::Vector3d centre_W;
    double radius_m;
    VoxelState enough;
    Eigen::Vector3i lo, hi;  // the blocks within reach (in node corner coordinates), inclusive
  };
  void Visit(std::int32_t node, int level, const Eigen::Vector3i& corner, const Query& q, RegionState& worst) const;

  const BlockGrid& grid_;
  std::vector<Node> nodes_;           // [0] is the root
  std::vector<const Block*> leaves_;  // the blocks below level-1 nodes, without hash look-ups
  std::uint32_t generation_ = 0;
};

}  // namespace mavex::maps
