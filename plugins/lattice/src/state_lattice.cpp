#include "state_lattice.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "mavex/core/errors.h"
#include "mavex/core/sensor.h"

namespace mavex::lattice {
namespace {

// Distance from a point to the segment a-b.
double SegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

const std::array<Heading, 16>& Headings() {
  static const std::array<Heading, 16> headings = [] {
    const int steps[16][2] = {{1, 0},  {2, 1},   {1, 1},   {1, 2},   {0, 1},  {-1, 2}, {-1, 1}, {-2, 1},
                              {-1, 0}, {-2, -1}, {-1, -1}, {-1, -2}, {0, -1}, {1, -2}, {1, -1}, {2, -1}};
    std::array<Heading, 16> h;
    for (int i = 0; i < 16; ++i)
      h[i] = {Eigen::Vector2i(steps[i][0], steps[i][1]), std::atan2(steps[i][1], steps[i][0])};
    return h;
  }();
  return headings;
}

int NearestHeading(double yaw_rad) {
  int best = 0;
  for (int i = 1; i < 16; ++i) {
    if (YawDistance(yaw_rad, Headings()[i].yaw_rad) < YawDistance(yaw_rad, Headings()[best].yaw_rad) - 1e-12) best = i;
  }
  return best;
}

LatticeSetup MakeSetup(const LatticeConfig& config, const std::string& block, double resolution_m, double hfov_rad,
                       double safety_radius_m, const Aabb& bounds_W, double band_min_z_m, double band_max_z_m) {
  if (!bounds_W.IsValid())
    throw UsageError(block + ": the state lattice lies inside the exploration bounds, which the host did not give");
  LatticeSetup s;
  s.resolution_m = resolution_m;
  s.safety_radius_m = safety_radius_m;
  s.bounds_W = bounds_W;
  s.spacing_m = config.spacing_m.value_or(std::ceil(0.2 / resolution_m - 1e-9) * resolution_m);
  const double voxels = s.spacing_m / resolution_m;
  if (std::abs(voxels - std::round(voxels)) > 1e-6 * std::max(1.0, voxels) || std::round(voxels) < 1.0) {
    const double below = std::max(1.0, std::floor(voxels)) * resolution_m, above = std::ceil(voxels) * resolution_m;
    throw ConfigError(block + ".spacing_m: " + FormatNumber(s.spacing_m) +
                      " m is not a whole number of map voxels (map.resolution_m " + FormatNumber(resolution_m) +
                      " m); allowed: multiples of it, e.g. " + FormatNumber(below) + " or " + FormatNumber(above));
  }
  s.spacing_m = std::round(voxels) * resolution_m;
  s.max_move_angle_rad = config.max_move_angle_deg ? *config.max_move_angle_deg * M_PI / 180.0 : 0.5 * hfov_rad;
  s.shift_voxels = config.shift_voxels.value_or(static_cast<int>(std::round(voxels)) / 2);
  const double z_lo = std::max(band_min_z_m, bounds_W.min_W.z()), z_hi = std::min(band_max_z_m, bounds_W.max_W.z());
  if (config.fixed_height_m) {
    const double z = *config.fixed_height_m;
    if (!(z >= bounds_W.min_W.z() && z <= bounds_W.max_W.z())) {
      throw ConfigError(block + ".fixed_height_m: " + FormatNumber(z) +
                        " m is outside the exploration bounds (z from " + FormatNumber(bounds_W.min_W.z()) + " to " +
                        FormatNumber(bounds_W.max_W.z()) + " m)");
    }
    s.origin_z_m = z;
    s.levels = 1;
  } else {
    if (!(z_hi >= z_lo))
      throw ConfigError(block + ": the sampling band lies outside the exploration bounds; the lattice has no level");
    s.origin_z_m = z_lo;
    s.levels = static_cast<int>(std::floor((z_hi - z_lo) / s.spacing_m + 1e-9)) + 1;
  }
  s.vertical_moves = config.vertical_moves && s.levels > 1;
  return s;
}

LatticeSetup MakeSetup(const LatticeConfig& config, const Context& context) {
  const double r = context.map().specs().resolution_m;
  return MakeSetup(config, context.block, r, context.sensor().specs().hfov_rad,
                   context.vehicle().specs().PlanningRadiusM(r), context.exploration_bounds_W, context.sampling_min_z_m,
                   context.sampling_max_z_m);
}

StateLattice::StateLattice(const LatticeSetup& setup, const Vehicle& vehicle) : setup_(setup) {
  const double r = setup.resolution_m;
  voxels_per_step_ = static_cast<int>(std::lround(setup.spacing_m / r));
  // x and y at voxel centres, z at the first level; the origin's voxel by a floor robust to the
  // rounding of heights such as 1.0 at 0.1 m (any consistent choice works: offsets are integers).
  origin_W_ = Eigen::Vector3d(0.5 * r, 0.5 * r, setup.origin_z_m);
  origin_voxel_ = (origin_W_ / r + Eigen::Vector3d::Constant(1e-9)).array().floor().cast<int>();
  sub_voxel_ = origin_W_ / r - origin_voxel_.cast<double>();
  const Eigen::Vector3d p0 = sub_voxel_ * r;  // a lattice point, in its voxel's frame (voxel 0 = [0, r)^3)
  const double R = setup.safety_radius_m;

  // The sphere: voxels whose centres lie within R, and the one holding the point.
  const int n = static_cast<int>(std::ceil(R / r)) + 1;
  for (int z = -n; z <= n; ++z) {
    for (int y = -n; y <= n; ++y) {
      for (int x = -n; x <= n; ++x) {
        const Eigen::Vector3i v(x, y, z);
        if (SphereCoversVoxel(p0, R, (v.cast<double>().array() + 0.5).matrix() * r, r)) sphere_.push_back(v);
      }
    }
  }
  std::sort(sphere_.begin(), sphere_.end(), VoxelLess);
  const int m = setup.shift_voxels;
  for (int y = -m; y <= m; ++y) {
    for (int x = -m; x <= m; ++x) {
      if (x != 0 || y != 0) shifts_.emplace_back(x, y, 0);
    }
  }
  std::stable_sort(shifts_.begin(), shifts_.end(), [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return a.squaredNorm() < b.squaredNorm();
  });

  for (int h = 0; h < 16; ++h) {
    const double yaw = Headings()[h].yaw_rad;
    const Pose here(Eigen::Vector3d::Zero(), yaw);
    std::vector<Primitive>& prims = primitives_[h];
    for (int m = 0; m < 16; ++m) {
      if (YawDistance(yaw, Headings()[m].yaw_rad) > setup.max_move_angle_rad + 1e-9) continue;
      Primitive p;
      p.step = Eigen::Vector3i(Headings()[m].step.x(), Headings()[m].step.y(), 0);
      p.to_heading = h;
      prims.push_back(p);
    }
    if (setup.vertical_moves) {
      for (int dz : {1, -1}) {
        Primitive p;
        p.step = Eigen::Vector3i(0, 0, dz);
        p.to_heading = h;
        prims.push_back(p);
      }
    }
    for (int dh : {1, 15}) {
      Primitive p;
      p.to_heading = (h + dh) % 16;
      prims.push_back(p);
    }
    for (Primitive& p : prims) {
      const Pose to(setup.spacing_m * p.step.cast<double>(), Headings()[p.to_heading].yaw_rad);
      p.cost_s = vehicle.SegmentTimeS(here, to);
      if (p.step == Eigen::Vector3i::Zero()) continue;
      p.swath = Swath(voxels_per_step_ * p.step);
      // Between shifted points: each end moved by up to shift_voxels in x and y.
      for (int y = -2 * m; y <= 2 * m && m > 0; ++y) {
        for (int x = -2 * m; x <= 2 * m; ++x) {
          const Eigen::Vector3i end = voxels_per_step_ * p.step + Eigen::Vector3i(x, y, 0);
          shifted_costs_[PackKey(end, h)] = vehicle.SegmentTimeS(here, Pose(r * end.cast<double>(), yaw));
        }
      }
    }
  }
}

bool StateLattice::VoxelLess(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
}

// Voxels whose centres lie within R of the segment, or that hold one of its points (every
// quarter voxel), less both end spheres.
std::vector<Eigen::Vector3i> StateLattice::Swath(const Eigen::Vector3i& end) const {
  const double r = setup_.resolution_m, R = setup_.safety_radius_m;
  const Eigen::Vector3d p0 = sub_voxel_ * r, p1 = p0 + r * end.cast<double>();
  const auto in_sphere = [&](const Eigen::Vector3i& v) {
    return std::binary_search(sphere_.begin(), sphere_.end(), v, VoxelLess);
  };
  const Eigen::Vector3i lo = (p0.cwiseMin(p1).array() / r - R / r - 1).floor().cast<int>();
  const Eigen::Vector3i hi = (p0.cwiseMax(p1).array() / r + R / r + 1).floor().cast<int>();
  std::vector<Eigen::Vector3i> held;
  const int samples = std::max(1, static_cast<int>(std::ceil((p1 - p0).norm() / (0.25 * r))));
  for (int i = 0; i <= samples; ++i)
    held.push_back(((p0 + (p1 - p0) * (static_cast<double>(i) / samples)) / r).array().floor().cast<int>());
  std::vector<Eigen::Vector3i> out;
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3i v(x, y, z);
        const bool covered = SegmentDistance((v.cast<double>().array() + 0.5).matrix() * r, p0, p1) <= R ||
                             std::find(held.begin(), held.end(), v) != held.end();
        if (covered && !in_sphere(v) && !in_sphere(v - end)) out.push_back(v);
      }
    }
  }
  return out;
}

