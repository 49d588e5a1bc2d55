#include "dynamic_model.h"

#include <algorithm>
#include <cmath>

namespace mavex::multirotor {
namespace {

constexpr double kMaxSubstepS = 0.005;

// A standard normal from the generator's bits (Box-Muller): the same on every standard library.
double Normal(std::mt19937_64& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(rng() >> 11) * 0x1.0p-53;          // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

Eigen::Vector3d CapNorm(const Eigen::Vector3d& v, double cap) {
  const double n = v.norm();
  return n > cap ? Eigen::Vector3d(v * (cap / n)) : v;
}

}  // namespace

DynamicModel::DynamicModel(const DynamicLimits& limits, const TrackingParams& tracking, std::uint64_t seed)
    : limits_(limits),
      tracking_(tracking),
      kp_(std::pow(2.0 * M_PI * tracking.frequency_hz, 2)),
      kd_(2.0 * tracking.damping * 2.0 * M_PI * tracking.frequency_hz),
      rng_(seed) {}

double DynamicModel::SegmentTime(const Pose& a_W, const Pose& b_W) const {
  return std::max(RestToRestTimeS((b_W.position_W - a_W.position_W).norm(), limits_),
                  YawTurnTimeS(WrapAngle(b_W.yaw_rad - a_W.yaw_rad), limits_));
}

double DynamicModel::PathTime(const Path& path_W, const Eigen::Vector3d& start_velocity_W) const {
  if (path_W.empty()) return 0.0;
  return Trajectory(path_W.waypoints_W.front(), start_velocity_W, path_W, limits_).DurationS();
}

void DynamicModel::Reset(const Pose& start_W) {
  pose_ = Pose(start_W.position_W, WrapAngle(start_W.yaw_rad));
  velocity_W_.setZero();
  gust_W_.setZero();
  reference_ = Trajectory(pose_);
  t_s_ = 0.0;
  following_ = false;
  path_size_ = 0;
}

void DynamicModel::Follow(const Path& path_W) {
  reference_ = Trajectory(pose_, velocity_W_, path_W, limits_);
  t_s_ = 0.0;
  following_ = !path_W.empty();
  path_size_ = path_W.size();
}

Eigen::Vector3d DynamicModel::Accel(const ReferenceState& r, const Eigen::Vector3d& p, const Eigen::Vector3d& v) const {
  const Eigen::Vector3d command = r.accel_W + kp_ * (r.position_W - p) + kd_ * (r.velocity_W - v);
  return CapNorm(command, tracking_.max_accel_mps2) + gust_W_;
}

void DynamicModel::StepGust(double h_s) {
  if (tracking_.gust_accel_mps2 <= 0.0) return;
  const double keep = std::exp(-h_s / tracking_.gust_time_s);
  const double spread = tracking_.gust_accel_mps2 * std::sqrt(1.0 - keep * keep);
  for (int axis = 0; axis < 3; ++axis) gust_W_[axis] = keep * gust_W_[axis] + spread * Normal(rng_);
}

VehicleStep DynamicModel::Advance(double dt_s) {
  VehicleStep step;
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt_s / kMaxSubstepS)));
  const double h = dt_s / substeps;
  Eigen::Vector3d p = pose_.position_W, v = velocity_W_;
  ReferenceState end = reference_.At(t_s_);  // each substep starts where the last one's reference ended
  for (int i = 0; i < substeps; ++i) {
    StepGust(h);
    const double t = t_s_;
    const ReferenceState start = end, middle = reference_.At(t + 0.5 * h);
    end = reference_.At(t + h);
    const Eigen::Vector3d a1 = Accel(start, p, v);
    const Eigen::Vector3d v2 = v + 0.5 * h * a1, a2 = Accel(middle, p + 0.5 * h * v, v2);
    const Eigen::Vector3d v3 = v + 0.5 * h * a2, a3 = Accel(middle, p + 0.5 * h * v2, v3);
    const Eigen::Vector3d v4 = v + h * a3, a4 = Accel(end, p + h * v3, v4);
    // The speed and each substep's displacement within v_max (the controller's speed limit).
    const Eigen::Vector3d moved = CapNorm((h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4), limits_.max_speed_mps * h);
    v = CapNorm(v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4), limits_.max_speed_mps);
    p += moved;
    step.distance_m += moved.norm();
    t_s_ = t + h;
  }
  pose_ = Pose(p, end.yaw_rad);
  velocity_W_ = v;
  if (following_ && t_s_ >= reference_.DurationS()) following_ = false;
  step.pose_W = pose_;
  step.elapsed_s = dt_s;
  step.path_done = !following_;
  return step;
}

}  // namespace mavex::multirotor
