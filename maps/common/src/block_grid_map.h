#pragma once
// The Map glue of the backends built on a BlockGrid (`block`, `octree`): every hook answered by
// the grid. A backend derives from it and overrides what it does differently.
#include <algorithm>
#include <cmath>

#include "block_grid.h"
#include "mavex/core/map.h"

namespace mavex::maps {

inline MapSpecs BlockGridSpecs(const OccupancyConfig& config) {
  MapSpecs specs;
  specs.resolution_m = config.resolution_m;
  specs.block_size_voxels = kBlockEdge;
  return specs;
}

/// The specs of a backend that records observed faces (the grid's Integrate marks them).
inline MapSpecs FaceRecordingSpecs(const OccupancyConfig& config) {
  MapSpecs specs = BlockGridSpecs(config);
  specs.observed_faces = true;
  return specs;
}

class BlockGridMap : public Map {
 public:
  explicit BlockGridMap(const BlockGridConfig& config)
      : Map(FaceRecordingSpecs(config)), grid_(config, config.threads) {}

 protected:
  IntegrationStats DoIntegrate(const DepthFrame& frame) override {
    const IntegrationStats stats = grid_.Integrate(frame);
    StatesChangedOnlyIn(grid_.state_changed_blocks());
    return stats;
  }
  double DoOccupancyProbability(const Eigen::Vector3d& p_W) const override {
    return ProbabilityOf(grid_.LogOdds(grid_.VoxelOf(p_W)));
  }
  VoxelState DoState(const Eigen::Vector3d& p_W) const override { return grid_.State(grid_.VoxelOf(p_W)); }
  void DoStatesInBox(const Eigen::Vector3i& first, const Eigen::Vector3i& size, VoxelState* states) const override {
    grid_.StatesInBox(first, size, states);
  }
  void DoObservedFacesInBox(const Eigen::Vector3i& first, const Eigen::Vector3i& size,
                            std::uint8_t* masks) const override {
    grid_.ObservedFacesInBox(first, size, masks);
  }
  std::int64_t DoObservedFaceCount() const override { return grid_.observed_faces(); }
  RegionState DoSphereState(const Eigen::Vector3d& c, double r) const override { return grid_.SphereState(c, r); }
  RegionState DoSweptSphereState(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r) const override {
    return grid_.SweptSphereState(a, b, r);
  }
  bool DoIsSphereFree(const Eigen::Vector3d& c, double r, UnknownSpace unknown) const override {
    return Allowed(grid_.SphereState(c, r, Forbidden(unknown)), unknown);
  }
  bool DoIsSweptSphereFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r,
                           UnknownSpace unknown) const override {
    return Allowed(grid_.SweptSphereState(a, b, r, Forbidden(unknown)), unknown);
  }
  RaycastResult DoRaycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double range) const override {
    return grid_.Raycast(o, d, range);
  }
  const std::vector<FrontierBlock>& DoFrontierBlocks() const override { return grid_.FrontierBlocks(); }
  std::vector<Eigen::Vector3d> DoFrontierVoxels(const FrontierBlock& block) const override {
    return grid_.FrontierVoxels(block);
  }
  void DoMarkFree(const Eigen::Vector3d& c, double r) override {
    grid_.MarkFree(c, r);
    StatesChangedOnlyIn(grid_.state_changed_blocks());
  }
  double DoKnownVolumeM3() const override {
    return static_cast<double>(grid_.known_voxels()) * std::pow(grid_.resolution_m(), 3);
  }
  std::size_t DoMemoryBytes() const override { return grid_.MemoryBytes(); }
  void DoSave(const std::filesystem::path& file) const override { grid_.Save(file); }
  void DoLoad(const std::filesystem::path& file) override { grid_.Load(file); }

  BlockGrid grid_;
};

}  // namespace mavex::maps
