#pragma once
// Receding-horizon next-best-view planning (Bircher et al., ICRA 2016, "Receding Horizon
// 'Next-Best-View' Planner for 3D Exploration"; NBVP): an RRT grown from the current pose in known
// free space, each node a viewpoint with a sampled yaw, scored by the unknown volume it sees
// discounted by the distance flown to reach it; only the first edge of the best branch is flown,
// and the rest of that branch seeds the next tree. The algorithm alone, over the core interfaces.
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "mavex/core/map.h"
#include "mavex/core/params.h"
#include "mavex/core/stop_condition.h"
#include "mavex/core/types.h"

namespace mavex::nbvp {

/// Parameters, named and defaulted as in the authors' public configuration
/// (ethz-asl/nbvplanner, nbvplanner/resource/exploration.yaml) where it has them.
struct NbvpConfig {
  double extension_range_m = 1.0;      // nbvp/tree/extension_range
  int initial_iterations = 30;         // nbvp/tree/initial_iterations (15 in the later rotors interface)
  int cutoff_iterations = 200;         // nbvp/tree/cuttoff_iterations
  double degressive_coeff = 0.5;       // nbvp/gain/degressive_coeff, lambda, 1/m
  double zero_gain_m3 = 0.0;           // nbvp/gain/zero
  std::optional<double> gain_range_m;  // nbvp/gain/range; null: the sensor's max range (d_max)
  double overshoot_m = 0.5;            // system/bbx/overshoot
  bool reuse_best_branch = true;       // the receding horizon: seed the next tree with the branch
  bool global_fallback = true;         // a mavex addition, after AEP (Selin et al. 2019)
  template <class V>
  void Visit(V& v) {
    v("extension_range_m", extension_range_m, "longest edge of the tree, m (nbvp/tree/extension_range)").Positive();
    v("initial_iterations", initial_iterations,
      "samples drawn at least per planning iteration (nbvp/tree/initial_iterations)")
        .AtLeast(1);
    v("cutoff_iterations", cutoff_iterations,
      "samples at most while no node has gain above zero_gain_m3; then exploration ends (nbvp/tree/cuttoff_iterations)")
        .AtLeast(1);
    v("degressive_coeff", degressive_coeff,
      "lambda of the gain's distance discount e^(-lambda d), 1/m (nbvp/gain/degressive_coeff)")
        .NonNegative();
    v("zero_gain_m3", zero_gain_m3, "a branch must see more unknown volume than this, m^3 (nbvp/gain/zero)")
        .NonNegative();
    v("gain_range_m", gain_range_m,
      "farthest voxel counted in a view's gain, m (nbvp/gain/range); null: the sensor's max range");
    v("overshoot_m", overshoot_m, "each edge must also be free this far beyond its end, m (system/bbx/overshoot)")
        .NonNegative();
    v("reuse_best_branch", reuse_best_branch, "seed each tree with the rest of the previous best branch");
    v("global_fallback", global_fallback,
      "where the tree sees nothing (or leaves no edge) but frontier remains, fly the wavefront path to the nearest "
      "frontier "
      "(AEP, Selin et al. 2019; a mavex addition) instead of ending");
  }
  template <class R>
  void Validate(R& rules) {
    rules.Check(cutoff_iterations >= initial_iterations, "cutoff_iterations", "must be at least initial_iterations");
    rules.Check(!gain_range_m || *gain_range_m > 0.0, "gain_range_m", "must be positive (or null)");
  }
};

/// The camera of a view: its mount on the body and its frustum.
struct ViewModel {
  Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();  // z_S forward, x_S right, y_S down
  double tan_half_hfov = 1.0, tan_half_vfov = 0.577;
  double range_m = 5.0;
};

/// Unknown voxels (inside `bounds_W`, if valid) whose centre lies in the view's frustum within
/// range and is in sight: the segment from the camera to the centre enters no occupied voxel
/// (Map::Raycast). Unknown voxels do not occlude, as in the original's visibility test.
std::int64_t VisibleUnknownVoxels(const Map& map, const Pose& pose_W, const ViewModel& view, const Aabb& bounds_W);

struct TreeNode {
  Pose pose_W;
  int parent = -1;          // index into the tree; -1 for the root
  double distance_m = 0.0;  // along the tree from the root
  double view_m3 = 0.0;     // unknown volume this node sees
  double gain = 0.0;        // parent's gain + view_m3 * e^(-lambda distance_m)
  bool reused = false;      // re-inserted from the previous best branch
};

struct PlanOutcome {
  enum class Status { kFound, kNoGain, kNoEdge, kStopped };
  Status status = Status::kNoGain;
  std::vector<TreeNode> tree;  // tree[0] is the root
  int best = -1;               // the node of highest gain
  int first = -1;              // the first node of the best branch (the pose to fly to)
  int samples = 0;             // samples drawn
  int reused = 0;              // nodes re-inserted from the previous best branch
  int escapes = 0;             // grid directions tried after the cutoff left the tree a root
  double radius_m = 0.0;       // the clearance the tree's edges keep
  std::string message;
};

struct Workspace {
  Aabb bounds_W;              // where nodes may lie (and gain is counted)
  double radius_m = 0.5;      // the vehicle's safety radius
  double min_radius_m = 0.2;  // the least clearance a tree may keep (the plugin: the body's, SphereRadiusForClearance)
                              // where the safety sphere does not fit (a mavex addition)
};

/// One NBVP planner across a mission: the random stream and the remembered branch.
class Nbvp {
 public:
  Nbvp(const NbvpConfig& config, const ViewModel& view, const Workspace& workspace, std::uint64_t seed);

  /// Grows a tree from `current_W` until `initial_iterations` samples are drawn and some node
  /// has gain above zero_gain (or `cutoff_iterations` samples are drawn); then remembers the best
  /// branch beyond its first node. An edge is free when the safety sphere swept along it and
  /// `overshoot_m` beyond is free of occupied and unknown voxels. Where the root's own safety
  /// sphere is not free (a corridor narrower than the sphere plus a voxel on each side), the
  /// tree keeps the largest clearance in [min_radius_m, radius_m] that the root has.
  /// A tree still a root after the cutoff tries moves of whole voxels along the 26 grid
  /// directions, without the overshoot (from a root whose sphere is not free: to a free sphere
  /// along a segment free of occupied voxels but the root's own), at the tree's clearance and
  /// then at smaller ones down to min_radius_m (the tree keeps the first that lets an edge leave). kNoEdge: no edge
  /// from the root is free; kNoGain: nothing worth seeing after the cutoff. Polls `stop` once per sample.
  PlanOutcome Plan(const Map& map, const Pose& current_W, const StopCondition& stop);

  /// Poses of the remembered branch, from the node after the first outward.
  const std::vector<Pose>& remembered_branch() const { return memory_; }
  void Reset() { memory_.clear(); }

 private:
  // A node towards `target` (at most the extension away from its nearest node) if the edge is
  // free; `escaping`: without the overshoot, and out of the root's voxel if its sphere is not free.
  bool Insert(const Map& map, std::vector<TreeNode>& tree, Eigen::Vector3d target, double yaw, bool reused,
              double radius_m, bool escaping) const;
  double TreeRadius(const Map& map, const Eigen::Vector3d& root_W) const;
  double Uniform();

  NbvpConfig config_;
  ViewModel view_;
  Workspace workspace_;
  std::mt19937_64 rng_;
  std::vector<Pose> memory_;
};

}  // namespace mavex::nbvp
