#pragma once
// The contract every Utility plugin keeps (utility.h): values that are finite, >= 0, at most
// specs().max_value, the same for the same inputs and seed; with optimise_yaw, a yaw within
// max_turn_rad of the view's and the best of the yaws it reports; with given views (marginal
// utilities), never more than the view alone and nothing for a view already given. Join with
//   INSTANTIATE_TEST_SUITE_P(Name, UtilityConformance, ::testing::Values(PluginUnderTest{"name"}), PluginTestName);
#include "mavex/conformance/scene.h"

namespace mavex::conformance {

class UtilityConformance : public ::testing::TestWithParam<PluginUnderTest> {
 protected:
  /// A fresh scene seen from Scene::Start() and the utility under test in it.
  void SetUp() override;
  Handle<Utility> Make() { return scene_->Create<Utility>(GetParam(), "utilities.under_test"); }
  /// Views through both rooms at the sampling band's heights.
  static std::vector<Pose> Views();

  std::unique_ptr<Scene> scene_;
  Handle<Utility> utility_;
};

}  // namespace mavex::conformance
