#include "mavex/sim/mission/frontier_ledger.h"

#include <algorithm>
#include <cmath>

namespace mavex::sim {
namespace {

bool LexicographicLess(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

}  // namespace

std::vector<Eigen::Vector3d> SortedFrontierVoxels(const Map& map, std::uint64_t morton) {
  const auto& blocks = map.FrontierBlocks();
  const auto it = std::lower_bound(blocks.begin(), blocks.end(), morton,
                                   [](const FrontierBlock& b, std::uint64_t key) { return b.morton < key; });
  if (it == blocks.end() || it->morton != morton) return {};
  std::vector<Eigen::Vector3d> voxels = map.FrontierVoxels(*it);
  std::sort(voxels.begin(), voxels.end(), LexicographicLess);
  return voxels;
}

void FrontierLedger::Fail(std::uint64_t block, int count) {
  if (block == 0) return;
  if ((failures_[block] += count) >= blacklist_after_failures_) {
    const auto it = std::lower_bound(blacklist_.begin(), blacklist_.end(), block);
    if (it == blacklist_.end() || *it != block) blacklist_.insert(it, block);
  }
}

int FrontierLedger::GiveUp(const std::vector<std::uint64_t>& blocks) {
  const std::size_t before = blacklist_.size();
  for (const std::uint64_t block : blocks) Fail(block, blacklist_after_failures_);
  return static_cast<int>(blacklist_.size() - before);
}

void FrontierLedger::Judge(const GoalResult& goal) {
  for (const GoalCandidate& c : goal.candidates) {
    if (c.CountsAgainstBlock()) Fail(c.block);
  }
}

FrontierLedger::Visit FrontierLedger::StartVisit(const Map& map, const GoalResult& goal, const Pose& from_W) const {
  return Visit{goal.target_block, SortedFrontierVoxels(map, goal.target_block), map.KnownVolumeM3(), from_W};
}

void FrontierLedger::EndVisit(const Map& map, const Visit& visit, const Pose& at_W) {
  if (visit.block == 0) return;
  const double learned_m3 = map.KnownVolumeM3() - visit.known_before_m3;
  const std::vector<Eigen::Vector3d> after = SortedFrontierVoxels(map, visit.block);
  const std::vector<Eigen::Vector3d>& before = visit.frontier_before;
  const double resolution = map.specs().resolution_m;
  const bool useless =
      learned_m3 < before.size() * std::pow(resolution, 3) &&
      std::includes(after.begin(), after.end(), before.begin(), before.end(), LexicographicLess);  // none cleared
  if (after.empty() || !useless) return;
  const bool stayed = (at_W.position_W - visit.from_W.position_W).norm() < resolution &&
                      YawDistance(visit.from_W.yaw_rad, at_W.yaw_rad) < 0.2;
  Fail(visit.block, stayed ? blacklist_after_failures_ : 1);
}

void FrontierLedger::Stalled(std::uint64_t block, std::uint64_t stalled_before) {
  if (stalled_before == block) Fail(block);
  stalled_block_ = block;
}

}  // namespace mavex::sim
