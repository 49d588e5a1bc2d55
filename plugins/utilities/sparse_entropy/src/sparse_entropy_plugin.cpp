// Plugin glue: the `sparse_entropy` Utility over Raycast360 and the yaw window, with the
// Context's map and sensor (vertical field of view, pitch, range, horizontal field of view).
#include <cmath>

#include "mavex/core/context.h"
#include "mavex/core/plugin.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "sparse_entropy.h"

namespace mavex::sparse_entropy {
namespace {

class SparseEntropy final : public Utility {
 public:
  SparseEntropy(const SparseEntropyConfig& config, const Context& context)
      : Utility(UtilitySpecs{"bits", true, false}), map_(context.map()), X_BS_(context.sensor().specs().X_BS) {
    const SensorSpecs& sensor = context.sensor().specs();
    fan_.width = config.horizontal_rays;
    fan_.height = config.vertical_rays;
    fan_.vfov_rad = sensor.vfov_rad;
    fan_.centre_elevation_rad = std::asin(std::clamp(X_BS_.linear().col(2).z(), -1.0, 1.0));  // optical axis z_S
    fan_.range_m = config.range_m.value_or(sensor.max_range_m);
    columns_ = WindowColumns(fan_, config.window_deg ? *config.window_deg * M_PI / 180.0 : sensor.hfov_rad);
  }

 private:
  UtilityResult DoEvaluate(const UtilityRequest& request) override {
    // From the camera's position on the vehicle; the mount's yaw offset (none on shipped
    // sensors) is left out, the rays go all around anyway.
    const Eigen::Vector3d origin = request.view_W.ToIsometry() * X_BS_.translation();
    const EntropyImage image = Raycast360(map_, origin, fan_);
    const double yaw = request.view_W.yaw_rad;
    const YawWindow window = request.optimise_yaw ? BestWindowWithin(image, columns_, yaw, request.max_turn_rad)
                                                  : WindowAt(image, columns_, yaw);
    return UtilityResult{window.entropy_bits, request.optimise_yaw ? window.yaw_rad : request.view_W.yaw_rad};
  }

  const Map& map_;
  Eigen::Isometry3d X_BS_;
  RayFan fan_;
  int columns_ = 9;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddUtility<SparseEntropy, SparseEntropyConfig>(
      "sparse_entropy", "seed 001: 360-degree sparse raycast of map entropy, best yaw by a sliding window of the camera's width");
}

}  // namespace
}  // namespace mavex::sparse_entropy

MAVEX_PLUGIN_LIBRARY(mavex::sparse_entropy::RegisterPlugins)
