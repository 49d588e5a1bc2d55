#include "block_grid.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>

#include "mavex/core/errors.h"
#include "mavex/core/morton.h"
#include "octomap_file.h"
#include "surface_band.h"

namespace mavex::maps {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point start) { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); }

int FloorDiv(int v, int d) { return v >= 0 ? v / d : -((-v + d - 1) / d); }
Eigen::Vector3i BlockOfVoxel(const Eigen::Vector3i& v) {
  return {FloorDiv(v.x(), kBlockEdge), FloorDiv(v.y(), kBlockEdge), FloorDiv(v.z(), kBlockEdge)};
}
int LocalOf(const Eigen::Vector3i& v, const Eigen::Vector3i& block) {
  const Eigen::Vector3i l = v - kBlockEdge * block;
  return Block::Local(l.x(), l.y(), l.z());
}
Eigen::Vector3i VoxelOfLocal(const Block& block, int local) {
  return kBlockEdge * block.index + Eigen::Vector3i(local % kBlockEdge, (local / kBlockEdge) % kBlockEdge, local / (kBlockEdge * kBlockEdge));
}

}  // namespace

struct BlockGrid::Pending {
  std::vector<std::pair<Block*, int>> changed;  // voxels whose state (unknown/free/occupied) changed
};

BlockGrid::BlockGrid(const OccupancyConfig& config)
    : config_(config), resolution_m_(config.resolution_m), min_cell_(Encode(config.log_odds_min)), max_cell_(Encode(config.log_odds_max)) {}

Eigen::Vector3i BlockGrid::VoxelOf(const Eigen::Vector3d& p_W) const {
  return (p_W / resolution_m_).array().floor().cast<int>();
}

