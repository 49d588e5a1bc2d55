#include "multirotor_model.h"

#include <algorithm>

namespace mavex::multirotor {

MultirotorModel::MultirotorModel(const VehicleSpecs& specs) : specs_(specs) {}

double MultirotorModel::SegmentTime(const Pose& a_W, const Pose& b_W) const {
  const double translation_s = (b_W.position_W - a_W.position_W).norm() / specs_.max_speed_mps;
  const double rotation_s = YawDistance(a_W.yaw_rad, b_W.yaw_rad) / specs_.max_yaw_rate_radps;
  return std::max(translation_s, rotation_s);
}

void MultirotorModel::Reset(const Pose& start_W) {
  pose_ = start_W;
  pose_.yaw_rad = WrapAngle(pose_.yaw_rad);
  path_ = Path{};
  next_ = 0;
  segment_elapsed_s_ = 0.0;
}

void MultirotorModel::Follow(const Path& path_W) {
  path_ = path_W;
  next_ = 0;
  segment_start_ = pose_;
  segment_elapsed_s_ = 0.0;
}

VehicleStep MultirotorModel::Advance(double dt_s) {
  VehicleStep step;
  double remaining_s = dt_s;
  while (remaining_s > 0.0 && !idle()) {
    const Pose& target = path_.waypoints_W[next_];
    const double duration_s = SegmentTime(segment_start_, target);
    const double left_s = duration_s - segment_elapsed_s_;
    const Eigen::Vector3d before = pose_.position_W;
    if (left_s <= remaining_s) {  // reach the waypoint within this step
      pose_ = target;
      pose_.yaw_rad = WrapAngle(target.yaw_rad);
      remaining_s -= std::max(left_s, 0.0);
      ++next_;
      segment_start_ = pose_;
      segment_elapsed_s_ = 0.0;
    } else {
      segment_elapsed_s_ += remaining_s;
      remaining_s = 0.0;
      const double s = segment_elapsed_s_ / duration_s;
      pose_.position_W = segment_start_.position_W + s * (target.position_W - segment_start_.position_W);
      pose_.yaw_rad = WrapAngle(segment_start_.yaw_rad + s * WrapAngle(target.yaw_rad - segment_start_.yaw_rad));
    }
    step.distance_m += (pose_.position_W - before).norm();
  }
  step.pose_W = pose_;
  step.elapsed_s = dt_s - remaining_s;
  step.path_done = idle();
  return step;
}

}  // namespace mavex::multirotor
