#pragma once
// The mission's test of the path being flown against a map that grows while it is flown.
#include <Eigen/Core>
#include <cstddef>
#include <optional>

#include "mavex/core/map.h"
#include "mavex/core/types.h"

namespace mavex::sim {

/// Whether what is left of `path` is blocked: from `position_W` (on the segment into waypoint
/// `next`) on, the segments swept by a sphere of `radius_m` (unknown space free: the planners
/// kept out of it, and a frontier seen on the way is no obstacle), as far as the first waypoint
/// beyond `reach_m` of the position (what the sensor can have changed), in metres, world frame.
///
/// `leave_radius_m`: the path began where the vehicle's own sphere was not free (a surface seen
/// late, or a coarse voxel turned occupied beside it), as the planners' escapes do; the radius of
/// LeavingRadiusM there. While the vehicle's sphere is not free, the first segment is then blocked
/// only where it comes closer to the map's obstacles than that (the sphere of that radius swept
/// along it). Before, such a path was blocked at once, and the replanned one the same, every frame
/// (a livelock: office, nearest_frontier, at a 1.2 m door). The radius is the clearance where the
/// path began, not the present one: measured anew each frame, it let a vehicle that approaches a
/// wall by less than a quarter voxel a frame creep into it (maze, a vehicle with dynamics that
/// crawled towards a goal beyond a wall in the start's marked-free sphere: 0.07 m of clearance for
/// a 0.2 m body). A sphere that closes in on the vehicle during a path still blocks it: the
/// vehicle replans, and the new path may leave.
///
/// `from_radius_m` (at most radius_m): the radius of the segment from the position on, for a
/// vehicle off its plan by a tracking error e (Vehicle::tracking_error_m): radius - e keeps the
/// check within the corridor the plan was found free in (a sphere of R - e about the flown point
/// lies in the plan's sphere of R about the reference point), so a path planned at the margin
/// is not dropped for the controller's centimetres (with dynamics: up to 330 replans in a 600 s
/// lattice run). The mission keeps it at least the radius that clears the voxels' corners.
bool PathAheadBlocked(const Map& map, const Path& path, std::size_t next, const Eigen::Vector3d& position_W,
                      double radius_m, double reach_m, std::optional<double> leave_radius_m = std::nullopt,
                      std::optional<double> from_radius_m = std::nullopt);

/// PathAheadBlocked's `from_radius_m` for a vehicle off its plan by tracking_error_m: radius_m
/// less the error, at least the radius that keeps body_radius_m clear of the voxels' corners
/// (SphereRadiusForClearance); nothing for a vehicle on its plan (the check as before).
std::optional<double> CorridorRadiusM(double radius_m, double tracking_error_m, double body_radius_m,
                                      double resolution_m);

/// For a path that starts at `p_W`: nothing when the sphere of `radius_m` there is free, else the
/// clearance to keep while leaving (FreeRadiusM less a quarter voxel, at least 0), in metres.
std::optional<double> LeavingRadiusM(const Map& map, const Eigen::Vector3d& p_W, double radius_m);

double FreeRadiusM(const Map& map, const Eigen::Vector3d& p_W, double radius_m);

/// A full turn in place at `pose_W`, in three 120 degree steps (the mission's look around).
Path TurnInPlace(const Pose& pose_W);

}  // namespace mavex::sim
