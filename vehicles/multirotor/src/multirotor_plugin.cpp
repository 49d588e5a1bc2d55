// Plugin glue: the `multirotor` Vehicle over MultirotorModel, or DynamicModel with `dynamics:`.
#include <variant>

#include "dynamic_model.h"
#include "mavex/core/plugin.h"
#include "mavex/core/vehicle.h"
#include "multirotor_model.h"

namespace mavex::multirotor {
namespace {

// A MAV's radii are well under this; larger ones only blow up the start's free sphere (twice the
// safety radius) and every planner's collision checks.
constexpr double kMaxRadiusM = 5.0;

// Off (absent): the kinematic model. Defaults: a_max as FUEL's (Zhou et al. 2021), a jerk that
// reaches it in 0.5 s, a position loop of 1 Hz critically damped.
struct DynamicsConfig {
  double max_accel_mps2 = 2.0;
  double max_jerk_mps3 = 4.0;
  double max_yaw_accel_radps2 = 1.5;
  double corner_deviation_m = 0.05;
  double tracking_frequency_hz = 1.0;
  double tracking_damping = 1.0;
  double tracking_max_accel_mps2 = 4.0;
  double gust_accel_mps2 = 0.0;
  double gust_time_s = 2.0;
  template <class V>
  void Visit(V& v) {
    v("max_accel_mps2", max_accel_mps2, "acceleration limit a_max of the reference, m/s^2").Positive();
    v("max_jerk_mps3", max_jerk_mps3, "jerk limit j_max of the reference, m/s^3").Positive();
    v("max_yaw_accel_radps2", max_yaw_accel_radps2, "yaw acceleration limit of the reference, rad/s^2").Positive();
    v("corner_deviation_m", corner_deviation_m,
      "a corner is passed at the speed that flies an arc this far from it at a_max, m")
        .Within(0.0, 1.0);
    v("tracking_frequency_hz", tracking_frequency_hz, "natural frequency of the position loop, Hz").Within(0.05, 20.0);
    v("tracking_damping", tracking_damping, "damping ratio of the position loop").Within(0.1, 5.0);
    v("tracking_max_accel_mps2", tracking_max_accel_mps2,
      "cap on the controller's commanded acceleration, m/s^2 (>= max_accel_mps2)")
        .Positive();
    v("gust_accel_mps2", gust_accel_mps2, "standard deviation of the gusts' acceleration per axis, m/s^2 (0: calm)")
        .AtLeast(0.0);
    v("gust_time_s", gust_time_s, "correlation time of the gusts, s").Positive();
  }
  void Validate(Rules& rules) const {
    rules.Check(tracking_max_accel_mps2 >= max_accel_mps2, "tracking_max_accel_mps2",
                "must be at least max_accel_mps2 (" + FormatLimit(max_accel_mps2) + ")");
  }
};

struct MultirotorConfig {
  double max_speed_mps = 1.5;
  double max_yaw_rate_radps = 0.75;
  double safety_radius_m = 0.5;
  double body_radius_m = 0.2;
  std::optional<DynamicsConfig> dynamics;
  template <class V>
  void Visit(V& v) {
    v("max_speed_mps", max_speed_mps, "top speed v_max, m/s").Positive();
    v("max_yaw_rate_radps", max_yaw_rate_radps, "top yaw rate w_max, rad/s").Positive();
    v("safety_radius_m", safety_radius_m, "clearance planners keep from obstacles, m").Within(0.0, kMaxRadiusM);
    v("body_radius_m", body_radius_m, "radius of the body for collision judging, m (<= safety_radius_m)")
        .Within(0.0, kMaxRadiusM);
    v("dynamics", dynamics, "acceleration, jerk and yaw limits, a tracking controller and gusts (absent: kinematic)");
  }
  void Validate(Rules& rules) const {
    rules.Check(body_radius_m <= safety_radius_m, "body_radius_m",
                "must not exceed safety_radius_m (" + FormatNumber(safety_radius_m) + ")");
  }
};

VehicleSpecs ToSpecs(const MultirotorConfig& c) {
  VehicleSpecs specs{c.max_speed_mps, c.max_yaw_rate_radps, c.safety_radius_m, c.body_radius_m};
  if (c.dynamics) specs.max_accel_mps2 = c.dynamics->max_accel_mps2;
  return specs;
}

using Model = std::variant<MultirotorModel, DynamicModel>;

Model MakeModel(const MultirotorConfig& c, const Context& context) {
  if (!c.dynamics) return MultirotorModel(ToSpecs(c));
  const DynamicsConfig& d = *c.dynamics;
  return DynamicModel(DynamicLimits{c.max_speed_mps, c.max_yaw_rate_radps, d.max_accel_mps2, d.max_jerk_mps3,
                                    d.max_yaw_accel_radps2, d.corner_deviation_m},
                      TrackingParams{d.tracking_frequency_hz, d.tracking_damping, d.tracking_max_accel_mps2,
                                     d.gust_accel_mps2, d.gust_time_s},
                      context.PluginSeed());
}

class MultirotorVehicle final : public Vehicle {
 public:
  MultirotorVehicle(const MultirotorConfig& config, const Context& context)
      : Vehicle(ToSpecs(config)), model_(MakeModel(config, context)) {}

