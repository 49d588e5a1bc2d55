#include "surface_band.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace mavex::maps {

std::vector<float> SurfaceBands(const DepthFrame& frame, double sigma_m, double normal_sigma_m) {
  const CameraIntrinsics& k = frame.intrinsics;
  const int w = k.width_px, h = k.height_px;
  const float sigma = static_cast<float>(sigma_m);
  std::vector<float> band(static_cast<std::size_t>(w) * h, sigma);
  if (normal_sigma_m <= 0.0) return band;
  const float normal_sigma = static_cast<float>(normal_sigma_m);
  const float min_cos = static_cast<float>(std::cos(kMaxBandIncidenceDeg * M_PI / 180.0));
  std::vector<float> mx(static_cast<std::size_t>(w)), my(static_cast<std::size_t>(h));
  for (int u = 0; u < w; ++u) mx[u] = static_cast<float>((u + 0.5 - k.cx_px) / k.fx_px);
  for (int v = 0; v < h; ++v) my[v] = static_cast<float>((v + 0.5 - k.cy_px) / k.fy_px);
  auto valid = [](float d) { return std::isfinite(d) && d > 0.0f; };
  auto point = [&](int u, int v, float d) { return Eigen::Vector3f(d * mx[u], d * my[v], d); };
  // To the neighbour along one image axis whose depth is closer to d, and that depth step;
  // false when neither neighbour is valid.
  auto tangent = [&](int u, int v, float d, int du, int dv, Eigen::Vector3f& t, float& step) {
    step = std::numeric_limits<float>::infinity();
    for (const int s : {-1, 1}) {
      const int un = u + s * du, vn = v + s * dv;
      if (un < 0 || vn < 0 || un >= w || vn >= h) continue;
      const float dn = frame.At(un, vn);
      if (!valid(dn) || std::abs(dn - d) >= step) continue;
      step = std::abs(dn - d);
      t = point(un, vn, dn) - point(u, v, d);
    }
    return std::isfinite(step);
  };
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const float d = frame.At(u, v);
      Eigen::Vector3f tu, tv;
      float step_u = 0.0f, step_v = 0.0f;
      if (!valid(d) || !tangent(u, v, d, 1, 0, tu, step_u) || !tangent(u, v, d, 0, 1, tv, step_v)) continue;
      const Eigen::Vector3f n = tu.cross(tv);
      const Eigen::Vector3f m(mx[u], my[v], 1.0f);
      const float n_norm = n.norm(), m_norm = m.norm();
      if (!(n_norm > 0.0f)) continue;
      // A point delta off the plane along the normal is delta / |n . m| off it along z.
      const float cos_incidence = std::max(std::abs(n.dot(m)) / (n_norm * m_norm), min_cos);
      // A voxel centre projects anywhere in the pixel, where the surface's depth differs from
      // the pixel centre's by up to half a step on each axis.
      const float slope = 0.5f * std::min(step_u + step_v, d);
      band[static_cast<std::size_t>(v) * w + u] = std::max(sigma, normal_sigma / (cos_incidence * m_norm) + slope);
    }
  }
  return band;
}

}  // namespace mavex::maps
