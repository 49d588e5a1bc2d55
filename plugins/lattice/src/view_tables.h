#pragma once
// Seed 000 §II-A.2 (Heng et al. 2015): per lattice heading, the view frustum's voxels, each with
// the voxels it would occlude if occupied and the image projections of its faces, precomputed
// once and cached in a file keyed by every parameter that changes them. Alg. 1 (information gain
// without raycasting) reads them with memory look-ups and integer arithmetic only.
//
// "Occluded by v" is stored as a ray tree: a voxel's parent is the voxel the ray from the camera
// to its centre crosses just before entering it, and the voxels are kept in depth-first order,
// so those v occludes are the run after v up to the end of its subtree. A voxel's ancestors are
// the voxels the rays to its ancestors cross, one voxel on from each other: the chain of voxels a
// 26-connected path takes towards the camera. It equals the literal definition (the voxels the
// ray to the voxel's centre crosses) wherever occupied voxels form surfaces the chain cannot slip
// past (walls, floors and boxes seen face on, tested); at a surface's rim the chain and the ray
// may pass on different sides. `mavex bench utility` measures the agreement on recorded maps.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "mavex/core/context.h"
#include "mavex/core/map.h"
#include "mavex/core/types.h"

namespace mavex::lattice {

/// What the tables depend on; Key() names every value, for the cache.
struct ViewSetup {
  double resolution_m = 0.1;
  Eigen::Vector3d sub_voxel = Eigen::Vector3d::Constant(0.5);  // lattice points inside their voxel, in voxels
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();  // camera mount on the body
  double min_range_m = 0.0, max_range_m = 5.0;             // depth along the optical axis
  double max_incidence_rad = M_PI / 3.0;                   // theta_max of the faces
  double min_face_pixels = 25.0;                           // p
  std::string Key() const;
};

/// The view-table keys a table-reading utility declares (lattice_info_gain, zbuffer_coverage):
/// the same keys, the same defaults, so utilities that keep them share one cache file.
struct ViewConfig {
  std::optional<double> fixed_height_m;
  double max_incidence_deg = 60.0;
  double min_face_pixels = 25.0;
  std::optional<std::string> cache_dir;
  template <class V>
  void Visit(V& v) {
    v("fixed_height_m", fixed_height_m,
      "the lattice's fixed flight height, m, as in the planner and selector (null: the sampling band's floor)");
    v("max_incidence_deg", max_incidence_deg, "theta_max of the face tables (Alg. 2's), deg").Within(0.0, 90.0);
    v("min_face_pixels", min_face_pixels, "p: least projected area of a tabled face, pixels").NonNegative();
    v("cache_dir", cache_dir,
      "folder of the table cache (null: $MAVEX_CACHE_DIR, else $XDG_CACHE_HOME/mavex, else ~/.cache/mavex; \"\": no "
      "cache)");
  }
};

/// The tables' setup from the config and a plugin's Context (its map's resolution, its sensor's
/// intrinsics, mount and range, the exploration bounds and sampling band); ConfigError naming
/// the block for a fixed height outside the bounds, UsageError without bounds.
ViewSetup MakeViewSetup(const ViewConfig& config, const Context& context);
/// The cache folder the config names (see ViewConfig::cache_dir); empty: no cache.
std::filesystem::path CacheDir(const std::optional<std::string>& configured);

/// One face of a frustum voxel that a camera at the heading observes: incidence of the ray to
/// the face's centre at most theta_max, projection at least p pixels (DESIGN §6's rules, whose
/// ray goes to the face centre), the face's centre in the image.
struct FaceProjection {
  std::int32_t node = 0;             // the voxel, an index into the table's nodes
  std::uint8_t face = 0;             // 0..5: -x, +x, -y, +y, -z, +z
  std::array<std::int16_t, 8> uv{};  // image coordinates of its 4 corners, 1/8 pixel, in order around the face
};

/// The tables of one heading. Nodes are voxel offsets from the lattice point's voxel.
struct ViewTable {
  std::vector<std::array<std::int16_t, 3>> offset;  // depth-first order of the ray tree
  std::vector<std::int32_t> end;                    // one past the last node of each node's subtree
  std::vector<std::uint8_t>
      counted;  // 1: in the frustum; 0: an occluder outside it (a ray's voxel whose centre is not)
  std::vector<std::int32_t> extra_begin;            // per node (and one past the last): its extra occluders in `extras`
  std::vector<std::array<std::int16_t, 3>> extras;  // the ray's voxels between a node's parent and the node
  std::vector<std::int32_t> by_distance;  // the counted nodes, by increasing distance of their centres from the camera
  std::vector<FaceProjection> faces;      // in the order of by_distance
  Eigen::Vector3i lo = Eigen::Vector3i::Zero(), hi = Eigen::Vector3i::Zero();  // box of the offsets
  std::int32_t frustum_voxels = 0;                                             // |V_psi|
  /// Derived, what Alg. 1 reads, one 8-byte record a node in depth-first order: its index in the
  /// box lo..hi (x fastest) and its subtree's end shifted left by one, with `counted` in bit 0.
  struct Walk {
    std::int32_t linear;
    std::int32_t end_counted;
    std::int32_t extra_begin;
  };
  std::vector<Walk> walk;                  // one more than the nodes: a sentinel
  std::vector<std::int32_t> extra_linear;  // derived: the extras' box indices
};

class ViewTables {
 public:
  /// Builds the tables of the 16 lattice headings (state_lattice.h's Headings()).
  static ViewTables Build(const ViewSetup& setup);
  /// The tables from `dir` when a file there was built from the same setup; otherwise built and
  /// written there (atomically). A file that cannot be read, is truncated, corrupt or of other
  /// parameters is never used: `log` gets a warning saying why, and the tables are rebuilt (a
  /// load or a build is logged at info, a cache that cannot be written is a warning). An empty
  /// `dir` builds without a cache.
  static ViewTables LoadOrBuild(const ViewSetup& setup, const std::filesystem::path& dir,
                                const std::function<void(LogLevel, const std::string&)>& log);
  /// Reads a file; none (with `why`) when unreadable, corrupt or of another setup.
  static std::optional<ViewTables> Load(const std::filesystem::path& file, const ViewSetup& setup, std::string* why);
  void Save(const std::filesystem::path& file) const;
  static std::filesystem::path CacheFile(const ViewSetup& setup, const std::filesystem::path& dir);

