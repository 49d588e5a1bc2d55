#include "state_cache.h"

#include <algorithm>

namespace mavex::lattice {

void StateCache::Reset(const Eigen::Vector3i& first_voxel, const Eigen::Vector3i& last_voxel, VoxelState outside) {
  first_ = first_voxel;
  last_ = last_voxel;
  outside_ = outside;
  // Blocks aligned with the map's 8^3 blocks: one block look-up in the map per fetch.
  const Eigen::Vector3i b0 = BlockOf(first_voxel), b1 = BlockOf(last_voxel.cwiseMax(first_voxel));
  origin_ = b0 * kEdge;
  blocks_ = b1 - b0 + Eigen::Vector3i::Ones();
  slots_.assign(static_cast<std::size_t>(blocks_.prod()), -1);
  fetched_ = 0;
}

std::int32_t StateCache::Fetch(const Eigen::Vector3i& block) {
  const std::size_t index = fetched_++;
  if (states_.size() < fetched_ * kVolume) states_.resize(fetched_ * kVolume);
  map_.StatesInBox(origin_ + block * kEdge, Eigen::Vector3i::Constant(kEdge), &states_[index * kVolume]);
  return static_cast<std::int32_t>(index);
}

}  // namespace mavex::lattice
