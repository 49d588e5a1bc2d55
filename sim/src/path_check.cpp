#include "mavex/sim/path_check.h"

#include <algorithm>

namespace mavex::sim {

double FreeRadiusM(const Map& map, const Eigen::Vector3d& p_W, double radius_m) {
  if (map.IsSphereFree(p_W, radius_m, UnknownSpace::kFree)) return radius_m;
  double lo = 0.0, hi = radius_m;
  for (int i = 0; i < 6; ++i) {
    const double mid = 0.5 * (lo + hi);
    (map.IsSphereFree(p_W, mid, UnknownSpace::kFree) ? lo : hi) = mid;
  }
  return lo;
}

std::optional<double> LeavingRadiusM(const Map& map, const Eigen::Vector3d& p_W, double radius_m) {
  if (map.IsSphereFree(p_W, radius_m, UnknownSpace::kFree)) return std::nullopt;
  return std::max(0.0, FreeRadiusM(map, p_W, radius_m) - 0.25 * map.specs().resolution_m);
}

std::optional<double> CorridorRadiusM(double radius_m, double tracking_error_m, double body_radius_m,
                                      double resolution_m) {
  if (!(tracking_error_m > 0.0)) return std::nullopt;
  return std::max(radius_m - tracking_error_m, SphereRadiusForClearance(body_radius_m, resolution_m));
}

bool PathAheadBlocked(const Map& map, const Path& path, std::size_t next, const Eigen::Vector3d& position_W,
                      double radius_m, double reach_m, std::optional<double> leave_radius_m,
                      std::optional<double> from_radius_m) {
  Eigen::Vector3d a = position_W;
  for (std::size_t i = next; i < path.size(); ++i) {
    const Eigen::Vector3d& b = path.waypoints_W[i].position_W;
    double r = i == next ? std::min(radius_m, from_radius_m.value_or(radius_m)) : radius_m;
    if (leave_radius_m && i == 1 && i == next && !map.IsSphereFree(a, r, UnknownSpace::kFree)) r = *leave_radius_m;
    if (!map.IsSweptSphereFree(a, b, r, UnknownSpace::kFree)) return true;
    if ((b - position_W).norm() > reach_m) break;
    a = b;
  }
  return false;
}

Path TurnInPlace(const Pose& pose_W) {
  Path path;
  for (int i = 0; i <= 3; ++i) path.waypoints_W.emplace_back(pose_W.position_W, pose_W.yaw_rad + i * 2.0 * M_PI / 3.0);
  return path;
}

}  // namespace mavex::sim
