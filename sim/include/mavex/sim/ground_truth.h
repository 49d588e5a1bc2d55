#pragma once
// The judge's ground truth (DESIGN §6): GT-occupied voxels, the explorable set, surface faces,
// and which faces the camera has observed.
#include <Eigen/Geometry>
#include <array>
#include <atomic>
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

/// The ground truth's grid is refused above this many voxels (a byte each for the labels, more
/// for the flood fill and the faces: about 1 GB of memory and a minute of building at the limit).
inline constexpr double kMaxGroundTruthVoxels = 400e6;
/// The voxels of the grid over `bounds_W` at `resolution_m` (each axis rounded up).
double GroundTruthVoxels(const Aabb& bounds_W, double resolution_m);

struct GroundTruthOptions {
  double resolution_m = 0.1;                          // metrics.resolution_m
  Aabb bounds_W;                                      // exploration bounds; the grid covers them from bounds.min
  Eigen::Vector3d start_W = Eigen::Vector3d::Zero();  // where the flood fill starts
  /// Only through free voxels the world encloses (IsEnclosed): for open meshes (walls only, no
  /// ceiling, a mine's entrance), whose flood fill leaks out over the bounds.
  bool enclosed_only = false;
  /// Set (Ctrl-C) to stop building: the constructor then throws RuntimeError within a second.
  const std::atomic<bool>* cancel = nullptr;
};

/// Throws RuntimeError "interrupted by a signal while PHASE" when `cancel` is set.
void ThrowIfCancelled(const std::atomic<bool>* cancel, const char* phase);

/// Horizontal rays of 16 that must meet a surface for a free voxel to count as enclosed: a
/// voxel within about half a door's width of an opening to the outside is not.
constexpr int kEnclosedHits = 12;

/// True when the world encloses p: a surface below it (a floor: not the rock between a mine's
/// ceiling-less tunnels) and at least kEnclosedHits of MeshWorld::kHorizontalRays horizontal rays
/// meet a surface (not above the walls of an open top, nor outside an entrance).
bool IsEnclosed(const MeshWorld& world, const Eigen::Vector3d& p_W);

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
  /// empty, or the start is outside them, in a GT-occupied voxel, inside a solid
  /// (MeshWorld::IsInsideSolid) or (enclosed_only) not enclosed.
  GroundTruth(const MeshWorld& world, const GroundTruthOptions& options);

  const Eigen::Vector3i& dims() const { return dims_; }
  double resolution_m() const { return resolution_m_; }
  const Eigen::Vector3d& origin_W() const { return origin_W_; }
  std::int64_t occupied_voxels() const { return occupied_; }      // GT-occupied, whole grid
  std::int64_t explorable_voxels() const { return explorable_; }  // reached free + adjacent occupied
  /// With enclosed_only: free voxels next to the explorable set that the world does not enclose
  /// (where the plain flood fill would have leaked).
  std::int64_t open_voxels() const { return open_; }
  double explorable_volume_m3() const;
  const std::vector<SurfaceFace>& faces() const { return faces_; }
  bool IsOccupied(const Eigen::Vector3i& index) const;
  bool IsExplorable(const Eigen::Vector3i& index) const;
  Eigen::Vector3i IndexOf(const Eigen::Vector3d& p_W) const;
  Eigen::Vector3d Centre(const Eigen::Vector3i& index) const;

  /// Explorable voxels whose centre is known (free or occupied) in `map`: DESIGN §6 "explored".
  std::int64_t CountExplored(const Map& map) const;

  /// The explorable voxels `map` holds against the world at their centres: free where the world
  /// is solid (GT-occupied: a triangle meets the cube), occupied where it is free. A few of
  /// either come of a surface through a voxel's corner; many false free voxels mean a map that
  /// "explores" by freeing walls (a sensor too coarse for the resolution).
  struct MapErrors {
    std::int64_t false_free = 0, false_occupied = 0;
  };
  MapErrors CountMapErrors(const Map& map) const;

  struct Timings {
    double occupied_ms = 0.0, explorable_ms = 0.0, faces_ms = 0.0;
  };
  const Timings& timings() const { return timings_; }

 private:
  // kReached | kOccupied: explorable occupied; kOpen: free, not enclosed (enclosed_only)
  enum Label : std::uint8_t { kFree = 0, kOccupied = 1, kReached = 2, kOpen = 4 };
  std::size_t Linear(const Eigen::Vector3i& i) const {
    return (static_cast<std::size_t>(i.z()) * dims_.y() + i.y()) * dims_.x() + i.x();
  }
  bool Inside(const Eigen::Vector3i& i) const { return (i.array() >= 0).all() && (i.array() < dims_.array()).all(); }
  // f(label, state) for every explorable voxel, with the map's state at its centre.
  template <class F>
  void VisitExplorable(const Map& map, const F& f) const;

  double resolution_m_;
  Eigen::Vector3d origin_W_;
  Eigen::Vector3i dims_;
  std::vector<std::uint8_t> labels_;
  std::int64_t occupied_ = 0;
  std::int64_t explorable_ = 0;
  std::int64_t open_ = 0;
  std::vector<SurfaceFace> faces_;
  Timings timings_;
};

