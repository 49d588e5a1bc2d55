// acme/straight_line keeps the PathPlanner contract: mavex's suite, run on this plugin.
#include <mavex/conformance/path_planner_conformance.h>

namespace mavex::conformance {
INSTANTIATE_TEST_SUITE_P(Acme, PathPlannerConformance, ::testing::Values(PluginUnderTest{"acme/straight_line"}),
                         PluginTestName);
}  // namespace mavex::conformance
