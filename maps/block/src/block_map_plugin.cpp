// Plugin glue: the `block` Map — hashed 8^3 voxel blocks without a tree, per-block summaries.
#include "block_grid_map.h"
#include "mavex/core/plugin.h"

namespace mavex::maps {
namespace {

class BlockMap final : public BlockGridMap {
 public:
  BlockMap(const BlockGridConfig& config, const Context&) : BlockGridMap(config) {}
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddMap<BlockMap, BlockGridConfig>(
      "block", "hashed 8^3 voxel blocks (no tree) with per-block summaries and frontier tracking");
}

}  // namespace
}  // namespace mavex::maps

MAVEX_PLUGIN_LIBRARY(mavex::maps::RegisterPlugins)
