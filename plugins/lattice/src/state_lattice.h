#pragma once
// Seed 000 §II (Heng et al. 2015): the 4D state lattice [x y z psi]. Positions on a regular grid
// whose spacing is a whole number of voxels, 16 headings along the grid's (1,0), (2,1), (1,1),
// (1,2) directions (non-uniform yaws, so forward moves end on lattice points), and primitive
// motions: turns on the spot to a neighbouring heading, and moves that keep the heading and stay
// inside the camera's horizontal field of view (the vehicle never flies into space it has not
// seen), optionally vertical moves. Edge costs are flight times by the vehicle model; swaths are
// voxel offsets, stored once per primitive (translational invariance), so collision checks are
// look-ups. The algorithm alone, over the core interfaces.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "grid_search.h"
#include "mavex/core/context.h"
#include "mavex/core/map.h"
#include "mavex/core/params.h"
#include "mavex/core/stop_condition.h"
#include "mavex/core/types.h"
#include "mavex/core/vehicle.h"
#include "state_cache.h"

namespace mavex::lattice {

/// The lattice's parameters, declared alike by every lattice plugin (the same keys, the same
/// defaults: a planner, a selector and a utility that keep them agree on the lattice).
struct LatticeConfig {
  std::optional<double> spacing_m;           // null: the least multiple of the resolution >= 0.2 m
  std::optional<double> fixed_height_m;      // null: levels through the sampling band
  bool vertical_moves = true;                // up and down one level (only without a fixed height)
  std::optional<double> max_move_angle_deg;  // null: half the camera's horizontal field of view
  std::optional<int> shift_voxels;           // null: half the spacing in voxels

  template <class V>
  void Visit(V& v) {
    v("spacing_m", spacing_m,
      "lattice spacing, m: a whole number of map voxels (null: the least multiple of the resolution >= 0.2 m)")
        .Positive();
    v("fixed_height_m", fixed_height_m,
      "fly every state at this height, m (seed 000: 1 m); null: levels from the sampling band's floor up through it");
    v("vertical_moves", vertical_moves, "primitives up and down one level (ignored with a fixed height)");
    v("max_move_angle_deg", max_move_angle_deg,
      "moves deviate at most this much from the heading, deg (null: half the camera's horizontal FOV)")
        .Within(0.0, 90.0);
    v("shift_voxels", shift_voxels,
      "a lattice point whose safety sphere is not free sits instead at the nearest voxel up to this many voxels away "
      "in x and y "
      "whose sphere is (narrow doors between lattice points); null: half the spacing in voxels, 0: off")
        .Within(0, 4);
  }
};

/// The 16 headings: yaw of the grid direction `step` (x, y in lattice units).
struct Heading {
  Eigen::Vector2i step;
  double yaw_rad;
};
const std::array<Heading, 16>& Headings();
/// The heading whose yaw is nearest (ties: the lower index).
int NearestHeading(double yaw_rad);

/// A primitive motion from a state of heading `from`: a move (step != 0, heading kept) or a turn.
struct Primitive {
  Eigen::Vector3i step = Eigen::Vector3i::Zero();  // lattice units
  int to_heading = 0;
  double cost_s = 0.0;  // flight time by the vehicle model
  /// Voxels the safety sphere sweeps that neither end's sphere covers, as offsets from the start
  /// state's voxel (the end spheres are checked as states).
  std::vector<Eigen::Vector3i> swath;
};

struct LatticeState {
  Eigen::Vector3i index = Eigen::Vector3i::Zero();  // position in lattice units
  int heading = 0;
  LatticeKey key() const { return PackKey(index, heading); }
  static LatticeState FromKey(LatticeKey key) { return {KeyIndex(key), KeyLayer(key)}; }
};

/// Where the lattice lies and what it is built from.
struct LatticeSetup {
  double resolution_m = 0.1;
  double spacing_m = 0.2;   // a multiple of the resolution
  double origin_z_m = 1.0;  // height of level 0
  int levels = 1;           // levels 0 .. levels - 1
  bool vertical_moves = false;
  double max_move_angle_rad = M_PI / 4.0;
  int shift_voxels = 1;          // how far a blocked lattice point may move, voxels in x and y
  double safety_radius_m = 0.5;  // the planning radius
  Aabb bounds_W;                 // states lie inside (valid)
};

/// Builds a LatticeSetup from the config and what the host gives; throws ConfigError naming
/// `block` for a spacing that is not a multiple of the resolution or a fixed height outside the
/// bounds or the sampling band.
LatticeSetup MakeSetup(const LatticeConfig& config, const std::string& block, double resolution_m, double hfov_rad,
                       double safety_radius_m, const Aabb& bounds_W, double band_min_z_m, double band_max_z_m);
/// The same from a plugin's Context: its map's resolution, its sensor's horizontal FOV, its
/// vehicle's planning radius, the exploration bounds and the sampling band.
LatticeSetup MakeSetup(const LatticeConfig& config, const Context& context);

/// The lattice geometry and its precomputed primitives and swaths.
class StateLattice {
 public:
  StateLattice(const LatticeSetup& setup, const Vehicle& vehicle);

