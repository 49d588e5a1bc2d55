// Plugin glue: the `octree` Map — 8^3 blocks at the leaves of an octree with max-occupancy
// up-propagation (SummaryOctree) for hierarchical free-space queries.
#include <chrono>

#include "block_grid.h"
#include "mavex/core/map.h"
#include "mavex/core/plugin.h"
#include "summary_octree.h"

namespace mavex::maps {
namespace {

MapSpecs Specs(const OccupancyConfig& config) {
  MapSpecs specs;
  specs.resolution_m = config.resolution_m;
  specs.block_size_voxels = kBlockEdge;
  return specs;
}

class OctreeMap final : public Map {
 public:
  OctreeMap(const OccupancyConfig& config, const Context&) : Map(Specs(config)), grid_(config), tree_(grid_) {}

 private:
  IntegrationStats DoIntegrate(const DepthFrame& frame) override {
    IntegrationStats stats = grid_.Integrate(frame);
    const auto start = std::chrono::steady_clock::now();
    tree_.Update(grid_.touched_blocks());  // up-propagation, part of the occupancy update
    stats.integration_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return stats;
  }
  double DoOccupancyProbability(const Eigen::Vector3d& p_W) const override { return ProbabilityOf(grid_.LogOdds(grid_.VoxelOf(p_W))); }
  VoxelState DoState(const Eigen::Vector3d& p_W) const override { return grid_.State(grid_.VoxelOf(p_W)); }
  RegionState DoSphereState(const Eigen::Vector3d& c, double r) const override { return tree_.SphereState(c, r); }
  RegionState DoSweptSphereState(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) const override {
    // Spheres every quarter voxel along the segment, each answered from the coarsest node.
    const double step = 0.25 * grid_.resolution_m();
    const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    RegionState worst = VoxelState::kFree;
    for (int i = 0; i <= samples && worst != VoxelState::kOccupied; ++i) {
      const RegionState s = tree_.SphereState(a + (b - a) * (static_cast<double>(i) / samples), r);
      if (s == VoxelState::kOccupied || (s == VoxelState::kUnknown && worst == VoxelState::kFree)) worst = s;
    }
    return worst;
  }
  RaycastResult DoRaycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double range) const override {
    return grid_.Raycast(o, d, range);
  }
  const std::vector<FrontierBlock>& DoFrontierBlocks() const override { return grid_.FrontierBlocks(); }
  std::vector<Eigen::Vector3d> DoFrontierVoxels(const FrontierBlock& block) const override { return grid_.FrontierVoxels(block); }
  double DoKnownVolumeM3() const override {
    const double r = grid_.resolution_m();
    return static_cast<double>(grid_.known_voxels()) * r * r * r;
  }
  std::size_t DoMemoryBytes() const override { return grid_.MemoryBytes() + tree_.MemoryBytes(); }
  void DoSave(const std::filesystem::path& file) const override { grid_.Save(file); }
  void DoLoad(const std::filesystem::path& file) override {
    grid_.Load(file);
    tree_.Clear();
    tree_.Update(grid_.touched_blocks());
  }

  BlockGrid grid_;
  SummaryOctree tree_;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddMap<OctreeMap, OccupancyConfig>(
      "octree", "supereight-style octree of 8^3 blocks, Morton keys, max-occupancy up-propagation, frontier tracking");
}

}  // namespace
}  // namespace mavex::maps

MAVEX_PLUGIN_LIBRARY(mavex::maps::RegisterPlugins)
