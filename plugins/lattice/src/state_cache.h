#pragma once
// Voxel states of a map region fetched a block at a time (Map::StatesInBox), so that the lattice
// tables' collision and visibility checks are memory look-ups: seed 000's "memory lookup
// operations and integer arithmetic" over a map behind a virtual interface.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "mavex/core/map.h"

namespace mavex::lattice {

/// States of the voxels of a box of the map's grid (voxel v = the cube [v r, (v + 1) r)), each
/// 8^3 block of it fetched from the map on its first look-up. Voxels outside the box answer
/// `outside`. Valid until the map changes: call Reset() before each planning call.
class StateCache {
 public:
  explicit StateCache(const Map& map) : map_(map) {}

  /// Forgets every fetched block and covers the voxels first .. last (inclusive).
  void Reset(const Eigen::Vector3i& first_voxel, const Eigen::Vector3i& last_voxel, VoxelState outside);

  VoxelState At(const Eigen::Vector3i& voxel) {
    const Eigen::Vector3i b = BlockOf(voxel - origin_);
    if ((b.array() < 0).any() || (b.array() >= blocks_.array()).any() || !Inside(voxel)) return outside_;
    const std::size_t slot = (static_cast<std::size_t>(b.z()) * blocks_.y() + b.y()) * blocks_.x() + b.x();
    std::int32_t& index = slots_[slot];
    if (index < 0) index = Fetch(b);
    const Eigen::Vector3i l = voxel - origin_ - b * kEdge;
    return states_[static_cast<std::size_t>(index) * kVolume + (l.z() * kEdge + l.y()) * kEdge + l.x()];
  }
  /// Blocks fetched since the last Reset().
  std::size_t fetched_blocks() const { return fetched_; }

 private:
  static constexpr int kShift = 3, kEdge = 8, kVolume = 512;
  static Eigen::Vector3i BlockOf(const Eigen::Vector3i& v) {
    return {v.x() >> kShift, v.y() >> kShift, v.z() >> kShift};
  }  // floor(v / 8)
  bool Inside(const Eigen::Vector3i& v) const {
    return (v.array() >= first_.array()).all() && (v.array() <= last_.array()).all();
  }
  std::int32_t Fetch(const Eigen::Vector3i& block);

  const Map& map_;
  Eigen::Vector3i first_ = Eigen::Vector3i::Zero(), last_ = -Eigen::Vector3i::Ones();
  Eigen::Vector3i origin_ = Eigen::Vector3i::Zero();  // first voxel of the box's first block (a map block)
  Eigen::Vector3i blocks_ = Eigen::Vector3i::Zero();  // blocks per axis
  VoxelState outside_ = VoxelState::kOccupied;
  std::vector<std::int32_t> slots_;  // per block of the box: index into states_, -1 not fetched
  std::vector<VoxelState> states_;   // fetched blocks, 512 states each, x fastest
  std::size_t fetched_ = 0;
};

}  // namespace mavex::lattice
