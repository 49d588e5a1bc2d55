#pragma once
// Rendering depth images of a pinhole camera against a World by ray casting. No plugin glue.
#include <Eigen/Geometry>
#include <vector>

#include "mavex/core/types.h"
#include "mavex/core/world.h"

namespace mavex::depth_camera {

class PinholeRenderer {
 public:
  /// Precomputes one unit ray per pixel centre in the optical frame.
  PinholeRenderer(const CameraIntrinsics& intrinsics, double min_range_m, double max_range_m);

  /// Writes metric depth along z_S into depth_m (width * height, row-major) for the camera pose
  /// X_WS; NaN where nothing is hit within [min, max] depth. Splits rows over `threads` threads
  /// (the result does not depend on the count). World::CastRays must be thread-safe.
  void Render(const World& world, const Eigen::Isometry3d& X_WS, int threads, float* depth_m) const;

  std::size_t pixels() const { return directions_S_.size(); }

 private:
  void RenderRows(const World& world, const Eigen::Isometry3d& X_WS, int row_begin, int row_end, float* depth_m) const;

  CameraIntrinsics intrinsics_;
  float min_range_m_;
  float max_range_m_;
  float max_ray_length_m_;                     // max depth / smallest z of a ray: the corner's
  std::vector<Eigen::Vector3f> directions_S_;  // unit rays
  std::vector<float> depth_per_length_;        // z of each unit ray: depth = length * z
};

}  // namespace mavex::depth_camera
