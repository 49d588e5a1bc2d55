#pragma once
// The contract every Sensor plugin keeps (sensor.h, types.h DepthFrame): an image of its specs,
// taken from X_WB * X_BS, whose pixel (u, v) holds the depth along z_S of the first surface on the
// ray through ((u + 0.5 - cx) / fx, (v + 0.5 - cy) / fy, 1), NaN where that depth is not in
// [min_range_m, max_range_m] or there is none; the
// same image from two sensors of one seed. Compared with an exact ray caster of BoxWorld (a noisy
// sensor is tested with its noise off). Join with
//   INSTANTIATE_TEST_SUITE_P(Name, SensorConformance, ::testing::Values(PluginUnderTest{"name"}), PluginTestName);
#include "mavex/conformance/scene.h"

namespace mavex::conformance {

class SensorConformance : public ::testing::TestWithParam<PluginUnderTest> {
 protected:
  void SetUp() override { scene_ = std::make_unique<Scene>(GetParam().scene); }
  Handle<Sensor> Make();
  std::unique_ptr<Scene> scene_;
};

/// Depths may differ from the exact ray caster's by this, m, except in this fraction of the
/// pixels (edges and grazing rays, where ray casters and rasterisers round differently).
constexpr double kDepthToleranceM = 1e-3;
constexpr double kMaxDisagreeingPixelFraction = 0.01;

}  // namespace mavex::conformance
