#pragma once
// The judge's ground truth (DESIGN §6): GT-occupied voxels, the explorable set, surface faces,
// and which faces the camera has observed.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "mavex/core/map.h"
#include "mavex/core/types.h"
#include "mavex/core/world.h"
#include "mavex/sim/mesh_world.h"
#include "mavex/sim/world_file.h"

namespace mavex::sim {

/// True when the closed axis-aligned box (centre, half edges) and the triangle intersect
/// (separating-axis test of Akenine-Möller, "Fast 3D triangle-box overlap testing", 2001).
bool TriangleBoxOverlap(const Eigen::Vector3d& centre, const Eigen::Vector3d& half, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, const Eigen::Vector3d& c);

struct GroundTruthOptions {
  double resolution_m = 0.1;  // metrics.resolution_m
  Aabb bounds_W;              // exploration bounds; the grid covers them from bounds.min
  Eigen::Vector3d start_W = Eigen::Vector3d::Zero();  // where the flood fill starts
};

/// A face between a GT-occupied explorable voxel and a GT-free explorable voxel.
struct SurfaceFace {
  Eigen::Vector3f centre_W;
  std::int8_t axis = 0;  // the normal is sign * e_axis, pointing into the free voxel
  std::int8_t sign = 1;
  Eigen::Vector3d Normal() const {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[axis] = sign;
    return n;
  }
};

/// Voxel grid over the exploration bounds at the metrics resolution. Voxel (i, j, k) is the
/// closed cube bounds.min + [i, i+1] x [j, j+1] x [k, k+1] times the resolution. Built once.
class GroundTruth {
 public:
  /// Voxelises the world's triangles (planes included). Throws ConfigError when the bounds are
  /// empty, or the start is outside them or in a GT-occupied voxel; warns when the start seems
  /// to be inside a solid (MeshWorld::IsInsideSolid).
  GroundTruth(const MeshWorld& world, const GroundTruthOptions& options);

  const Eigen::Vector3i& dims() const { return dims_; }
  double resolution_m() const { return resolution_m_; }
  const Eigen::Vector3d& origin_W() const { return origin_W_; }
  std::int64_t occupied_voxels() const { return occupied_; }      // GT-occupied, whole grid
  std::int64_t explorable_voxels() const { return explorable_; }  // reached free + adjacent occupied
  double explorable_volume_m3() const;
  const std::vector<SurfaceFace>& faces() const { return faces_; }
  bool IsOccupied(const Eigen::Vector3i& index) const;
  bool IsExplorable(const Eigen::Vector3i& index) const;
  Eigen::Vector3i IndexOf(const Eigen::Vector3d& p_W) const;
  Eigen::Vector3d Centre(const Eigen::Vector3i& index) const;

  /// Explorable voxels whose centre is known (free or occupied) in `map`: DESIGN §6 "explored".
  std::int64_t CountExplored(const Map& map) const;

  struct Timings {
    double occupied_ms = 0.0, explorable_ms = 0.0, faces_ms = 0.0;
  };
  const Timings& timings() const { return timings_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  enum Label : std::uint8_t { kFree = 0, kOccupied = 1, kReached = 2 };  // kReached | kOccupied: explorable occupied
  std::size_t Linear(const Eigen::Vector3i& i) const {
    return (static_cast<std::size_t>(i.z()) * dims_.y() + i.y()) * dims_.x() + i.x();
  }
  bool Inside(const Eigen::Vector3i& i) const { return (i.array() >= 0).all() && (i.array() < dims_.array()).all(); }

  double resolution_m_;
  Eigen::Vector3d origin_W_;
  Eigen::Vector3i dims_;
  std::vector<std::uint8_t> labels_;
  std::int64_t occupied_ = 0;
  std::int64_t explorable_ = 0;
  std::vector<SurfaceFace> faces_;
  Timings timings_;
  std::vector<std::string> warnings_;
};

/// The planes of a camera's view volume in the world, for culling boxes conservatively.
class FrustumCuller {
 public:
  /// From the camera pose X_WS (optical frame), its intrinsics and the depth range [min, max]
  /// along the optical axis.
  FrustumCuller(const Eigen::Isometry3d& X_WS, const CameraIntrinsics& intrinsics, double min_range_m,
                double max_range_m);
  /// True when the box lies wholly outside the view volume grown by `margin_m` on every side.
  bool Outside(const Aabb& box_W, double margin_m = 0.0) const;

