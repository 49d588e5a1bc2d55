#include "nbvp.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mavex::nbvp {

std::int64_t VisibleUnknownVoxels(const Map& map, const Pose& pose_W, const ViewModel& view, const Aabb& bounds_W) {
  const Eigen::Isometry3d X_WS = pose_W.ToIsometry() * view.X_BS;
  const Eigen::Vector3d origin = X_WS.translation();
  const Eigen::Matrix3d R_SW = X_WS.linear().transpose();
  const double range = view.range_m;
  // The pyramid to depth `range` holds every point of the frustum within range.
  Eigen::Vector3d lo = origin, hi = origin;
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) {
      const Eigen::Vector3d corner =
          X_WS * Eigen::Vector3d(sx * view.tan_half_hfov * range, sy * view.tan_half_vfov * range, range);
      lo = lo.cwiseMin(corner);
      hi = hi.cwiseMax(corner);
    }
  }
  if (bounds_W.IsValid()) {
    lo = lo.cwiseMax(bounds_W.min_W);
    hi = hi.cwiseMin(bounds_W.max_W);
  }
  const double res = map.specs().resolution_m;
  Eigen::Vector3i first, last;
  for (int a = 0; a < 3; ++a) {
    first[a] = static_cast<int>(std::ceil(lo[a] / res - 0.5));  // centres (i + 0.5) res >= lo
    last[a] = static_cast<int>(std::floor(hi[a] / res - 0.5));  // centres <= hi
  }
  std::vector<Eigen::Vector3d> centres;
  for (int i = first.x(); i <= last.x(); ++i) {
    for (int j = first.y(); j <= last.y(); ++j) {
      for (int k = first.z(); k <= last.z(); ++k) {
        const Eigen::Vector3d c((i + 0.5) * res, (j + 0.5) * res, (k + 0.5) * res);
        const Eigen::Vector3d d = c - origin;
        if (d.squaredNorm() > range * range) continue;
        const Eigen::Vector3d p_S = R_SW * d;
        if (p_S.z() <= 0.0 || std::abs(p_S.x()) > view.tan_half_hfov * p_S.z() ||
            std::abs(p_S.y()) > view.tan_half_vfov * p_S.z()) {
          continue;
        }
        centres.push_back(c);
      }
    }
  }
  std::vector<VoxelState> states(centres.size());
  map.States(centres.data(), centres.size(), states.data());
  std::int64_t visible = 0;
  for (std::size_t n = 0; n < centres.size(); ++n) {
    if (states[n] != VoxelState::kUnknown) continue;
    const Eigen::Vector3d d = centres[n] - origin;
    const double distance = d.norm();
    if (distance < 1e-9 || map.Raycast(origin, d / distance, distance).status == RaycastResult::Status::kMaxRange)
      ++visible;
  }
  return visible;
}

Nbvp::Nbvp(const NbvpConfig& config, const ViewModel& view, const Workspace& workspace, std::uint64_t seed)
    : config_(config), view_(view), workspace_(workspace), rng_(seed) {}

double Nbvp::Uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

double Nbvp::TreeRadius(const Map& map, const Eigen::Vector3d& root_W) const {
  const double full = workspace_.radius_m, least = std::min(workspace_.min_radius_m, full);
  if (map.IsSphereFree(root_W, full, UnknownSpace::kBlocked)) return full;
  if (!map.IsSphereFree(root_W, least, UnknownSpace::kBlocked)) return least;  // no edge will be free
  double lo = least, hi = full;                                                // free at lo, not at hi
  for (int i = 0; i < 10; ++i) {
    const double mid = 0.5 * (lo + hi);
    (map.IsSphereFree(root_W, mid, UnknownSpace::kBlocked) ? lo : hi) = mid;
  }
  return lo;
}

bool Nbvp::Insert(const Map& map, std::vector<TreeNode>& tree, Eigen::Vector3d target, double yaw, bool reused,
                  double radius_m, bool escaping) const {
  int parent = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t n = 0; n < tree.size(); ++n) {
    const double d = (tree[n].pose_W.position_W - target).squaredNorm();
    if (d < nearest) {
      nearest = d;
      parent = static_cast<int>(n);
    }
  }
  const Eigen::Vector3d from = tree[parent].pose_W.position_W;
  Eigen::Vector3d direction = target - from;
  const double length = direction.norm();
  if (length < 1e-6) return false;
  if (length > config_.extension_range_m) direction *= config_.extension_range_m / length;
  const Eigen::Vector3d to = from + direction;
  const Eigen::Vector3d beyond = to + direction.normalized() * (escaping ? 0.0 : config_.overshoot_m);
  const double r = map.specs().resolution_m;
  // An escape from a root whose own sphere is not free (a surface seen late, or coarse voxels):
  // to a free sphere along a segment that passes no occupied voxel but the root's own.
  const bool free = escaping && !map.IsSphereFree(from, radius_m, UnknownSpace::kBlocked)
                        ? map.IsSphereFree(to, radius_m, UnknownSpace::kBlocked) &&
                              map.IsSweptSphereFree(LeavingVoxel(from, to, r), to, 0.5 * r, UnknownSpace::kFree)
                        : map.IsSweptSphereFree(from, beyond, radius_m, UnknownSpace::kBlocked);
  if (!free) return false;
  TreeNode node;
  node.pose_W = Pose(to, WrapAngle(yaw));
  node.parent = parent;
  node.distance_m = tree[parent].distance_m + direction.norm();
  const double voxel_m3 = std::pow(map.specs().resolution_m, 3);
  node.view_m3 = static_cast<double>(VisibleUnknownVoxels(map, node.pose_W, view_, workspace_.bounds_W)) * voxel_m3;
  node.gain = tree[parent].gain + node.view_m3 * std::exp(-config_.degressive_coeff * node.distance_m);
  node.reused = reused;
  tree.push_back(node);
  return true;
}

