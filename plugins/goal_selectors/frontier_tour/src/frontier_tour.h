#pragma once
// A global tour over the frontier, after FUEL (Zhou et al. 2021, "FUEL: Fast UAV Exploration
// using Incremental Frontier Structure and Hierarchical Planning"): frontier clusters kept across
// selections with a few viewpoints each, an open tour from the vehicle through one viewpoint of
// every cluster (a TSP by nearest neighbour and 2-opt), the viewpoints of the first clusters
// chosen again together near the vehicle, and the first one the path planner reaches flown to.
// The algorithm alone, over the core interfaces.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mavex/core/goal_selector.h"
#include "mavex/core/map.h"
#include "mavex/core/params.h"
#include "mavex/core/path_planner.h"
#include "mavex/core/vehicle.h"

namespace mavex::frontier_tour {

struct FrontierTourConfig {
  int max_plans = 4;
  double max_view_distance_m = 3.0;
  int ring_points = 16;
  int viewpoints_per_cluster = 3;
  int refine_clusters = 3;
  int max_voxels_checked = 32;
  double cluster_size_m = 2.0;
  int max_tour_clusters = 100;
  double min_cluster_fraction = 0.1;
  std::int64_t wavefront_max_nodes = 20000;
  double lattice_step_m = 0.25;
  std::string sight = "unoccluded";
  bool spread_turns = false;
  template <class V>
  void Visit(V& v) {
    v("max_plans", max_plans, "paths planned per selection at most, to the clusters in tour order").AtLeast(1);
    v("max_view_distance_m", max_view_distance_m,
      "viewpoints lie on rings 1 m apart around a cluster's centre, out to this, m")
        .Within(1.0, 20.0);
    v("ring_points", ring_points, "viewpoint candidates per ring, evenly around").Within(4, 64);
    v("viewpoints_per_cluster", viewpoints_per_cluster, "viewpoints kept per cluster, the best first").Within(1, 10);
    v("refine_clusters", refine_clusters,
      "clusters at the tour's start whose viewpoints are chosen again together (0: none)")
        .Within(0, 10);
    v("max_voxels_checked", max_voxels_checked,
      "a cluster's frontier voxels checked for sight from a viewpoint, at most")
        .Within(1, 512);
    v("cluster_size_m", cluster_size_m,
      "frontier blocks are clustered in cubes of about this edge (a whole number of blocks, one at least), m")
        .Within(0.1, 20.0);
    v("max_tour_clusters", max_tour_clusters,
      "the tour runs through this many clusters at most, those nearest in time from the vehicle")
        .Within(2, 10000);
    v("min_cluster_fraction", min_cluster_fraction,
      "clusters with fewer frontier voxels than this fraction of the largest toured one's wait until none is larger "
      "(0: none wait)")
        .Within(0.0, 1.0);
    v("wavefront_max_nodes", wavefront_max_nodes,
      "the tour's times from the vehicle come from a wavefront through known free space of at most this many points "
      "(0: straight lines)")
        .NonNegative();
    v("lattice_step_m", lattice_step_m,
      "spacing of that wavefront's lattice, m (rounded to a multiple of half a voxel)")
        .Within(0.02, 5.0);
    v("sight", sight,
      "what a viewpoint sees: frontier voxels no occupied voxel hides (unoccluded), or the frontier's faces in known "
      "free sight, and only where no viewpoint has one those no occupied voxel hides (known_free_first)")
        .OneOf({"unoccluded", "known_free_first"});
    v("spread_turns", spread_turns,
      "the turn to the goal's yaw is spread over the path, each waypoint facing along the path only as far as slows "
      "no segment (false: every waypoint faces along its segment, the goal its cluster)");
  }
};

/// How viewpoints are found and judged.
struct ViewOptions {
  double radius_m = 0.5;  // the vehicle's planning radius: a viewpoint's sphere is free
  double max_view_distance_m = 3.0;
  int ring_points = 16;
  int max_viewpoints = 3;
  int max_voxels_checked = 32;
  double hfov_rad = 1.57, vfov_rad = 1.05;  // the camera's, facing the cluster's centre level
  double range_m = 5.0;
  bool known_free_first = false;  // FindViewpoints: known free sight first (else: unoccluded)
};

struct Viewpoint {
  Pose pose_W;   // facing the cluster's centre
  int sees = 0;  // of the cluster's checked frontier voxels, those in view and in sight
};

/// The frontier of the frontier blocks in one cube of the clustering grid, with its viewpoints.
struct Cluster {
  std::uint64_t block = 0;  // its block with the most usable frontier voxels: what the mission
                            // counts failures against (ties: the lower Morton code)
  std::vector<std::pair<std::uint64_t, int>> members;  // blocks and their frontier voxel counts
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();  // mean of its usable frontier voxels
  std::vector<Viewpoint> viewpoints;                   // best first; empty: none sees it
};

/// Viewpoints of a cluster: on rings around its centre 1, 2, ... m out to max_view_distance_m,
/// ring_points each, at the centre's height clamped into the band, inside the bounds, with a free
/// sphere (unknown blocked). Each faces the centre and sees those of the points (at most
/// max_voxels_checked, evenly through them) within range and both fields of view that no occupied
/// voxel hides (Map::Raycast reaches them without a hit). With `known_free_first` it sees those in
/// known free sight (nearest_frontier::InKnownFreeSight, FUEL's rule: behind an unknown voxel may
/// be a wall), and only where no candidate sees one so, those no occupied voxel hides (frontier
/// seen only across unknown space is still visited, not given up). The best max_viewpoints seeing
/// at least half as many as the best (and one at least), best first, ties in ring order.
std::vector<Viewpoint> FindViewpoints(const Map& map, const std::vector<Eigen::Vector3d>& points_W,
                                      const Eigen::Vector3d& centre_W, const SamplingRegion& area,
                                      const ViewOptions& options);

/// The clusters: the frontier blocks with at least `request.min_frontier_voxels` voxels, not
/// blacklisted, holding frontier voxels inside the bounds that face unknown space inside them,
/// grouped by cubes of a whole number of blocks about `cluster_size_m` on edge (at 0.1 m, 3 x 3 x
/// 3 blocks of 0.8 m; lone 8^3-voxel blocks made the vehicle hop 0.05-0.5 m between them). Kept
/// across selections: a cluster's viewpoints are searched again only when its blocks or their
/// frontier voxel counts changed (FUEL's incremental frontier structure, at the granularity of
/// the map's frontier blocks).
class ClusterSet {
 public:
  explicit ClusterSet(double cluster_size_m = 2.0) : cluster_size_m_(cluster_size_m) {}
  /// Brings the set up to date with the map; the clusters in Morton order.
  const std::vector<Cluster>& Update(const Map& map, const GoalRequest& request, const SamplingRegion& area,
                                     const ViewOptions& options);
  /// Clusters whose viewpoints the last Update searched.
  int searched() const { return searched_; }
  /// The viewpoints of the cluster holding this block are searched again at the next Update (a
  /// plan to it failed: the map around it may have changed while its frontier did not).
  void Forget(std::uint64_t block);
  void Clear() { cache_.clear(); }

