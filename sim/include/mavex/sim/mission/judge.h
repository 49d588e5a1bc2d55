#pragma once
// The mission's judge (DESIGN §6): what a run achieved, measured against the ground truth, which
// the planners never see: explored volume, surface faces observed (of all and of the
// observable), and the vehicle's clearance from the mesh along everything it flew.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "mavex/core/map.h"
#include "mavex/core/parallel.h"
#include "mavex/core/sensor.h"
#include "mavex/core/vehicle.h"
#include "mavex/sim/experiment.h"
#include "mavex/sim/ground_truth.h"
#include "mavex/sim/mesh_world.h"

namespace mavex::sim {

/// Distance from the vehicle centre to the mesh along every flown segment, sampled at most 2 cm
/// apart; a collision is an entry into distance < body radius (one event per entry).
class ClearanceJudge {
 public:
  ClearanceJudge(const MeshWorld& world, double body_radius_m) : world_(world), body_radius_m_(body_radius_m) {}

  void Point(const Eigen::Vector3d& p_W, double t_s);
  /// The segment a -> b flown from t0 to t1 (a itself was judged before).
  void Segment(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double t0_s, double t1_s);
  double min_clearance_m() const { return min_clearance_m_; }  // +inf before any point
  /// [{t_s, position_m, clearance_m}] at each entry into collision.
  const nlohmann::ordered_json& events() const { return events_; }

 private:
  static constexpr double kStepM = 0.02;
  static constexpr double kHorizonM = 1e3;
  const MeshWorld& world_;
  double body_radius_m_;
  double min_clearance_m_ = std::numeric_limits<double>::infinity();
  bool colliding_ = false;
  nlohmann::ordered_json events_ = nlohmann::ordered_json::array();
};

/// Where the judge's observable faces come from: the sampling band and the vehicle's planning
/// radius bound the poses a planner could take.
struct JudgeSetup {
  double sampling_min_z_m = 0.0, sampling_max_z_m = 0.0;
  double planning_radius_m = 0.5;
  const std::atomic<bool>* cancel = nullptr;  // ends the observable faces' search (Ctrl-C)
};

class Judge {
 public:
  /// Finds the observable faces at once (FindObservableFaces: the costly part).
  Judge(const GroundTruth& truth, const MeshWorld& world, const SensorSpecs& sensor, const VehicleSpecs& vehicle,
        double map_resolution_m, const MetricsConfig& metrics, const JudgeSetup& setup);

  /// The vehicle at its start (t = 0).
  void Start(const Eigen::Vector3d& p_W) { clearance_.Point(p_W, 0.0); }
  /// A step flown from a to b between t0 and t1.
  void Flown(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double t0_s, double t1_s) {
    clearance_.Segment(a_W, b_W, t0_s, t1_s);
  }
  /// The faces a frame observes (its pose alone), on a worker of the process's pool when
  /// `beside`: while the map integrates the frame. Frame() and what reads the faces wait for them.
  void ObserveFaces(const DepthFrame& frame, bool beside);
  /// A frame the map has integrated, taken at t: explored voxels, times to 90 / 95 %; waits for
  /// its faces.
  void Frame(const Map& map, const DepthFrame& frame, double t_s);

  std::int64_t explored_voxels() const { return explored_.explored(); }
  double explored_volume_m3() const;
  double explored_fraction() const;
  const std::optional<double>& time_to_90_s() const { return time_to_90_; }
  const std::optional<double>& time_to_95_s() const { return time_to_95_; }
  const FaceObserver& faces() const {
    faces_task_.Wait();
    return faces_;
  }
  const ObservableFaces& observable() const { return observable_; }
  const ClearanceJudge& clearance() const { return clearance_; }
  const GroundTruth& truth() const { return truth_; }
  /// The explored count from scratch (a check of the incremental one).
  std::int64_t Recount(const Map& map) const { return explored_.Recount(map); }
  double wall_ms() const {  // in Frame() and ObserveFaces()
    faces_task_.Wait();
    return wall_ms_ + faces_ms_;
  }

 private:
  const GroundTruth& truth_;
  ExploredCounter explored_;
  FaceObserver faces_;
  ObservableFaces observable_;
  ClearanceJudge clearance_;
  std::optional<double> time_to_90_, time_to_95_;
  double wall_ms_ = 0.0, faces_ms_ = 0.0;  // apart: the faces may be observed on another thread
  mutable WorkerPool::Task faces_task_;    // last: destroyed first, waiting for the faces
};

}  // namespace mavex::sim
