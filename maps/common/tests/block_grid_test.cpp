#include "block_grid.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "mavex/core/errors.h"
#include "mavex/core/morton.h"

namespace mavex::maps {
namespace {

// A camera at `eye` looking along +x (optical z = world x), with a constant depth image.
DepthFrame FacingX(const Eigen::Vector3d& eye, float depth, int w = 64, int h = 48) {
  DepthFrame frame;
  frame.intrinsics = CameraIntrinsics::FromHorizontalFov(w, h, M_PI / 2.0);
  frame.min_range_m = 0.1;
  frame.max_range_m = 5.0;
  Eigen::Matrix3d R_WS;
  R_WS << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  frame.X_WS.linear() = R_WS;
  frame.X_WS.translation() = eye;
  frame.depth_m.assign(static_cast<std::size_t>(w) * h, depth);
  return frame;
}

OccupancyConfig Config(double r = 0.1) {
  OccupancyConfig c;
  c.resolution_m = r;
  return c;
}

// Frontier blocks by a map-wide search over every allocated voxel: the reference.
std::map<std::uint64_t, int> BruteForceFrontiers(const BlockGrid& grid) {
  std::map<std::uint64_t, int> counts;
  const Eigen::Vector3i faces[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  grid.ForEachBlock([&](const Block& block) {
    for (int i = 0; i < kBlockVoxels; ++i) {
      const Eigen::Vector3i v = kBlockEdge * block.index + Eigen::Vector3i(i % 8, (i / 8) % 8, i / 64);
      if (grid.State(v) != VoxelState::kFree) continue;
      bool frontier = false;
      for (const auto& d : faces) frontier = frontier || grid.State(v + d) == VoxelState::kUnknown;
      if (frontier) ++counts[MortonEncode(block.index)];
    }
  });
  return counts;
}

std::map<std::uint64_t, int> Incremental(const BlockGrid& grid) {
  std::map<std::uint64_t, int> counts;
  for (const FrontierBlock& b : grid.FrontierBlocks()) counts[b.morton] = b.frontier_voxels;
  return counts;
}

TEST(BlockGrid, AWallAheadIsOccupiedTheSpaceBeforeFreeAndBehindUnknown) {
  BlockGrid grid(Config());
  const IntegrationStats stats = grid.Integrate(FacingX({0.05, 0.05, 0.05}, 2.0f));
  EXPECT_GT(stats.voxels_updated, 1000);
  EXPECT_EQ(stats.pixels_skipped, 0);
  EXPECT_EQ(grid.State(grid.VoxelOf({1.0, 0.05, 0.05})), VoxelState::kFree);
  EXPECT_EQ(grid.State(grid.VoxelOf({2.05, 0.05, 0.05})), VoxelState::kOccupied);
  EXPECT_EQ(grid.State(grid.VoxelOf({2.5, 0.05, 0.05})), VoxelState::kUnknown);
  EXPECT_EQ(grid.State(grid.VoxelOf({-1.0, 0.05, 0.05})), VoxelState::kUnknown);  // behind the camera
  EXPECT_GT(grid.known_voxels(), 0);
}

// A camera at `eye` (level, y_S down) looking along `forward` at the plane x = wall_x, rendered
// exactly; rays beyond the max range are invalid.
DepthFrame FacingPlaneX(const Eigen::Vector3d& eye, const Eigen::Vector3d& forward, double wall_x) {
  DepthFrame frame = FacingX(eye, 0.0f, 96, 48);
  const Eigen::Vector3d z_S = forward.normalized(), y_S(0.0, 0.0, -1.0);
  frame.X_WS.linear() << y_S.cross(z_S), y_S, z_S;
  const CameraIntrinsics& k = frame.intrinsics;
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) {
      const Eigen::Vector3d ray_W =
          frame.X_WS.linear() * Eigen::Vector3d((u + 0.5 - k.cx_px) / k.fx_px, (v + 0.5 - k.cy_px) / k.fy_px, 1.0);
      const double z = ray_W.x() > 0.0 ? (wall_x - eye.x()) / ray_W.x() : INFINITY;  // ray z_S component is 1
      frame.depth_m[static_cast<std::size_t>(v) * k.width_px + u] =
          z <= frame.max_range_m ? static_cast<float>(z) : NAN;
    }
  }
  return frame;
}

TEST(BlockGrid, AThinWallSeenObliquelyIsNotCarvedAway) {
  // The maze's case: a 0.15 m wall at x = 0.12..0.27 lies between the centres of 0.2 m voxels
  // (x = 0.1 is 0.02 m in front of it); seen from x = -0.4 at 25-115 degrees of incidence.
  const Eigen::Vector3d eye(-0.4, 0.0, 1.1), forward(std::cos(70.0 * M_PI / 180.0), std::sin(70.0 * M_PI / 180.0), 0.0);
  auto states_along_wall = [&](std::optional<double> normal_thickness_m, double x) {
    OccupancyConfig config = Config(0.2);
    config.surface_normal_thickness_m = normal_thickness_m;  // null: a quarter voxel
    BlockGrid grid(config);
    grid.Integrate(FacingPlaneX(eye, forward, 0.12));
    std::map<VoxelState, int> counts;
    for (double y = 0.1; y < 4.8; y += 0.2) ++counts[grid.State(grid.VoxelOf({x, y, 1.1}))];
    return counts;
  };
  const auto touching = states_along_wall(std::nullopt, 0.1);
  EXPECT_EQ(touching.count(VoxelState::kFree), 0u);
  EXPECT_GT(touching.at(VoxelState::kOccupied), 20);
  EXPECT_GT(states_along_wall(0.0, 0.1).at(VoxelState::kFree), 5);  // the plain model carves the wall
  // The voxels before the wall's voxels are as free as under the plain model: no thickening.
  const auto before = states_along_wall(std::nullopt, -0.1);
  EXPECT_EQ(before, states_along_wall(0.0, -0.1));
  EXPECT_EQ(before.count(VoxelState::kOccupied), 0u);
  EXPECT_GT(before.at(VoxelState::kFree), 10);
}

// The state of each point after one frame in a 0.2 m grid, plain then with conservative free space.
std::vector<std::pair<VoxelState, VoxelState>> PlainAndConservative(const DepthFrame& frame,
                                                                    const std::vector<Eigen::Vector3d>& points) {
  OccupancyConfig config = Config(0.2);
  BlockGrid plain(config);
  plain.Integrate(frame);
  config.conservative_free_space = true;
  BlockGrid conservative(config);
  conservative.Integrate(frame);
  std::vector<std::pair<VoxelState, VoxelState>> states;
  for (const Eigen::Vector3d& p : points) {
    states.emplace_back(plain.State(plain.VoxelOf(p)), conservative.State(conservative.VoxelOf(p)));
  }
  return states;
}

// A wall at x = 1.1 whose end lies at y = -0.05, inside the 0.2 m voxel [1.0, 1.2] x [-0.2, 0]:
// that voxel's centre sees past the end, to 4 m. The plain model clears it (the maze's, forest's
// and mine's collisions: a surface inside a free voxel); conservative free space does not, and
// still clears open space.
TEST(BlockGrid, ConservativeFreeSpaceKeepsAVoxelHoldingAWallsEndFromBeingCleared) {
  DepthFrame frame = FacingX({0.0, 0.0, 0.1}, 4.0f, 96, 72);
  const CameraIntrinsics& k = frame.intrinsics;
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) {
      const double y_at_wall = -(u + 0.5 - k.cx_px) / k.fx_px * 1.1;  // x_S is -y_W
      if (y_at_wall >= -0.05) frame.depth_m[static_cast<std::size_t>(v) * k.width_px + u] = 1.1f;
    }
  }
  // The voxel holding the end, an open one, the wall, one behind the wall, one far past the end.
  const auto states = PlainAndConservative(
      frame, {{1.1, -0.1, 0.1}, {0.7, -0.3, 0.1}, {1.1, 0.1, 0.1}, {1.5, 0.3, 0.1}, {3.0, -1.0, 0.1}});
  EXPECT_EQ(states[0].first, VoxelState::kFree);
  EXPECT_NE(states[0].second, VoxelState::kFree);
  EXPECT_EQ(states[1].second, VoxelState::kFree);
  EXPECT_EQ(states[2].second, VoxelState::kOccupied);
  EXPECT_EQ(states[3].second, VoxelState::kUnknown);
  EXPECT_EQ(states[4].second, VoxelState::kFree);
}

