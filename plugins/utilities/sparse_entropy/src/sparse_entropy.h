#pragma once
// Seed 001 §IV-F.1 (Dai et al. 2020): a 360° sparse raycast of map entropy from a position and the
// yaw whose camera window sees the most of it. The algorithm alone, over Map::Raycast.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "mavex/core/map.h"
#include "mavex/core/params.h"

namespace mavex::sparse_entropy {

struct SparseEntropyConfig {
  int horizontal_rays = 36;          // 360 / delta_psi (10 deg)
  int vertical_rays = 10;            // over the sensor's vertical field of view
  std::optional<double> range_m;     // d_max; null: the sensor's max range
  std::optional<double> window_deg;  // alpha_h; null: the sensor's horizontal field of view
  template <class V>
  void Visit(V& v) {
    v("horizontal_rays", horizontal_rays, "rays around the vertical axis (360 / delta_psi)").Within(4, 3600);
    v("vertical_rays", vertical_rays, "rays across the sensor's vertical field of view (alpha_v / delta_theta)")
        .Within(1, 1000);
    v("range_m", range_m, "d_max: rays stop there, m; null: the sensor's max range");
    v("window_deg", window_deg,
      "alpha_h: width of the yaw window summed, deg; null: the sensor's horizontal field of view");
  }
  template <class R>
  void Validate(R& rules) {
    rules.Check(!range_m || *range_m > 0.0, "range_m", "must be positive (or null)");
    rules.Check(!window_deg || (*window_deg > 0.0 && *window_deg <= 360.0), "window_deg",
                "must be in (0, 360] (or null)");
  }
};

/// The rays: column i points at yaw i * 360/width deg (world frame, 0 along +x, counter-clockwise);
/// row j at elevation centre_elevation + vfov * ((j + 0.5) / height - 0.5), row 0 lowest.
struct RayFan {
  int width = 36, height = 10;
  double vfov_rad = 1.047;
  double centre_elevation_rad = 0.0;  // the camera's pitch (its optical axis above the horizon)
  double range_m = 5.0;
  Eigen::Vector3d Direction(int i, int j) const;
  double YawOf(double column) const;  // yaw of a (fractional) column, wrapped to (-pi, pi]
};

/// Per ray: the summed entropy of the voxels it crosses until the first occupied voxel or d_max
/// (Map::Raycast), and the depth of that voxel (NaN when it reaches d_max: no return).
struct EntropyImage {
  RayFan fan;
  std::vector<double> entropy_bits;  // row-major, index j * width + i
  std::vector<double> depth_m;
  double At(int i, int j) const { return entropy_bits[static_cast<std::size_t>(j) * fan.width + i]; }
};
EntropyImage Raycast360(const Map& map, const Eigen::Vector3d& position_W, const RayFan& fan);

/// A window of `window_columns` columns (wrapping around) and the entropy it holds.
struct YawWindow {
  int first_column = 0;
  double yaw_rad = 0.0;  // the window's centre
  double entropy_bits = 0.0;
};
/// Columns of an angular window: round(window / column spacing), at least 1, at most all.
int WindowColumns(const RayFan& fan, double window_rad);
/// Every window, by first column (0 .. width - 1).
std::vector<YawWindow> Windows(const EntropyImage& image, int window_columns);
/// The window of highest entropy (the first of equal ones): the optimised yaw and H(x).
YawWindow BestWindow(const EntropyImage& image, int window_columns);
/// The window of highest entropy whose centre is at most max_turn_rad from from_yaw_rad (the first
/// of equal ones); none: the window at from_yaw_rad, its yaw kept as from_yaw_rad.
YawWindow BestWindowWithin(const EntropyImage& image, int window_columns, double from_yaw_rad, double max_turn_rad);
/// The window centred nearest to `yaw_rad`.
YawWindow WindowAt(const EntropyImage& image, int window_columns, double yaw_rad);

}  // namespace mavex::sparse_entropy
