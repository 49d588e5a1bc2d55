// Plugin glue: the `multirotor` Vehicle over MultirotorModel.
#include "mavex/core/plugin.h"
#include "mavex/core/vehicle.h"
#include "multirotor_model.h"

namespace mavex::multirotor {
namespace {

// A MAV's radii are well under this; larger ones only blow up the start's free sphere (twice the
// safety radius) and every planner's collision checks.
constexpr double kMaxRadiusM = 5.0;

struct MultirotorConfig {
  double max_speed_mps = 1.5;
  double max_yaw_rate_radps = 0.75;
  double safety_radius_m = 0.5;
  double body_radius_m = 0.2;
  template <class V>
  void Visit(V& v) {
    v("max_speed_mps", max_speed_mps, "top speed v_max, m/s").Positive();
    v("max_yaw_rate_radps", max_yaw_rate_radps, "top yaw rate w_max, rad/s").Positive();
    v("safety_radius_m", safety_radius_m, "clearance planners keep from obstacles, m").Within(0.0, kMaxRadiusM);
    v("body_radius_m", body_radius_m, "radius of the body for collision judging, m (<= safety_radius_m)")
        .Within(0.0, kMaxRadiusM);
  }
  void Validate(Rules& rules) const {
    rules.Check(body_radius_m <= safety_radius_m, "body_radius_m",
                "must not exceed safety_radius_m (" + FormatNumber(safety_radius_m) + ")");
  }
};

VehicleSpecs ToSpecs(const MultirotorConfig& c) {
  return VehicleSpecs{c.max_speed_mps, c.max_yaw_rate_radps, c.safety_radius_m, c.body_radius_m};
}

class MultirotorVehicle final : public Vehicle {
 public:
  MultirotorVehicle(const MultirotorConfig& config, const Context&)
      : Vehicle(ToSpecs(config)), model_(ToSpecs(config)) {}

 private:
  void DoReset(const Pose& start_W) override { model_.Reset(start_W); }
  void DoFollow(const Path& path_W) override { model_.Follow(path_W); }
  VehicleStep DoAdvance(double dt_s) override { return model_.Advance(dt_s); }
  std::optional<Pose> DoPoseAfter(double dt_s) const override {
    MultirotorModel ahead = model_;  // value semantics: the same step on a copy
    return ahead.Advance(dt_s).pose_W;
  }
  const Pose& DoPose() const override { return model_.pose(); }
  bool DoIdle() const override { return model_.idle(); }
  std::size_t DoNextWaypoint() const override { return model_.next_waypoint(); }
  double DoSegmentTimeS(const Pose& a_W, const Pose& b_W) const override { return model_.SegmentTime(a_W, b_W); }

  MultirotorModel model_;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddVehicle<MultirotorVehicle, MultirotorConfig>(
      "multirotor", "kinematic multirotor [x y z yaw] flying polylines at v_max and w_max");
}

}  // namespace
}  // namespace mavex::multirotor

MAVEX_PLUGIN_LIBRARY(mavex::multirotor::RegisterPlugins)