// A voxel whose centre projects just outside the image (here 1.8 px past its right edge, within
// half the voxel's image size) takes the border pixel's depth under the plain model. Most of it
// was not seen, and a surface there (the mine's wall ends, met at the edge of the view) would be
// cleared: conservative free space frees only a voxel whose centre projects into the image.
TEST(BlockGrid, ConservativeFreeSpaceLeavesAVoxelAtTheImagesEdgeUnknown) {
  // A voxel at the edge, one well inside.
  const auto states =
      PlainAndConservative(FacingX({0.0, 0.05, 0.1}, 4.0f, 96, 72), {{1.3, -1.3, 0.1}, {1.3, -0.5, 0.1}});
  EXPECT_EQ(states[0].first, VoxelState::kFree);
  EXPECT_EQ(states[0].second, VoxelState::kUnknown);
  EXPECT_EQ(states[1].second, VoxelState::kFree);
}

TEST(BlockGrid, InvalidPixelsAreSkippedUnlessConfiguredToClear) {
  DepthFrame frame = FacingX({0.05, 0.05, 0.05}, NAN);
  BlockGrid keep(Config());
  const IntegrationStats stats = keep.Integrate(frame);
  EXPECT_EQ(stats.pixels_skipped, 64 * 48);
  EXPECT_EQ(keep.known_voxels(), 0);
  OccupancyConfig clear = Config();
  clear.clear_invalid_to_max_range = true;
  BlockGrid carve(clear);
  carve.Integrate(frame);
  EXPECT_EQ(carve.State(carve.VoxelOf({4.5, 0.05, 0.05})), VoxelState::kFree);
  EXPECT_EQ(carve.State(carve.VoxelOf({5.5, 0.05, 0.05})), VoxelState::kUnknown);
}