  const ViewTable& table(int heading) const { return tables_[heading]; }
  const ViewSetup& setup() const { return setup_; }
  /// max |V_psi| over the headings: the bound of Alg. 1 (seed 000 §II-B).
  std::int32_t max_frustum_voxels() const;
  std::size_t Bytes() const;
  double build_ms = 0.0, load_ms = 0.0;  // how this instance was made (one of them is 0)

 private:
  void Derive();  // the box indices of every table
  ViewSetup setup_;
  std::array<ViewTable, 16> tables_;
};

/// Voxels Alg. 1 leaves out: a bit per voxel, stored per 8^3 block of the map's voxel grid.
class VoxelSet {
 public:
  void Insert(const Eigen::Vector3i& voxel);
  bool Contains(const Eigen::Vector3i& voxel) const;
  std::size_t size() const { return size_; }
  /// Every voxel of the set inside the box [first, first + size) whose state is unknown becomes
  /// free in `states` (the box's states, x fastest): counted for nothing, occluding nothing.
  void ClearIn(const Eigen::Vector3i& first, const Eigen::Vector3i& size, VoxelState* states) const;

 private:
  std::unordered_map<std::uint64_t, std::array<std::uint64_t, 8>> blocks_;  // 512 bits a block
  std::size_t size_ = 0;
};

/// The voxel of the lattice-aligned point nearest to a position (the point at setup.sub_voxel
/// inside its voxel): the voxel the tables are translated to for a view from there.
Eigen::Vector3i ViewVoxel(const ViewSetup& setup, const Eigen::Vector3d& p_W);

/// What lattice views counted and the sensor did not see once it observed from them, per heading:
/// voxels behind a surface the map does not hold as occupied on the voxel's chain.
class UnobservedVoxels {
 public:
  /// After the sensor observed from `view_W` (its frame integrated into `map`): when that is a
  /// lattice view (within 1 mm of a lattice-aligned point, 1 mrad of a heading), the voxels its
  /// table still counts are left out of later counts at its heading. Returns how many were added,
  /// -1 for a pose that is no lattice view (nothing learnt: its camera saw another frustum).
  int Learn(const ViewTables& tables, const Map& map, const Pose& view_W, const Eigen::Vector3i& count_lo,
            const Eigen::Vector3i& count_hi, std::vector<VoxelState>& scratch);
  const VoxelSet& at(int heading) const { return by_heading_[heading]; }

 private:
  std::array<VoxelSet, 16> by_heading_;
  std::vector<Eigen::Vector3i> counted_;
};

/// Alg. 1: the unknown voxels of the heading's frustum, seen from the lattice point in `voxel`,
/// that no occupied voxel occludes, counting only voxels inside [count_lo, count_hi] (the
/// exploration bounds, in voxels) and not in `ignored` (may be null). `states` is scratch,
/// resized to the table's box. With `counted`, the counted voxels are appended to it.
int InformationGain(const ViewTable& table, const Map& map, const Eigen::Vector3i& voxel,
                    const Eigen::Vector3i& count_lo, const Eigen::Vector3i& count_hi, std::vector<VoxelState>& states,
                    const VoxelSet* ignored = nullptr, std::vector<Eigen::Vector3i>* counted = nullptr);

/// The paper's definition by brute force, for tests and benchmarks: every voxel whose centre lies
/// in the camera's frustum (six planes: the image's four edges, the min and max depth), unknown
/// and inside [count_lo, count_hi], with no occupied voxel on the ray from the camera to its centre
/// (Amanatides-Woo, the camera's own voxel and the voxel itself left out).
int BruteForceInformationGain(const Map& map, const Eigen::Isometry3d& X_WS, const CameraIntrinsics& intrinsics,
                              double min_range_m, double max_range_m, const Eigen::Vector3i& count_lo,
                              const Eigen::Vector3i& count_hi);

}  // namespace mavex::lattice
