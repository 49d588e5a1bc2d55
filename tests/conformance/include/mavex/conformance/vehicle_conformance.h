#pragma once
// The contract every Vehicle plugin keeps (vehicle.h): it flies a path to its last waypoint
// within its speed and yaw-rate limits, never faster than its own SegmentTimeS, the same way for
// the same inputs; a vehicle with a tracking loop settles on the last waypoint while it holds it. Join with
//   INSTANTIATE_TEST_SUITE_P(Name, VehicleConformance, ::testing::Values(PluginUnderTest{"name"}), PluginTestName);
#include "mavex/conformance/scene.h"

namespace mavex::conformance {

class VehicleConformance : public ::testing::TestWithParam<PluginUnderTest> {
 protected:
  void SetUp() override { scene_ = std::make_unique<Scene>(GetParam().scene); }
  Handle<Vehicle> Make() { return scene_->Create<Vehicle>(GetParam(), "vehicle"); }
  std::unique_ptr<Scene> scene_;
};

}  // namespace mavex::conformance