/// How open a world is around its explorable set, for `mavex world`: from up to `max_samples`
/// explorable free voxels evenly through the set (in grid order), the share the world does not
/// enclose (GroundTruthOptions::enclosed_only; where a flood fill leaks) and the share under an
/// open top (the upward ray meets nothing); the areas of the floor and ceiling faces; the box of
/// the explorable voxels.
struct Openness {
  std::int64_t sampled = 0, not_enclosed = 0, open_above = 0;
  double floor_m2 = 0.0, ceiling_m2 = 0.0;
  Aabb explorable_box_W;
};
Openness MeasureOpenness(const GroundTruth& truth, const MeshWorld& world, std::int64_t max_samples = 20000);

/// True when some explorable free voxel's centre is `radius_m` from every surface: a vehicle of
/// that safety radius has room to move. False inside an open solid (a pillar of four walls) or a
/// small sealed pocket, which no winding-based test may catch. Stops at the first such voxel.
bool ExplorableSpaceHolds(const GroundTruth& truth, const MeshWorld& world, double radius_m);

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
    Aabb box_W;                              // of the voxel cubes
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
  /// The same for several views from about one place (e.g. yaws around a point): the faces near
  /// them gathered once, one batch of occlusion rays, each face from the first view that sees it.
  std::int64_t Observe(const std::vector<Eigen::Isometry3d>& views_WS);

  /// The geometric tests alone (no occlusion), for one face: why it is not seen, or kVisible.
  enum class Test { kVisible, kBehind, kOutOfRange, kOutOfImage, kGrazing, kTooSmall };
  Test Check(const SurfaceFace& face, const Eigen::Isometry3d& X_WS) const;

  const CameraModel& camera() const { return camera_; }
  const FaceObservationOptions& options() const { return options_; }
  std::int64_t observed() const { return counts_[0].observed; }
  std::int64_t total() const { return static_cast<std::int64_t>(truth_.faces().size()); }
  double coverage_fraction() const { return total() ? static_cast<double>(observed()) / total() : 0.0; }
  bool IsObserved(std::size_t face) const { return observed_[face] != 0; }

  /// Counts by kind of face: every face, walls (normal horizontal), floors and ceilings
  /// (normal vertical); each in all faces and in the observable ones (SetObservable).
  struct Counts {
    std::int64_t total = 0, observed = 0, observable = 0, observed_observable = 0;
  };
  /// Faces some allowed pose would observe (ObservableFaces), one flag per face; before any
  /// Observe().
  void SetObservable(const std::vector<std::uint8_t>& observable);
  const Counts& all() const { return counts_[0]; }
  const Counts& walls() const { return counts_[1]; }
  const Counts& floors_ceilings() const { return counts_[2]; }
  /// observed / observable of every face (0 when none is observable).
  double coverage_observable_fraction() const;

 private:
  struct Chunk {
    Aabb box_W;
    std::vector<std::uint32_t> faces;
  };
  Test Check(const SurfaceFace& face, const Eigen::Isometry3d& X_WS, const Eigen::Isometry3d& X_SW) const;
  const GroundTruth& truth_;
  const World& world_;
  CameraModel camera_;
  FaceObservationOptions options_;
  double cos_max_incidence_;
  double min_face_pixels_;
  std::vector<Chunk> chunks_;
  std::vector<std::uint8_t> observed_;
  std::vector<std::uint8_t> pending_;  // candidates of the current Observe
  std::vector<std::uint8_t> observable_;
  std::array<Counts, 3> counts_;  // all, walls, floors and ceilings
};

/// Where DESIGN §6's observable faces may be seen from: camera poses the mission allows.
/// Positions on a grid inside the bounds (x and y every `stride_m` from half a stride in; z at
/// `levels` heights evenly from `min_z_m` to `max_z_m`, both included), each in an explorable
/// GT-free voxel with no GT-occupied voxel within `planning_radius_m` (SphereCoversVoxel, as the
/// maps judge a free sphere); at `yaws` yaws evenly around; the camera at X_BS on the body.
struct ObservableOptions {
  double min_z_m = 0.0, max_z_m = 0.0;
  double planning_radius_m = 0.5;
  double stride_m = 0.5;
  double level_stride_m = 0.2;                // levels through the band: ceil(height / this) + 1
  const std::atomic<bool>* cancel = nullptr;  // set (Ctrl-C): throws RuntimeError within a second
  int yaws = 16;
  Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();
};

struct ObservableFaces {
  std::vector<std::uint8_t> observable;  // per face of GroundTruth::faces()
  std::int64_t count = 0;
  std::int64_t positions = 0;  // allowed positions found on the grid
  double ms = 0.0;             // wall time of the computation
};

/// The surface faces that some allowed pose observes under the rules of FaceObserver (frustum,
/// range, incidence, projected area, occlusion): the poses are those of `poses`, sampled, so a
/// face seen from no sampled pose (only from between two) is missed.
ObservableFaces FindObservableFaces(const GroundTruth& truth, const World& world, const CameraModel& camera,
                                    const FaceObservationOptions& options, const ObservableOptions& poses);

}  // namespace mavex::sim