Eigen::Vector3d BlockGrid::VoxelCentre(const Eigen::Vector3i& voxel) const {
  return (voxel.cast<double>().array() + 0.5).matrix() * resolution_m_;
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
        const Eigen::Vector3i lo = (b * kBlockEdge).cwiseMax(first), hi = (b * kBlockEdge + Eigen::Vector3i::Constant(kBlockEdge - 1)).cwiseMin(last);
        for (int z = lo.z(); z <= hi.z(); ++z) {
          for (int y = lo.y(); y <= hi.y(); ++y) {
            VoxelState* row = &out(lo.x(), y, z);
            if (!block) {
              std::fill(row, row + (hi.x() - lo.x() + 1), VoxelState::kUnknown);
              continue;
            }
            const LogOddsCell* cells = &block->log_odds[Block::Local(lo.x() - bx * kBlockEdge, y - by * kBlockEdge, z - bz * kBlockEdge)];
            // Branch-free, so that it vectorises: kUnknown 0, kFree 1, kOccupied 2.
            static_assert(static_cast<int>(VoxelState::kUnknown) == 0 && static_cast<int>(VoxelState::kFree) == 1 &&
                          static_cast<int>(VoxelState::kOccupied) == 2);
            for (int x = 0; x <= hi.x() - lo.x(); ++x) row[x] = static_cast<VoxelState>(2 * (cells[x] > 0) + (cells[x] < 0));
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

IntegrationStats BlockGrid::Integrate(const DepthFrame& frame) {
  IntegrationStats stats;
  const auto start = Clock::now();
  const CameraIntrinsics& k = frame.intrinsics;
  const int w = k.width_px, h = k.height_px;
  // Per pixel, the half-width of the surface band along z (sigma, wider where seen obliquely).
  SurfaceBands(frame, config_.Sigma(), config_.NormalSigma(), band_);
  const std::vector<float>& band = band_;
  float farthest = 0.0f;
  for (std::size_t i = 0; i < frame.depth_m.size(); ++i) {
    const float d = frame.depth_m[i];
    if (std::isfinite(d) && d > 0.0f) {
      farthest = std::max(farthest, d + band[i]);
    } else {
      ++stats.pixels_skipped;
    }
  }
  const double max_range = frame.max_range_m;
  const double far = config_.clear_invalid_to_max_range ? max_range : std::min(max_range, static_cast<double>(farthest));
  if (far <= 0.0) return stats;

  // The frustum: its planes in the camera frame (normals point inside) and its world AABB.
  const double x0 = -k.cx_px / k.fx_px, x1 = (w - k.cx_px) / k.fx_px;
  const double y0 = -k.cy_px / k.fy_px, y1 = (h - k.cy_px) / k.fy_px;
  const Eigen::Vector3d planes[4] = {Eigen::Vector3d(1, 0, -x0).normalized(), Eigen::Vector3d(-1, 0, x1).normalized(),
                                     Eigen::Vector3d(0, 1, -y0).normalized(), Eigen::Vector3d(0, -1, y1).normalized()};
  const Eigen::Vector3d origin = frame.X_WS.translation();
  Eigen::Vector3d lo = origin, hi = origin;
  for (const double x : {x0, x1}) {
    for (const double y : {y0, y1}) {
      const Eigen::Vector3d corner = frame.X_WS * (far * Eigen::Vector3d(x, y, 1.0));
      lo = lo.cwiseMin(corner);
      hi = hi.cwiseMax(corner);
    }
  }
  const double block_m = kBlockEdge * resolution_m_;
  const Eigen::Vector3i b_lo = (lo / block_m).array().floor().cast<int>();
  const Eigen::Vector3i b_hi = (hi / block_m).array().floor().cast<int>();
  const Eigen::Isometry3d X_SW = frame.X_WS.inverse();
  const Eigen::Matrix3d R_SW = X_SW.linear();
  const Eigen::Vector3d step[3] = {R_SW.col(0) * resolution_m_, R_SW.col(1) * resolution_m_, R_SW.col(2) * resolution_m_};
  const double block_radius = std::sqrt(3.0) * 0.5 * block_m;
  const float half_voxel_fx = static_cast<float>(0.5 * resolution_m_ * k.fx_px), half_voxel_fy = static_cast<float>(0.5 * resolution_m_ * k.fy_px);
  const float fx = static_cast<float>(k.fx_px), fy = static_cast<float>(k.fy_px), cx = static_cast<float>(k.cx_px), cy = static_cast<float>(k.cy_px);
  const float far_f = static_cast<float>(far), max_range_f = static_cast<float>(max_range);
  const Eigen::Vector3f step_f[3] = {step[0].cast<float>(), step[1].cast<float>(), step[2].cast<float>()};
  const std::int16_t hit = Encode(config_.log_odds_hit), miss = Encode(config_.log_odds_miss);
  const bool clear_invalid = config_.clear_invalid_to_max_range;
  const bool conservative = config_.conservative_free_space;
  if (conservative) near_.Build(frame.depth_m, band, w, h, clear_invalid);

  // Per 16 x 16 pixel tile: the farthest reach of a band (+inf where invalid pixels clear space)
  // and the nearest start of one (-inf where a pixel is invalid). A block behind every band of its
  // footprint is skipped; a block in front of every band, inside the image, is all misses.
  constexpr int kTile = 16;
  const int tiles_x = (w + kTile - 1) / kTile, tiles_y = (h + kTile - 1) / kTile;
  std::vector<float> tile_far(static_cast<std::size_t>(tiles_x) * tiles_y, -1.0f);
  std::vector<float> tile_near(static_cast<std::size_t>(tiles_x) * tiles_y, std::numeric_limits<float>::infinity());
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * w + u;
      const float d = frame.depth_m[i];
      const bool valid = std::isfinite(d) && d > 0.0f;
      const std::size_t t = static_cast<std::size_t>(v / kTile) * tiles_x + u / kTile;
      tile_far[t] = std::max(tile_far[t], valid ? d + band[i] : (clear_invalid ? std::numeric_limits<float>::infinity() : -1.0f));
      tile_near[t] = std::min(tile_near[t], valid ? d - band[i] : -std::numeric_limits<float>::infinity());
    }
  }
  enum class Footprint { kMixed, kBehind, kInFront };
  auto classify = [&](const Eigen::Vector3i& b) {
    double z_near = std::numeric_limits<double>::infinity(), z_far = 0.0;
    double u_lo = w, u_hi = 0.0, v_lo = h, v_hi = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p = X_SW * ((b + Eigen::Vector3i(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1)).cast<double>() * block_m);
      if (p.z() <= 1e-6) return Footprint::kMixed;  // straddles the camera plane: no cheap answer
      z_near = std::min(z_near, p.z());
      z_far = std::max(z_far, p.z());
      const double u = k.fx_px * p.x() / p.z() + k.cx_px, v = k.fy_px * p.y() / p.z() + k.cy_px;
      u_lo = std::min(u_lo, u);
      u_hi = std::max(u_hi, u);
      v_lo = std::min(v_lo, v);
      v_hi = std::max(v_hi, v);
    }
    const bool inside_image = u_lo >= 0.0 && v_lo >= 0.0 && u_hi < w && v_hi < h;
    const int tx0 = std::clamp(static_cast<int>(u_lo) / kTile, 0, tiles_x - 1), tx1 = std::clamp(static_cast<int>(u_hi) / kTile, 0, tiles_x - 1);
    const int ty0 = std::clamp(static_cast<int>(v_lo) / kTile, 0, tiles_y - 1), ty1 = std::clamp(static_cast<int>(v_hi) / kTile, 0, tiles_y - 1);
    float reach = -1.0f, nearest = std::numeric_limits<float>::infinity();
    for (int ty = ty0; ty <= ty1; ++ty) {
      for (int tx = tx0; tx <= tx1; ++tx) {
        reach = std::max(reach, tile_far[static_cast<std::size_t>(ty) * tiles_x + tx]);
        nearest = std::min(nearest, tile_near[static_cast<std::size_t>(ty) * tiles_x + tx]);
      }
    }
    if (z_near > reach) return Footprint::kBehind;
    if (inside_image && z_far < nearest && z_far <= far) return Footprint::kInFront;
    return Footprint::kMixed;
  };

  Pending pending;
  touched_.clear();
  hits_.clear();
  std::array<std::int16_t, kBlockVoxels> updates;
  std::array<std::size_t, kBlockVoxels> pixel_of;  // the pixel a hit voxel took its depth from
  for (int bz = b_lo.z(); bz <= b_hi.z(); ++bz) {
    for (int by = b_lo.y(); by <= b_hi.y(); ++by) {
      for (int bx = b_lo.x(); bx <= b_hi.x(); ++bx) {
        const Eigen::Vector3i b(bx, by, bz);
        const Eigen::Vector3d centre_S = X_SW * ((b.cast<double>().array() + 0.5).matrix() * block_m);
        if (centre_S.z() < -block_radius || centre_S.z() > far + block_radius) continue;
        bool outside = false;
        for (const Eigen::Vector3d& n : planes) outside = outside || n.dot(centre_S) < -block_radius;
        if (outside) continue;
        const Footprint footprint = classify(b);
        if (footprint == Footprint::kBehind) continue;
        int count = 0;
        if (footprint == Footprint::kInFront) {  // every voxel is between the camera and the surfaces
          Block& block = GetOrCreate(b);
          for (int i = 0; i < kBlockVoxels; ++i) UpdateVoxel(block, i, miss, pending);
          RefreshSummary(block);
          touched_.push_back(b);
          stats.voxels_updated += kBlockVoxels;
          ++stats.blocks_touched;
          continue;
        }
        // Project every voxel centre of the block (float: 8 steps from the block's first
        // voxel); collect the updates before allocating.
        const Eigen::Vector3f base = (X_SW * VoxelCentre(kBlockEdge * b)).cast<float>();
        for (int z = 0; z < kBlockEdge; ++z) {
          for (int y = 0; y < kBlockEdge; ++y) {
            Eigen::Vector3f p = base + static_cast<float>(z) * step_f[2] + static_cast<float>(y) * step_f[1];
            for (int x = 0; x < kBlockEdge; ++x, p += step_f[0]) {
              std::int16_t delta = 0;
              if (p.z() > 0.0f && p.z() <= far_f) {
                const float inverse_z = 1.0f / p.z();
                const float u = fx * p.x() * inverse_z + cx, v = fy * p.y() * inverse_z + cy;
                // A voxel whose centre projects just outside the image but whose cube still meets
                // the frustum (within half a voxel's image size) takes the nearest border pixel.
                const float mu = half_voxel_fx * inverse_z, mv = half_voxel_fy * inverse_z;
                if (u >= -mu && v >= -mv && u < w + mu && v < h + mv) {
                  // Clamped as floats: near the camera plane u and v exceed the int range.
                  const int ui = static_cast<int>(std::clamp(u, 0.0f, static_cast<float>(w - 1)));
                  const int vi = static_cast<int>(std::clamp(v, 0.0f, static_cast<float>(h - 1)));
                  const std::size_t i = static_cast<std::size_t>(vi) * w + static_cast<std::size_t>(ui);
                  const float d = frame.depth_m[i];
                  // Conservative: a miss also needs every pixel of the voxel's footprint to see past it.
                  const auto footprint_clear = [&] {
                    return !conservative || p.z() < near_.Min(static_cast<int>(std::floor(u - mu)), static_cast<int>(std::floor(v - mv)),
                                                              static_cast<int>(std::floor(u + mu)), static_cast<int>(std::floor(v + mv)));
                  };
                  if (std::isfinite(d) && d > 0.0f) {
                    if (p.z() < d - band[i]) {
                      if (footprint_clear()) delta = miss;
                    } else if (p.z() <= d + band[i]) {
                      delta = hit;
                      pixel_of[Block::Local(x, y, z)] = i;
                    }
                  } else if (clear_invalid && p.z() <= max_range_f && footprint_clear()) {
                    delta = miss;
                  }
                }
              }
              updates[Block::Local(x, y, z)] = delta;
              count += delta != 0;
            }
          }
        }
        if (count == 0) continue;
        Block& block = GetOrCreate(b);
        for (int i = 0; i < kBlockVoxels; ++i) {
          if (updates[i] != 0) UpdateVoxel(block, i, updates[i], pending);
          if (updates[i] == hit) hits_.push_back(Hit{b, i, pixel_of[i]});
        }
        RefreshSummary(block);
        touched_.push_back(b);
        stats.voxels_updated += count;
        ++stats.blocks_touched;
      }
    }
  }
  MarkObservedFaces(frame, hits_);
  stats.integration_ms = MsSince(start);
  const auto frontier_start = Clock::now();
  RetestFrontiers(pending);
  stats.frontier_ms = MsSince(frontier_start);
  return stats;
}

