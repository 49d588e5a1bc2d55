// Plugin glue: the `octomap` Map over Debian's OctoMap 1.9 — the interop backend (.bt files)
// and the speed anchor. Frontiers are tracked with OctoMap's change detection: only the keys a
// scan changed, and their face neighbours, are re-tested.
#include <octomap/OcTree.h>

#include <bitset>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <unordered_map>
#include <unordered_set>

#include "block_grid_map.h"
#include "mavex/core/errors.h"
#include "mavex/core/map.h"
#include "mavex/core/morton.h"
#include "mavex/core/plugin.h"
#include "octomap_file.h"

namespace mavex::maps {
namespace {

using Clock = std::chrono::steady_clock;
double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}
constexpr int kEdge = 8;
constexpr int kKeyOffset = 32768;  // OctoMap's key of the voxel at the origin
const Eigen::Vector3i kFaces[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

int FloorDiv(int v, int d) { return v >= 0 ? v / d : -((-v + d - 1) / d); }

class OctomapMap final : public Map {
 public:
  OctomapMap(const OccupancyConfig& config, const Context&)
      : Map(BlockGridSpecs(config)),
        config_(config),
        tree_(config.resolution_m) {  // frontier blocks are 8^3 groups here too
    tree_.setProbHit(ProbabilityOf(static_cast<float>(config.log_odds_hit)));
    tree_.setProbMiss(ProbabilityOf(static_cast<float>(config.log_odds_miss)));
    tree_.setClampingThresMin(ProbabilityOf(static_cast<float>(config.log_odds_min)));
    tree_.setClampingThresMax(ProbabilityOf(static_cast<float>(config.log_odds_max)));
    tree_.setOccupancyThres(0.5);
    tree_.enableChangeDetection(true);
  }

 private:
  octomap::OcTreeKey KeyOf(const Eigen::Vector3i& v) const {
    return octomap::OcTreeKey(static_cast<octomap::key_type>(v.x() + kKeyOffset),
                              static_cast<octomap::key_type>(v.y() + kKeyOffset),
                              static_cast<octomap::key_type>(v.z() + kKeyOffset));
  }
  Eigen::Vector3i VoxelOf(const octomap::OcTreeKey& k) const {
    return Eigen::Vector3i(k[0], k[1], k[2]) - Eigen::Vector3i::Constant(kKeyOffset);
  }
  Eigen::Vector3i VoxelOf(const Eigen::Vector3d& p) const {
    return (p / specs().resolution_m).array().floor().cast<int>();
  }
  Eigen::Vector3d Centre(const Eigen::Vector3i& v) const {
    return (v.cast<double>().array() + 0.5).matrix() * specs().resolution_m;
  }
  VoxelState StateOfVoxel(const Eigen::Vector3i& v) const {
    if ((v.array() < -kKeyOffset).any() || (v.array() >= kKeyOffset).any()) return VoxelState::kUnknown;
    const octomap::OcTreeNode* node = tree_.search(KeyOf(v));
    if (!node) return VoxelState::kUnknown;
    return StateOf(node->getLogOdds());
  }

  IntegrationStats DoIntegrate(const DepthFrame& frame) override {
    IntegrationStats stats;
    const auto start = Clock::now();
    const CameraIntrinsics& k = frame.intrinsics;
    // Valid pixels are whole beams ending in a hit (the depth image is already range-limited);
    // invalid ones, when configured, are beams truncated at the max range (free, no hit).
    octomap::Pointcloud hits, misses;
    hits.reserve(frame.depth_m.size());
    for (int v = 0; v < k.height_px; ++v) {
      for (int u = 0; u < k.width_px; ++u) {
        float d = frame.At(u, v);
        const bool valid = std::isfinite(d) && d > 0.0f;
        if (!valid) {
          ++stats.pixels_skipped;
          if (!config_.clear_invalid_to_max_range) continue;
          d = static_cast<float>(frame.max_range_m * 2.0);
        }
        const Eigen::Vector3d p =
            frame.X_WS * (d * Eigen::Vector3d((u + 0.5 - k.cx_px) / k.fx_px, (v + 0.5 - k.cy_px) / k.fy_px, 1.0));
        (valid ? hits : misses)
            .push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      }
    }
    const Eigen::Vector3d o = frame.X_WS.translation();
    const octomap::point3d origin(o.x(), o.y(), o.z());
    tree_.insertPointCloud(hits, origin, -1.0);
    if (misses.size() > 0) tree_.insertPointCloud(misses, origin, frame.max_range_m);
    stats.integration_ms = MsSince(start);
    const auto frontier_start = Clock::now();
    stats.voxels_updated = RetestChanged();
    stats.frontier_ms = MsSince(frontier_start);
    return stats;
  }

  // Re-tests the frontier flags of the keys OctoMap saw change, and of their face neighbours.
  std::int64_t RetestChanged() {
    std::int64_t changed_count = 0;
    std::unordered_set<std::uint64_t> seen;
    for (auto it = tree_.changedKeysBegin(); it != tree_.changedKeysEnd(); ++it) {
      ++changed_count;
      const Eigen::Vector3i changed = VoxelOf(it->first);
      for (int n = -1; n < 6; ++n) {
        const Eigen::Vector3i voxel = n < 0 ? changed : Eigen::Vector3i(changed + kFaces[n]);
        if (seen.insert(MortonEncode(voxel)).second) Retest(voxel);
      }
    }
    tree_.resetChangeDetection();
    return changed_count;
  }

  void DoMarkFree(const Eigen::Vector3d& c, double r) override {
    const Eigen::Vector3i lo = VoxelOf(Eigen::Vector3d(c - Eigen::Vector3d::Constant(r)));
    const Eigen::Vector3i hi = VoxelOf(Eigen::Vector3d(c + Eigen::Vector3d::Constant(r)));
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Eigen::Vector3i v(x, y, z);
          if ((Centre(v) - c).norm() > r || (v.array() < -kKeyOffset).any() || (v.array() >= kKeyOffset).any())
            continue;
          if (!tree_.search(KeyOf(v))) tree_.updateNode(KeyOf(v), false);
        }
      }
    }
    RetestChanged();
  }

  void Retest(const Eigen::Vector3i& voxel) {
    bool frontier = StateOfVoxel(voxel) == VoxelState::kFree;
    if (frontier) {
      frontier = false;
      for (const Eigen::Vector3i& d : kFaces) frontier = frontier || StateOfVoxel(voxel + d) == VoxelState::kUnknown;
    }
    const Eigen::Vector3i b(FloorDiv(voxel.x(), kEdge), FloorDiv(voxel.y(), kEdge), FloorDiv(voxel.z(), kEdge));
    const std::uint64_t key = MortonEncode(b);
    const Eigen::Vector3i l = voxel - kEdge * b;
    const int local = (l.z() * kEdge + l.y()) * kEdge + l.x();
    auto it = frontier_bits_.find(key);
    if (!frontier && it == frontier_bits_.end()) return;
    std::bitset<512>& bits = frontier_bits_[key];
    if (bits[local] == frontier) return;
    bits[local] = frontier;
    const int count = static_cast<int>(bits.count());
    if (count > 0) {
      frontier_counts_[key] = count;
    } else {
      frontier_counts_.erase(key);
      frontier_bits_.erase(key);
    }
    frontier_list_dirty_ = true;
  }

  double DoOccupancyProbability(const Eigen::Vector3d& p_W) const override {
    const octomap::OcTreeNode* node = tree_.search(p_W.x(), p_W.y(), p_W.z());
    return node ? node->getOccupancy() : 0.5;
  }
  VoxelState DoState(const Eigen::Vector3d& p_W) const override { return StateOfVoxel(VoxelOf(p_W)); }

  RegionState DoSphereState(const Eigen::Vector3d& c, double radius) const override {
    return SphereStateUpTo(c, radius, VoxelState::kOccupied);
  }
  RegionState DoSweptSphereState(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) const override {
    return SweptBySpheres(a, b, radius, specs().resolution_m,
                          [this](const Eigen::Vector3d& c, double r) { return DoSphereState(c, r); });
  }
  bool DoIsSphereFree(const Eigen::Vector3d& c, double radius, UnknownSpace unknown) const override {
    return Allowed(SphereStateUpTo(c, radius, Forbidden(unknown)), unknown);
  }
  bool DoIsSweptSphereFree(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                           UnknownSpace unknown) const override {
    const auto sphere = [this](const Eigen::Vector3d& c, double r, VoxelState enough) {
      return SphereStateUpTo(c, r, enough);
    };
    return SweptSpheresAllowed(a, b, radius, specs().resolution_m, sphere, unknown);
  }
  // Every voxel the sphere covers (SphereCoversVoxel), by OctoMap's key search, up to `enough`.
  RegionState SphereStateUpTo(const Eigen::Vector3d& c, double radius, VoxelState enough) const {
    const double r = specs().resolution_m;
    const Eigen::Vector3i lo = VoxelOf(Eigen::Vector3d(c.array() - radius)),
                          hi = VoxelOf(Eigen::Vector3d(c.array() + radius));
    RegionState worst = VoxelState::kFree;
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          if (!SphereCoversVoxel(c, radius, Centre({x, y, z}), r)) continue;
          Worsen(worst, StateOfVoxel({x, y, z}));
          if (Rank(worst) >= Rank(enough)) return worst;
        }
      }
    }
    return worst;
  }
  RaycastResult DoRaycast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double range) const override {
    RaycastResult result;
    octomap::KeyRay ray;
    const Eigen::Vector3d end = o + range * d;
    tree_.computeRayKeys(octomap::point3d(o.x(), o.y(), o.z()), octomap::point3d(end.x(), end.y(), end.z()), ray);
    for (const octomap::OcTreeKey& key : ray) {
      const octomap::OcTreeNode* node = tree_.search(key);
      const float log_odds = node ? node->getLogOdds() : 0.0f;
      if (log_odds > 0.0f) {
        const Eigen::Vector3d c = Centre(VoxelOf(key));
        result.status = RaycastResult::Status::kHit;
        result.distance_m = std::max(0.0, (c - o).dot(d) - 0.5 * specs().resolution_m);
        result.end_W = o + result.distance_m * d;
        return result;
      }
      result.entropy_bits += EntropyOf(log_odds);
      ++result.voxels_crossed;
    }
    result.distance_m = range;
    result.end_W = end;
    return result;
  }
  const std::vector<FrontierBlock>& DoFrontierBlocks() const override {
    if (!frontier_list_dirty_) return frontier_list_;
    frontier_list_.clear();
    const double block_m = kEdge * specs().resolution_m;
    for (const auto& [key, count] : frontier_counts_) {
      const Eigen::Vector3i b = MortonDecode(key);
      frontier_list_.push_back(FrontierBlock{key, b, (b.cast<double>().array() + 0.5).matrix() * block_m, count});
    }
    frontier_list_dirty_ = false;
    return frontier_list_;
  }
  std::vector<Eigen::Vector3d> DoFrontierVoxels(const FrontierBlock& block) const override {
    std::vector<Eigen::Vector3d> voxels;
    const auto it = frontier_bits_.find(block.morton);
    if (it == frontier_bits_.end()) return voxels;
    for (int i = 0; i < 512; ++i) {
      if (it->second[i])
        voxels.push_back(
            Centre(kEdge * block.block_index + Eigen::Vector3i(i % kEdge, (i / kEdge) % kEdge, i / (kEdge * kEdge))));
    }
    return voxels;
  }
  double DoKnownVolumeM3() const override {
    double volume = 0.0;
    for (auto it = tree_.begin_leafs(); it != tree_.end_leafs(); ++it) volume += std::pow(it.getSize(), 3);
    return volume;
  }
  std::size_t DoMemoryBytes() const override { return tree_.memoryUsage(); }
  void DoSave(const std::filesystem::path& file) const override {
    const std::string extension = file.extension().string();
    if (extension == ".bt") {
      octomap::OcTree copy(tree_);
      WriteBinaryTree(copy, file);
      return;
    }
    if (extension != ".ply")
      throw UsageError("map: cannot write '" + file.string() + "': the formats are .bt (OctoMap) and .ply");
    std::vector<Eigen::Vector3d> occupied;
    const double r = specs().resolution_m;
    for (auto it = tree_.begin_leafs(); it != tree_.end_leafs(); ++it) {
      if (!tree_.isNodeOccupied(*it)) continue;
      const int n = static_cast<int>(std::lround(it.getSize() / r));
      const Eigen::Vector3d first =
          Eigen::Vector3d(it.getX(), it.getY(), it.getZ()) - Eigen::Vector3d::Constant(0.5 * it.getSize() - 0.5 * r);
      for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
          for (int x = 0; x < n; ++x) occupied.push_back(first + r * Eigen::Vector3d(x, y, z));
    }
    std::ofstream out(file);
    out << "ply\nformat ascii 1.0\nelement vertex " << occupied.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    for (const Eigen::Vector3d& p : occupied) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    if (!out.flush()) throw RuntimeError("cannot write " + file.string());
  }
  void DoLoad(const std::filesystem::path& file) override {
    if (file.extension() != ".bt")
      throw UsageError("map: cannot read '" + file.string() + "': only .bt (OctoMap binary)");
    octomap::OcTree loaded(specs().resolution_m);
    ReadBinaryTree(loaded, file, specs().resolution_m);
    tree_.clear();
    frontier_bits_.clear();
    frontier_counts_.clear();
    frontier_list_dirty_ = true;
    std::vector<Eigen::Vector3i> voxels;
    const double r = specs().resolution_m;
    for (auto it = loaded.begin_leafs(); it != loaded.end_leafs(); ++it) {
      const float value = loaded.isNodeOccupied(*it) ? static_cast<float>(config_.log_odds_max)
                                                     : static_cast<float>(config_.log_odds_min);
      const int n = static_cast<int>(std::lround(it.getSize() / r));
      const Eigen::Vector3i first = VoxelOf(Eigen::Vector3d(it.getX(), it.getY(), it.getZ()) -
                                            Eigen::Vector3d::Constant(0.5 * it.getSize() - 0.5 * r));
      for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
          for (int x = 0; x < n; ++x) {
            const Eigen::Vector3i v = first + Eigen::Vector3i(x, y, z);
            tree_.setNodeValue(KeyOf(v), value);
            voxels.push_back(v);
          }
    }
    tree_.resetChangeDetection();
    std::unordered_set<std::uint64_t> seen;
    for (const Eigen::Vector3i& changed : voxels) {
      for (int n = -1; n < 6; ++n) {
        const Eigen::Vector3i voxel = n < 0 ? changed : Eigen::Vector3i(changed + kFaces[n]);
        if (seen.insert(MortonEncode(voxel)).second) Retest(voxel);
      }
    }
  }

  OccupancyConfig config_;
  octomap::OcTree tree_;
  std::unordered_map<std::uint64_t, std::bitset<512>> frontier_bits_;
  std::map<std::uint64_t, int> frontier_counts_;
  mutable std::vector<FrontierBlock> frontier_list_;
  mutable bool frontier_list_dirty_ = true;
};

void RegisterPlugins(Registrar& registrar) {
  registrar.AddMap<OctomapMap, OccupancyConfig>(
      "octomap", "OctoMap 1.9 OcTree (insertPointCloud ray casting), .bt interop, frontiers by change detection");
}

}  // namespace
}  // namespace mavex::maps

MAVEX_PLUGIN_LIBRARY(mavex::maps::RegisterPlugins)
