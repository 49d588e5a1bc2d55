#pragma once
// The contract every Map plugin keeps, as one value-parameterized suite. A backend joins with
//   INSTANTIATE_TEST_SUITE_P(Name, MapConformance, ::testing::Values(PluginUnderTest{"name"}), PluginTestName);
// The checks go through the Map interface only; the references are brute force over voxels.
#include <gtest/gtest.h>

#include <string>

#include "mavex/conformance/scene.h"
#include "mavex/core/map.h"
#include "mavex/core/registry.h"

namespace mavex::conformance {

class MapConformance : public ::testing::TestWithParam<PluginUnderTest> {
 protected:
  void SetUp() override;
  /// A fresh map of the plugin under test at `resolution_m`, `extra` (a YAML map) over its parameters.
  Handle<Map> Make(double resolution_m = 0.1, const std::string& extra = "{}");

  Registry registry_;
};

}  // namespace mavex::conformance
