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

class SparseEntropyUtility final : public Utility {
 public:
  SparseEntropyUtility(const SparseEntropyConfig& config, const Context& context)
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
    if (!request.optimise_yaw) return UtilityResult{WindowAt(image, columns_, yaw).entropy_bits, yaw, {}};
    const YawWindow best = BestWindowWithin(image, columns_, yaw, request.max_turn_rad);
    UtilityResult result{best.entropy_bits, best.yaw_rad, {}};
    for (const YawWindow& w : Windows(image, columns_)) {
      if (YawDistance(yaw, w.yaw_rad) <= request.max_turn_rad + 1e-12)
        result.yaw_values.push_back({w.yaw_rad, w.entropy_bits});
    }
    return result;
  }

  const Map& map_;
  Eigen::Isometry3d X_BS_;
  RayFan fan_;
  int columns_ = 9;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddUtility<SparseEntropyUtility, SparseEntropyConfig>(
      "sparse_entropy",
      "seed 001: 360-degree sparse raycast of map entropy, best yaw by a sliding window of the camera's width");
}

}  // namespace
}  // namespace mavex::sparse_entropy

MAVEX_PLUGIN_LIBRARY(mavex::sparse_entropy::RegisterPlugins)