 private:
  Eigen::Vector3d normals_W_[6];  // pointing inside
  double offsets_[6];             // inside: normal . p >= offset
};

/// DESIGN §6 "explored" kept up to date frame by frame: after a frame, only the explorable voxels
/// of the 8^3-voxel chunks that meet the frame's view volume (grown by `margin_m`, which must
/// cover the map's voxels and sensor model around it) and are not yet known are queried. A voxel
/// once known stays known in every shipped backend; Recount() checks that claim at the end.
class ExploredCounter {
 public:
  ExploredCounter(const GroundTruth& truth, double margin_m);
  /// Updates after `map` integrated `frame`; returns the explored count.
  std::int64_t Update(const Map& map, const DepthFrame& frame);
  /// Every explorable voxel queried again (GroundTruth::CountExplored).
  std::int64_t Recount(const Map& map) const { return truth_.CountExplored(map); }
  std::int64_t explored() const { return explored_; }

 private:
  struct Chunk {
    Aabb box_W;                          // of the voxel cubes
    std::vector<Eigen::Vector3d> unknown_W;  // centres of explorable voxels not yet known
  };
  const GroundTruth& truth_;
  double margin_m_;
  std::vector<Chunk> chunks_;
  std::int64_t explored_ = 0;
};

/// The camera a FaceObserver judges with (a depth sensor's specs).
struct CameraModel {
  CameraIntrinsics intrinsics;
  double min_range_m = 0.0;  // on depth along the optical axis
  double max_range_m = 5.0;
};

struct FaceObservationOptions {
  double max_incidence_deg = 60.0;  // metrics.max_incidence_deg
  double min_face_pixels = 25.0;    // metrics.min_face_pixels
};

/// Marks surface faces as observed frame by frame (DESIGN §6): centre in the frustum and range,
/// angle between viewing ray and normal <= max incidence, projected area >= min pixels, and
/// unoccluded by a ground-truth ray to the centre. Only unobserved faces in chunks that touch
/// the frustum are tested. Not thread-safe.
class FaceObserver {
 public:
  FaceObserver(const GroundTruth& truth, const World& world, const CameraModel& camera,
               const FaceObservationOptions& options);

  /// Observes from the camera pose X_WS (optical frame); returns how many faces became observed.
  std::int64_t Observe(const Eigen::Isometry3d& X_WS);

  /// The geometric tests alone (no occlusion), for one face: why it is not seen, or kVisible.
  enum class Test { kVisible, kBehind, kOutOfRange, kOutOfImage, kGrazing, kTooSmall };
  Test Check(const SurfaceFace& face, const Eigen::Isometry3d& X_WS) const;

  std::int64_t observed() const { return observed_count_; }
  std::int64_t total() const { return static_cast<std::int64_t>(truth_.faces().size()); }
  double coverage_fraction() const { return total() ? static_cast<double>(observed_count_) / total() : 0.0; }
  bool IsObserved(std::size_t face) const { return observed_[face] != 0; }

 private:
  struct Chunk {
    Aabb box_W;
    std::vector<std::uint32_t> faces;
  };
  const GroundTruth& truth_;
  const World& world_;
  CameraModel camera_;
  double cos_max_incidence_;
  double min_face_pixels_;
  std::vector<Chunk> chunks_;
  std::vector<std::uint8_t> observed_;
  std::int64_t observed_count_ = 0;
};

}  // namespace mavex::sim
