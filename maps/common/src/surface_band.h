#pragma once
// The half-width of the sensor model's surface band per pixel, wider where the surface is seen
// obliquely (algorithm only; used by BlockGrid::Integrate).
#include <vector>

#include "mavex/core/types.h"

namespace mavex::maps {

/// Surfaces seen more obliquely than this keep the band of this incidence (a guard against depth
/// edges read as grazing surfaces).
constexpr double kMaxBandIncidenceDeg = 80.0;

/// For each pixel, the half-width along z_S (m) of the band around its depth in which a voxel
/// centre counts as on the surface: `sigma_m` along z, or `normal_sigma_m` along the surface
/// normal plus half the pixel's depth step on each axis (the surface's depth across the pixel a
/// voxel centre falls in), whichever is wider. The surface's plane
/// is estimated from the pixel and, on each image axis, the neighbour whose depth is closer (so a
/// depth edge does not pass for a slanted surface); beyond kMaxBandIncidenceDeg the band of that
/// incidence is used. Pixels without a valid neighbour on an axis, on the image border, and
/// invalid pixels get `sigma_m`; so does every pixel when `normal_sigma_m` is 0 (the plain
/// projective model).
/// Why: a wall thinner than a voxel can lie between two voxel centres, which are then d1 and d2
/// in front of its two faces with d1 + d2 = r - thickness. Seen at 80 degrees, a centre 0.03 m in
/// front lies 0.03 / cos(80) = 0.17 m before the measured depth, outside a fixed band of 0.1 m, and
/// each such view frees it: the maze's 0.15 m walls vanished from 0.2 m maps. With a band of
/// normal_sigma along the normal, a wall at least r - 2 normal_sigma thick always keeps a voxel.
/// `band` is resized to the image (row-major); pass the same vector every frame to reuse it.
/// `threads` split the rows (a thread started for each beyond the caller's; the result does not
/// depend on them).
void SurfaceBands(const DepthFrame& frame, double sigma_m, double normal_sigma_m, std::vector<float>& band,
                  int threads = 1);

}  // namespace mavex::maps
