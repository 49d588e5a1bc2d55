#include "mavex/core/types.h"

#include <cmath>

namespace mavex {

bool Pose::IsFinite() const { return position_W.allFinite() && std::isfinite(yaw_rad); }

Eigen::Isometry3d Pose::ToIsometry() const {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WB.translation() = position_W;
  return X_WB;
}

double WrapAngle(double angle_rad) {
  double wrapped = std::remainder(angle_rad, 2.0 * M_PI);  // [-pi, pi]
  if (wrapped <= -M_PI) wrapped += 2.0 * M_PI;
  return wrapped;
}

double YawDistance(double from_rad, double to_rad) { return std::abs(WrapAngle(to_rad - from_rad)); }

double Path::LengthM() const {
  double length = 0.0;
  for (std::size_t i = 1; i < waypoints_W.size(); ++i) {
    length += (waypoints_W[i].position_W - waypoints_W[i - 1].position_W).norm();
  }
  return length;
}

bool Aabb::IsValid() const { return min_W.allFinite() && max_W.allFinite() && (min_W.array() <= max_W.array()).all(); }

bool Aabb::Contains(const Eigen::Vector3d& p_W) const {
  return (p_W.array() >= min_W.array()).all() && (p_W.array() <= max_W.array()).all();
}

double Aabb::VolumeM3() const { return IsValid() ? Size().prod() : 0.0; }

const char* ToString(VoxelState state) {
  switch (state) {
    case VoxelState::kUnknown:
      return "unknown";
    case VoxelState::kFree:
      return "free";
    case VoxelState::kOccupied:
      return "occupied";
  }
  return "invalid";
}

bool CameraIntrinsics::IsValid() const {
  return width_px > 0 && height_px > 0 && std::isfinite(fx_px) && fx_px > 0.0 && std::isfinite(fy_px) && fy_px > 0.0 &&
         std::isfinite(cx_px) && std::isfinite(cy_px);
}

CameraIntrinsics CameraIntrinsics::FromHorizontalFov(int width_px, int height_px, double hfov_rad) {
  CameraIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  k.fy_px = k.fx_px;
  k.cx_px = 0.5 * width_px;
  k.cy_px = 0.5 * height_px;
  return k;
}

}  // namespace mavex
