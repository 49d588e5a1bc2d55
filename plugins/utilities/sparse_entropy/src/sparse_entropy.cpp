#include "sparse_entropy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "mavex/core/types.h"

namespace mavex::sparse_entropy {

Eigen::Vector3d RayFan::Direction(int i, int j) const {
  const double yaw = 2.0 * M_PI * i / width;
  const double elevation = centre_elevation_rad + vfov_rad * ((j + 0.5) / height - 0.5);
  return Eigen::Vector3d(std::cos(elevation) * std::cos(yaw), std::cos(elevation) * std::sin(yaw), std::sin(elevation));
}

double RayFan::YawOf(double column) const { return WrapAngle(2.0 * M_PI * column / width); }

EntropyImage Raycast360(const Map& map, const Eigen::Vector3d& position_W, const RayFan& fan) {
  EntropyImage image;
  image.fan = fan;
  const std::size_t n = static_cast<std::size_t>(fan.width) * fan.height;
  image.entropy_bits.resize(n);
  image.depth_m.resize(n);
  for (int j = 0; j < fan.height; ++j) {
    for (int i = 0; i < fan.width; ++i) {
      const RaycastResult ray = map.Raycast(position_W, fan.Direction(i, j), fan.range_m);
      const std::size_t k = static_cast<std::size_t>(j) * fan.width + i;
      image.entropy_bits[k] = ray.entropy_bits;
      image.depth_m[k] =
          ray.status == RaycastResult::Status::kHit ? ray.distance_m : std::numeric_limits<double>::quiet_NaN();
    }
  }
  return image;
}

int WindowColumns(const RayFan& fan, double window_rad) {
  const int columns = static_cast<int>(std::lround(window_rad / (2.0 * M_PI / fan.width)));
  return std::clamp(columns, 1, fan.width);
}

namespace {

std::vector<double> ColumnSums(const EntropyImage& image) {
  std::vector<double> sums(image.fan.width, 0.0);
  for (int j = 0; j < image.fan.height; ++j) {
    for (int i = 0; i < image.fan.width; ++i) sums[i] += image.At(i, j);
  }
  return sums;
}

YawWindow Window(const EntropyImage& image, const std::vector<double>& sums, int columns, int first) {
  YawWindow w;
  w.first_column = first;
  w.yaw_rad = image.fan.YawOf(first + 0.5 * (columns - 1));
  for (int c = 0; c < columns; ++c) w.entropy_bits += sums[(first + c) % image.fan.width];
  return w;
}

}  // namespace

std::vector<YawWindow> Windows(const EntropyImage& image, int window_columns) {
  const std::vector<double> sums = ColumnSums(image);
  std::vector<YawWindow> windows;
  for (int first = 0; first < image.fan.width; ++first) windows.push_back(Window(image, sums, window_columns, first));
  return windows;
}

YawWindow BestWindow(const EntropyImage& image, int window_columns) {
  return BestWindowWithin(image, window_columns, 0.0, M_PI);  // every yaw is within pi
}

YawWindow BestWindowWithin(const EntropyImage& image, int window_columns, double from_yaw_rad, double max_turn_rad) {
  std::optional<YawWindow> best;
  for (const YawWindow& w : Windows(image, window_columns)) {
    if (YawDistance(from_yaw_rad, w.yaw_rad) > max_turn_rad + 1e-12) continue;
    if (!best || w.entropy_bits > best->entropy_bits) best = w;
  }
  if (best) return *best;
  YawWindow here = WindowAt(image, window_columns, from_yaw_rad);
  here.yaw_rad = from_yaw_rad;
  return here;
}

YawWindow WindowAt(const EntropyImage& image, int window_columns, double yaw_rad) {
  const int width = image.fan.width;
  const double centre_column = yaw_rad / (2.0 * M_PI / width);
  int first = static_cast<int>(std::lround(centre_column - 0.5 * (window_columns - 1)));
  first = ((first % width) + width) % width;
  return Window(image, ColumnSums(image), window_columns, first);
}

}  // namespace mavex::sparse_entropy
