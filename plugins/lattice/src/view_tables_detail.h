#pragma once
// ViewTables' private helpers, shared by its three source files (building, cache files, gain).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "mavex/core/types.h"

namespace mavex::lattice::view_tables_detail {

constexpr char kMagic[8] = {'M', 'A', 'V', 'E', 'X', 'V', 'T', '1'};
constexpr std::uint32_t kFormat = 3;

inline double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// FNV-1a over 8-byte words (then the tail bytes): a checksum of the cache files and the hash of
// their keys, fast enough to check 100 MB in a fraction of the 1 s load budget.
inline std::uint64_t Fnv1a(const char* data, std::size_t n, std::uint64_t h = 1469598103934665603ULL) {
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, data + i, 8);
    h = (h ^ w) * 1099511628211ULL;
  }
  for (; i < n; ++i) h = (h ^ static_cast<unsigned char>(data[i])) * 1099511628211ULL;
  return h;
}

inline Eigen::Vector3d Centre(const Eigen::Vector3i& v, double r) {
  return (v.cast<double>().array() + 0.5).matrix() * r;
}

// The voxels the ray from c to the centre of w crosses (Amanatides-Woo), in order, after c's own
// voxel and before w: `visit(voxel)` returns false to stop. The one traversal of the tables and
// of the brute-force reference.
template <class Visit>
void Traverse(const Eigen::Vector3d& c, const Eigen::Vector3i& w, double r, Visit&& visit) {
  const Eigen::Vector3d d = Centre(w, r) - c;
  Eigen::Vector3i v = (c / r).array().floor().cast<int>(), step;
  Eigen::Vector3d t_max, t_delta;
  for (int i = 0; i < 3; ++i) {
    step[i] = d[i] > 0 ? 1 : (d[i] < 0 ? -1 : 0);
    t_max[i] = step[i] ? ((v[i] + (step[i] > 0 ? 1 : 0)) * r - c[i]) / d[i] : 1e300;
    t_delta[i] = step[i] ? r / std::abs(d[i]) : 1e300;
  }
  while (v != w) {
    int axis = 0;
    if (t_max[1] < t_max[axis]) axis = 1;
    if (t_max[2] < t_max[axis]) axis = 2;
    if (t_max[axis] >= 1.0) return;  // the centre comes first (only by rounding)
    v[axis] += step[axis];
    t_max[axis] += t_delta[axis];
    if (v == w || !visit(v)) return;
  }
}

// The camera of a heading in the frame of the lattice point's voxel (voxel 0 = [0, r)^3).
struct Camera {
  Eigen::Isometry3d X_LS, X_SL;
  const CameraIntrinsics* k;
  double near_m, far_m;
  Eigen::Vector3d centre() const { return X_LS.translation(); }
  bool Contains(const Eigen::Vector3d& q) const {
    const Eigen::Vector3d p = X_SL * q;
    if (!(p.z() >= near_m && p.z() <= far_m)) return false;
    const double u = k->fx_px * p.x() / p.z() + k->cx_px, v = k->fy_px * p.y() / p.z() + k->cy_px;
    return u >= 0.0 && u <= k->width_px && v >= 0.0 && v <= k->height_px;
  }
  // Image coordinates, false behind the camera.
  bool Project(const Eigen::Vector3d& q, Eigen::Vector2d* uv) const {
    const Eigen::Vector3d p = X_SL * q;
    if (p.z() <= 1e-9) return false;
    *uv = Eigen::Vector2d(k->fx_px * p.x() / p.z() + k->cx_px, k->fy_px * p.y() / p.z() + k->cy_px);
    return true;
  }
  // Voxel box holding the frustum.
  void Box(double r, Eigen::Vector3i* lo, Eigen::Vector3i* hi) const {
    Eigen::Vector3d mn = Eigen::Vector3d::Constant(1e300), mx = -mn;
    for (double z : {near_m, far_m}) {
      for (double u : {0.0, static_cast<double>(k->width_px)}) {
        for (double v : {0.0, static_cast<double>(k->height_px)}) {
          const Eigen::Vector3d q =
              X_LS * Eigen::Vector3d((u - k->cx_px) / k->fx_px * z, (v - k->cy_px) / k->fy_px * z, z);
          mn = mn.cwiseMin(q);
          mx = mx.cwiseMax(q);
        }
      }
    }
    *lo = (mn / r).array().floor().cast<int>();
    *hi = (mx / r).array().floor().cast<int>();
  }
};

}  // namespace mavex::lattice::view_tables_detail