double StateLattice::ShiftedMoveCost(const Eigen::Vector3i& end, int heading) const {
  const auto it = shifted_costs_.find(PackKey(end, heading));
  if (it == shifted_costs_.end()) throw std::logic_error("StateLattice: no move by that many voxels");
  return it->second;
}

Eigen::Vector3i StateLattice::VoxelAt(const Eigen::Vector3d& p_W) const {
  return origin_voxel_ + ((p_W - origin_W_) / setup_.resolution_m).array().round().cast<int>().matrix();
}

Eigen::Vector3i StateLattice::Nearest(const Eigen::Vector3d& p_W) const {
  Eigen::Vector3i i = ((p_W - origin_W_) / setup_.spacing_m).array().round().cast<int>();
  i.z() = std::clamp(i.z(), 0, setup_.levels - 1);
  return i;
}

bool StateLattice::InLattice(const Eigen::Vector3i& index) const {
  return index.z() >= 0 && index.z() < setup_.levels && setup_.bounds_W.Contains(Position(index)) && FitsKey(index);
}

std::size_t StateLattice::SwathVoxels() const {
  std::size_t n = 0;
  for (const auto& prims : primitives_) {
    for (const Primitive& p : prims) n += p.swath.size();
  }
  return n;
}

LatticeCollision::LatticeCollision(const StateLattice& lattice, const Map& map)
    : lattice_(lattice), map_(map), cache_(map) {
  Reset();
}

