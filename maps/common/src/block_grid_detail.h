#pragma once
// BlockGrid's private helpers, shared by its three source files: voxel / block / local index
// arithmetic and the voxels whose state changed in one update.
#include <Eigen/Core>
#include <utility>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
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

/// Bit x set where the row's cell x (of kBlockEdge = 8) holds at least `least`: one SSE2 compare
/// of the 8 int16 cells (a loop where SSE2 is missing).
inline unsigned RowCellsAtLeast(const LogOddsCell* row, LogOddsCell least) {
  static_assert(kBlockEdge == 8 && sizeof(LogOddsCell) == 2, "a row is 8 int16 cells: 16 bytes");
#if defined(__SSE2__)
  const __m128i cells = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row));
  const __m128i at_least = _mm_cmpgt_epi16(cells, _mm_set1_epi16(static_cast<short>(least - 1)));
  return static_cast<unsigned>(_mm_movemask_epi8(_mm_packs_epi16(at_least, _mm_setzero_si128()))) & 0xffu;
#else
  unsigned bits = 0;
  for (int x = 0; x < kBlockEdge; ++x) bits |= static_cast<unsigned>(row[x] >= least) << x;
  return bits;
#endif
}

}  // namespace mavex::maps::block_grid_detail

namespace mavex::maps {

struct BlockGrid::Pending {
  std::vector<std::pair<Block*, int>> changed;  // voxels whose state (unknown/free/occupied) changed
};

}  // namespace mavex::maps
