#pragma once
// The contract every Map plugin keeps, as one value-parameterized suite. A backend joins with
//   INSTANTIATE_TEST_SUITE_P(Name, MapConformance, ::testing::Values("plugin_name"));
// The checks go through the Map interface only; the references are brute force over voxels.
#include <gtest/gtest.h>

#include <string>

#include "mavex/core/map.h"
#include "mavex/core/registry.h"

namespace mavex::conformance {

class MapConformance : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override;
  /// A fresh map of the plugin under test at `resolution_m`.
  Handle<Map> Make(double resolution_m = 0.1, const std::string& extra = "");

  Registry registry_;
};

}  // namespace mavex::conformance