// A face of a hit voxel is observed when it faces the camera, the voxel across it is not occupied
// (a face of the surface, as the judge's), its centre projects into the image
// at the depth the voxel was measured at (within that pixel's band and half a voxel), the ray to
// its centre meets it at <= theta_max and its projection covers >= p pixels (the judge's rules,
// DESIGN §6, on the map's voxels).
void BlockGrid::MarkObservedFaces(const DepthFrame& frame, const std::vector<Hit>& hits) {
  if (hits.empty()) return;
  const CameraIntrinsics& k = frame.intrinsics;
  const Eigen::Isometry3d X_SW = frame.X_WS.inverse();
  const Eigen::Vector3d o = frame.X_WS.translation();
  const double h = 0.5 * resolution_m_;
  const double cos_max = std::cos(config_.face_max_incidence_deg * M_PI / 180.0);
  Block* block_ptr = nullptr;
  std::array<std::uint8_t, kBlockVoxels>* masks = nullptr;
  for (const Hit& hit : hits) {
    if (block_ptr == nullptr || block_ptr->index != hit.block) {  // hits come a block at a time
      block_ptr = Find(hit.block);
      const auto it = faces_.find(MortonEncode(hit.block));
      masks = it == faces_.end() ? nullptr : &it->second;
    }
    Block& block = *block_ptr;
    if (block.log_odds[hit.local] <= 0) continue;  // not occupied after this frame
    const Eigen::Vector3i voxel = VoxelOfLocal(block, hit.local);
    const Eigen::Vector3d c = VoxelCentre(voxel);
    const double d = frame.depth_m[hit.pixel], band = band_[hit.pixel];
    const int coords[3] = {hit.local % kBlockEdge, (hit.local / kBlockEdge) % kBlockEdge, hit.local / (kBlockEdge * kBlockEdge)};
    constexpr int kStrides[3] = {1, kBlockEdge, kBlockEdge * kBlockEdge};
    for (int axis = 0; axis < 3; ++axis) {
      const double to_camera = o[axis] - c[axis];
      if (std::abs(to_camera) <= h) continue;  // the camera is level with the face's plane
      const int sign = to_camera > 0.0 ? 1 : -1;
      const std::uint8_t bit = FaceBit(axis, sign);
      if (masks && ((*masks)[hit.local] & bit)) continue;
      Eigen::Vector3d f = c;
      f[axis] += sign * h;
      const Eigen::Vector3d view = f - o;
      const double distance = view.norm();
      if (-sign * view[axis] < cos_max * distance) continue;  // grazing
      const int next = coords[axis] + sign;
      if (next >= 0 && next < kBlockEdge) {
        if (block.log_odds[hit.local + sign * kStrides[axis]] > 0) continue;  // inside the surface: no face of it
      } else {
        Eigen::Vector3i across = voxel;
        across[axis] += sign;
        if (LogOdds(across) > 0.0f) continue;
      }
      const Eigen::Vector3d f_S = X_SW * f;
      if (f_S.z() <= 0.0 || std::abs(f_S.z() - d) > band + h) continue;
      const double u = k.fx_px * f_S.x() / f_S.z() + k.cx_px, v = k.fy_px * f_S.y() / f_S.z() + k.cy_px;
      if (u < 0.0 || v < 0.0 || u > k.width_px || v > k.height_px) continue;
      // Projected area by the shoelace formula over the four corners.
      const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
      const double du[4] = {-h, h, h, -h}, dv[4] = {-h, -h, h, h};
      double px[4], py[4];
      bool behind = false;
      for (int i = 0; i < 4; ++i) {
        Eigen::Vector3d corner = f;
        corner[a1] += du[i];
        corner[a2] += dv[i];
        const Eigen::Vector3d p = X_SW * corner;
        behind = behind || p.z() <= 0.0;
        px[i] = k.fx_px * p.x() / p.z();
        py[i] = k.fy_px * p.y() / p.z();
      }
      double twice_area = 0.0;
      for (int i = 0; i < 4; ++i) twice_area += px[i] * py[(i + 1) % 4] - px[(i + 1) % 4] * py[i];
      if (behind || 0.5 * std::abs(twice_area) < config_.face_min_pixels) continue;
      if (!masks) masks = &faces_.try_emplace(MortonEncode(hit.block)).first->second;
      (*masks)[hit.local] |= bit;
      ++observed_faces_;
    }
  }
}

