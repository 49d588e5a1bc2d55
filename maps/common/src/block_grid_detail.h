#pragma once
// BlockGrid's private helpers, shared by its three source files: voxel / block / local index
// arithmetic and the voxels whose state changed in one update.
#include <Eigen/Core>
#include <utility>
#include <vector>

#include "block_grid.h"

namespace mavex::maps::block_grid_detail {

inline int FloorDiv(int v, int d) { return v >= 0 ? v / d : -((-v + d - 1) / d); }
inline Eigen::Vector3i BlockOfVoxel(const Eigen::Vector3i& v) {
  return {FloorDiv(v.x(), kBlockEdge), FloorDiv(v.y(), kBlockEdge), FloorDiv(v.z(), kBlockEdge)};
}
inline int LocalOf(const Eigen::Vector3i& v, const Eigen::Vector3i& block) {
  const Eigen::Vector3i l = v - kBlockEdge * block;
  return Block::Local(l.x(), l.y(), l.z());
}
inline Eigen::Vector3i VoxelOfLocal(const Block& block, int local) {
  return kBlockEdge * block.index +
         Eigen::Vector3i(local % kBlockEdge, (local / kBlockEdge) % kBlockEdge, local / (kBlockEdge * kBlockEdge));
}

}  // namespace mavex::maps::block_grid_detail

namespace mavex::maps {

struct BlockGrid::Pending {
  std::vector<std::pair<Block*, int>> changed;  // voxels whose state (unknown/free/occupied) changed
};

}  // namespace mavex::maps
