#pragma once
// Value types exchanged through the core interfaces.
// Frames: W is the world frame (z up, metres, as in the world files); B is the vehicle body
// (x forward, z up); S is the camera's optical frame (x right, y down, z along the optical axis).
// X_AB is the pose of frame B expressed in A.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "mavex/core/export.h"

namespace mavex {

/// Vehicle pose in the world: position in m, yaw in rad about +z_W (0 = facing +x_W).
/// Roll and pitch are not modelled: both seeds plan in (x, y, z, yaw).
struct Pose {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;

  Pose() = default;
  Pose(const Eigen::Vector3d& position, double yaw) : position_W(position), yaw_rad(yaw) {}
  MAVEX_API bool IsFinite() const;
  /// X_WB: rotation about z by yaw, then translation.
  MAVEX_API Eigen::Isometry3d ToIsometry() const;
};

/// Wraps an angle to (-pi, pi].
MAVEX_API double WrapAngle(double angle_rad);
/// Smallest absolute rotation between two yaws, in [0, pi].
MAVEX_API double YawDistance(double from_rad, double to_rad);

/// A polyline of poses, flown in order; the first waypoint is the start.
struct Path {
  std::vector<Pose> waypoints_W;
  /// The radius of the sphere the planner kept free along the path, m; 0: the vehicle's planning
  /// radius (VehicleSpecs::PlanningRadiusM). A path through a passage too narrow for that radius
  /// says so with a smaller one, and the mission checks the path against it while flying.
  double radius_m = 0.0;

  bool empty() const { return waypoints_W.empty(); }
  std::size_t size() const { return waypoints_W.size(); }
  /// Sum of the Euclidean lengths of the segments, in m.
  MAVEX_API double LengthM() const;
};

/// Axis-aligned box in the world frame, in m. Valid when min <= max on every axis.
struct Aabb {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_W = Eigen::Vector3d::Zero();

  MAVEX_API bool IsValid() const;
  MAVEX_API bool Contains(const Eigen::Vector3d& p_W) const;  // closed box
  Eigen::Vector3d Size() const { return max_W - min_W; }
  MAVEX_API double VolumeM3() const;
};

/// Where a plugin may put goals, viewpoints or candidates: the exploration bounds (invalid:
/// everywhere) and the band of heights goals are sampled in, m (Context::sampling_region()).
struct SamplingRegion {
  Aabb bounds_W;
  double min_z_m = -1e9, max_z_m = 1e9;
};

/// Occupancy state of a voxel or region. Thresholds on the occupancy probability are the map's.
enum class VoxelState : std::uint8_t { kUnknown, kFree, kOccupied };
MAVEX_API const char* ToString(VoxelState state);

/// Pinhole intrinsics, in pixels; the pixel (u, v) has its centre at (u + 0.5, v + 0.5)
/// in the convention u = fx * x/z + cx.
struct CameraIntrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;

  MAVEX_API bool IsValid() const;
  /// From a horizontal field of view, square pixels, principal point at the image centre.
  MAVEX_API static CameraIntrinsics FromHorizontalFov(int width_px, int height_px, double hfov_rad);
};

/// One depth image with the pose it was taken from.
/// `depth_m` is row-major (index v * width + u), the metric depth along z_S (not the ray length).
/// A pixel without a valid return (no hit within range, dropout) is NaN; nothing else is invalid.
struct DepthFrame {
  double time_s = 0.0;                                     // simulated time of capture
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();  // camera pose in the world
  CameraIntrinsics intrinsics;
  double min_range_m = 0.0;
  double max_range_m = 0.0;
  std::vector<float> depth_m;

  float At(int u, int v) const { return depth_m[static_cast<std::size_t>(v) * intrinsics.width_px + u]; }
};

/// A map block (8^3 voxels in the shipped maps) that holds at least one frontier voxel:
/// a free voxel with an unknown face neighbour (seed 001, §IV-C).
struct FrontierBlock {
  std::uint64_t morton = 0;                               // key of the block; lists are sorted by it
  Eigen::Vector3i block_index = Eigen::Vector3i::Zero();  // block coordinates in the map's grid
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();     // centre of the block's cube, m
  int frontier_voxels = 0;                                // count of frontier voxels in the block
};

}  // namespace mavex
