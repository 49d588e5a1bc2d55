#pragma once
// Occupancy semantics shared by every map backend (see maps/README.md).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>

#include "mavex/core/map.h"
#include "mavex/core/params.h"
#include "mavex/core/types.h"

namespace mavex::maps {

/// Log-odds occupancy with clamping. A voxel never observed has log-odds exactly 0 (P = 0.5) and
/// is unknown; log-odds > 0 (P > 0.5) is occupied, < 0 free — the convention of both seeds.
/// Inverse sensor model (beam based, per pixel): along the pixel's depth d, free before d - b,
/// occupied within d +- b, untouched behind, where b is sigma along z or normal sigma along the
/// surface normal, whichever is wider (SurfaceBands()); invalid pixels clear free space up to the
/// max range only when clear_invalid_to_max_range is set.
/// The largest log-odds magnitude a map stores (block_grid.h: thousandths in an int16).
constexpr double kMaxAbsLogOdds = 32.767;

struct OccupancyConfig {
  double resolution_m = 0.1;
  double log_odds_hit = 0.85;   // P = 0.70
  double log_odds_miss = -0.4;  // P = 0.40
  double log_odds_min = -2.0;   // P = 0.12
  double log_odds_max = 3.5;    // P = 0.97
  std::optional<double> surface_thickness_m;
  std::optional<double> surface_normal_thickness_m;
  bool clear_invalid_to_max_range = false;
  bool conservative_free_space = false;
  double face_max_incidence_deg = 60.0;
  double face_min_pixels = 25.0;

  template <class V>
  void Visit(V& v) {
    v("resolution_m", resolution_m, "voxel edge, m").Within(0.005, 10.0);
    v("log_odds_hit", log_odds_hit, "log-odds added where a measurement ends").Positive();
    v("log_odds_miss", log_odds_miss, "log-odds added where a beam passes").AtMost(-1e-6);
    v("log_odds_min", log_odds_min, "lower clamp of the log-odds").AtMost(-1e-6);
    v("log_odds_max", log_odds_max, "upper clamp of the log-odds").Positive();
    v("surface_thickness_m", surface_thickness_m, "sigma of the sensor model, m (null: half a voxel)").Positive();
    v("surface_normal_thickness_m", surface_normal_thickness_m,
      "least half-width of the band along the surface normal, m (null: a quarter voxel; 0: none)")
        .AtLeast(0.0);
    v("clear_invalid_to_max_range", clear_invalid_to_max_range, "invalid pixels mark free space up to the max range");
    v("conservative_free_space", conservative_free_space,
      "a voxel is marked free only when every pixel its cube covers sees past it, so a thin surface inside it (a "
      "branch, a "
      "wall's end) keeps it from being cleared; off: the pixel of its centre decides");
    v("face_max_incidence_deg", face_max_incidence_deg,
      "observed faces: largest angle between the ray to a face's centre and its normal, deg (as "
      "metrics.max_incidence_deg)")
        .Within(0.0, 90.0);
    v("face_min_pixels", face_min_pixels, "observed faces: least projected area, pixels (as metrics.min_face_pixels)")
        .AtLeast(0.0);
  }
  void Validate(Rules& rules) const {
    rules.Check(log_odds_min <= log_odds_miss, "log_odds_min", "must be <= log_odds_miss");
    rules.Check(log_odds_max >= log_odds_hit, "log_odds_max", "must be >= log_odds_hit");
    rules.Check(log_odds_min >= -kMaxAbsLogOdds, "log_odds_min",
                "must be >= -32.767 (log-odds are stored in thousandths as int16)");
    rules.Check(log_odds_max <= kMaxAbsLogOdds, "log_odds_max",
                "must be <= 32.767 (log-odds are stored in thousandths as int16)");
  }
  double Sigma() const { return surface_thickness_m.value_or(0.5 * resolution_m); }
  double NormalSigma() const { return surface_normal_thickness_m.value_or(0.25 * resolution_m); }
};

/// The block backends' (`block`, `octree`) config: the occupancy model, and the threads of the
/// surface-band pass of each frame.
struct BlockGridConfig : OccupancyConfig {
  int threads = 1;
  template <class V>
  void Visit(V& v) {
    OccupancyConfig::Visit(v);
    v("threads", threads, "threads of the per-pixel pass of each frame (0: all cores); the map does not depend on it")
        .Within(0, 256);
  }
};

inline VoxelState StateOf(float log_odds) {
  return log_odds > 0.0f ? VoxelState::kOccupied : log_odds < 0.0f ? VoxelState::kFree : VoxelState::kUnknown;
}
inline double ProbabilityOf(float log_odds) { return 1.0 / (1.0 + std::exp(-static_cast<double>(log_odds))); }
/// Binary Shannon entropy of a voxel, bits.
inline double EntropyOf(float log_odds) {
  const double p = ProbabilityOf(log_odds);
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -(p * std::log2(p) + (1.0 - p) * std::log2(1.0 - p));
}

/// Order of badness of region states: occupied > unknown > free.
inline int Rank(VoxelState s) { return s == VoxelState::kOccupied ? 2 : s == VoxelState::kUnknown ? 1 : 0; }

inline void Worsen(VoxelState& worst, VoxelState s) {
  if (Rank(s) > Rank(worst)) worst = s;
}

/// The least state that makes a region not free under the policy: a free-space query may stop
/// as soon as its worst state reaches it.
inline VoxelState Forbidden(UnknownSpace unknown) {
  return unknown == UnknownSpace::kBlocked ? VoxelState::kUnknown : VoxelState::kOccupied;
}
/// Whether a region whose worst state (searched up to Forbidden(unknown)) is `worst` is free.
inline bool Allowed(VoxelState worst, UnknownSpace unknown) { return Rank(worst) < Rank(Forbidden(unknown)); }

/// A swept sphere as spheres every quarter voxel along the segment (every backend's swept-sphere
/// semantics), stopping once the worst state reaches `enough`. `sphere(centre, radius)` gives a
/// RegionState.
template <class SphereState>
VoxelState SweptBySpheres(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, double resolution_m,
                          SphereState&& sphere, VoxelState enough = VoxelState::kOccupied) {
  const double step = 0.25 * resolution_m;
  const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  VoxelState worst = VoxelState::kFree;
  for (int i = 0; i <= samples && Rank(worst) < Rank(enough); ++i) {
    Worsen(worst, sphere(a + (b - a) * (static_cast<double>(i) / samples), radius));
  }
  return worst;
}

/// Whether the segment swept by the sphere is free under the policy: SweptBySpheres searched only
/// up to Forbidden(unknown). `sphere(centre, radius, enough)` gives a RegionState searched up to `enough`.
template <class SphereStateUpTo>
bool SweptSpheresAllowed(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius, double resolution_m,
                         SphereStateUpTo&& sphere, UnknownSpace unknown) {
  const VoxelState enough = Forbidden(unknown);
  const auto up_to_enough = [&](const Eigen::Vector3d& c, double r) { return sphere(c, r, enough); };
  return Allowed(SweptBySpheres(a, b, radius, resolution_m, up_to_enough, enough), unknown);
}

}  // namespace mavex::maps