void LatticeCollision::Reset() {
  const LatticeSetup& s = lattice_.setup();
  const double margin = s.safety_radius_m + s.resolution_m;
  cache_.Reset(((s.bounds_W.min_W.array() - margin) / s.resolution_m).floor().cast<int>(),
               ((s.bounds_W.max_W.array() + margin) / s.resolution_m).floor().cast<int>(), VoxelState::kUnknown);
  states_.clear();
}

bool LatticeCollision::AllFree(const Eigen::Vector3i& voxel, const std::vector<Eigen::Vector3i>& offsets) {
  for (const Eigen::Vector3i& o : offsets) {
    if (cache_.At(voxel + o) != VoxelState::kFree) return false;
  }
  return true;
}

std::optional<Eigen::Vector3i> LatticeCollision::StateVoxel(const Eigen::Vector3i& index) {
  const Eigen::Vector3i voxel = lattice_.VoxelOf(index);
  const std::vector<Eigen::Vector3i>& shifts = lattice_.Shifts();
  const auto [it, inserted] = states_.try_emplace(PackKey(index), -1);
  if (inserted && lattice_.InLattice(index)) {
    for (int i = 0; i <= static_cast<int>(shifts.size()); ++i) {
      const Eigen::Vector3i v = i == 0 ? voxel : Eigen::Vector3i(voxel + shifts[i - 1]);
      if ((i == 0 || lattice_.setup().bounds_W.Contains(lattice_.VoxelPosition(v))) &&
          AllFree(v, lattice_.SphereOffsets())) {
        it->second = i;
        break;
      }
    }
  }
  if (it->second < 0) return std::nullopt;
  return it->second == 0 ? voxel : Eigen::Vector3i(voxel + shifts[it->second - 1]);
}