PlanOutcome Nbvp::Plan(const Map& map, const Pose& current_W, const StopCondition& stop) {
  PlanOutcome out;
  TreeNode root;
  root.pose_W = current_W;
  root.gain = config_.zero_gain_m3;
  out.tree.push_back(root);
  double best_gain = config_.zero_gain_m3;
  out.radius_m = TreeRadius(map, current_W.position_W);
  auto note_best = [&] {
    const TreeNode& node = out.tree.back();
    if (node.gain > best_gain) {
      best_gain = node.gain;
      out.best = static_cast<int>(out.tree.size()) - 1;
    }
  };
  if (config_.reuse_best_branch) {
    for (const Pose& pose : memory_) {
      if (Insert(map, out.tree, pose.position_W, pose.yaw_rad, true, out.radius_m, false)) {
        ++out.reused;
        note_best();
      }
    }
  }
  // Samples uniform in the bounds less the safety radius: the original samples a ball around the
  // root that holds the bounds, rejecting what falls outside (the same distribution).
  const Eigen::Vector3d lo = workspace_.bounds_W.min_W + Eigen::Vector3d::Constant(workspace_.radius_m);
  const Eigen::Vector3d hi = (workspace_.bounds_W.max_W - Eigen::Vector3d::Constant(workspace_.radius_m)).cwiseMax(lo);
  bool stopped = false;
  while (out.samples < config_.initial_iterations || (out.best < 0 && out.samples < config_.cutoff_iterations)) {
    if (stop.ShouldStop(out.samples)) {
      stopped = true;
      break;
    }
    Eigen::Vector3d target;
    for (int a = 0; a < 3; ++a) target[a] = lo[a] + Uniform() * (hi[a] - lo[a]);
    const double yaw = -M_PI + 2.0 * M_PI * Uniform();
    ++out.samples;
    if (Insert(map, out.tree, target, yaw, false, out.radius_m, false)) note_best();
  }

  // A tree that is still its root after the cutoff (a tight spot: few directions are free, and
  // uniform samples over the bounds rarely fall in them) tries the 26 grid directions, moves of
  // whole voxels (as many as the extension holds, then halving), deterministically and without
  // the overshoot (free space 0.5 m beyond each edge is what the tight spot lacks), and from a
  // root whose own sphere is not free, out of its voxel (Insert): at 0.4 m in the apartment, the
  // root's sphere held an occupied voxel's centre (its clearance, 0.546 m, is the least), no
  // sampled edge was free, and 7 of 10 runs ended `stuck`.
  // Failing that, the same at clearances down to min_radius_m, in four steps: the tree then keeps
  // the one that let an edge leave.
  const double least = std::min(workspace_.min_radius_m, out.radius_m);
  // Whole voxels: a move keeps the root's offset to the voxel centres, by which its sphere fits.
  const double voxel_m = map.specs().resolution_m;
  const int most = std::max(1, static_cast<int>(std::floor(config_.extension_range_m / voxel_m)));
  for (int step = 0; step <= 4 && !stopped && out.tree.size() == 1; ++step) {
    const double radius = out.radius_m - step * 0.25 * (out.radius_m - least);
    for (int voxels = most; voxels >= 1; voxels = voxels > 1 ? voxels / 2 : 0) {
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if (!dx && !dy && !dz) continue;
            const Eigen::Vector3d target = current_W.position_W + voxels * voxel_m * Eigen::Vector3d(dx, dy, dz);
            if (!workspace_.bounds_W.Contains(target)) continue;
            ++out.escapes;
            const double yaw = dx || dy ? std::atan2(dy, dx) : current_W.yaw_rad;  // facing the way out
            if (Insert(map, out.tree, target, yaw, false, radius, true)) note_best();
          }
        }
      }
      if (out.tree.size() > 1) {
        out.radius_m = radius;
        break;
      }
    }
  }

  memory_.clear();
  if (out.best < 0) {
    out.status = stopped                ? PlanOutcome::Status::kStopped
                 : out.tree.size() == 1 ? PlanOutcome::Status::kNoEdge
                                        : PlanOutcome::Status::kNoGain;
    out.message =
        out.tree.size() == 1
            ? "no free edge from the current pose in " + std::to_string(out.samples) + " samples" +
                  (out.radius_m < workspace_.radius_m ? " at a clearance of " + std::to_string(out.radius_m) + " m"
                                                      : "") +
                  " and " + std::to_string(out.escapes) + " grid moves down to a clearance of " +
                  std::to_string(least) + " m"
            : "no branch sees more than " + std::to_string(config_.zero_gain_m3) + " m^3 of unknown space after " +
                  std::to_string(out.samples) + " samples (" + std::to_string(out.tree.size() - 1) + " nodes)";
    return out;
  }
  // The first node of the best branch is flown to; the rest is remembered, outward.
  std::vector<int> branch;
  for (int n = out.best; n > 0; n = out.tree[n].parent) branch.push_back(n);
  out.first = branch.back();
  for (auto it = branch.rbegin() + 1; it != branch.rend(); ++it) memory_.push_back(out.tree[*it].pose_W);
  out.status = PlanOutcome::Status::kFound;
  out.message = "best branch: " + std::to_string(branch.size()) + " nodes, gain " + std::to_string(best_gain) +
                " m^3; tree of " + std::to_string(out.tree.size()) + " nodes (" + std::to_string(out.reused) +
                " reused) from " + std::to_string(out.samples) + " samples, clearance " + std::to_string(out.radius_m) +
                " m";
  return out;
}

}  // namespace mavex::nbvp
