#pragma once
// The hand-built maps and requests the nearest_frontier tests share.
#include <memory>

#include "grid_map.h"
#include "nearest_frontier.h"

namespace mavex::nearest_frontier::test_maps {

const Aabb kBounds{{0.0, 0.0, 0.0}, {8.0, 8.0, 3.2}};

// A walled, known half (x < 4) open to the unknown half: frontier voxels at x = 3.95.
inline std::unique_ptr<testing::GridMap> HalfKnown() {
  auto map = std::make_unique<testing::GridMap>(kBounds, 0.1);
  map->Fill(Aabb{{0.0, 0.0, 0.0}, {4.0, 8.0, 3.2}}, VoxelState::kOccupied);
  map->Fill(Aabb{{0.3, 0.3, 0.3}, {4.0, 7.7, 2.9}}, VoxelState::kFree);
  return map;
}

inline GoalRequest At(const Eigen::Vector3d& p) {
  GoalRequest request;
  request.current_W = Pose(p, 0.0);
  return request;
}

// The known half split by a wall at y = 4 (x < 3.2), open near the frontier; the vehicle is
// south of it, so the frontier north of the wall is nearer in a straight line than by flight.
inline std::unique_ptr<testing::GridMap> SplitKnown() {
  auto map = HalfKnown();
  map->Fill(Aabb{{0.0, 3.9, 0.0}, {3.2, 4.1, 3.2}}, VoxelState::kOccupied);
  return map;
}

inline WavefrontOptions Options(double radius, double reach, std::size_t wanted) {
  WavefrontOptions o;
  o.step_m = 0.25;
  o.radius_m = radius;
  o.bounds_W = kBounds;
  o.reach_m = reach;
  o.max_elevation_rad = 1.5;  // any angle
  o.min_view_distance_m = 0.0;
  o.wanted = wanted;
  return o;
}

}  // namespace mavex::nearest_frontier::test_maps
