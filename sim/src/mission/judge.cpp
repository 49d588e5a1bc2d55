#include "mavex/sim/mission/judge.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace mavex::sim {

void ClearanceJudge::Point(const Eigen::Vector3d& p_W, double t_s) {
  const double d = world_.DistanceToSurface(p_W, kHorizonM);
  min_clearance_m_ = std::min(min_clearance_m_, d);
  const bool colliding = d < body_radius_m_;
  if (colliding && !colliding_) {
    events_.push_back(
        nlohmann::ordered_json{{"t_s", t_s}, {"position_m", {p_W.x(), p_W.y(), p_W.z()}}, {"clearance_m", d}});
  }
  colliding_ = colliding;
}

void ClearanceJudge::Segment(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double t0_s, double t1_s) {
  const int n = std::max(1, static_cast<int>(std::ceil((b_W - a_W).norm() / kStepM)));
  for (int i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    Point(a_W + s * (b_W - a_W), t0_s + s * (t1_s - t0_s));
  }
}

Judge::Judge(const GroundTruth& truth, const MeshWorld& world, const SensorSpecs& sensor, const VehicleSpecs& vehicle,
             double map_resolution_m, const MetricsConfig& metrics, const JudgeSetup& setup)
    : truth_(truth),
      explored_(truth, 3.0 * map_resolution_m),
      faces_(truth, world, CameraModel{sensor.intrinsics, sensor.min_range_m, sensor.max_range_m},
             FaceObservationOptions{metrics.max_incidence_deg, static_cast<double>(metrics.min_face_pixels)}),
      clearance_(world, vehicle.body_radius_m) {
  ObservableOptions poses;
  poses.min_z_m = setup.sampling_min_z_m;
  poses.max_z_m = setup.sampling_max_z_m;
  poses.planning_radius_m = setup.planning_radius_m;
  poses.stride_m = metrics.observable_stride_m;
  poses.yaws = metrics.observable_yaws;
  poses.X_BS = sensor.X_BS;
  poses.cancel = setup.cancel;
  observable_ = FindObservableFaces(truth, world, faces_.camera(), faces_.options(), poses);
  faces_.SetObservable(observable_.observable);
}

void Judge::ObserveFaces(const DepthFrame& frame, bool beside) {
  faces_task_.Wait();
  const auto observe = [this, X_WS = frame.X_WS] {
    const auto start = std::chrono::steady_clock::now();
    faces_.Observe(X_WS);
    faces_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  };
  if (beside) {
    faces_task_ = WorkerPool::Shared().Async(observe);
  } else {
    observe();
  }
}

void Judge::Frame(const Map& map, const DepthFrame& frame, double t_s) {
  const auto start = std::chrono::steady_clock::now();
  explored_.Update(map, frame);
  wall_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  faces_task_.Wait();
  const double fraction = explored_fraction();
  if (!time_to_90_ && fraction >= 0.90) time_to_90_ = t_s;
  if (!time_to_95_ && fraction >= 0.95) time_to_95_ = t_s;
}

double Judge::explored_volume_m3() const { return explored_.explored() * std::pow(truth_.resolution_m(), 3); }

double Judge::explored_fraction() const {
  return truth_.explorable_voxels() ? static_cast<double>(explored_.explored()) / truth_.explorable_voxels() : 0.0;
}

}  // namespace mavex::sim