  const LatticeSetup& setup() const { return setup_; }
  Eigen::Vector3d Position(const Eigen::Vector3i& index) const {
    return origin_W_ + setup_.spacing_m * index.cast<double>();
  }
  Pose StatePose(const LatticeState& s) const { return Pose(Position(s.index), Headings()[s.heading].yaw_rad); }
  /// The map voxel holding a lattice position (integer arithmetic from the origin's voxel).
  Eigen::Vector3i VoxelOf(const Eigen::Vector3i& index) const { return origin_voxel_ + voxels_per_step_ * index; }
  /// Where a lattice point sits when moved to another voxel (the same place inside it).
  Eigen::Vector3d VoxelPosition(const Eigen::Vector3i& voxel) const {
    return origin_W_ + setup_.resolution_m * (voxel - origin_voxel_).cast<double>();
  }
  /// The lattice position nearest to a point (levels clamped to the lattice's).
  Eigen::Vector3i Nearest(const Eigen::Vector3d& p_W) const;
  /// Whether the position lies in the bounds and on a level.
  bool InLattice(const Eigen::Vector3i& index) const;
  const std::vector<Primitive>& Primitives(int heading) const { return primitives_[heading]; }
  /// The voxel offsets (x, y) a blocked lattice point may move by, nearest first (ties in a
  /// fixed order); empty when shift_voxels is 0.
  const std::vector<Eigen::Vector3i>& Shifts() const { return shifts_; }
  /// Voxels the safety sphere sweeps from a lattice point to the point `end` voxels away that
  /// neither end's sphere covers, as offsets from the start's voxel (a primitive's swath).
  std::vector<Eigen::Vector3i> Swath(const Eigen::Vector3i& end) const;
  /// The flight time of a move by `end` voxels between shifted points at a heading (the vehicle
  /// model's; `end` a primitive's move with each end shifted by at most shift_voxels).
  double ShiftedMoveCost(const Eigen::Vector3i& end, int heading) const;
  /// The voxel whose lattice-placed point lies nearest to p.
  Eigen::Vector3i VoxelAt(const Eigen::Vector3d& p_W) const;
  /// Voxels a state's safety sphere covers (SphereCoversVoxel), as offsets from its voxel.
  const std::vector<Eigen::Vector3i>& SphereOffsets() const { return sphere_; }
  /// Where lattice points lie inside their voxel, in voxels ([0, 1) per axis).
  const Eigen::Vector3d& SubVoxel() const { return sub_voxel_; }
  std::size_t SwathVoxels() const;  // over every primitive, for the tables' size report