// A 32 x 24 frame from a random pose near the origin at a random yaw, depths around one random
// distance, a fraction of them invalid.
DepthFrame RandomFrame(std::mt19937& rng, float invalid_fraction) {
  std::uniform_real_distribution<double> pos(-1.0, 1.0), yaw(-M_PI, M_PI);
  std::uniform_real_distribution<float> depth(0.5f, 4.0f), noise(0.0f, 1.0f);
  DepthFrame frame = FacingX({pos(rng), pos(rng), 0.5 * pos(rng)}, 0.0f, 32, 24);
  Eigen::Matrix3d R_WS;
  R_WS << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  frame.X_WS.linear() = Eigen::AngleAxisd(yaw(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_WS;
  const float base = depth(rng);
  for (float& d : frame.depth_m) d = noise(rng) < invalid_fraction ? NAN : base + 0.3f * noise(rng);
  return frame;
}

TEST(BlockGrid, FrontiersMatchAMapWideSearchOverRandomFrames) {
  std::mt19937 rng(3);
  BlockGrid grid(Config(0.1));
  for (int f = 0; f < 12; ++f) {
    grid.Integrate(RandomFrame(rng, 0.1f));
    ASSERT_EQ(Incremental(grid), BruteForceFrontiers(grid)) << "after frame " << f;
  }
  EXPECT_FALSE(grid.FrontierBlocks().empty());
  const auto& blocks = grid.FrontierBlocks();
  EXPECT_TRUE(
      std::is_sorted(blocks.begin(), blocks.end(), [](const auto& a, const auto& b) { return a.morton < b.morton; }));
  EXPECT_EQ(grid.FrontierVoxels(blocks[0]).size(), static_cast<std::size_t>(blocks[0].frontier_voxels));
}

TEST(BlockGrid, ScaledLogOddsKeepEveryStateAndLowerTheEntropyOfWhatIsKnown) {
  // The seed-001 missions' map: every update and clamp x 9. Integer multiples of the defaults'
  // thousandths, so every sum and clamp is 9 x the default's: the same state everywhere, but
  // a voxel seen free once holds 0.18 bits, not 0.97 (what the entropy utility sums).
  OccupancyConfig scaled = Config(0.1);
  scaled.log_odds_hit = 7.65, scaled.log_odds_miss = -3.6, scaled.log_odds_min = -18.0, scaled.log_odds_max = 31.5;
  BlockGrid a(Config(0.1)), b(scaled);
  std::mt19937 rng(5);
  for (int f = 0; f < 20; ++f) {
    const DepthFrame frame = RandomFrame(rng, 0.0f);
    a.Integrate(frame);
    b.Integrate(frame);
  }
  ASSERT_EQ(a.block_count(), b.block_count());
  int checked = 0;
  a.ForEachBlock([&](const Block& block) {
    for (int i = 0; i < kBlockVoxels; ++i) {
      const Eigen::Vector3i v = kBlockEdge * block.index + Eigen::Vector3i(i % 8, (i / 8) % 8, i / 64);
      ASSERT_EQ(a.State(v), b.State(v)) << v.transpose();
      EXPECT_FLOAT_EQ(b.LogOdds(v), 9.0f * a.LogOdds(v)) << v.transpose();
      ++checked;
    }
  });
  EXPECT_GT(checked, 10000);
  EXPECT_EQ(Incremental(a), Incremental(b));
  EXPECT_NEAR(EntropyOf(-0.4f), 0.971, 1e-3);
  EXPECT_NEAR(EntropyOf(-3.6f), 0.177, 1e-3);
  // Beyond the int16 store: a config error naming the key, not a wrapped value.
  struct Failures final : Rules {
    std::vector<std::string> keys;
    void Check(bool ok, const char* key, const std::string&) override {
      if (!ok) keys.push_back(key);
    }
  } failures;
  scaled.Validate(failures);
  EXPECT_TRUE(failures.keys.empty());
  scaled.log_odds_max = 40.0;
  scaled.log_odds_min = -33.0;
  scaled.Validate(failures);
  EXPECT_EQ(failures.keys, (std::vector<std::string>{"log_odds_min", "log_odds_max"}));
}

TEST(BlockGrid, FrontiersDisappearWhenTheUnknownBesideThemIsObserved) {
  BlockGrid grid(Config(0.1));
  grid.SetLogOdds({0, 0, 0}, -1.0f);
  ASSERT_EQ(grid.FrontierBlocks().size(), 1u);
  EXPECT_EQ(grid.FrontierBlocks()[0].frontier_voxels, 1);
  const Eigen::Vector3i faces[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& d : faces) grid.SetLogOdds(d, 1.0f);  // enclose it in occupied voxels
  EXPECT_TRUE(grid.FrontierBlocks().empty());
}

TEST(BlockGrid, SphereStatesUseSummariesAndVoxels) {
  BlockGrid grid(Config(0.1));
  for (int x = -10; x < 10; ++x)
    for (int y = -10; y < 10; ++y)
      for (int z = -10; z < 10; ++z) grid.SetLogOdds({x, y, z}, -1.0f);
  grid.SetLogOdds({5, 0, 0}, 2.0f);
  EXPECT_EQ(grid.SphereState({0.05, 0.05, 0.05}, 0.3), VoxelState::kFree);
  EXPECT_EQ(grid.SphereState({0.3, 0.05, 0.05}, 0.3), VoxelState::kOccupied);  // reaches voxel 5
  // Voxel 5's cube is 0.45 m away, its centre 0.5 m: a sphere covers voxels by their centres...
  EXPECT_EQ(grid.SphereState({0.05, 0.05, 0.05}, 0.46), VoxelState::kFree);
  EXPECT_EQ(grid.SphereState({0.05, 0.05, 0.05}, 0.5), VoxelState::kOccupied);
  // ...and the voxel holding its centre, however small it is.
  EXPECT_EQ(grid.SphereState({0.52, 0.05, 0.05}, 0.01), VoxelState::kOccupied);
  EXPECT_EQ(grid.SphereState({0.05, 0.05, 0.05}, 1.2), VoxelState::kOccupied);
  EXPECT_EQ(grid.SphereState({-0.5, -0.5, -0.5}, 0.75), VoxelState::kUnknown);  // pokes out below -1
  EXPECT_EQ(grid.SweptSphereState({-0.5, 0.05, 0.05}, {0.1, 0.05, 0.05}, 0.2), VoxelState::kFree);
  EXPECT_EQ(grid.SweptSphereState({-0.5, 0.05, 0.05}, {0.36, 0.05, 0.05}, 0.2), VoxelState::kOccupied);
}

TEST(BlockGrid, RaycastStopsAtTheFirstOccupiedVoxel) {
  BlockGrid grid(Config(0.1));
  for (int x = 0; x < 10; ++x) grid.SetLogOdds({x, 0, 0}, -2.0f);
  grid.SetLogOdds({10, 0, 0}, 2.0f);
  const RaycastResult hit = grid.Raycast({0.05, 0.05, 0.05}, {1, 0, 0}, 5.0);
  EXPECT_EQ(hit.status, RaycastResult::Status::kHit);
  EXPECT_NEAR(hit.distance_m, 0.95, 1e-9);
  EXPECT_EQ(hit.voxels_crossed, 10);
  EXPECT_NEAR(hit.entropy_bits, 10 * EntropyOf(-2.0f), 1e-9);
  const RaycastResult unknown = grid.Raycast({0.05, 0.55, 0.05}, {1, 0, 0}, 1.0);
  EXPECT_EQ(unknown.status, RaycastResult::Status::kMaxRange);
  EXPECT_NEAR(unknown.entropy_bits, unknown.voxels_crossed * 1.0, 1e-9);
}

TEST(BlockGrid, SavesAndLoadsOctoMapFilesAndWritesPly) {
  BlockGrid grid(Config(0.1));
  grid.Integrate(FacingX({0.05, 0.05, 0.05}, 2.0f));
  const auto dir = std::filesystem::temp_directory_path();
  grid.Save(dir / "mavex_block_grid.bt");
  grid.Save(dir / "mavex_block_grid.ply");
  BlockGrid loaded(Config(0.1));
  loaded.Load(dir / "mavex_block_grid.bt");
  EXPECT_EQ(loaded.known_voxels(), grid.known_voxels());
  int mismatches = 0;
  grid.ForEachBlock([&](const Block& block) {
    for (int i = 0; i < kBlockVoxels; ++i) {
      const Eigen::Vector3i v = kBlockEdge * block.index + Eigen::Vector3i(i % 8, (i / 8) % 8, i / 64);
      mismatches += loaded.State(v) != grid.State(v);
    }
  });
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(Incremental(loaded), BruteForceFrontiers(loaded));
  EXPECT_THROW(grid.Save(dir / "x.obj"), UsageError);
  BlockGrid coarse(Config(0.2));
  EXPECT_THROW(coarse.Load(dir / "mavex_block_grid.bt"), RuntimeError);
}

}  // namespace
}  // namespace mavex::maps