Pose LatticeCollision::StatePose(const LatticeState& state) {
  const std::optional<Eigen::Vector3i> voxel = StateVoxel(state.index);
  return voxel ? Pose(lattice_.VoxelPosition(*voxel), Headings()[state.heading].yaw_rad) : lattice_.StatePose(state);
}

std::optional<Eigen::Vector3i> LatticeCollision::StateAt(const Eigen::Vector3d& p_W) {
  const Eigen::Vector3i voxel = lattice_.VoxelAt(p_W);
  if ((lattice_.VoxelPosition(voxel) - p_W).norm() > 1e-6) return std::nullopt;
  const Eigen::Vector3i centre = lattice_.Nearest(p_W);
  const int k = static_cast<int>(std::lround(lattice_.setup().spacing_m / lattice_.setup().resolution_m));
  const int n = (lattice_.setup().shift_voxels + k - 1) / k;
  for (int d = 0; d <= n; ++d) {  // rings outward: the own lattice point first
    for (int dy = -d; dy <= d; ++dy) {
      for (int dx = -d; dx <= d; ++dx) {
        if (std::max(std::abs(dx), std::abs(dy)) != d) continue;
        const Eigen::Vector3i i = centre + Eigen::Vector3i(dx, dy, 0);
        if (StateVoxel(i) == voxel) return i;
      }
    }
  }
  return std::nullopt;
}

std::optional<Eigen::Vector3i> LatticeCollision::FreeStateAt(const Eigen::Vector3d& p_W) {
  if (const std::optional<Eigen::Vector3i> at = StateAt(p_W)) return at;
  const Eigen::Vector3i nearest = lattice_.Nearest(p_W);
  return IsStateFree(nearest) ? std::optional<Eigen::Vector3i>(nearest) : std::nullopt;
}

BestFirstSearch::Heuristic TimeToHeuristic(const StateLattice& lattice, const Vehicle& vehicle,
                                           const LatticeState& goal) {
  const Eigen::Vector3d g = lattice.Position(goal.index);
  const double yaw_g = Headings()[goal.heading].yaw_rad;
  const VehicleSpecs v = vehicle.specs();
  const double slack = 2.0 * std::sqrt(2.0) * lattice.setup().shift_voxels * lattice.setup().resolution_m;
  return [&lattice, g, yaw_g, v, slack](LatticeKey k) {
    const LatticeState s = LatticeState::FromKey(k);
    return std::max(0.0, (lattice.Position(s.index) - g).norm() - slack) / v.max_speed_mps +
           YawDistance(Headings()[s.heading].yaw_rad, yaw_g) / v.max_yaw_rate_radps;
  };
}

std::optional<double> LatticeCollision::MoveCost(const Eigen::Vector3i& from, const Primitive& primitive) {
  const std::optional<Eigen::Vector3i> a = StateVoxel(from), b = StateVoxel(from + primitive.step);
  if (!a || !b) return std::nullopt;
  const Eigen::Vector3i end = *b - *a;
  if (end == lattice_.VoxelOf(primitive.step) - lattice_.VoxelOf(Eigen::Vector3i::Zero())) {
    return AllFree(*a, primitive.swath) ? std::optional<double>(primitive.cost_s) : std::nullopt;
  }
  auto it = shifted_swaths_.find(PackKey(end));
  if (it == shifted_swaths_.end()) it = shifted_swaths_.emplace(PackKey(end), lattice_.Swath(end)).first;
  return AllFree(*a, it->second) ? std::optional<double>(lattice_.ShiftedMoveCost(end, primitive.to_heading))
                                 : std::nullopt;
}

