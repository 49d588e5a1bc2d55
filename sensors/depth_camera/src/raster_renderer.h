#pragma once
// Rendering depth images of a pinhole camera by rasterising a world's triangles into a z-buffer:
// the same image as PinholeRenderer's ray casting (README: where they may differ), without a ray
// per pixel. No plugin glue.
#include <Eigen/Geometry>
#include <vector>

#include "mavex/core/types.h"
#include "mavex/core/world.h"

namespace mavex::depth_camera {

class RasterRenderer {
 public:
  /// Keeps `triangles` (the world's; they must outlive the renderer) and a bounding sphere of each.
  RasterRenderer(const CameraIntrinsics& intrinsics, double min_range_m, double max_range_m,
                 const WorldTriangles& triangles);

  /// Writes metric depth along z_S into depth_m (width * height, row-major) for the camera pose
  /// X_WS: the nearest surface through each pixel centre, NaN where it is not within [min, max]
  /// depth (as the ray caster: a surface nearer than min occludes what lies behind it). Splits rows
  /// over `threads` threads; the image does not depend on the count.
  void Render(const Eigen::Isometry3d& X_WS, int threads, float* depth_m) const;

 private:
  void RenderRows(const Eigen::Isometry3d& X_SW, const Eigen::Vector3f& camera_W, int row_begin, int row_end,
                  float* depth_m) const;

  CameraIntrinsics intrinsics_;
  float min_range_m_;
  float max_range_m_;
  float max_ray_length_m_;  // the longest ray that can return a depth within range: the corner's
  WorldTriangles triangles_;
  std::vector<Eigen::Vector4f> spheres_W_;  // centre, radius
};

}  // namespace mavex::depth_camera