 private:
  template <class F>
  decltype(auto) With(F&& f) const {
    return std::visit(std::forward<F>(f), model_);
  }
  template <class F>
  decltype(auto) With(F&& f) {
    return std::visit(std::forward<F>(f), model_);
  }
  void DoReset(const Pose& start_W) override {
    With([&](auto& m) { m.Reset(start_W); });
  }
  void DoFollow(const Path& path_W) override {
    With([&](auto& m) { m.Follow(path_W); });
  }
  VehicleStep DoAdvance(double dt_s) override {
    return With([&](auto& m) { return m.Advance(dt_s); });
  }
  std::optional<Pose> DoPoseAfter(double dt_s) const override {
    Model ahead = model_;  // value semantics: the same step on a copy
    return std::visit([&](auto& m) { return m.Advance(dt_s).pose_W; }, ahead);
  }
  const Pose& DoPose() const override {
    return With([](const auto& m) -> const Pose& { return m.pose(); });
  }
  Eigen::Vector3d DoVelocity() const override {
    const auto* dynamic = std::get_if<DynamicModel>(&model_);
    return dynamic ? dynamic->velocity() : Eigen::Vector3d::Zero();
  }
  double DoTrackingErrorM() const override {
    const auto* dynamic = std::get_if<DynamicModel>(&model_);
    return dynamic ? dynamic->tracking_error_m() : 0.0;
  }
  bool DoIdle() const override {
    return With([](const auto& m) { return m.idle(); });
  }
  std::size_t DoNextWaypoint() const override {
    return With([](const auto& m) { return m.next_waypoint(); });
  }
  double DoSegmentTimeS(const Pose& a_W, const Pose& b_W) const override {
    return With([&](const auto& m) { return m.SegmentTime(a_W, b_W); });
  }
  double DoPathTimeS(const Path& path_W, const Eigen::Vector3d& start_velocity_W) const override {
    const auto* dynamic = std::get_if<DynamicModel>(&model_);
    return dynamic ? dynamic->PathTime(path_W, start_velocity_W) : Vehicle::DoPathTimeS(path_W, start_velocity_W);
  }

  Model model_;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddVehicle<MultirotorVehicle, MultirotorConfig>(
      "multirotor",
      "multirotor [x y z yaw]: kinematic polylines at v_max and w_max, or with `dynamics:` a jerk-limited "
      "reference flown through a tracking controller");
}

}  // namespace
}  // namespace mavex::multirotor

MAVEX_PLUGIN_LIBRARY(mavex::multirotor::RegisterPlugins)