void BlockGrid::ObservedFacesInBox(const Eigen::Vector3i& first, const Eigen::Vector3i& size, std::uint8_t* masks) const {
  const Eigen::Vector3i last = first + size - Eigen::Vector3i::Ones();
  const Eigen::Vector3i b0 = BlockOfVoxel(first), b1 = BlockOfVoxel(last);
  for (int bz = b0.z(); bz <= b1.z(); ++bz) {
    for (int by = b0.y(); by <= b1.y(); ++by) {
      for (int bx = b0.x(); bx <= b1.x(); ++bx) {
        const Eigen::Vector3i b(bx, by, bz);
        const auto it = faces_.find(MortonEncode(b));
        const std::array<std::uint8_t, kBlockVoxels>* block = it == faces_.end() ? nullptr : &it->second;
        const Eigen::Vector3i lo = (b * kBlockEdge).cwiseMax(first), hi = (b * kBlockEdge + Eigen::Vector3i::Constant(kBlockEdge - 1)).cwiseMin(last);
        for (int z = lo.z(); z <= hi.z(); ++z) {
          for (int y = lo.y(); y <= hi.y(); ++y) {
            std::uint8_t* row = masks + (static_cast<std::size_t>(z - first.z()) * size.y() + (y - first.y())) * size.x() + (lo.x() - first.x());
            const int n = hi.x() - lo.x() + 1;
            if (!block) {
              std::fill(row, row + n, std::uint8_t{0});
              continue;
            }
            const std::uint8_t* cells = &(*block)[Block::Local(lo.x() - bx * kBlockEdge, y - by * kBlockEdge, z - bz * kBlockEdge)];
            std::copy(cells, cells + n, row);
          }
        }
      }
    }
  }
}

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

