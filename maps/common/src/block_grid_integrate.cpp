// BlockGrid's integration of a depth frame (seed 001 §IV-B/C) and the faces it observes.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "block_grid.h"
#include "block_grid_detail.h"
#include "mavex/core/errors.h"
#include "mavex/core/morton.h"
#include "surface_band.h"

namespace mavex::maps {
using namespace block_grid_detail;
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

}  // namespace

IntegrationStats BlockGrid::Integrate(const DepthFrame& frame) {
  IntegrationStats stats;
  state_changed_.clear();  // stays empty when nothing is integrated
  const auto start = Clock::now();
  const CameraIntrinsics& k = frame.intrinsics;
  const int w = k.width_px, h = k.height_px;
  // Per pixel, the half-width of the surface band along z (sigma, wider where seen obliquely).
  SurfaceBands(frame, config_.Sigma(), config_.NormalSigma(), band_, threads_);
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
  const double far =
      config_.clear_invalid_to_max_range ? max_range : std::min(max_range, static_cast<double>(farthest));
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
  const Eigen::Vector3d step[3] = {R_SW.col(0) * resolution_m_, R_SW.col(1) * resolution_m_,
                                   R_SW.col(2) * resolution_m_};
  const double block_radius = std::sqrt(3.0) * 0.5 * block_m;
  const float half_voxel_fx = static_cast<float>(0.5 * resolution_m_ * k.fx_px),
              half_voxel_fy = static_cast<float>(0.5 * resolution_m_ * k.fy_px);
  const float fx = static_cast<float>(k.fx_px), fy = static_cast<float>(k.fy_px), cx = static_cast<float>(k.cx_px),
              cy = static_cast<float>(k.cy_px);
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
      tile_far[t] =
          std::max(tile_far[t], valid ? d + band[i] : (clear_invalid ? std::numeric_limits<float>::infinity() : -1.0f));
      tile_near[t] = std::min(tile_near[t], valid ? d - band[i] : -std::numeric_limits<float>::infinity());
    }
  }
  enum class Footprint { kMixed, kBehind, kInFront };
  auto classify = [&](const Eigen::Vector3i& b) {
    double z_near = std::numeric_limits<double>::infinity(), z_far = 0.0;
    double u_lo = w, u_hi = 0.0, v_lo = h, v_hi = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d p =
          X_SW * ((b + Eigen::Vector3i(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1)).cast<double>() * block_m);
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
    const int tx0 = std::clamp(static_cast<int>(u_lo) / kTile, 0, tiles_x - 1),
              tx1 = std::clamp(static_cast<int>(u_hi) / kTile, 0, tiles_x - 1);
    const int ty0 = std::clamp(static_cast<int>(v_lo) / kTile, 0, tiles_y - 1),
              ty1 = std::clamp(static_cast<int>(v_hi) / kTile, 0, tiles_y - 1);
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
                  // Conservative: a miss also needs the centre to project into the image (one just
                  // outside takes the border pixel, which says nothing of the part not seen) and
                  // every pixel of the footprint in the image to see past it.
                  const auto footprint_clear = [&] {
                    return !conservative ||
                           (u >= 0.0f && v >= 0.0f && u < static_cast<float>(w) && v < static_cast<float>(h) &&
                            p.z() <
                                near_.Min(static_cast<int>(std::floor(u - mu)), static_cast<int>(std::floor(v - mv)),
                                          static_cast<int>(std::floor(u + mu)), static_cast<int>(std::floor(v + mv))));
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
    const int coords[3] = {hit.local % kBlockEdge, (hit.local / kBlockEdge) % kBlockEdge,
                           hit.local / (kBlockEdge * kBlockEdge)};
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

void BlockGrid::ObservedFacesInBox(const Eigen::Vector3i& first, const Eigen::Vector3i& size,
                                   std::uint8_t* masks) const {
  const Eigen::Vector3i last = first + size - Eigen::Vector3i::Ones();
  const Eigen::Vector3i b0 = BlockOfVoxel(first), b1 = BlockOfVoxel(last);
  for (int bz = b0.z(); bz <= b1.z(); ++bz) {
    for (int by = b0.y(); by <= b1.y(); ++by) {
      for (int bx = b0.x(); bx <= b1.x(); ++bx) {
        const Eigen::Vector3i b(bx, by, bz);
        const auto it = faces_.find(MortonEncode(b));
        const std::array<std::uint8_t, kBlockVoxels>* block = it == faces_.end() ? nullptr : &it->second;
        const Eigen::Vector3i lo = (b * kBlockEdge).cwiseMax(first),
                              hi = (b * kBlockEdge + Eigen::Vector3i::Constant(kBlockEdge - 1)).cwiseMin(last);
        for (int z = lo.z(); z <= hi.z(); ++z) {
          for (int y = lo.y(); y <= hi.y(); ++y) {
            std::uint8_t* row = masks +
                                (static_cast<std::size_t>(z - first.z()) * size.y() + (y - first.y())) * size.x() +
                                (lo.x() - first.x());
            const int n = hi.x() - lo.x() + 1;
            if (!block) {
              std::fill(row, row + n, std::uint8_t{0});
              continue;
            }
            const std::uint8_t* cells =
                &(*block)[Block::Local(lo.x() - bx * kBlockEdge, y - by * kBlockEdge, z - bz * kBlockEdge)];
            std::copy(cells, cells + n, row);
          }
        }
      }
    }
  }
}

}  // namespace mavex::maps