 private:
  static bool VoxelLess(const Eigen::Vector3i& a, const Eigen::Vector3i& b);
  LatticeSetup setup_;
  Eigen::Vector3d origin_W_;
  Eigen::Vector3i origin_voxel_;
  Eigen::Vector3d sub_voxel_;
  int voxels_per_step_;
  std::array<std::vector<Primitive>, 16> primitives_;
  std::vector<Eigen::Vector3i> sphere_;
  std::vector<Eigen::Vector3i> shifts_;
  std::unordered_map<LatticeKey, double> shifted_costs_;  // by end offset (PackKey)
};

/// Collision checks of states and primitives by look-ups in a StateCache over the bounds:
/// occupied and unknown voxels are blocked (seed 000 plans in known free space). A lattice point
/// whose sphere is not free sits at the first of its Shifts() whose sphere is, if any: a door
/// narrower than the spacing allows is passed through the voxels between lattice points. A
/// state's answer is kept until Reset(), which must follow every map update.
class LatticeCollision {
 public:
  LatticeCollision(const StateLattice& lattice, const Map& map);
  void Reset();
  /// The voxel a lattice position's state sits at (its own or a shifted one); none when blocked.
  std::optional<Eigen::Vector3i> StateVoxel(const Eigen::Vector3i& index);
  bool IsStateFree(const Eigen::Vector3i& index) { return StateVoxel(index).has_value(); }
  /// Where a state sits (its lattice pose when it is blocked).
  Pose StatePose(const LatticeState& state);
  /// The lattice position whose state sits at this point, if one does.
  std::optional<Eigen::Vector3i> StateAt(const Eigen::Vector3d& p_W);
  /// The free state a goal point asks for: the one sitting there, else the nearest lattice
  /// position's when it is free; none otherwise.
  std::optional<Eigen::Vector3i> FreeStateAt(const Eigen::Vector3d& p_W);
  /// The flight time of the move when its end state and its swath are free (the start state,
  /// free, is the caller's); none when blocked.
  std::optional<double> MoveCost(const Eigen::Vector3i& from, const Primitive& primitive);
  const Map& map() const { return map_; }

 private:
  bool AllFree(const Eigen::Vector3i& voxel, const std::vector<Eigen::Vector3i>& offsets);
  const StateLattice& lattice_;
  const Map& map_;
  StateCache cache_;
  std::unordered_map<LatticeKey, int> states_;  // -1 blocked, 0 its own voxel, i: Shifts()[i - 1]
  std::unordered_map<LatticeKey, std::vector<Eigen::Vector3i>> shifted_swaths_;  // by end offset; kept across Reset()
};

/// A*'s heuristic towards a state: the straight flight at v_max between lattice positions, less
/// what shifting both ends can save, plus the turn at w_max. Not a lower bound for a vehicle that
/// turns while it flies (then the paths are near-shortest), kept as lattice_shortest had it.
BestFirstSearch::Heuristic TimeToHeuristic(const StateLattice& lattice, const Vehicle& vehicle,
                                           const LatticeState& goal);

/// A lattice path to the goal's state ends where that state sits, which need not be the goal: it
/// is joined to the goal by a straight segment when its swept sphere is free of occupied and
/// unknown space. True when the path then ends at the goal (a plan is kFound), false when it
/// stops short (kPartial).
bool JoinGoal(Path& path_W, const Pose& goal_W, const Map& map, double safety_radius_m);

/// One search over the lattice from a pose: Dijkstra (no heuristic) or A*. The start joins the
/// lattice through the nearby free states a free straight segment reaches (or, when its own
/// sphere is not free, through the segment that leaves its voxel, as a vehicle that came too close
/// to a new surface must), entering at the heading nearest its yaw at the segment's flight time.
class LatticeSearch {
 public:
  LatticeSearch(const StateLattice& lattice, LatticeCollision& collision, const Vehicle& vehicle, const Pose& start_W,
                BestFirstSearch::Heuristic heuristic = {});
  /// Whether any lattice state joined the start.
  bool started() const { return started_; }
  /// The next state in order of cost (flight time from the start, s); none when all are settled.
  std::optional<BestFirstSearch::Settled> Next();
  /// The poses from the start pose to a reached state: the start, then one waypoint per state
  /// where the motion changes (a turn, or a move in another direction).
  Path PathTo(LatticeKey key) const;
  const BestFirstSearch& search() const { return search_; }

 private:
  const StateLattice& lattice_;
  LatticeCollision& collision_;
  Pose start_W_;
  BestFirstSearch search_;
  bool started_ = false;
};

}  // namespace mavex::lattice