RegionState BlockGrid::BlockSphereState(const Block& block, const Eigen::Vector3d& c, double radius, VoxelState enough) const {
  // Only a cell that can worsen the answer takes the coverage test: free cells never do, and
  // unknown ones no longer once an unknown voxel is covered. The order of the cells does not
  // change the answer (the worst state up to `enough`).
  RegionState worst = VoxelState::kFree;
  if (Rank(worst) >= Rank(enough)) return worst;
  const Eigen::Vector3i base = kBlockEdge * block.index;
  const Eigen::Vector3i v_lo = ((c.array() - radius) / resolution_m_).floor().cast<int>();
  const Eigen::Vector3i v_hi = ((c.array() + radius) / resolution_m_).floor().cast<int>();
  const Eigen::Vector3i first = v_lo.cwiseMax(base) - base;
  const Eigen::Vector3i last = v_hi.cwiseMin(base + Eigen::Vector3i::Constant(kBlockEdge - 1)) - base;
  LogOddsCell least = 0;  // the least cell that can worsen `worst`: 0 (unknown), then 1 (occupied)
  for (int z = first.z(); z <= last.z(); ++z) {
    for (int y = first.y(); y <= last.y(); ++y) {
      const LogOddsCell* row = &block.log_odds[Block::Local(0, y, z)];
      for (int x = first.x(); x <= last.x(); ++x) {
        if (row[x] < least) continue;
        if (!SphereCoversVoxel(c, radius, VoxelCentre(base + Eigen::Vector3i(x, y, z)), resolution_m_)) continue;
        Worsen(worst, row[x] > 0 ? VoxelState::kOccupied : VoxelState::kUnknown);
        if (Rank(worst) >= Rank(enough)) return worst;
        least = 1;
      }
    }
  }
  return worst;
}

