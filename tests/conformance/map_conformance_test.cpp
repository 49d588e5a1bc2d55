// Every shipped map backend keeps the Map contract: one line each.
#include "map_conformance.h"

namespace mavex::conformance {
INSTANTIATE_TEST_SUITE_P(Octree, MapConformance, ::testing::Values("octree"));
INSTANTIATE_TEST_SUITE_P(Block, MapConformance, ::testing::Values("block"));
INSTANTIATE_TEST_SUITE_P(Octomap, MapConformance, ::testing::Values("octomap"));
}  // namespace mavex::conformance