LatticeSearch::LatticeSearch(const StateLattice& lattice, LatticeCollision& collision, const Vehicle& vehicle,
                             const Pose& start_W, BestFirstSearch::Heuristic heuristic)
    : lattice_(lattice), collision_(collision), start_W_(start_W), search_(std::move(heuristic)) {
  const LatticeSetup& s = lattice.setup();
  const Map& map = collision.map();
  const int heading = NearestHeading(start_W.yaw_rad);
  const double reach = 2.0 * s.safety_radius_m;
  const int n = static_cast<int>(std::ceil(reach / s.spacing_m)) + 1;
  const Eigen::Vector3i centre = lattice.Nearest(start_W.position_W);
  std::vector<std::pair<double, Eigen::Vector3i>> near;
  for (int dz = (s.levels > 1 ? -n : 0); dz <= (s.levels > 1 ? n : 0); ++dz) {
    for (int dy = -n; dy <= n; ++dy) {
      for (int dx = -n; dx <= n; ++dx) {
        const Eigen::Vector3i i = centre + Eigen::Vector3i(dx, dy, dz);
        const double d = (lattice.Position(i) - start_W.position_W).norm();
        if (d <= reach) near.emplace_back(d, i);
      }
    }
  }
  std::stable_sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // The way out of a start whose sphere is not free: first along a segment that keeps the body's
  // clearance, unknown space free (a segment checked at half a voxel passed 0.18 m from a wall's
  // end with a 0.2 m body, the maze's one collision); else out of the start's own voxel at half a
  // voxel (a vehicle whose own voxel turned occupied must get out).
  const double clearance = SphereRadiusForClearance(vehicle.specs().body_radius_m, s.resolution_m);
  enum class Join { kNear, kKeepingClearance, kLeavingTheVoxel };
  const auto join = [&](Join how) {
    for (const auto& [d, i] : near) {
      if (how == Join::kNear && d > s.spacing_m * 1.8) break;  // the states around the start's cell
      if (!collision.IsStateFree(i)) continue;
      const Eigen::Vector3d p = collision.StatePose({i, heading}).position_W;
      const bool free = how == Join::kNear
                            ? map.IsSweptSphereFree(start_W.position_W, p, s.safety_radius_m, UnknownSpace::kBlocked)
                        : how == Join::kKeepingClearance
                            ? map.IsSweptSphereFree(start_W.position_W, p, clearance, UnknownSpace::kFree)
                            : map.IsSweptSphereFree(LeavingVoxel(start_W.position_W, p, s.resolution_m), p,
                                                    0.5 * s.resolution_m, UnknownSpace::kFree);
      if (!free) continue;
      search_.AddStart(PackKey(i, heading), vehicle.SegmentTimeS(start_W, Pose(p, Headings()[heading].yaw_rad)));
      started_ = true;
      if (how != Join::kNear) return;  // the nearest way out only
    }
  };
  join(Join::kNear);
  if (!started_) join(Join::kKeepingClearance);
  if (!started_) join(Join::kLeavingTheVoxel);
}

std::optional<BestFirstSearch::Settled> LatticeSearch::Next() {
  return search_.Next([&](LatticeKey key, const auto& emit) {
    const LatticeState s = LatticeState::FromKey(key);
    for (const Primitive& p : lattice_.Primitives(s.heading)) {
      if (p.step == Eigen::Vector3i::Zero()) {
        emit(PackKey(s.index, p.to_heading), p.cost_s);
      } else if (const std::optional<double> cost = collision_.MoveCost(s.index, p)) {
        emit(PackKey(s.index + p.step, p.to_heading), *cost);
      }
    }
  });
}

Path LatticeSearch::PathTo(LatticeKey key) const {
  Path path;
  path.waypoints_W.push_back(start_W_);
  const std::vector<LatticeKey> keys = search_.PathTo(key);
  std::vector<Pose> poses;
  for (LatticeKey k : keys) poses.push_back(collision_.StatePose(LatticeState::FromKey(k)));
  for (std::size_t i = 0; i < poses.size(); ++i) {
    // A state between two moves of the same displacement and heading is no turning point.
    if (i >= 1 && i + 1 < poses.size() && poses[i - 1].yaw_rad == poses[i].yaw_rad &&
        poses[i].yaw_rad == poses[i + 1].yaw_rad) {
      const Eigen::Vector3d in = poses[i].position_W - poses[i - 1].position_W,
                            out = poses[i + 1].position_W - poses[i].position_W;
      if (in.squaredNorm() > 0.0 && (in - out).norm() < 1e-9) continue;
    }
    path.waypoints_W.push_back(poses[i]);
  }
  return path;
}

bool JoinGoal(Path& path_W, const Pose& goal_W, const Map& map, double safety_radius_m) {
  const Pose& last = path_W.waypoints_W.back();
  if ((last.position_W - goal_W.position_W).norm() <= 1e-9) return true;
  if (!map.IsSweptSphereFree(last.position_W, goal_W.position_W, safety_radius_m, UnknownSpace::kBlocked)) return false;
  path_W.waypoints_W.emplace_back(goal_W.position_W, last.yaw_rad);
  return true;
}

}  // namespace mavex::lattice