RegionState BlockGrid::SweptSphereState(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, VoxelState enough) const {
  return SweptBySpheres(
      a, b, radius, resolution_m_, [&](const Eigen::Vector3d& c, double r) { return SphereState(c, r, enough); }, enough);
}

RaycastResult BlockGrid::Raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double max_range) const {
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
  while (t <= max_range) {
    const float log_odds = LogOdds(voxel);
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

std::size_t BlockGrid::MemoryBytes() const {
  return blocks_.size() * (sizeof(Block) + sizeof(std::unique_ptr<Block>) + sizeof(std::uint64_t) + 2 * sizeof(void*)) +
         blocks_.bucket_count() * sizeof(void*) + frontier_counts_.size() * 48 +
         faces_.size() * (kBlockVoxels + sizeof(std::uint64_t) + 2 * sizeof(void*)) + faces_.bucket_count() * sizeof(void*);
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
  std::sort(touched_.begin(), touched_.end(), [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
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
    if (!out) throw RuntimeError("cannot write " + file.string());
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
  if (file.extension() != ".bt") throw UsageError("map: cannot read '" + file.string() + "': only .bt (OctoMap binary)");
  octomap::OcTree tree(resolution_m_);
  if (!tree.readBinary(file.string())) throw RuntimeError("cannot read the OctoMap file " + file.string());
  if (std::abs(tree.getResolution() - resolution_m_) > 1e-9) {
    throw RuntimeError(file.string() + ": resolution " + std::to_string(tree.getResolution()) + " m, the map has " +
                       std::to_string(resolution_m_) + " m");
  }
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
    const Eigen::Vector3i first = VoxelOf(Eigen::Vector3d(c.x(), c.y(), c.z()) - Eigen::Vector3d::Constant(0.5 * it.getSize() - 0.5 * resolution_m_));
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
