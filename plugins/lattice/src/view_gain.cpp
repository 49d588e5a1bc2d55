// The information gain of seed 000 Alg. 1 from the precomputed view tables, and its brute-force
// reference.
#include <algorithm>
#include <cmath>

#include "grid_search.h"
#include "mavex/core/errors.h"
#include "state_lattice.h"
#include "view_tables.h"
#include "view_tables_detail.h"

namespace mavex::lattice {
using namespace view_tables_detail;

namespace {

// The block of a voxel (8^3, as the maps' blocks; packed by PackKey) and the voxel's bit in it.
int BitInBlock(const Eigen::Vector3i& voxel) { return (voxel.z() & 7) << 6 | (voxel.y() & 7) << 3 | (voxel.x() & 7); }
Eigen::Vector3i BlockOf(const Eigen::Vector3i& voxel) {
  return Eigen::Vector3i(voxel.x() >> 3, voxel.y() >> 3, voxel.z() >> 3);
}

}  // namespace

void VoxelSet::Insert(const Eigen::Vector3i& voxel) {
  std::array<std::uint64_t, 8>& bits = blocks_.try_emplace(PackKey(BlockOf(voxel))).first->second;
  const int b = BitInBlock(voxel);
  const std::uint64_t mask = std::uint64_t{1} << (b & 63);
  if ((bits[b >> 6] & mask) == 0) ++size_;
  bits[b >> 6] |= mask;
}

bool VoxelSet::Contains(const Eigen::Vector3i& voxel) const {
  const auto it = blocks_.find(PackKey(BlockOf(voxel)));
  const int b = BitInBlock(voxel);
  return it != blocks_.end() && (it->second[b >> 6] >> (b & 63) & 1) != 0;
}

void VoxelSet::ClearIn(const Eigen::Vector3i& first, const Eigen::Vector3i& size, VoxelState* states) const {
  if (blocks_.empty()) return;
  const Eigen::Vector3i last = first + size - Eigen::Vector3i::Ones();
  const Eigen::Vector3i b0 = BlockOf(first), b1 = BlockOf(last);
  for (int bz = b0.z(); bz <= b1.z(); ++bz) {
    for (int by = b0.y(); by <= b1.y(); ++by) {
      for (int bx = b0.x(); bx <= b1.x(); ++bx) {
        const auto it = blocks_.find(PackKey(Eigen::Vector3i(bx, by, bz)));
        if (it == blocks_.end()) continue;
        const Eigen::Vector3i lo = first.cwiseMax(Eigen::Vector3i(bx, by, bz) * 8),
                              hi = last.cwiseMin(Eigen::Vector3i(bx, by, bz) * 8 + Eigen::Vector3i::Constant(7));
        for (int z = lo.z(); z <= hi.z(); ++z) {
          for (int y = lo.y(); y <= hi.y(); ++y) {
            for (int x = lo.x(); x <= hi.x(); ++x) {
              const int b = BitInBlock(Eigen::Vector3i(x, y, z));
              if ((it->second[b >> 6] >> (b & 63) & 1) == 0) continue;
              VoxelState& v = states[(static_cast<std::size_t>(z - first.z()) * size.y() + (y - first.y())) * size.x() +
                                     (x - first.x())];
              if (v == VoxelState::kUnknown) v = VoxelState::kFree;
            }
          }
        }
      }
    }
  }
}

Eigen::Vector3i ViewVoxel(const ViewSetup& setup, const Eigen::Vector3d& p_W) {
  return (p_W / setup.resolution_m - setup.sub_voxel).array().round().cast<int>();
}

int UnobservedVoxels::Learn(const ViewTables& tables, const Map& map, const Pose& view_W,
                            const Eigen::Vector3i& count_lo, const Eigen::Vector3i& count_hi,
                            std::vector<VoxelState>& scratch) {
  const ViewSetup& s = tables.setup();
  const Eigen::Vector3i voxel = ViewVoxel(s, view_W.position_W);
  const int h = NearestHeading(view_W.yaw_rad);
  if (((voxel.cast<double>() + s.sub_voxel) * s.resolution_m - view_W.position_W).norm() > 1e-3 ||
      YawDistance(view_W.yaw_rad, Headings()[h].yaw_rad) > 1e-3) {
    return -1;
  }
  counted_.clear();
  InformationGain(tables.table(h), map, voxel, count_lo, count_hi, scratch, &by_heading_[h], &counted_);
  for (const Eigen::Vector3i& v : counted_) by_heading_[h].Insert(v);
  return static_cast<int>(counted_.size());
}

int InformationGain(const ViewTable& t, const Map& map, const Eigen::Vector3i& voxel, const Eigen::Vector3i& count_lo,
                    const Eigen::Vector3i& count_hi, std::vector<VoxelState>& states, const VoxelSet* ignored,
                    std::vector<Eigen::Vector3i>* counted) {
  const Eigen::Vector3i size = t.hi - t.lo + Eigen::Vector3i::Ones();
  states.resize(static_cast<std::size_t>(size.prod()));
  const Eigen::Vector3i first = voxel + t.lo;
  map.StatesInBox(first, size, states.data());
  if (ignored != nullptr) ignored->ClearIn(first, size, states.data());
  // Unknown voxels outside the bounds count for nothing and occlude nothing: as free ones.
  const Eigen::Vector3i lo = (count_lo - first).cwiseMax(0).cwiseMin(size),
                        hi = (count_hi - first + Eigen::Vector3i::Ones()).cwiseMax(0).cwiseMin(size);
  const auto clear = [](VoxelState* a, VoxelState* b) {
    for (; a < b; ++a) *a = *a == VoxelState::kUnknown ? VoxelState::kFree : *a;
  };
  for (int z = 0; z < size.z(); ++z) {
    for (int y = 0; y < size.y(); ++y) {
      VoxelState* row = &states[(static_cast<std::size_t>(z) * size.y() + y) * size.x()];
      if (z < lo.z() || z >= hi.z() || y < lo.y() || y >= hi.y()) {
        clear(row, row + size.x());
      } else {
        clear(row, row + lo.x());
        clear(row + hi.x(), row + size.x());
      }
    }
  }
  // One pass in depth-first order; an occupied voxel's subtree is occluded and skipped.
  const ViewTable::Walk* walk = t.walk.data();
  const std::int32_t* extra = t.extra_linear.data();
  const VoxelState* s = states.data();
  const std::int32_t n = static_cast<std::int32_t>(t.offset.size());
  int gain = 0;
  for (std::int32_t i = 0; i < n;) {
    const VoxelState v = s[walk[i].linear];
    bool occluded = v == VoxelState::kOccupied;
    for (std::int32_t e = walk[i].extra_begin; e < walk[i + 1].extra_begin; ++e)
      occluded |= s[extra[e]] == VoxelState::kOccupied;
    if (occluded) {
      i = walk[i].end_counted >> 1;
      continue;
    }
    const bool count = (v == VoxelState::kUnknown) & (walk[i].end_counted & 1);
    gain += count;
    if (counted != nullptr && count)
      counted->push_back(voxel + Eigen::Vector3i(t.offset[i][0], t.offset[i][1], t.offset[i][2]));
    ++i;
  }
  return gain;
}

int BruteForceInformationGain(const Map& map, const Eigen::Isometry3d& X_WS, const CameraIntrinsics& k,
                              double min_range_m, double max_range_m, const Eigen::Vector3i& count_lo,
                              const Eigen::Vector3i& count_hi) {
  const double r = map.specs().resolution_m;
  Camera cam;
  cam.X_LS = X_WS;
  cam.X_SL = X_WS.inverse();
  cam.k = &k;
  cam.near_m = std::max(min_range_m, 1e-6);
  cam.far_m = max_range_m;
  const Eigen::Vector3d c = X_WS.translation();
  const Eigen::Vector3i camera_voxel = (c / r).array().floor().cast<int>();
  Eigen::Vector3i lo, hi;
  cam.Box(r, &lo, &hi);
  lo = lo.cwiseMax(count_lo);
  hi = hi.cwiseMin(count_hi);
  int gain = 0;
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3i w(x, y, z);
        const Eigen::Vector3d t = Centre(w, r);
        if (w == camera_voxel || !cam.Contains(t) || map.State(t) != VoxelState::kUnknown) continue;
        bool occluded = false;
        Traverse(c, w, r, [&](const Eigen::Vector3i& v) {
          return !(occluded = map.State(Centre(v, r)) == VoxelState::kOccupied);
        });
        gain += !occluded;
      }
    }
  }
  return gain;
}

}  // namespace mavex::lattice
