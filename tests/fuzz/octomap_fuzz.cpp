// Fuzz target: an OctoMap binary tree (.bt), as Map::Load and `mavex report` read one: the
// check first, then OctoMap 1.9's reader on what the check passed, then a walk of its leaves.
#include <octomap/OcTree.h>

#include <iostream>
#include <sstream>

#include "fuzz_target.h"
#include "mavex/core/octomap_format.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream check(mavex::fuzz::Text(data, size));
  mavex::OctomapBinaryInfo info;
  if (!mavex::OctomapBinaryProblem(check, &info).empty()) return 0;
  std::istringstream in(mavex::fuzz::Text(data, size));
  octomap::OcTree tree(0.1);
  std::ostringstream discard;  // OctoMap's "Reading binary octree type OcTree"
  std::streambuf* cerr = std::cerr.rdbuf(discard.rdbuf());
  const bool read = tree.readBinary(in);
  std::cerr.rdbuf(cerr);
  if (!read || tree.size() != info.nodes) __builtin_trap();  // the check passed what OctoMap refuses
  static volatile std::size_t occupied = 0;                  // kept, so the walk is not optimised away
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) occupied = occupied + tree.isNodeOccupied(*it);
  double x, y, z;
  tree.getMetricMin(x, y, z);
  return 0;
}
