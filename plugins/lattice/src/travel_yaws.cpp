// Yaws along a path: travel_yaws.h.
#include "travel_yaws.h"

#include <cmath>

namespace mavex::lattice {

YawArc IntersectYawArcs(const YawArc& a, const YawArc& b) {
  if (b.half_width_rad >= M_PI) return a;
  if (a.half_width_rad >= M_PI) return b;
  // On the line of yaws relative to a's centre, a is [-w_a, w_a] and b one of its 2 pi copies.
  const double d = WrapAngle(b.centre_rad - a.centre_rad);
  double lo = 0.0, hi = -1.0;
  for (int k = -1; k <= 1; ++k) {
    const double l = std::max(-a.half_width_rad, d + 2.0 * M_PI * k - b.half_width_rad);
    const double h = std::min(a.half_width_rad, d + 2.0 * M_PI * k + b.half_width_rad);
    if (h - l > hi - lo) lo = l, hi = h;
  }
  if (hi < lo) return {WrapAngle(a.centre_rad + std::copysign(a.half_width_rad, d)), 0.0};
  return {WrapAngle(a.centre_rad + 0.5 * (lo + hi)), 0.5 * (hi - lo)};
}

double NearestYawIn(const YawArc& arc, double yaw_rad) {
  const double d = WrapAngle(yaw_rad - arc.centre_rad);
  if (std::abs(d) <= arc.half_width_rad) return WrapAngle(yaw_rad);
  return WrapAngle(arc.centre_rad + std::copysign(arc.half_width_rad, d));
}

void AssignTravelYaws(Path& path_W, const Eigen::Vector3d& look_at_W, double turn_rad_per_m) {
  auto& w = path_W.waypoints_W;
  if (w.empty()) return;
  const Eigen::Vector3d look = look_at_W - w.back().position_W;
  const bool looks = look.head<2>().norm() > 0.1;
  // The goal's yaw: facing look_at_W, else along the last segment that moves horizontally.
  double goal_yaw = w.front().yaw_rad, remaining_m = 0.0;
  for (std::size_t i = 1; i < w.size(); ++i) {
    const Eigen::Vector3d d = w[i].position_W - w[i - 1].position_W;
    remaining_m += d.norm();
    if (d.head<2>().norm() > 1e-6) goal_yaw = std::atan2(d.y(), d.x());
  }
  if (looks) goal_yaw = std::atan2(look.y(), look.x());
  for (std::size_t i = 1; i < w.size(); ++i) {
    const Eigen::Vector3d d = w[i].position_W - w[i - 1].position_W;
    const double travel = d.head<2>().norm() > 1e-6 ? std::atan2(d.y(), d.x()) : w[i - 1].yaw_rad;
    if (turn_rad_per_m <= 0.0 || i + 1 == w.size()) {
      w[i].yaw_rad = travel;
      continue;
    }
    const double step_m = d.norm();
    remaining_m -= step_m;
    const YawArc reach =
        IntersectYawArcs({w[i - 1].yaw_rad, turn_rad_per_m * step_m}, {goal_yaw, turn_rad_per_m * remaining_m});
    w[i].yaw_rad = NearestYawIn(reach, travel);
  }
  if (looks) w.back().yaw_rad = goal_yaw;
}

}  // namespace mavex::lattice
