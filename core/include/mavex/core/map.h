#pragma once
#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <optional>
#include <vector>

#include "mavex/core/errors.h"
#include "mavex/core/export.h"
#include "mavex/core/types.h"

namespace mavex {

/// How a free-space query treats unknown voxels. Planners block unknown space by default.
enum class UnknownSpace { kBlocked, kFree };

/// Aggregate state of a region (a sphere or a swept sphere) over the voxels it covers (see
/// SphereCoversVoxel): kOccupied if any is occupied, else kUnknown if any is unknown, else kFree.
using RegionState = VoxelState;

/// The voxels a sphere query covers: those whose centre lies in the closed sphere, and the one
/// holding the sphere's centre. This is the sphere rasterised to voxels (as MarkFree), not every
/// voxel whose cube meets it: a wall voxel reaches up to a voxel edge into a passage, and counting
/// cubes made passages narrower than 2 (R + r) impassable (1.8 m at R = 0.5, r = 0.4). The price:
/// a free sphere of radius R keeps occupied and unknown voxels' faces R - r/2 from its centre,
/// their edges R - (sqrt(2)/2) r and their corners R - (sqrt(3)/2) r. Every backend answers this.
inline bool SphereCoversVoxel(const Eigen::Vector3d& centre_W, double radius_m, const Eigen::Vector3d& voxel_centre_W,
                              double resolution_m) {
  const Eigen::Vector3d d = centre_W - voxel_centre_W;
  return d.squaredNorm() <= radius_m * radius_m || d.cwiseAbs().maxCoeff() <= 0.5 * resolution_m;
}

/// Half a voxel's diagonal over its edge, sqrt(3)/2: how far a voxel's corners lie from its centre.
inline constexpr double kVoxelHalfDiagonal = 0.8660254037844386;

/// The least radius whose free sphere keeps every occupied and unknown voxel at least clearance_m
/// from its centre, corners included: clearance + (sqrt(3)/2) r.
inline double SphereRadiusForClearance(double clearance_m, double resolution_m) {
  return clearance_m + kVoxelHalfDiagonal * resolution_m;
}

/// Where the segment p-q leaves the voxel holding p (q if it never does); voxels are the cubes
/// [k r, (k + 1) r) of every backend. Planners leave a start whose own voxel turned occupied
/// along a segment checked from there.
inline Eigen::Vector3d LeavingVoxel(const Eigen::Vector3d& p_W, const Eigen::Vector3d& q_W, double resolution_m) {
  const double r = resolution_m;
  const Eigen::Vector3d d = q_W - p_W;
  const Eigen::Vector3d lo = (p_W / r).array().floor().matrix() * r;
  double exit = 1.0;  // fraction of the segment at which it leaves p's voxel
  for (int i = 0; i < 3; ++i) {
    if (d[i] > 0.0) exit = std::min(exit, (lo[i] + r - p_W[i]) / d[i]);
    if (d[i] < 0.0) exit = std::min(exit, (lo[i] - p_W[i]) / d[i]);
  }
  return p_W + std::min(1.0, exit + 1e-9) * d;
}

/// Whether an axis-aligned box made of whole voxels, [lo, hi], may hold a voxel the sphere covers:
/// false guarantees it holds none (the box of its voxel centres is out of reach), for pruning.
inline bool SphereMayCoverBox(const Eigen::Vector3d& centre_W, double radius_m, const Eigen::Vector3d& lo_W,
                              const Eigen::Vector3d& hi_W, double resolution_m) {
  const double half = 0.5 * resolution_m;
  const Eigen::Vector3d first = lo_W.array() + half, last = hi_W.array() - half;  // voxel centres span
  const Eigen::Vector3d nearest = centre_W.cwiseMax(first).cwiseMin(last);
  const double reach = std::max(radius_m, kVoxelHalfDiagonal * resolution_m);  // the voxel holding the centre
  return (centre_W - nearest).squaredNorm() <= reach * reach;
}

/// The order of Map::ChangedBlocksSince's blocks: by x, then y, then z.
inline bool BlockIndexLess(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

/// Fixed properties of a map, set at construction.
struct MapSpecs {
  double resolution_m = 0.1;          // voxel edge
  int block_size_voxels = 8;          // edge of a block (1 for maps without blocks)
  double occupied_probability = 0.5;  // P_o above which a voxel is occupied
  double free_probability = 0.5;      // P_o below which a voxel is free
  /// Integrate() marks the faces of occupied voxels the sensor observed (ObservedFacesInBox).
  bool observed_faces = false;
};

/// The six faces of a voxel, as bits of a mask, by their outward normal: -x, +x, -y, +y, -z, +z.
constexpr int kFaceBits = 6;
inline constexpr std::uint8_t FaceBit(int axis, int sign) {
  return static_cast<std::uint8_t>(1u << (2 * axis + (sign > 0)));
}

/// What one integration did, for benchmarks and logs (times are wall clock).
struct IntegrationStats {
  std::int64_t voxels_updated = 0;
  std::int64_t blocks_touched = 0;
  std::int64_t pixels_skipped = 0;  // NaN or out-of-range pixels not used
  double integration_ms = 0.0;      // occupancy update
  double frontier_ms = 0.0;         // frontier bookkeeping of the touched voxels
};

/// Result of Map::Raycast.
struct RaycastResult {
  enum class Status { kHit, kMaxRange };
  Status status = Status::kMaxRange;
  double distance_m = 0.0;                          // to the hit voxel's entry, or max range
  Eigen::Vector3d end_W = Eigen::Vector3d::Zero();  // where the ray stopped
  double entropy_bits = 0.0;                        // sum of voxel entropies crossed before the hit (seed 001 §IV-F)
  int voxels_crossed = 0;
};

/// Occupancy map: log-odds voxels with three states, fed by depth frames, with an incremental
/// list of frontier blocks. Coordinates are world frame, metres.
///
/// Thread-safety: const queries may run concurrently with each other, never with Integrate().
/// Errors: UsageError on non-finite arguments; RuntimeError on I/O in Save().
class MAVEX_API Map : public PluginObject {
 public:
  virtual ~Map();
  Map(const Map&) = delete;
  Map& operator=(const Map&) = delete;

  /// Integrates one frame (beam model: free before the return, occupied around it) and updates
  /// the frontier blocks of the touched voxels only.
  /// Throws UsageError on a non-finite pose or an image whose size does not match its intrinsics;
  /// NaN, infinite and non-positive pixels are skipped (counted in pixels_skipped).
  IntegrationStats Integrate(const DepthFrame& frame);

  VoxelState State(const Eigen::Vector3d& p_W) const;
  /// Occupancy probability in [0, 1]; 0.5 for a voxel never observed.
  double OccupancyProbability(const Eigen::Vector3d& p_W) const;
  /// Binary Shannon entropy of the voxel at p_W, in bits: 1 for unknown, near 0 when certain.
  double EntropyBits(const Eigen::Vector3d& p_W) const;
  /// States of many points at once (the lattice utilities query thousands per view).
  void States(const Eigen::Vector3d* points_W, std::size_t count, VoxelState* states) const;
  /// States of every voxel of an integer box: voxel v is the cube [v r, (v + 1) r) of the map's
  /// grid (r = specs().resolution_m), the box holds the voxels first .. first + size - 1, and
  /// `states` receives size.prod() values, x fastest, then y, then z. Block backends answer a
  /// block at a time (the lattice utilities' batched look-ups). Throws UsageError on a negative size.
  void StatesInBox(const Eigen::Vector3i& first_voxel, const Eigen::Vector3i& size, VoxelState* states) const;

  /// Which faces of the voxels of an integer box (as StatesInBox) the sensor has observed: a
  /// FaceBit mask per voxel, x fastest. A face counts once a frame measured its voxel occupied
  /// and saw the face centre at the measured depth, at an incidence <= the backend's theta_max
  /// and with a projected area >= its p pixels (seed 000's "previously observed"; a voxel freed
  /// later keeps its marks). Throws UsageError when !specs().observed_faces.
  void ObservedFacesInBox(const Eigen::Vector3i& first_voxel, const Eigen::Vector3i& size, std::uint8_t* masks) const;
  /// How many faces are marked (0 when !specs().observed_faces).
  std::int64_t ObservedFaceCount() const { return DoObservedFaceCount(); }

  /// Worst state of the voxels the sphere covers (SphereCoversVoxel), answered at the coarsest
  /// level that suffices.
  RegionState SphereState(const Eigen::Vector3d& centre_W, double radius_m) const;
  /// Worst state of the voxels covered by the segment a-b swept by a sphere (a capsule): spheres
  /// every quarter voxel along it.
  RegionState SweptSphereState(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius_m) const;
  /// Whether the region holds no voxel the policy forbids (occupied; unknown too when blocked).
  /// The same answer as testing SphereState(), but a backend may stop at the first such voxel.
  bool IsSphereFree(const Eigen::Vector3d& centre_W, double radius_m, UnknownSpace unknown) const;
  bool IsSweptSphereFree(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius_m,
                         UnknownSpace unknown) const;

  /// Marches from origin along a unit direction until the first occupied voxel or max range,
  /// summing the entropy of the voxels crossed.
  RaycastResult Raycast(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W, double max_range_m) const;

  /// Blocks holding frontier voxels, sorted by Morton code, kept up to date by Integrate().
  const std::vector<FrontierBlock>& FrontierBlocks() const { return DoFrontierBlocks(); }
  /// Frontier voxels of the block with this Morton code (0 when it is not a frontier block).
  int FrontierVoxelsIn(std::uint64_t morton) const;
  /// Centres of the frontier voxels of one block, in a deterministic order.
  std::vector<Eigen::Vector3d> FrontierVoxels(const FrontierBlock& block) const;

  /// Marks the unknown voxels whose centres lie in the sphere as free (as one miss each), leaving
  /// observed voxels as they are, and updates the frontiers. The mission calls it once around the
  /// start pose: the space the vehicle fills is free, but its camera never sees below itself.
  void MarkFree(const Eigen::Vector3d& centre_W, double radius_m);

  double KnownVolumeM3() const { return DoKnownVolumeM3(); }
  std::size_t MemoryBytes() const { return DoMemoryBytes(); }
  /// Writes the map; the format follows the extension (".bt" OctoMap binary, ".ply" occupied
  /// voxel centres). Throws UsageError for a format the backend cannot write.
  void Save(const std::filesystem::path& file) const;
  /// Replaces the map's contents by a file written by Save() (frontiers recomputed). Throws
  /// UsageError for a format the backend cannot read, RuntimeError for an unreadable file.
  void Load(const std::filesystem::path& file);

  const MapSpecs& specs() const { return specs_; }
  /// Grows whenever the map's contents may have changed (Integrate, MarkFree, Load, Changed):
  /// what a planner caches about the map holds while it stays the same.
  std::uint64_t revision() const { return revision_; }
  /// The blocks (cubes of specs().block_size_voxels voxels, block b holding voxels b n .. b n +
  /// n - 1) that hold every voxel whose state (unknown, free, occupied) may have changed since the
  /// map had `revision`, each once, sorted (BlockIndexLess): what a planner's cache of verdicts
  /// over the map must forget. False when the map cannot tell (a backend that does not say, a
  /// Load, a revision older than the log kept): anything may have changed.
  bool ChangedBlocksSince(std::uint64_t revision, std::vector<Eigen::Vector3i>& blocks) const;

 protected:
  explicit Map(MapSpecs specs) : specs_(specs) {}
  /// For a backend (or test double) that changes voxels by other means than the calls above:
  /// a new revision, changed anywhere.
  void Changed();
  /// A backend says, during the update that made the current revision (DoIntegrate,
  /// DoMarkFree), which blocks hold every voxel whose state that update changed (repeats and
  /// any order allowed); without it the revision counts as changed anywhere.
  void StatesChangedOnlyIn(const std::vector<Eigen::Vector3i>& blocks);

 private:
  virtual IntegrationStats DoIntegrate(const DepthFrame& frame) = 0;
  virtual double DoOccupancyProbability(const Eigen::Vector3d& p_W) const = 0;
  virtual VoxelState DoState(const Eigen::Vector3d& p_W) const;  // from the probability
  virtual void DoStates(const Eigen::Vector3d* points_W, std::size_t count, VoxelState* states) const;
  // Default: DoStates() at the voxel centres.
  virtual void DoStatesInBox(const Eigen::Vector3i& first_voxel, const Eigen::Vector3i& size, VoxelState* states) const;
  // Defaults: UsageError (no observed faces), 0.
  virtual void DoObservedFacesInBox(const Eigen::Vector3i& first_voxel, const Eigen::Vector3i& size,
                                    std::uint8_t* masks) const;
  virtual std::int64_t DoObservedFaceCount() const { return 0; }
  virtual RegionState DoSphereState(const Eigen::Vector3d& centre_W, double radius_m) const = 0;
  virtual RegionState DoSweptSphereState(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W,
                                         double radius_m) const = 0;
  // Default: from DoSphereState() / DoSweptSphereState().
  virtual bool DoIsSphereFree(const Eigen::Vector3d& centre_W, double radius_m, UnknownSpace unknown) const;
  virtual bool DoIsSweptSphereFree(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius_m,
                                   UnknownSpace unknown) const;
  virtual RaycastResult DoRaycast(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W,
                                  double max_range_m) const = 0;
  virtual const std::vector<FrontierBlock>& DoFrontierBlocks() const = 0;
  virtual std::vector<Eigen::Vector3d> DoFrontierVoxels(const FrontierBlock& block) const = 0;
  virtual void DoMarkFree(const Eigen::Vector3d& centre_W, double radius_m) = 0;
  virtual double DoKnownVolumeM3() const = 0;
  virtual std::size_t DoMemoryBytes() const = 0;
  virtual void DoSave(const std::filesystem::path& file) const = 0;
  virtual void DoLoad(const std::filesystem::path& file);  // default: UsageError, not supported

  MapSpecs specs_;
  std::uint64_t revision_ = 0;
  struct Change {
    std::uint64_t revision = 0;
    bool anywhere = true;
    std::vector<Eigen::Vector3i> blocks;
  };
  std::deque<Change> changes_;  // one a revision, the newest last, bounded (ChangedBlocksSince)
  std::size_t logged_blocks_ = 0;
};

/// True when a face neighbour of the voxel is unknown and inside the bounds (if valid): a
/// frontier voxel whose unknown side lies only beyond the bounds (below the floor, past a wall
/// on the bounds' face) can never be observed from inside them. Goal selectors filter with it.
MAVEX_API bool FacesUnknownInBounds(const Map& map, const Eigen::Vector3d& voxel_W, const Aabb& bounds_W);
/// The centre of the voxel's first unknown face neighbour inside the bounds (if valid), the
/// horizontal ones (+x, -x, +y, -y) before those above and below: the point a camera must see to
/// clear this frontier voxel. Empty when FacesUnknownInBounds is false.
MAVEX_API std::optional<Eigen::Vector3d> UnknownNeighbourInBounds(const Map& map, const Eigen::Vector3d& voxel_W,
                                                                  const Aabb& bounds_W);

}  // namespace mavex
