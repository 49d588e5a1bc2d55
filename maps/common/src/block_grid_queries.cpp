// BlockGrid's queries: frontiers (kept during integration), spheres answered block by block,
// raycasts.
#include <algorithm>
#include <cmath>
#include <limits>

#include "block_grid.h"
#include "block_grid_detail.h"
#include "mavex/core/errors.h"
#include "mavex/core/morton.h"

namespace mavex::maps {
using namespace block_grid_detail;

bool BlockGrid::IsFrontier(const Block& block, int local) const {
  if (block.log_odds[local] >= 0) return false;  // not free
  const int x = local % kBlockEdge, y = (local / kBlockEdge) % kBlockEdge, z = local / (kBlockEdge * kBlockEdge);
  const int coords[3] = {x, y, z};
  const int strides[3] = {1, kBlockEdge, kBlockEdge * kBlockEdge};
  for (int axis = 0; axis < 3; ++axis) {
    for (const int d : {-1, 1}) {
      const int c = coords[axis] + d;
      bool unknown;
      if (c >= 0 && c < kBlockEdge) {  // inside the block: no lookup
        unknown = block.log_odds[local + d * strides[axis]] == 0;
      } else {
        Eigen::Vector3i voxel = VoxelOfLocal(block, local);
        voxel[axis] += d;
        unknown = LogOdds(voxel) == 0.0f;
      }
      if (unknown) return true;
    }
  }
  return false;
}

void BlockGrid::RetestFrontiers(Pending& pending) {
  // A voxel's frontier flag depends on its state and its face neighbours': re-test the voxels
  // that changed state and their neighbours, nothing else. Marks go into each block's scratch.
  state_changed_.clear();
  for (const auto& [block, local] : pending.changed) {
    if (state_changed_.empty() || state_changed_.back() != block->index) state_changed_.push_back(block->index);
  }
  std::vector<Block*> marked;
  auto mark = [&](Block* block, int local) {
    if (block->retest.none()) marked.push_back(block);
    block->retest.set(local);
  };
  constexpr int kStrides[3] = {1, kBlockEdge, kBlockEdge * kBlockEdge};
  for (const auto& [block, local] : pending.changed) {
    mark(block, local);
    const int coords[3] = {local % kBlockEdge, (local / kBlockEdge) % kBlockEdge, local / (kBlockEdge * kBlockEdge)};
    for (int axis = 0; axis < 3; ++axis) {
      for (const int d : {-1, 1}) {
        const int c = coords[axis] + d;
        if (c >= 0 && c < kBlockEdge) {  // the neighbour is in the same block
          mark(block, local + d * kStrides[axis]);
          continue;
        }
        Eigen::Vector3i neighbour_block = block->index;
        neighbour_block[axis] += d;
        Block* neighbour = Find(neighbour_block);
        if (!neighbour) continue;  // unallocated: unknown, never a frontier
        mark(neighbour, local - d * (kBlockEdge - 1) * kStrides[axis]);
      }
    }
  }
  for (Block* block : marked) {
    const int before = block->frontier_count;
    for (int local = 0; local < kBlockVoxels; ++local) {
      if (!block->retest[local]) continue;
      const bool now = IsFrontier(*block, local);
      if (block->frontier[local] == now) continue;
      block->frontier[local] = now;
      block->frontier_count += now ? 1 : -1;
    }
    block->retest.reset();
    if (block->frontier_count == before) continue;
    const std::uint64_t key = MortonEncode(block->index);
    if (block->frontier_count > 0) {
      frontier_counts_[key] = block->frontier_count;
    } else {
      frontier_counts_.erase(key);
    }
    frontier_list_dirty_ = true;
  }
}

const std::vector<FrontierBlock>& BlockGrid::FrontierBlocks() const {
  if (!frontier_list_dirty_) return frontier_list_;
  frontier_list_.clear();
  frontier_list_.reserve(frontier_counts_.size());
  const double block_m = kBlockEdge * resolution_m_;
  for (const auto& [key, count] : frontier_counts_) {
    const Eigen::Vector3i b = MortonDecode(key);
    frontier_list_.push_back(FrontierBlock{key, b, (b.cast<double>().array() + 0.5).matrix() * block_m, count});
  }
  frontier_list_dirty_ = false;
  return frontier_list_;
}

std::vector<Eigen::Vector3d> BlockGrid::FrontierVoxels(const FrontierBlock& frontier) const {
  std::vector<Eigen::Vector3d> voxels;
  const Block* block = FindBlock(frontier.block_index);
  if (!block) return voxels;
  for (int i = 0; i < kBlockVoxels; ++i) {
    if (block->frontier[i]) voxels.push_back(VoxelCentre(VoxelOfLocal(*block, i)));
  }
  return voxels;
}

RegionState BlockGrid::SphereState(const Eigen::Vector3d& c, double radius, VoxelState enough) const {
  RegionState worst = VoxelState::kFree;
  const double block_m = kBlockEdge * resolution_m_;
  const Eigen::Vector3i b_lo = ((c.array() - radius) / block_m).floor().cast<int>();
  const Eigen::Vector3i b_hi = ((c.array() + radius) / block_m).floor().cast<int>();
  for (int bz = b_lo.z(); bz <= b_hi.z(); ++bz) {
    for (int by = b_lo.y(); by <= b_hi.y(); ++by) {
      for (int bx = b_lo.x(); bx <= b_hi.x(); ++bx) {
        const Eigen::Vector3i b(bx, by, bz);
        const Eigen::Vector3d lo = b.cast<double>() * block_m;
        if (!SphereMayCoverBox(c, radius, lo, lo + Eigen::Vector3d::Constant(block_m), resolution_m_)) continue;
        const Block* block = FindBlock(b);
        if (!block) {  // never observed: all unknown
          Worsen(worst, VoxelState::kUnknown);
        } else if (!block->AllFree()) {
          Worsen(worst, BlockSphereState(*block, c, radius, enough));
        }
        if (Rank(worst) >= Rank(enough)) return worst;
      }
    }
  }
  return worst;
}

RegionState BlockGrid::BlockSphereState(const Block& block, const Eigen::Vector3d& c, double radius,
                                        VoxelState enough) const {
  // Only a cell that can worsen the answer takes the coverage test: free cells never do, and
  // unknown ones no longer once an unknown voxel is covered. A row's such cells are found at once
  // (RowCellsAtLeast), not one by one. The order of the cells does not change the answer (the
  // worst state up to `enough`).
  RegionState worst = VoxelState::kFree;
  if (Rank(worst) >= Rank(enough)) return worst;
  const Eigen::Vector3i base = kBlockEdge * block.index;
  const Eigen::Vector3i v_lo = ((c.array() - radius) / resolution_m_).floor().cast<int>();
  const Eigen::Vector3i v_hi = ((c.array() + radius) / resolution_m_).floor().cast<int>();
  const Eigen::Vector3i first = v_lo.cwiseMax(base) - base;
  const Eigen::Vector3i last = v_hi.cwiseMin(base + Eigen::Vector3i::Constant(kBlockEdge - 1)) - base;
  if ((first.array() > last.array()).any()) return worst;
  const unsigned in_range = (2u << last.x()) - (1u << first.x());  // bit x: x in [first.x, last.x]
  LogOddsCell least = 0;  // the least cell that can worsen `worst`: 0 (unknown), then 1 (occupied)
  for (int z = first.z(); z <= last.z(); ++z) {
    for (int y = first.y(); y <= last.y(); ++y) {
      const LogOddsCell* row = &block.log_odds[Block::Local(0, y, z)];
      unsigned cells = RowCellsAtLeast(row, least) & in_range;
      while (cells != 0) {
        const int x = __builtin_ctz(cells);
        cells &= cells - 1;
        if (!SphereCoversVoxel(c, radius, VoxelCentre(base + Eigen::Vector3i(x, y, z)), resolution_m_)) continue;
        Worsen(worst, row[x] > 0 ? VoxelState::kOccupied : VoxelState::kUnknown);
        if (Rank(worst) >= Rank(enough)) return worst;
        least = 1;
        cells &= RowCellsAtLeast(row, least);
      }
    }
  }
  return worst;
}

RegionState BlockGrid::SweptSphereState(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                                        VoxelState enough) const {
  return SweptBySpheres(
      a, b, radius, resolution_m_, [&](const Eigen::Vector3d& c, double r) { return SphereState(c, r, enough); },
      enough);
}

RaycastResult BlockGrid::Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                 double max_range) const {
  RaycastResult result;
  Eigen::Vector3i voxel = VoxelOf(origin);
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;
  for (int i = 0; i < 3; ++i) {
    step[i] = direction[i] > 0 ? 1 : (direction[i] < 0 ? -1 : 0);
    const double boundary = (voxel[i] + (step[i] > 0 ? 1 : 0)) * resolution_m_;
    t_max[i] = step[i] ? (boundary - origin[i]) / direction[i] : std::numeric_limits<double>::infinity();
    t_delta[i] = step[i] ? resolution_m_ / std::abs(direction[i]) : std::numeric_limits<double>::infinity();
  }
  double t = 0.0;
  // Voxels along a ray come a block at a time: one look-up per block entered.
  Eigen::Vector3i block_index = BlockOfVoxel(voxel);
  const Block* block = FindBlock(block_index);
  while (t <= max_range) {
    const Eigen::Vector3i b = BlockOfVoxel(voxel);
    if (b != block_index) {
      block_index = b;
      block = FindBlock(b);
    }
    const float log_odds = block ? Decode(block->log_odds[LocalOf(voxel, b)]) : 0.0f;
    if (StateOf(log_odds) == VoxelState::kOccupied) {
      result.status = RaycastResult::Status::kHit;
      result.distance_m = t;
      result.end_W = origin + t * direction;
      return result;
    }
    result.entropy_bits += EntropyOf(log_odds);
    ++result.voxels_crossed;
    int axis = 0;
    if (t_max[1] < t_max[axis]) axis = 1;
    if (t_max[2] < t_max[axis]) axis = 2;
    t = t_max[axis];
    voxel[axis] += step[axis];
    t_max[axis] += t_delta[axis];
  }
  result.distance_m = max_range;
  result.end_W = origin + max_range * direction;
  return result;
}

}  // namespace mavex::maps
