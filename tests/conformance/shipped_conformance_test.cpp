// Every shipped plugin keeps its role's contract: one line each, the lines an out-of-tree author
// writes for a plugin of their own (docs/examples/acme_planner does, against an installed mavex).
#include "mavex/conformance/goal_selector_conformance.h"
#include "mavex/conformance/map_conformance.h"
#include "mavex/conformance/path_planner_conformance.h"
#include "mavex/conformance/sensor_conformance.h"
#include "mavex/conformance/utility_conformance.h"
#include "mavex/conformance/vehicle_conformance.h"

namespace mavex::conformance {
namespace {

// Seed 000's lattice plugins at the suites' flight height, with the utilities they read.
const char* const kLattice = "{fixed_height_m: 1.0}";
const char* const kLatticeScene =
    "{utilities: {gain: {type: lattice_info_gain, fixed_height_m: 1.0}, coverage: {type: zbuffer_coverage, "
    "fixed_height_m: 1.0}},"
    " path_planner: {type: lattice_shortest, fixed_height_m: 1.0}}";

INSTANTIATE_TEST_SUITE_P(Shipped, MapConformance,
                         ::testing::Values(PluginUnderTest{"octree"}, PluginUnderTest{"block"},
                                           PluginUnderTest{"octomap"}),
                         PluginTestName);

INSTANTIATE_TEST_SUITE_P(Shipped, SensorConformance, ::testing::Values(PluginUnderTest{"depth_camera"}),
                         PluginTestName);

INSTANTIATE_TEST_SUITE_P(Shipped, VehicleConformance,
                         ::testing::Values(PluginUnderTest{"multirotor"},
                                           PluginUnderTest{"multirotor", "{dynamics: {}}"}),
                         PluginTestName);

INSTANTIATE_TEST_SUITE_P(Shipped, PathPlannerConformance,
                         ::testing::Values(PluginUnderTest{"rrt_star"}, PluginUnderTest{"lattice_shortest", kLattice},
                                           PluginUnderTest{"lattice_coverage",
                                                           "{fixed_height_m: 1.0, utility: coverage}", kLatticeScene}),
                         PluginTestName);

INSTANTIATE_TEST_SUITE_P(
    Shipped, GoalSelectorConformance,
    ::testing::Values(PluginUnderTest{"nearest_frontier"}, PluginUnderTest{"frontier_entropy", "{utility: entropy}"},
                      PluginUnderTest{"frontier_tour"}, PluginUnderTest{"nbvp", "{}", "{path_planner: null}"},
                      PluginUnderTest{"lattice_gain", "{fixed_height_m: 1.0, utility: gain}", kLatticeScene}),
    PluginTestName);

INSTANTIATE_TEST_SUITE_P(Shipped, UtilityConformance,
                         ::testing::Values(PluginUnderTest{"sparse_entropy"},
                                           PluginUnderTest{"lattice_info_gain", kLattice},
                                           PluginUnderTest{"zbuffer_coverage", kLattice}),
                         PluginTestName);

}  // namespace
}  // namespace mavex::conformance
