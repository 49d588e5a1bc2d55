#pragma once
// Voxel blocks of 8^3 log-odds voxels keyed by Morton code, with projective integration,
// frontier tracking during integration and per-block summaries. The storage and algorithms that
// the `block` and `octree` backends share; no plugin glue.
#include <Eigen/Geometry>
#include <array>
#include <bitset>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <unordered_map>
#include <vector>

#include "mavex/core/map.h"
#include "mavex/core/types.h"
#include "near_pyramid.h"
#include "occupancy.h"

namespace mavex::maps {

constexpr int kBlockEdge = 8;
constexpr int kBlockVoxels = kBlockEdge * kBlockEdge * kBlockEdge;

/// Log-odds are stored in thousandths as int16 (range +-32.767, step 0.001): half the memory of
/// floats, well below any clamp or update value. 0 still means never observed.
using LogOddsCell = std::int16_t;
constexpr float kLogOddsScale = 1000.0f;
inline float Decode(LogOddsCell cell) { return static_cast<float>(cell) / kLogOddsScale; }
inline LogOddsCell Encode(double log_odds) { return static_cast<LogOddsCell>(std::lround(log_odds * kLogOddsScale)); }

struct Block {
  Eigen::Vector3i index = Eigen::Vector3i::Zero();   // block coordinates
  std::array<LogOddsCell, kBlockVoxels> log_odds{};  // 0: never observed
  std::bitset<kBlockVoxels> frontier;
  std::bitset<kBlockVoxels> retest;  // scratch of RetestFrontiers(): voxels to re-test
  int frontier_count = 0;
  int known_count = 0;        // voxels with log-odds != 0
  float max_log_odds = 0.0f;  // over the known voxels (0 when none)

  static int Local(int x, int y, int z) { return (z * kBlockEdge + y) * kBlockEdge + x; }
  bool AllFree() const { return known_count == kBlockVoxels && max_log_odds < 0.0f; }
};

/// Voxel v (integer coordinates) covers [v, v + 1) * resolution on each axis; block b holds the
/// voxels 8 b .. 8 b + 7. Not thread-safe for writes; const queries may run concurrently.
class BlockGrid {
 public:
  /// `threads` (0: all cores) split each frame's per-pixel pass; the map does not depend on them.
  explicit BlockGrid(const OccupancyConfig& config, int threads = 1);

  /// Projective integration: every voxel of the blocks that meet the frustum (up to the frame's
  /// farthest valid depth + its band, SurfaceBands()) is projected into the image and updated by
  /// the sensor model;
  /// blocks are allocated only where a voxel is updated. Then the frontier flags of the voxels
  /// whose state changed, and of their face neighbours, are re-tested.
  IntegrationStats Integrate(const DepthFrame& frame);

  double resolution_m() const { return resolution_m_; }
  Eigen::Vector3i VoxelOf(const Eigen::Vector3d& p_W) const;
  Eigen::Vector3d VoxelCentre(const Eigen::Vector3i& voxel) const {
    return (voxel.cast<double>().array() + 0.5).matrix() * resolution_m_;
  }
  float LogOdds(const Eigen::Vector3i& voxel) const;  // 0 where nothing is allocated
  VoxelState State(const Eigen::Vector3i& voxel) const { return StateOf(LogOdds(voxel)); }
  const Block* FindBlock(const Eigen::Vector3i& block) const;
  /// Map::StatesInBox: the states of the voxels first .. first + size - 1, x fastest, one block
  /// look-up per block the box meets (unallocated blocks are unknown).
  void StatesInBox(const Eigen::Vector3i& first, const Eigen::Vector3i& size, VoxelState* states) const;
  /// Map::ObservedFacesInBox, the same way.
  void ObservedFacesInBox(const Eigen::Vector3i& first, const Eigen::Vector3i& size, std::uint8_t* masks) const;
  std::int64_t observed_faces() const { return observed_faces_; }

