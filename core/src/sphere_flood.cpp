#include "mavex/core/sphere_flood.h"

#include <algorithm>
#include <cmath>

namespace mavex {
namespace {

// Boxes with more lattice points than this are not flooded (the flood is incomplete).
constexpr std::int64_t kMaxBoxPoints = std::int64_t{1} << 32;

}  // namespace

double SphereLatticeStepM(double resolution_m, double radius_m) {
  const double segment_step = std::max(0.5 * radius_m, 0.5 * resolution_m);
  return resolution_m / std::ceil(resolution_m / segment_step - 1e-9);
}

SphereFlood::SphereFlood(const Map& map, const Aabb& bounds_W, double radius_m, UnknownSpace unknown, Lattice lattice)
    : map_(map),
      radius_m_(radius_m),
      unknown_(unknown),
      lattice_(lattice),
      step_m_(SphereLatticeStepM(map.specs().resolution_m, radius_m) * (lattice == Lattice::kBodyCentred ? 0.5 : 1.0)),
      origin_W_(Eigen::Vector3d::Constant(0.5 * map.specs().resolution_m)) {
  if (!bounds_W.IsValid()) return;
  box_.lo = ((bounds_W.min_W - origin_W_) / step_m_).array().ceil().cast<int>();
  const Eigen::Vector3i hi = ((bounds_W.max_W - origin_W_) / step_m_).array().floor().cast<int>();
  box_.size = (hi - box_.lo + Eigen::Vector3i::Ones()).cwiseMax(0);
}

Eigen::Vector3i SphereFlood::Nearest(const Eigen::Vector3d& p_W) const {
  if (lattice_ == Lattice::kCubic) return ((p_W - origin_W_) / step_m_).array().round().cast<int>();
  const Eigen::Vector3d u = (p_W - origin_W_) / (2.0 * step_m_);  // in cubic steps
  const Eigen::Vector3i even = 2 * u.array().round().cast<int>(), odd = 2 * (u.array() - 0.5).round().cast<int>() + 1;
  return (Point(even) - p_W).squaredNorm() <= (Point(odd) - p_W).squaredNorm() ? even : odd;
}

bool SphereFlood::Reached(const Eigen::Vector3i& i) const {
  return box_.Contains(i) && !reached_bits_.empty() && reached_bits_[box_.Index(i)];
}

void SphereFlood::ForgetChangedVerdicts() {
  const std::uint64_t now = map_.revision();
  if (verdicts_revision_ == now) return;
  std::vector<Eigen::Vector3i> blocks;
  if (!verdicts_revision_ || !map_.ChangedBlocksSince(*verdicts_revision_, blocks)) {
    checked_.assign(static_cast<std::size_t>(box_.count()), false);
    free_.assign(checked_.size(), false);
  } else {
    // A sphere covers the voxels whose centres lie within its radius and the one holding its
    // centre: the points within that reach of a changed block's voxel centres.
    const double r = map_.specs().resolution_m;
    const int n = map_.specs().block_size_voxels;
    const double reach = std::max(radius_m_, kVoxelHalfDiagonal * r) + 1e-9 * r;
    const Eigen::Vector3i box_hi = box_.lo + box_.size - Eigen::Vector3i::Ones();
    for (const Eigen::Vector3i& b : blocks) {
      const Eigen::Vector3d first = (n * b).cast<double>() * r + Eigen::Vector3d::Constant(0.5 * r);
      const Eigen::Vector3d last = first + Eigen::Vector3d::Constant((n - 1) * r);
      const Eigen::Vector3i lo =
          ((first.array() - reach - origin_W_.array()) / step_m_).ceil().cast<int>().matrix().cwiseMax(box_.lo);
      const Eigen::Vector3i hi =
          ((last.array() + reach - origin_W_.array()) / step_m_).floor().cast<int>().matrix().cwiseMin(box_hi);
      for (int z = lo.z(); z <= hi.z(); ++z) {
        for (int y = lo.y(); y <= hi.y(); ++y) {
          std::size_t k = box_.Index(Eigen::Vector3i(lo.x(), y, z));
          for (int x = lo.x(); x <= hi.x(); ++x, ++k) checked_[k] = false;
        }
      }
    }
  }
  verdicts_revision_ = now;
}

const std::vector<Eigen::Vector3i>& SphereFlood::NeighbourSteps(Lattice lattice) {
  static const std::vector<Eigen::Vector3i> kCubic = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                                      {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  static const std::vector<Eigen::Vector3i> kBodyCentred = [] {
    std::vector<Eigen::Vector3i> steps;
    for (const Eigen::Vector3i& s : kCubic) steps.push_back(2 * s);
    for (int k = 0; k < 8; ++k) steps.emplace_back(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
    return steps;
  }();
  return lattice == Lattice::kBodyCentred ? kBodyCentred : kCubic;
}

bool SphereFlood::Verdict(std::size_t k, const Eigen::Vector3i& i) {
  if (!checked_[k]) {
    checked_[k] = true;
    free_[k] = map_.IsSphereFree(Point(i), radius_m_, unknown_);
    ++sphere_queries_;
  }
  return free_[k];
}

bool SphereFlood::IsFree(const Eigen::Vector3i& i) {
  if (!box_.Contains(i) || box_.count() > kMaxBoxPoints) return map_.IsSphereFree(Point(i), radius_m_, unknown_);
  ForgetChangedVerdicts();
  return Verdict(box_.Index(i), i);
}

bool SphereFlood::Flood(const std::vector<Eigen::Vector3i>& seeds, std::int64_t max_checks, const StopCondition& stop) {
  complete_ = false;
  sphere_queries_ = 0;
  const std::int64_t points = box_.count();
  if (points == 0 || points > kMaxBoxPoints) return false;
  ForgetChangedVerdicts();
  std::vector<bool> seen(static_cast<std::size_t>(points), false);
  reached_bits_.assign(static_cast<std::size_t>(points), false);
  reached_.clear();
  std::int64_t checks = 0;
  bool out_of_checks = false;
  const auto visit = [&](const Eigen::Vector3i& i) {
    if (!box_.Contains(i)) return;
    const std::size_t k = box_.Index(i);
    if (seen[k]) return;
    if (checks >= max_checks) {
      out_of_checks = true;
      return;
    }
    seen[k] = true;
    ++checks;
    if (!Verdict(k, i)) return;
    reached_bits_[k] = true;
    reached_.push_back(i);
  };
  for (const Eigen::Vector3i& s : seeds) visit(s);
  const std::vector<Eigen::Vector3i>& steps = NeighbourSteps(lattice_);
  for (std::size_t head = 0; head < reached_.size() && !out_of_checks; ++head) {
    if ((head & 4095) == 0 && stop.ShouldStop(0)) return false;
    for (const Eigen::Vector3i& s : steps) visit(reached_[head] + s);
  }
  complete_ = !out_of_checks && !reached_.empty();
  return complete_;
}

}  // namespace mavex
