// Frontier clusters and their viewpoints: FindViewpoints and ClusterSet (frontier_tour.h).
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "frontier_tour.h"
#include "grid_search.h"
#include "nearest_frontier.h"

namespace mavex::frontier_tour {

std::vector<Viewpoint> FindViewpoints(const Map& map, const std::vector<Eigen::Vector3d>& points_W,
                                      const Eigen::Vector3d& centre_W, const SamplingRegion& area,
                                      const ViewOptions& o) {
  std::vector<Eigen::Vector3d> checked;
  const std::size_t stride =
      std::max<std::size_t>(1, (points_W.size() + o.max_voxels_checked - 1) / o.max_voxels_checked);
  for (std::size_t k = 0; k < points_W.size(); k += stride) checked.push_back(points_W[k]);
  // Each candidate's count of points in known free sight (with known_free_first) and of those no
  // occupied voxel hides: the second is the measure when no candidate has the first.
  std::vector<Viewpoint> found, hopeful;
  const int rings = static_cast<int>(std::floor(o.max_view_distance_m + 1e-9));
  for (int ring = 1; ring <= rings; ++ring) {
    for (int k = 0; k < o.ring_points; ++k) {
      const double angle = 2.0 * M_PI * k / o.ring_points;
      Eigen::Vector3d p = centre_W + ring * Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
      p.z() = std::clamp(p.z(), area.min_z_m, area.max_z_m);
      if (area.bounds_W.IsValid() && !area.bounds_W.Contains(p)) continue;
      if (!map.IsSphereFree(p, o.radius_m, UnknownSpace::kBlocked)) continue;
      const double yaw = std::atan2(centre_W.y() - p.y(), centre_W.x() - p.x());
      int sees = 0, unoccluded = 0;
      for (const Eigen::Vector3d& v : checked) {
        const Eigen::Vector3d d = v - p;
        const double distance = d.norm(), horizontal = d.head<2>().norm();
        if (distance > o.range_m || horizontal < 1e-6) continue;
        if (std::abs(WrapAngle(std::atan2(d.y(), d.x()) - yaw)) > 0.5 * o.hfov_rad) continue;
        if (std::abs(std::atan2(d.z(), horizontal)) > 0.5 * o.vfov_rad) continue;
        if (o.known_free_first && nearest_frontier::InKnownFreeSight(map, p, v)) {
          ++sees;
        } else if (found.empty() && map.Raycast(p, d / distance, distance).status != RaycastResult::Status::kHit) {
          ++unoccluded;
        }
      }
      if (sees > 0) {
        found.push_back(Viewpoint{Pose(p, yaw), sees});
      } else if (found.empty() && unoccluded > 0) {
        hopeful.push_back(Viewpoint{Pose(p, yaw), unoccluded});
      }
    }
  }
  if (found.empty()) found = std::move(hopeful);
  std::stable_sort(found.begin(), found.end(), [](const Viewpoint& a, const Viewpoint& b) { return a.sees > b.sees; });
  std::vector<Viewpoint> best;
  for (const Viewpoint& v : found) {
    if (static_cast<int>(best.size()) >= o.max_viewpoints || 2 * v.sees < found.front().sees) break;
    best.push_back(v);
  }
  return best;
}

const std::vector<Cluster>& ClusterSet::Update(const Map& map, const GoalRequest& request, const SamplingRegion& area,
                                               const ViewOptions& o) {
  searched_ = 0;
  clusters_.clear();
  const int blocks_per_cube =
      std::max(1, static_cast<int>(std::lround(cluster_size_m_ / (8.0 * map.specs().resolution_m))));
  std::map<lattice::LatticeKey, std::vector<const FrontierBlock*>> cubes;  // in key order: deterministic
  for (const FrontierBlock* block : UsableFrontierBlocks(map, request)) {
    const Eigen::Vector3i cube = (block->block_index.cast<double>() / blocks_per_cube).array().floor().cast<int>();
    cubes[lattice::PackKey(cube)].push_back(block);
  }
  std::unordered_map<std::uint64_t, Cluster> kept;
  for (const auto& [key, blocks] : cubes) {
    std::vector<std::pair<std::uint64_t, int>> members;
    for (const FrontierBlock* b : blocks) members.emplace_back(b->morton, b->frontier_voxels);
    const auto cached = cache_.find(key);
    if (cached != cache_.end() && cached->second.members == members) {
      clusters_.push_back(cached->second);
      kept.emplace(key, cached->second);
      continue;
    }
    std::vector<Eigen::Vector3d> usable, faces;  // frontier voxels and their faces to unknown space
    std::uint64_t representative = 0;
    std::size_t most = 0;
    for (const FrontierBlock* b : blocks) {
      const std::size_t before = usable.size();
      for (const Eigen::Vector3d& voxel : map.FrontierVoxels(*b)) {
        if (area.bounds_W.IsValid() && !area.bounds_W.Contains(voxel)) continue;
        const std::optional<Eigen::Vector3d> unknown = UnknownNeighbourInBounds(map, voxel, area.bounds_W);
        if (!unknown) continue;
        usable.push_back(voxel);
        faces.push_back(0.5 * (voxel + *unknown));
      }
      if (usable.size() - before > most) most = usable.size() - before, representative = b->morton;
    }
    if (usable.empty()) continue;
    Cluster cluster;
    cluster.block = representative;
    cluster.members = std::move(members);
    for (const Eigen::Vector3d& v : usable) cluster.centre_W += v / static_cast<double>(usable.size());
    cluster.viewpoints = FindViewpoints(map, o.known_free_first ? faces : usable, cluster.centre_W, area, o);
    ++searched_;
    clusters_.push_back(cluster);
    kept.emplace(key, std::move(cluster));
  }
  cache_ = std::move(kept);
  return clusters_;
}

void ClusterSet::Forget(std::uint64_t block) {
  for (auto it = cache_.begin(); it != cache_.end(); ++it) {
    for (const auto& [member, count] : it->second.members) {
      if (member == block) {
        cache_.erase(it);
        return;
      }
    }
  }
}

}  // namespace mavex::frontier_tour
