#pragma once
// A dense voxel grid whose states tests set by hand, answering every Map query by brute force.
// It is the reference the real backends are compared with and the map of planner tests; it has
// no sensor model, so Integrate() throws UsageError.
#include <vector>

#include "mavex/core/map.h"

namespace mavex::testing {

/// The box (x0, y0, z0)-(x1, y1, z1), m: the hand-built maps' regions.
inline Aabb Box(double x0, double y0, double z0, double x1, double y1, double z1) {
  Aabb b;
  b.min_W = Eigen::Vector3d(x0, y0, z0);
  b.max_W = Eigen::Vector3d(x1, y1, z1);
  return b;
}

class GridMap final : public Map {
 public:
  /// Every voxel of the bounds starts unknown; outside the bounds is unknown too.
  GridMap(const Aabb& bounds_W, double resolution_m);

  /// Sets the voxels whose centres lie in the box (closed).
  void Fill(const Aabb& box_W, VoxelState state);
  Eigen::Vector3d VoxelCentre(const Eigen::Vector3i& index) const;
  /// Marks a face (0..5: -x, +x, -y, +y, -z, +z) of the voxel holding p as observed.
  void MarkFaceObserved(const Eigen::Vector3d& p_W, int face);

 private:
  IntegrationStats DoIntegrate(const DepthFrame& frame) override;
  double DoOccupancyProbability(const Eigen::Vector3d& p_W) const override;
  RegionState DoSphereState(const Eigen::Vector3d& centre_W, double radius_m) const override;
  RegionState DoSweptSphereState(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                                 double radius_m) const override;
  RaycastResult DoRaycast(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                          double max_range_m) const override;
  const std::vector<FrontierBlock>& DoFrontierBlocks() const override;
  std::vector<Eigen::Vector3d> DoFrontierVoxels(const FrontierBlock& block) const override;
  void DoMarkFree(const Eigen::Vector3d& centre_W, double radius_m) override;
  double DoKnownVolumeM3() const override;
  std::size_t DoMemoryBytes() const override;
  void DoSave(const std::filesystem::path& file) const override;
  void DoObservedFacesInBox(const Eigen::Vector3i& first, const Eigen::Vector3i& size,
                            std::uint8_t* masks) const override;
  std::int64_t DoObservedFaceCount() const override;

  Eigen::Vector3i IndexOf(const Eigen::Vector3d& p_W) const;
  bool Inside(const Eigen::Vector3i& index) const;
  VoxelState At(const Eigen::Vector3i& index) const;  // unknown outside
  bool IsFrontier(const Eigen::Vector3i& index) const;
  // Worst state of the voxels within `radius_m` of a point (cube-to-point distance).
  void Accumulate(const Eigen::Vector3d& p_W, double radius_m, RegionState& worst) const;

  Eigen::Vector3d origin_W_;
  Eigen::Vector3i size_;
  std::vector<VoxelState> states_;
  std::vector<std::uint8_t> faces_;  // observed-face masks
  mutable std::vector<FrontierBlock> frontier_blocks_;
  mutable bool frontiers_valid_ = false;
};

}  // namespace mavex::testing