  /// Worst state of the voxels the sphere covers (SphereCoversVoxel): block summaries first, voxels only
  /// in blocks that are neither all free nor unallocated (= all unknown). The search stops once
  /// the worst state reaches `enough` (Forbidden(): a free-space query's answer is known then).
  RegionState SphereState(const Eigen::Vector3d& centre_W, double radius_m,
                          VoxelState enough = VoxelState::kOccupied) const;
  /// Worst state of the voxels of one block the sphere covers, up to `enough`.
  RegionState BlockSphereState(const Block& block, const Eigen::Vector3d& centre_W, double radius_m,
                               VoxelState enough = VoxelState::kOccupied) const;
  /// The segment swept by the sphere, as spheres every quarter voxel along it, up to `enough`.
  RegionState SweptSphereState(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius_m,
                               VoxelState enough = VoxelState::kOccupied) const;
  /// Voxel traversal (Amanatides-Woo) summing entropies until the first occupied voxel.
  RaycastResult Raycast(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W, double max_range_m) const;

  const std::vector<FrontierBlock>& FrontierBlocks() const;
  std::vector<Eigen::Vector3d> FrontierVoxels(const FrontierBlock& block) const;

  /// Blocks whose voxels changed in the last Integrate(), SetLogOdds() or Load() (for indexes
  /// kept over the blocks, such as the octree's up-propagation).
  const std::vector<Eigen::Vector3i>& touched_blocks() const { return touched_; }
  /// Blocks holding a voxel whose state (unknown, free, occupied) the last Integrate(),
  /// MarkFree(), SetLogOdds() or Load() changed, in the order met, a block again where another
  /// came between (Map::ChangedBlocksSince sorts them).
  const std::vector<Eigen::Vector3i>& state_changed_blocks() const { return state_changed_; }
  std::int64_t known_voxels() const { return known_voxels_; }
  std::size_t block_count() const { return blocks_.size(); }
  std::size_t MemoryBytes() const;

  /// PLY of occupied voxel centres (".ply") or an OctoMap binary tree (".bt": free/occupied).
  void Save(const std::filesystem::path& file) const;
  /// Reads a ".bt" file: its leaves become voxels at the clamp values (occupied: max, free: min).
  void Load(const std::filesystem::path& file);

  /// Map::MarkFree: unknown voxels with centres in the sphere get one miss; frontiers re-tested.
  void MarkFree(const Eigen::Vector3d& centre_W, double radius_m);
  /// Sets one voxel (tests and loading); frontiers are re-tested around it.
  void SetLogOdds(const Eigen::Vector3i& voxel, float log_odds);
  template <class F>
  void ForEachBlock(F&& f) const {
    for (const auto& [key, block] : blocks_) f(*block);
  }

 private:
  struct Pending;  // voxels (block, local index) whose state changed in the current update
  Block& GetOrCreate(const Eigen::Vector3i& block);
  Block* Find(const Eigen::Vector3i& block);
  void UpdateVoxel(Block& block, int local, int delta, Pending& pending);
  struct Hit {  // a voxel a frame's measurement ended in
    Eigen::Vector3i block;
    int local;
    std::size_t pixel;
  };
  /// Marks the faces of the hit voxels, occupied now, that the frame observed (Map::ObservedFacesInBox).
  void MarkObservedFaces(const DepthFrame& frame, const std::vector<Hit>& hits);
  void RefreshSummary(Block& block) const;
  void RetestFrontiers(Pending& pending);
  bool IsFrontier(const Block& block, int local) const;

  OccupancyConfig config_;
  int threads_;
  double resolution_m_;
  int min_cell_, max_cell_;                                           // the clamps, encoded
  std::unordered_map<std::uint64_t, std::unique_ptr<Block>> blocks_;  // key: Morton code of the block index
  std::map<std::uint64_t, int> frontier_counts_;                      // sorted frontier-block list
  mutable std::vector<FrontierBlock> frontier_list_;
  mutable bool frontier_list_dirty_ = true;
  std::int64_t known_voxels_ = 0;
  std::vector<Eigen::Vector3i> touched_;
  std::vector<Eigen::Vector3i> state_changed_;
  std::vector<float> band_;  // scratch of Integrate(): the surface band of each pixel
  NearPyramid near_;         // scratch of Integrate() with conservative_free_space
  std::vector<Hit> hits_;    // scratch of Integrate()
  // Observed faces (FaceBit masks) of the blocks with any, by Morton code; apart from the blocks
  // so that the queries over log-odds keep their memory layout.
  std::unordered_map<std::uint64_t, std::array<std::uint8_t, kBlockVoxels>> faces_;
  std::int64_t observed_faces_ = 0;
};

}  // namespace mavex::maps