 private:
  double cluster_size_m_;
  std::unordered_map<std::uint64_t, Cluster> cache_;  // by clustering cube
  std::vector<Cluster> clusters_;
  int searched_ = 0;
};

/// An open tour: the order in which to visit nodes 0..n-1 from a start, minimising
/// from_start[first] + sum of between[a][b] along it, for symmetric `between`. Nearest neighbour
/// from the start (ties: lower index), then passes of 2-opt reversals and or-opt moves (a run of
/// up to three nodes, either way round, into another gap: what mends a node left behind) while
/// one shortens the tour, at most `max_passes`. A heuristic, deterministic.
std::vector<int> SolveOpenTour(const std::vector<double>& from_start, const std::vector<std::vector<double>>& between,
                               int max_passes = 100);
double TourCost(const std::vector<int>& order, const std::vector<double>& from_start,
                const std::vector<std::vector<double>>& between);

/// How the tour's times from the vehicle are found.
struct StartTimeOptions {
  double step_m = 0.25;              // lattice spacing
  std::size_t max_expanded = 20000;  // lattice points expanded at most
  double radius_m = 0.5;             // the vehicle's planning radius
};

/// Added to the time of a viewpoint the wavefront could not reach although it searched all it
/// could, s: the tour visits it last, and the path planner (whose lattice is finer) may still
/// find a way there.
inline constexpr double kUnreachedS = 1e5;

/// Flight times from the vehicle to every viewpoint of every cluster, s ([cluster][viewpoint]),
/// through known free space: a nearest_frontier::Wavefront over the map's grid (the lattice kept
/// within a step of the sampling band, at most `max_expanded` points) to a lattice point within
/// 1.5 steps of the viewpoint and in sight of it; the time is max(path / v_max,
/// Vehicle::SegmentTimeS of the straight segment). A viewpoint the search did not reach gets a
/// lower bound, max(the straight time, the searched radius / v_max), plus kUnreachedS when the
/// search ran out of space (then once more at the map's voxel spacing: a coarser lattice misses
/// passages a sphere only just fits). FUEL's costs are A* paths; straight lines led tours through
/// walls (a cluster behind one looks near) and into clusters with no path at all (the mine's tour
/// stuck on them).
std::vector<std::vector<double>> StartTimes(const Map& map, const Pose& start, const std::vector<Cluster>& clusters,
                                            const Vehicle& vehicle, const SamplingRegion& area,
                                            const StartTimeOptions& options);

struct TourOptions {
  int max_plans = 4;
  int refine_clusters = 3;
  int max_clusters = 100;             // toured, the nearest in time from the vehicle (ties: cluster order)
  double min_cluster_fraction = 0.1;  // of the largest toured cluster's frontier voxels: smaller ones wait
  bool spread_turns = false;          // lattice::AssignTravelYaws with w_max / v_max
};

/// Tours the clusters with viewpoints (costs: Vehicle::SegmentTimeS between best viewpoints),
/// chooses the viewpoints of the first `refine_clusters` of the tour again, together, to shorten
/// the way through them to the next cluster's (a shortest path through one viewpoint per cluster),
/// then plans to the clusters in tour order (partial paths allowed), at most `max_plans`, and
/// takes the first path. Yaws: along the path, the goal facing the cluster's centre. Utility
/// 1 / (1 + flight time, s). Clusters no viewpoint sees report kStopped, clusters without a
/// path their planner status, once for each of their blocks (the mission counts that against
/// every block, and gives the cluster up as a whole); clusters not planned report kStopped. Clusters
/// with fewer frontier voxels (their blocks' counts) than `min_cluster_fraction` of the largest
/// cluster that can be toured wait, reported kStopped (never counted against their blocks): they
/// are toured once no larger one is left. kExhausted without
/// clusters, kNoReachable when no path was found. With `start_times` (StartTimes), the times from the vehicle are
/// those, each cluster enters the tour through its best viewpoint with a finite time, and a cluster without one (a
/// caller that knows none can be reached) reports kNoPath without a plan.
GoalResult SelectByTour(const std::vector<Cluster>& clusters, const GoalRequest& request, PathPlanner& planner,
                        const Vehicle& vehicle, const TourOptions& options, const StopCondition& stop,
                        const std::vector<std::vector<double>>* start_times = nullptr);

}  // namespace mavex::frontier_tour
