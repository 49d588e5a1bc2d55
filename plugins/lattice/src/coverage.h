#pragma once
// Seed 000 §II-C, Alg. 2 (Heng et al. 2015): the marginal coverage C(s | S) of a lattice view, the
// voxel faces it observes that neither the map has marked as observed nor an earlier view of S
// claimed, by a z-buffer of face indices filled from the precomputed face projections (view
// tables) in order of distance: look-ups and integer arithmetic only. The algorithm alone.
#include <Eigen/Geometry>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "mavex/core/map.h"
#include "mavex/core/types.h"
#include "view_tables.h"

namespace mavex::lattice {

/// A face of a map voxel: the voxel and its face 0..5 (-x, +x, -y, +y, -z, +z; bit f of a
/// Map::ObservedFacesInBox mask).
struct VoxelFace {
  Eigen::Vector3i voxel;
  int face;
};

/// Faces claimed by the views of S (seed 000's "observed by the MAV at a state t in S").
class FaceSet {
 public:
  void Insert(const VoxelFace& f) { keys_.insert(Key(f)); }
  bool Contains(const VoxelFace& f) const { return keys_.count(Key(f)) != 0; }
  std::size_t size() const { return keys_.size(); }
  void Clear() { keys_.clear(); }

 private:
  static std::uint64_t Key(const VoxelFace& f);
  std::unordered_set<std::uint64_t> keys_;
};

/// Reused buffers of Coverage() (one per caller).
struct CoverageScratch {
  std::vector<VoxelState> states;
  std::vector<std::uint8_t> masks;
  std::vector<std::uint32_t> visible;  // per table node: the generation that found it visible
  std::vector<std::uint32_t> written;  // per pixel: the generation that wrote it
  std::uint32_t generation = 0;
};

/// Alg. 2 for the heading's table from the lattice point in `voxel`: the occupied voxels no other
/// occupied voxel hides (the ray tree of Alg. 1, extra occluders included) write their tabled
/// faces, nearest voxel first, into a width x height buffer (pixel centres inside a face's
/// projected quad); a face that writes a pixel and is neither marked observed in the map, nor
/// in `claimed` (may be null), nor backed by an occupied voxel across it, counts. Faces the
/// tables leave out (grazing, smaller than p) occlude nothing here; hidden voxels are skipped
/// by the ray tree (so a face partly visible past an outline whose voxel centre is hidden does not
/// count: on hand-built maps within 8 % of the definition, equal on a wall seen head-on). With
/// `counted`, the counted faces are appended. The map must record
/// observed faces (MapSpecs::observed_faces).
int Coverage(const ViewTable& table, const Map& map, const Eigen::Vector3i& voxel, int width_px, int height_px,
             const FaceSet* claimed, CoverageScratch& scratch, std::vector<VoxelFace>* counted = nullptr);

/// The definition by brute force, for tests and benchmarks: every face of an occupied voxel of
/// V_psi (centre in the frustum and the range) whose neighbour across it is not occupied, rasterised with its true
/// depth per pixel (the face's plane on the pixel centre's ray) into a z-buffer; the faces that own a pixel, whose
/// centre lies in the image and the range, seen at an incidence <= max_incidence and with a projected area >=
/// min_face_pixels, not marked observed in the map and not in `claimed`, count.
int BruteForceCoverage(const Map& map, const Eigen::Isometry3d& X_WS, const CameraIntrinsics& intrinsics,
                       double min_range_m, double max_range_m, double max_incidence_rad, double min_face_pixels,
                       const FaceSet* claimed, std::vector<VoxelFace>* counted = nullptr);

}  // namespace mavex::lattice
