// Plugin glue: the `block` Map — hashed 8^3 voxel blocks without a tree, per-block summaries.
#include "block_grid.h"
#include "mavex/core/map.h"
#include "mavex/core/plugin.h"

namespace mavex::maps {
namespace {

MapSpecs Specs(const OccupancyConfig& config) {
  MapSpecs specs;
  specs.resolution_m = config.resolution_m;
  specs.block_size_voxels = kBlockEdge;
  return specs;
}

class BlockMap final : public Map {
 public:
  BlockMap(const OccupancyConfig& config, const Context&) : Map(Specs(config)), grid_(config) {}

 private:
  IntegrationStats DoIntegrate(const DepthFrame& frame) override { return grid_.Integrate(frame); }
  double DoOccupancyProbability(const Eigen::Vector3d& p_W) const override { return ProbabilityOf(grid_.LogOdds(grid_.VoxelOf(p_W))); }
  VoxelState DoState(const Eigen::Vector3d& p_W) const override { return grid_.State(grid_.VoxelOf(p_W)); }
  RegionState DoSphereState(const Eigen::Vector3d& c, double r) const override { return grid_.SphereState(c, r); }
  RegionState DoSweptSphereState(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) const override {
    return grid_.SweptSphereState(a, b, r);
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
  std::size_t DoMemoryBytes() const override { return grid_.MemoryBytes(); }
  void DoSave(const std::filesystem::path& file) const override { grid_.Save(file); }
  void DoLoad(const std::filesystem::path& file) override { grid_.Load(file); }

  BlockGrid grid_;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddMap<BlockMap, OccupancyConfig>(
      "block", "hashed 8^3 voxel blocks (no tree) with per-block summaries and frontier tracking");
}

}  // namespace
}  // namespace mavex::maps

MAVEX_PLUGIN_LIBRARY(mavex::maps::RegisterPlugins)
