#pragma once
// The mission's test of the path being flown against a map that grows while it is flown.
#include <Eigen/Core>
#include <cstddef>

#include "mavex/core/map.h"
#include "mavex/core/types.h"

namespace mavex::sim {

/// Whether what is left of `path` is blocked: from `position_W` (on the segment into waypoint
/// `next`) on, the segments swept by a sphere of `radius_m` (unknown space free: the planners
/// kept out of it, and a frontier seen on the way is no obstacle), as far as the first waypoint
/// beyond `reach_m` of the position (what the sensor can have changed), in metres, world frame.
///
/// `leaving`: the path began where the vehicle's own sphere was not free (a surface seen late,
/// or a coarse voxel turned occupied beside it), as the planners' escapes do. Its first segment
/// is then blocked only where it comes closer to the map's obstacles than the vehicle is (the
/// sphere of its present clearance, less a quarter voxel, swept along it). Before, such a path
/// was blocked at once, and the replanned one the same, every frame (a livelock: office,
/// nearest_frontier, at a 1.2 m door). A sphere that closes in on the vehicle during a path
/// still blocks it: the vehicle replans, and the new path may leave.
bool PathAheadBlocked(const Map& map, const Path& path, std::size_t next, const Eigen::Vector3d& position_W,
                      double radius_m, double reach_m, bool leaving = false);

/// The radius, up to `radius_m`, of the largest sphere around `p_W` free of occupied voxels
/// (unknown space free), to 1/64 of `radius_m`; 0 when p's own voxel is occupied.
double FreeRadiusM(const Map& map, const Eigen::Vector3d& p_W, double radius_m);

}  // namespace mavex::sim
