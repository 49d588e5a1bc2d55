#include "block_grid.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "block_grid_detail.h"
#include "mavex/core/errors.h"
#include "mavex/core/morton.h"
#include "mavex/core/parallel.h"
#include "octomap_file.h"

namespace mavex::maps {
using namespace block_grid_detail;

BlockGrid::BlockGrid(const OccupancyConfig& config, int threads)
    : config_(config),
      threads_(ThreadsFor(threads)),
      resolution_m_(config.resolution_m),
      min_cell_(Encode(config.log_odds_min)),
      max_cell_(Encode(config.log_odds_max)) {}

Eigen::Vector3i BlockGrid::VoxelOf(const Eigen::Vector3d& p_W) const {
  return (p_W / resolution_m_).array().floor().cast<int>();
}

const Block* BlockGrid::FindBlock(const Eigen::Vector3i& block) const {
  const auto it = blocks_.find(MortonEncode(block));
  return it == blocks_.end() ? nullptr : it->second.get();
}

void BlockGrid::StatesInBox(const Eigen::Vector3i& first, const Eigen::Vector3i& size, VoxelState* states) const {
  const Eigen::Vector3i last = first + size - Eigen::Vector3i::Ones();
  const Eigen::Vector3i b0 = BlockOfVoxel(first), b1 = BlockOfVoxel(last);
  const auto out = [&](int x, int y, int z) -> VoxelState& {
    return states[(static_cast<std::size_t>(z - first.z()) * size.y() + (y - first.y())) * size.x() + (x - first.x())];
  };
  for (int bz = b0.z(); bz <= b1.z(); ++bz) {
    for (int by = b0.y(); by <= b1.y(); ++by) {
      for (int bx = b0.x(); bx <= b1.x(); ++bx) {
        const Eigen::Vector3i b(bx, by, bz);
        const Block* block = FindBlock(b);
        const Eigen::Vector3i lo = (b * kBlockEdge).cwiseMax(first),
                              hi = (b * kBlockEdge + Eigen::Vector3i::Constant(kBlockEdge - 1)).cwiseMin(last);
        for (int z = lo.z(); z <= hi.z(); ++z) {
          for (int y = lo.y(); y <= hi.y(); ++y) {
            VoxelState* row = &out(lo.x(), y, z);
            if (!block) {
              std::fill(row, row + (hi.x() - lo.x() + 1), VoxelState::kUnknown);
              continue;
            }
            const LogOddsCell* cells =
                &block->log_odds[Block::Local(lo.x() - bx * kBlockEdge, y - by * kBlockEdge, z - bz * kBlockEdge)];
            // Branch-free, so that it vectorises: kUnknown 0, kFree 1, kOccupied 2.
            static_assert(static_cast<int>(VoxelState::kUnknown) == 0 && static_cast<int>(VoxelState::kFree) == 1 &&
                          static_cast<int>(VoxelState::kOccupied) == 2);
            for (int x = 0; x <= hi.x() - lo.x(); ++x)
              row[x] = static_cast<VoxelState>(2 * (cells[x] > 0) + (cells[x] < 0));
          }
        }
      }
    }
  }
}

Block* BlockGrid::Find(const Eigen::Vector3i& block) { return const_cast<Block*>(FindBlock(block)); }

Block& BlockGrid::GetOrCreate(const Eigen::Vector3i& block) {
  auto& slot = blocks_[MortonEncode(block)];
  if (!slot) {
    slot = std::make_unique<Block>();
    slot->index = block;
  }
  return *slot;
}

float BlockGrid::LogOdds(const Eigen::Vector3i& voxel) const {
  const Eigen::Vector3i b = BlockOfVoxel(voxel);
  const Block* block = FindBlock(b);
  return block ? Decode(block->log_odds[LocalOf(voxel, b)]) : 0.0f;
}

void BlockGrid::UpdateVoxel(Block& block, int local, int delta, Pending& pending) {
  LogOddsCell& cell = block.log_odds[local];
  const LogOddsCell old = cell;
  int value = std::clamp(old + delta, min_cell_, max_cell_);
  if (value == 0) value = delta > 0 ? 1 : -1;  // observed voxels never return to unknown
  cell = static_cast<LogOddsCell>(value);
  if (old == 0) ++known_voxels_;
  if ((old > 0) != (value > 0) || (old < 0) != (value < 0)) pending.changed.emplace_back(&block, local);
}

void BlockGrid::RefreshSummary(Block& block) const {
  int max_value = std::numeric_limits<int>::min();
  int known = 0;
  for (const LogOddsCell cell : block.log_odds) {
    if (cell == 0) continue;
    ++known;
    max_value = std::max<int>(max_value, cell);
  }
  block.known_count = known;
  block.max_log_odds = known ? Decode(static_cast<LogOddsCell>(max_value)) : 0.0f;
}

std::size_t BlockGrid::MemoryBytes() const {
  return blocks_.size() * (sizeof(Block) + sizeof(std::unique_ptr<Block>) + sizeof(std::uint64_t) + 2 * sizeof(void*)) +
         blocks_.bucket_count() * sizeof(void*) + frontier_counts_.size() * 48 +
         faces_.size() * (kBlockVoxels + sizeof(std::uint64_t) + 2 * sizeof(void*)) +
         faces_.bucket_count() * sizeof(void*);
}

void BlockGrid::SetLogOdds(const Eigen::Vector3i& voxel, float log_odds) {
  const Eigen::Vector3i b = BlockOfVoxel(voxel);
  Block& block = GetOrCreate(b);
  const int local = LocalOf(voxel, b);
  Pending pending;
  const LogOddsCell old = block.log_odds[local], value = Encode(log_odds);
  known_voxels_ += (value != 0) - (old != 0);
  block.log_odds[local] = value;
  if (StateOf(Decode(old)) != StateOf(Decode(value))) pending.changed.emplace_back(&block, local);
  RefreshSummary(block);
  touched_.assign(1, b);
  RetestFrontiers(pending);
}

void BlockGrid::MarkFree(const Eigen::Vector3d& centre_W, double radius_m) {
  const Eigen::Vector3i lo = VoxelOf(centre_W - Eigen::Vector3d::Constant(radius_m));
  const Eigen::Vector3i hi = VoxelOf(centre_W + Eigen::Vector3d::Constant(radius_m));
  const int miss = Encode(config_.log_odds_miss);
  Pending pending;
  touched_.clear();
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3i voxel(x, y, z);
        if ((VoxelCentre(voxel) - centre_W).norm() > radius_m) continue;
        const Eigen::Vector3i b = BlockOfVoxel(voxel);
        Block& block = GetOrCreate(b);
        const int local = LocalOf(voxel, b);
        if (block.log_odds[local] != 0) continue;
        UpdateVoxel(block, local, miss, pending);
        if (touched_.empty() || touched_.back() != b) touched_.push_back(b);
      }
    }
  }
  std::sort(touched_.begin(), touched_.end(), BlockIndexLess);
  touched_.erase(std::unique(touched_.begin(), touched_.end()), touched_.end());
  for (const Eigen::Vector3i& b : touched_) RefreshSummary(*Find(b));
  RetestFrontiers(pending);
}

