// Plugin glue: the `octree` Map — 8^3 blocks at the leaves of an octree with max-occupancy
// up-propagation (SummaryOctree) for hierarchical free-space queries.
#include <chrono>

#include "block_grid_map.h"
#include "mavex/core/plugin.h"
#include "summary_octree.h"

namespace mavex::maps {
namespace {

class OctreeMap final : public BlockGridMap {
 public:
  OctreeMap(const BlockGridConfig& config, const Context&) : BlockGridMap(config), tree_(grid_) {}

 private:
  IntegrationStats DoIntegrate(const DepthFrame& frame) override {
    IntegrationStats stats = BlockGridMap::DoIntegrate(frame);
    const auto start = std::chrono::steady_clock::now();
    tree_.Update(grid_.touched_blocks());  // up-propagation, part of the occupancy update
    stats.integration_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return stats;
  }
  RegionState DoSphereState(const Eigen::Vector3d& c, double r) const override { return tree_.SphereState(c, r); }
  RegionState DoSweptSphereState(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) const override {
    return SweptBySpheres(a, b, r, grid_.resolution_m(),
                          [this](const Eigen::Vector3d& c, double rr) { return tree_.SphereState(c, rr); });
  }
  bool DoIsSphereFree(const Eigen::Vector3d& c, double r, UnknownSpace unknown) const override {
    return Allowed(tree_.SphereState(c, r, Forbidden(unknown)), unknown);
  }
  bool DoIsSweptSphereFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r,
                           UnknownSpace unknown) const override {
    const auto sphere = [this](const Eigen::Vector3d& c, double rr, VoxelState enough) {
      return tree_.SphereState(c, rr, enough);
    };
    return SweptSpheresAllowed(a, b, r, grid_.resolution_m(), sphere, unknown);
  }
  void DoMarkFree(const Eigen::Vector3d& c, double r) override {
    BlockGridMap::DoMarkFree(c, r);
    tree_.Update(grid_.touched_blocks());
  }
  std::size_t DoMemoryBytes() const override { return BlockGridMap::DoMemoryBytes() + tree_.MemoryBytes(); }
  void DoLoad(const std::filesystem::path& file) override {
    BlockGridMap::DoLoad(file);
    tree_.Clear();
    tree_.Update(grid_.touched_blocks());
  }

  SummaryOctree tree_;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddMap<OctreeMap, BlockGridConfig>(
      "octree", "supereight-style octree of 8^3 blocks, Morton keys, max-occupancy up-propagation, frontier tracking");
}

}  // namespace
}  // namespace mavex::maps

MAVEX_PLUGIN_LIBRARY(mavex::maps::RegisterPlugins)
