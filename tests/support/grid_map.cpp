#include "grid_map.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "mavex/core/errors.h"
#include "mavex/core/morton.h"

namespace mavex::testing {
namespace {

int Rank(RegionState s) { return s == VoxelState::kOccupied ? 2 : s == VoxelState::kUnknown ? 1 : 0; }

MapSpecs Specs(double resolution_m) {
  MapSpecs specs;
  specs.resolution_m = resolution_m;
  specs.block_size_voxels = 8;
  specs.observed_faces = true;
  return specs;
}

}  // namespace

GridMap::GridMap(const Aabb& bounds_W, double resolution_m) : Map(Specs(resolution_m)), origin_W_(bounds_W.min_W) {
  size_ = ((bounds_W.max_W - bounds_W.min_W) / resolution_m).array().ceil().cast<int>().max(1);
  states_.assign(static_cast<std::size_t>(size_.prod()), VoxelState::kUnknown);
  faces_.assign(states_.size(), 0);
}

void GridMap::MarkFaceObserved(const Eigen::Vector3d& p_W, int face) {
  const Eigen::Vector3i i = IndexOf(p_W);
  if (!Inside(i) || face < 0 || face >= kFaceBits)
    throw UsageError("GridMap::MarkFaceObserved: outside the grid or no face");
  faces_[(static_cast<std::size_t>(i.z()) * size_.y() + i.y()) * size_.x() + i.x()] |=
      static_cast<std::uint8_t>(1u << face);
}

void GridMap::DoObservedFacesInBox(const Eigen::Vector3i& first, const Eigen::Vector3i& size,
                                   std::uint8_t* masks) const {
  const double r = specs().resolution_m;
  for (int z = 0; z < size.z(); ++z) {
    for (int y = 0; y < size.y(); ++y) {
      for (int x = 0; x < size.x(); ++x) {
        const Eigen::Vector3i i =
            IndexOf(((first + Eigen::Vector3i(x, y, z)).cast<double>().array() + 0.5).matrix() * r);
        *masks++ = Inside(i) ? faces_[(static_cast<std::size_t>(i.z()) * size_.y() + i.y()) * size_.x() + i.x()] : 0;
      }
    }
  }
}

std::int64_t GridMap::DoObservedFaceCount() const {
  std::int64_t n = 0;
  for (const std::uint8_t m : faces_) n += __builtin_popcount(m);
  return n;
}

Eigen::Vector3i GridMap::IndexOf(const Eigen::Vector3d& p_W) const {
  return ((p_W - origin_W_) / specs().resolution_m).array().floor().cast<int>();
}

Eigen::Vector3d GridMap::VoxelCentre(const Eigen::Vector3i& index) const {
  return origin_W_ + (index.cast<double>().array() + 0.5).matrix() * specs().resolution_m;
}

bool GridMap::Inside(const Eigen::Vector3i& i) const {
  return (i.array() >= 0).all() && (i.array() < size_.array()).all();
}

VoxelState GridMap::At(const Eigen::Vector3i& i) const {
  if (!Inside(i)) return VoxelState::kUnknown;
  return states_[(static_cast<std::size_t>(i.z()) * size_.y() + i.y()) * size_.x() + i.x()];
}

void GridMap::Fill(const Aabb& box_W, VoxelState state) {
  Changed();
  const double r = specs().resolution_m;
  const int n = specs().block_size_voxels;
  std::vector<Eigen::Vector3i> blocks;  // of the voxels changed, on the map's grid ([k r, (k + 1) r))
  for (int z = 0; z < size_.z(); ++z) {
    for (int y = 0; y < size_.y(); ++y) {
      for (int x = 0; x < size_.x(); ++x) {
        const Eigen::Vector3d centre = VoxelCentre({x, y, z});
        VoxelState& s = states_[(static_cast<std::size_t>(z) * size_.y() + y) * size_.x() + x];
        if (!box_W.Contains(centre) || s == state) continue;
        s = state;
        blocks.push_back((centre / (n * r)).array().floor().cast<int>());
      }
    }
  }
  // Told only where the grid's voxels are the map grid's (its origin a multiple of r).
  const Eigen::Vector3d cells = origin_W_ / r;
  if ((cells - cells.array().round().matrix()).cwiseAbs().maxCoeff() < 1e-9) StatesChangedOnlyIn(blocks);
  frontier_blocks_.clear();
  frontiers_valid_ = false;
}

void GridMap::DoMarkFree(const Eigen::Vector3d& centre_W, double radius_m) {
  for (int z = 0; z < size_.z(); ++z) {
    for (int y = 0; y < size_.y(); ++y) {
      for (int x = 0; x < size_.x(); ++x) {
        VoxelState& state = states_[(static_cast<std::size_t>(z) * size_.y() + y) * size_.x() + x];
        if (state == VoxelState::kUnknown && (VoxelCentre({x, y, z}) - centre_W).norm() <= radius_m)
          state = VoxelState::kFree;
      }
    }
  }
  frontier_blocks_.clear();
  frontiers_valid_ = false;
}

IntegrationStats GridMap::DoIntegrate(const DepthFrame&) {
  throw UsageError("testing::GridMap has no sensor model: set its voxels with Fill()");
}

double GridMap::DoOccupancyProbability(const Eigen::Vector3d& p_W) const {
  switch (At(IndexOf(p_W))) {
    case VoxelState::kFree:
      return 0.1;
    case VoxelState::kOccupied:
      return 0.9;
    case VoxelState::kUnknown:
      break;
  }
  return 0.5;
}

void GridMap::Accumulate(const Eigen::Vector3d& p_W, double radius_m, RegionState& worst) const {
  const double r = specs().resolution_m;
  const Eigen::Vector3i lo = IndexOf(p_W - Eigen::Vector3d::Constant(radius_m));
  const Eigen::Vector3i hi = IndexOf(p_W + Eigen::Vector3d::Constant(radius_m));
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        if (!SphereCoversVoxel(p_W, radius_m, VoxelCentre({x, y, z}), r)) continue;
        const RegionState s = At({x, y, z});
        if (Rank(s) > Rank(worst)) worst = s;
      }
    }
  }
}