void BlockGrid::Save(const std::filesystem::path& file) const {
  const std::string extension = file.extension().string();
  if (extension == ".ply") {
    std::vector<Eigen::Vector3d> occupied;
    ForEachBlock([&](const Block& block) {
      for (int i = 0; i < kBlockVoxels; ++i) {
        if (block.log_odds[i] > 0) occupied.push_back(VoxelCentre(VoxelOfLocal(block, i)));
      }
    });
    std::ofstream out(file);
    out << "ply\nformat ascii 1.0\nelement vertex " << occupied.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    for (const Eigen::Vector3d& p : occupied) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    if (!out.flush()) throw RuntimeError("cannot write " + file.string());
  } else if (extension == ".bt") {
    octomap::OcTree tree(resolution_m_);
    ForEachBlock([&](const Block& block) {
      for (int i = 0; i < kBlockVoxels; ++i) {
        if (block.log_odds[i] == 0) continue;
        const Eigen::Vector3d c = VoxelCentre(VoxelOfLocal(block, i));
        tree.setNodeValue(octomap::point3d(c.x(), c.y(), c.z()), Decode(block.log_odds[i]));
      }
    });
    tree.updateInnerOccupancy();
    WriteBinaryTree(tree, file);
  } else {
    throw UsageError("map: cannot write '" + file.string() + "': the formats are .bt (OctoMap) and .ply");
  }
}

void BlockGrid::Load(const std::filesystem::path& file) {
  if (file.extension() != ".bt")
    throw UsageError("map: cannot read '" + file.string() + "': only .bt (OctoMap binary)");
  octomap::OcTree tree(resolution_m_);
  ReadBinaryTree(tree, file, resolution_m_);
  blocks_.clear();
  faces_.clear();  // a loaded map has no observed faces
  observed_faces_ = 0;
  frontier_counts_.clear();
  frontier_list_dirty_ = true;
  known_voxels_ = 0;
  Pending pending;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const LogOddsCell value = Encode(tree.isNodeOccupied(*it) ? config_.log_odds_max : config_.log_odds_min);
    const int n = static_cast<int>(std::lround(it.getSize() / resolution_m_));
    const octomap::point3d c = it.getCoordinate();
    const Eigen::Vector3i first = VoxelOf(Eigen::Vector3d(c.x(), c.y(), c.z()) -
                                          Eigen::Vector3d::Constant(0.5 * it.getSize() - 0.5 * resolution_m_));
    for (int z = 0; z < n; ++z) {
      for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
          const Eigen::Vector3i voxel = first + Eigen::Vector3i(x, y, z);
          const Eigen::Vector3i b = BlockOfVoxel(voxel);
          Block& block = GetOrCreate(b);
          const int local = LocalOf(voxel, b);
          LogOddsCell& slot = block.log_odds[local];
          if (slot == 0) ++known_voxels_;
          slot = value;
          pending.changed.emplace_back(&block, local);
        }
      }
    }
  }
  touched_.clear();
  for (auto& [key, block] : blocks_) {
    RefreshSummary(*block);
    touched_.push_back(block->index);
  }
  RetestFrontiers(pending);
}

}  // namespace mavex::maps
