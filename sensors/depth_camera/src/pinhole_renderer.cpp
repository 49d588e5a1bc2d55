#include "pinhole_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mavex/core/parallel.h"

namespace mavex::depth_camera {

PinholeRenderer::PinholeRenderer(const CameraIntrinsics& intrinsics, double min_range_m, double max_range_m)
    : intrinsics_(intrinsics),
      min_range_m_(static_cast<float>(min_range_m)),
      max_range_m_(static_cast<float>(max_range_m)) {
  const int w = intrinsics.width_px, h = intrinsics.height_px;
  directions_S_.reserve(static_cast<std::size_t>(w) * h);
  depth_per_length_.reserve(static_cast<std::size_t>(w) * h);
  float smallest_z = 1.0f;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d ray((u + 0.5 - intrinsics.cx_px) / intrinsics.fx_px,
                                (v + 0.5 - intrinsics.cy_px) / intrinsics.fy_px, 1.0);
      const Eigen::Vector3d unit = ray.normalized();
      directions_S_.push_back(unit.cast<float>());
      depth_per_length_.push_back(static_cast<float>(unit.z()));
      smallest_z = std::min(smallest_z, static_cast<float>(unit.z()));
    }
  }
  max_ray_length_m_ = max_range_m_ / smallest_z * 1.0001f;
}

void PinholeRenderer::RenderRows(const World& world, const Eigen::Isometry3d& X_WS, int row_begin, int row_end,
                                 float* depth_m) const {
  const int w = intrinsics_.width_px;
  const Eigen::Matrix3f R_WS = X_WS.linear().cast<float>();
  const std::vector<Eigen::Vector3f> origins(static_cast<std::size_t>(w), X_WS.translation().cast<float>());
  std::vector<Eigen::Vector3f> directions(static_cast<std::size_t>(w));
  std::vector<float> lengths(static_cast<std::size_t>(w));
  for (int v = row_begin; v < row_end; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * w;
    for (int u = 0; u < w; ++u) directions[u] = R_WS * directions_S_[row + u];
    world.CastRays(origins.data(), directions.data(), static_cast<std::size_t>(w), 0.0f, max_ray_length_m_,
                   lengths.data());
    for (int u = 0; u < w; ++u) {
      const float depth = lengths[u] * depth_per_length_[row + u];
      depth_m[row + u] =
          depth >= min_range_m_ && depth <= max_range_m_ ? depth : std::numeric_limits<float>::quiet_NaN();
    }
  }
}

void PinholeRenderer::Render(const World& world, const Eigen::Isometry3d& X_WS, int threads, float* depth_m) const {
  const int h = intrinsics_.height_px;
  ForBands(h, threads, [&](int begin, int end) { RenderRows(world, X_WS, begin, end, depth_m); });
}

}  // namespace mavex::depth_camera
