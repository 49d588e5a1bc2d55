// The 360° entropy image on hand-built maps (per-ray sums counted by hand) and the yaw window.
#include "sparse_entropy.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "grid_map.h"

namespace mavex::sparse_entropy {
namespace {

using mavex::testing::Box;
using mavex::testing::GridMap;

double H(double p) { return -(p * std::log2(p) + (1 - p) * std::log2(1 - p)); }

TEST(Raycast360, EachRaySumsTheEntropyOfTheVoxelsItCrossesUntilAnOccupiedOneOrRange) {
  // Unknown everywhere but a free row of five voxels along +x from the origin's voxel, ended by an
  // occupied voxel at x 1.0-1.2. The grid's free voxels have P_o = 0.1, unknown 0.5 (1 bit).
  GridMap map(Box(-3, -3, 0, 3, 3, 2.4), 0.2);
  map.Fill(Box(0.0, 0.0, 1.0, 1.0, 0.2, 1.2), VoxelState::kFree);
  map.Fill(Box(1.0, 0.0, 1.0, 1.2, 0.2, 1.2), VoxelState::kOccupied);
  RayFan fan;
  fan.width = 4;   // +x, +y, -x, -y
  fan.height = 1;  // one ray at the camera's elevation (0)
  fan.range_m = 2.0;
  const EntropyImage image = Raycast360(map, Eigen::Vector3d(0.1, 0.1, 1.1), fan);
  ASSERT_EQ(image.entropy_bits.size(), 4u);
  EXPECT_NEAR(image.At(0, 0), 5 * H(0.1), 1e-9);  // five free voxels, then the occupied one stops it
  EXPECT_NEAR(image.depth_m[0], 0.9, 0.03);       // the occupied voxel starts 0.9 m away
  for (int i : {1, 2, 3}) {
    EXPECT_NEAR(image.At(i, 0), H(0.1) + 10.0, 1e-9) << i;  // its own voxel, then ten unknown ones to 2 m
    EXPECT_TRUE(std::isnan(image.depth_m[i])) << i;         // no return
  }
}

TEST(Raycast360, RowsSpanTheVerticalFieldOfViewAroundThePitch) {
  RayFan fan;
  fan.width = 36;
  fan.height = 10;
  fan.vfov_rad = M_PI / 3;
  EXPECT_NEAR(std::asin(fan.Direction(0, 0).z()), -M_PI / 6 + M_PI / 60, 1e-12);  // bin centres: -27 deg
  EXPECT_NEAR(std::asin(fan.Direction(0, 9).z()), M_PI / 6 - M_PI / 60, 1e-12);
  EXPECT_NEAR(std::atan2(fan.Direction(9, 4).y(), fan.Direction(9, 4).x()), M_PI / 2, 1e-12);  // column 9: 90 deg
  fan.centre_elevation_rad = 0.2;
  EXPECT_NEAR(std::asin(fan.Direction(0, 0).z()), 0.2 - M_PI / 6 + M_PI / 60, 1e-12);
}

// An image whose column sums are given.
EntropyImage Columns(const std::vector<double>& sums) {
  EntropyImage image;
  image.fan.width = static_cast<int>(sums.size());
  image.fan.height = 2;
  image.entropy_bits.assign(2 * sums.size(), 0.0);
  image.depth_m.assign(2 * sums.size(), 0.0);
  for (std::size_t i = 0; i < sums.size(); ++i) {
    image.entropy_bits[i] = 0.25 * sums[i];
    image.entropy_bits[sums.size() + i] = 0.75 * sums[i];
  }
  return image;
}

TEST(YawWindow, TheSlidingWindowPicksTheYawOfMostEntropy) {
  // 36 columns of 10 deg, entropy peaking at column 12 (120 deg); a 90 deg window is 9 columns.
  std::vector<double> sums(36);
  for (int i = 0; i < 36; ++i) sums[i] = std::max(0, 10 - std::abs(i - 12));
  const EntropyImage image = Columns(sums);
  ASSERT_EQ(WindowColumns(image.fan, M_PI / 2), 9);
  const YawWindow best = BestWindow(image, 9);
  EXPECT_EQ(best.first_column, 8);
  EXPECT_NEAR(best.yaw_rad, 120.0 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(best.entropy_bits, 10 + 2 * (9 + 8 + 7 + 6));
  // Around the wrap: the peak at column 1 (10 deg); the window starts at column 33.
  std::vector<double> wrapped(36, 0.0);
  for (int d = -4; d <= 4; ++d) wrapped[(1 + d + 36) % 36] = 5 - std::abs(d);
  const YawWindow around = BestWindow(Columns(wrapped), 9);
  EXPECT_EQ(around.first_column, 33);
  EXPECT_NEAR(around.yaw_rad, 10.0 * M_PI / 180.0, 1e-12);
  EXPECT_DOUBLE_EQ(around.entropy_bits, 25.0);
  // An even window's centre lies between two columns.
  EXPECT_NEAR(BestWindow(image, 4).yaw_rad, 115.0 * M_PI / 180.0, 1e-12);
  // The window at a given yaw.
  const YawWindow at = WindowAt(image, 9, -170.0 * M_PI / 180.0);  // column 19
  EXPECT_EQ(at.first_column, 15);
  EXPECT_DOUBLE_EQ(at.entropy_bits, 7 + 6 + 5 + 4 + 3 + 2 + 1 + 0 + 0);
  // Every window, by first column: the best is among them, the one at a yaw too.
  const std::vector<YawWindow> all = Windows(image, 9);
  ASSERT_EQ(all.size(), 36u);
  EXPECT_DOUBLE_EQ(all[8].entropy_bits, best.entropy_bits);
  EXPECT_DOUBLE_EQ(all[15].entropy_bits, at.entropy_bits);
  for (int i = 0; i < 36; ++i) EXPECT_LE(all[i].entropy_bits, best.entropy_bits) << i;
}

TEST(YawWindow, WithinATurnItPicksTheBestReachableYaw) {
  // The peak at 120 deg again; from 0 deg with 60 deg of turn the best reachable centre is 60 deg.
  std::vector<double> sums(36);
  for (int i = 0; i < 36; ++i) sums[i] = std::max(0, 10 - std::abs(i - 12));
  const EntropyImage image = Columns(sums);
  const double deg = M_PI / 180.0;
  EXPECT_NEAR(BestWindowWithin(image, 9, 0.0, 60.0 * deg).yaw_rad, 60.0 * deg, 1e-12);
  EXPECT_NEAR(BestWindowWithin(image, 9, 0.0, M_PI).yaw_rad, BestWindow(image, 9).yaw_rad, 1e-12);
  // Across the wrap: from -170 deg, 40 deg of turn reaches 150 deg (the side nearer the peak).
  EXPECT_NEAR(BestWindowWithin(image, 9, -170.0 * deg, 40.0 * deg).yaw_rad, 150.0 * deg, 1e-12);
  // No window centre within the turn: the yaw is kept, the entropy is the window's there.
  const YawWindow kept = BestWindowWithin(image, 9, 3.0 * deg, 1.0 * deg);
  EXPECT_DOUBLE_EQ(kept.yaw_rad, 3.0 * deg);
  EXPECT_DOUBLE_EQ(kept.entropy_bits, WindowAt(image, 9, 3.0 * deg).entropy_bits);
}

TEST(YawWindow, OnAMapItFacesTheUnknownSide) {
  // Free all around but for an unknown box towards yaw 120 deg.
  GridMap map(Box(-6, -6, 0, 6, 6, 3), 0.2);
  map.Fill(Box(-6, -6, 0, 6, 6, 3), VoxelState::kFree);
  const Eigen::Vector3d p(0.1, 0.1, 1.5);
  const Eigen::Vector3d towards(std::cos(2 * M_PI / 3), std::sin(2 * M_PI / 3), 0.0);
  const Eigen::Vector3d c = p + 3.0 * towards;
  map.Fill(Box(c.x() - 0.8, c.y() - 0.8, 0.5, c.x() + 0.8, c.y() + 0.8, 2.5), VoxelState::kUnknown);
  RayFan fan;  // 36 x 10 over 60 deg, 5 m
  const EntropyImage image = Raycast360(map, p, fan);
  const YawWindow best = BestWindow(image, WindowColumns(fan, M_PI / 2));
  // The box spans about 30 deg, so every 90 deg window holding it is best; the first is taken.
  EXPECT_GT(best.entropy_bits, 10.0);
  EXPECT_DOUBLE_EQ(best.entropy_bits, WindowAt(image, 9, 2 * M_PI / 3).entropy_bits);
  EXPECT_LE(std::abs(best.yaw_rad - 2 * M_PI / 3), M_PI / 6 + 1e-9);
  // Facing away sees free voxels only (0.47 bits each at P_o = 0.1): less.
  EXPECT_LT(WindowAt(image, 9, -M_PI / 3).entropy_bits, best.entropy_bits - 100.0);
}

}  // namespace
}  // namespace mavex::sparse_entropy