RegionState GridMap::DoSphereState(const Eigen::Vector3d& centre_W, double radius_m) const {
  RegionState worst = VoxelState::kFree;
  Accumulate(centre_W, radius_m, worst);
  return worst;
}

RegionState GridMap::DoSweptSphereState(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius_m) const {
  // Spheres every quarter voxel along the segment: brute force, slightly optimistic between samples.
  const double step = 0.25 * specs().resolution_m;
  const int samples = std::max(1, static_cast<int>(std::ceil((b_W - a_W).norm() / step)));
  RegionState worst = VoxelState::kFree;
  for (int i = 0; i <= samples && worst != VoxelState::kOccupied; ++i) {
    Accumulate(a_W + (b_W - a_W) * (static_cast<double>(i) / samples), radius_m, worst);
  }
  return worst;
}

RaycastResult GridMap::DoRaycast(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                                 double max_range_m) const {
  RaycastResult result;
  const double step = 0.125 * specs().resolution_m;
  Eigen::Vector3i last(INT32_MIN, INT32_MIN, INT32_MIN);
  for (double t = 0.0; t <= max_range_m; t += step) {
    const Eigen::Vector3d p = origin_W + t * direction_W;
    const Eigen::Vector3i index = IndexOf(p);
    if (index == last) continue;
    last = index;
    if (At(index) == VoxelState::kOccupied) {
      result.status = RaycastResult::Status::kHit;
      result.distance_m = t;
      result.end_W = p;
      return result;
    }
    result.entropy_bits += EntropyBits(p);
    ++result.voxels_crossed;
  }
  result.distance_m = max_range_m;
  result.end_W = origin_W + max_range_m * direction_W;
  return result;
}

bool GridMap::IsFrontier(const Eigen::Vector3i& i) const {
  if (At(i) != VoxelState::kFree) return false;
  static const Eigen::Vector3i kFaces[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& d : kFaces) {
    if (At(i + d) == VoxelState::kUnknown) return true;
  }
  return false;
}

const std::vector<FrontierBlock>& GridMap::DoFrontierBlocks() const {
  // Recomputed map-wide after every Fill(): this is the brute-force reference, not a backend.
  if (frontiers_valid_) return frontier_blocks_;
  frontiers_valid_ = true;
  const int b = specs().block_size_voxels;
  std::map<std::uint64_t, FrontierBlock> blocks;
  for (int z = 0; z < size_.z(); ++z) {
    for (int y = 0; y < size_.y(); ++y) {
      for (int x = 0; x < size_.x(); ++x) {
        if (!IsFrontier({x, y, z})) continue;
        const Eigen::Vector3i block_index = Eigen::Vector3i(x, y, z) / b;  // indices are >= 0
        FrontierBlock& block = blocks[MortonEncode(block_index)];
        block.morton = MortonEncode(block_index);
        block.block_index = block_index;
        block.centre_W = origin_W_ + ((block_index.cast<double>().array() + 0.5) * b * specs().resolution_m).matrix();
        ++block.frontier_voxels;
      }
    }
  }
  for (const auto& [code, block] : blocks) frontier_blocks_.push_back(block);
  return frontier_blocks_;
}

std::vector<Eigen::Vector3d> GridMap::DoFrontierVoxels(const FrontierBlock& block) const {
  std::vector<Eigen::Vector3d> voxels;
  const int b = specs().block_size_voxels;
  for (int z = 0; z < b; ++z) {
    for (int y = 0; y < b; ++y) {
      for (int x = 0; x < b; ++x) {
        const Eigen::Vector3i index = block.block_index * b + Eigen::Vector3i(x, y, z);
        if (IsFrontier(index)) voxels.push_back(VoxelCentre(index));
      }
    }
  }
  return voxels;
}

double GridMap::DoKnownVolumeM3() const {
  const auto known =
      std::count_if(states_.begin(), states_.end(), [](VoxelState s) { return s != VoxelState::kUnknown; });
  return static_cast<double>(known) * std::pow(specs().resolution_m, 3);
}

std::size_t GridMap::DoMemoryBytes() const { return states_.capacity() * sizeof(VoxelState); }

void GridMap::DoSave(const std::filesystem::path& file) const {
  if (file.extension() != ".ply") throw UsageError("testing::GridMap writes .ply only, not '" + file.string() + "'");
  std::vector<Eigen::Vector3d> occupied;
  for (int z = 0; z < size_.z(); ++z) {
    for (int y = 0; y < size_.y(); ++y) {
      for (int x = 0; x < size_.x(); ++x) {
        if (At({x, y, z}) == VoxelState::kOccupied) occupied.push_back(VoxelCentre({x, y, z}));
      }
    }
  }
  std::ofstream out(file);
  out << "ply\nformat ascii 1.0\nelement vertex " << occupied.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (const auto& p : occupied) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  if (!out) throw RuntimeError("cannot write " + file.string());
}

}  // namespace mavex::testing
