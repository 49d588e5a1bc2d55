#include "view_tables.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <random>

#include "grid_map.h"
#include "state_lattice.h"

namespace mavex::lattice {
namespace {

using testing::Box;

// A small camera (64 x 48, 90 deg, 2 m) so that brute force stays quick; the mount of the
// shipped depth camera (optical z along body x).
ViewSetup SmallCamera() {
  ViewSetup s;
  s.resolution_m = 0.1;
  s.sub_voxel = Eigen::Vector3d(0.5, 0.5, 0.0);  // height 1.0 at 0.1 m lies on a voxel face
  s.intrinsics = CameraIntrinsics::FromHorizontalFov(64, 48, M_PI / 2.0);
  Eigen::Matrix3d R_BS;
  R_BS << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  s.X_BS.linear() = R_BS;
  s.X_BS.translation() = Eigen::Vector3d(0.05, 0.0, 0.0);
  s.max_range_m = 2.0;
  return s;
}

struct View {
  Eigen::Vector3i voxel;
  int heading;
};

// Alg. 1 from the tables and the brute-force definition, for a lattice point in `voxel`.
std::pair<int, int> BothGains(const ViewTables& tables, const Map& map, const View& view, const Eigen::Vector3i& lo,
                              const Eigen::Vector3i& hi) {
  const ViewSetup& s = tables.setup();
  std::vector<VoxelState> scratch;
  const int fast = InformationGain(tables.table(view.heading), map, view.voxel, lo, hi, scratch);
  const Eigen::Vector3d p = (view.voxel.cast<double>() + s.sub_voxel) * s.resolution_m;
  const Eigen::Isometry3d X_WS = Pose(p, Headings()[view.heading].yaw_rad).ToIsometry() * s.X_BS;
  const int slow = BruteForceInformationGain(map, X_WS, s.intrinsics, s.min_range_m, s.max_range_m, lo, hi);
  return {fast, slow};
}

class HandBuiltMaps : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { tables_ = new ViewTables(ViewTables::Build(SmallCamera())); }
  static void TearDownTestSuite() { delete tables_; }
  void ExpectEqualEverywhere(const testing::GridMap& map) {
    const Eigen::Vector3i lo(-40, -40, -10), hi(40, 40, 30);
    for (const View& v : {View{{0, 0, 10}, 0}, View{{0, 0, 10}, 1}, View{{0, 0, 10}, 2}, View{{3, -2, 9}, 5},
                          View{{-1, 4, 12}, 9}, View{{2, 2, 10}, 14}}) {
      const auto [fast, slow] = BothGains(*tables_, map, v, lo, hi);
      EXPECT_EQ(fast, slow) << "heading " << v.heading;
    }
  }
  static ViewTables* tables_;
};
ViewTables* HandBuiltMaps::tables_ = nullptr;

TEST_F(HandBuiltMaps, UnknownSpaceCountsTheWholeFrustum) {
  testing::GridMap map(Box(-4, -4, -1, 4, 4, 3), 0.1);
  ExpectEqualEverywhere(map);
  std::vector<VoxelState> scratch;
  const int gain = InformationGain(tables_->table(0), map, {0, 0, 10}, Eigen::Vector3i::Constant(-1000),
                                   Eigen::Vector3i::Constant(1000), scratch);
  EXPECT_EQ(gain, tables_->table(0).frustum_voxels);
  EXPECT_GT(gain, 5000);  // about a third of 2 x 2 x 1.5 m^3 at 1 dm^3
}

TEST_F(HandBuiltMaps, KnownFreeSpaceCountsNothing) {
  testing::GridMap map(Box(-4, -4, -1, 4, 4, 3), 0.1);
  map.Fill(Box(-4, -4, -1, 4, 4, 3), VoxelState::kFree);
  std::vector<VoxelState> scratch;
  EXPECT_EQ(InformationGain(tables_->table(3), map, {0, 0, 10}, Eigen::Vector3i::Constant(-1000),
                            Eigen::Vector3i::Constant(1000), scratch),
            0);
  ExpectEqualEverywhere(map);
}

TEST_F(HandBuiltMaps, AWallHidesWhatLiesBehindIt) {
  testing::GridMap map(Box(-4, -4, -1, 4, 4, 3), 0.1);
  map.Fill(Box(-4, -4, -1, 1.02, 4, 3), VoxelState::kFree);
  map.Fill(Box(1.02, -4, -1, 1.08, 4, 3), VoxelState::kOccupied);  // the voxels of x in [1.0, 1.1]: unknown behind
  ExpectEqualEverywhere(map);
  std::vector<VoxelState> scratch;
  EXPECT_EQ(InformationGain(tables_->table(0), map, {0, 0, 10}, Eigen::Vector3i::Constant(-1000),
                            Eigen::Vector3i::Constant(1000), scratch),
            0);
}

TEST_F(HandBuiltMaps, ARoomWithFloorCeilingAndWallsCountsItsUnknownInside) {
  testing::GridMap map(Box(-4, -4, -1, 4, 4, 3), 0.1);
  // Box faces between voxel centres (centres lie at k/10 + 0.05 m), so that rounding picks no side.
  map.Fill(Box(-1.52, -1.52, 0.18, 1.52, 1.52, 1.82), VoxelState::kFree);
  map.Fill(Box(-1.52, -1.52, 0.12, 1.52, 1.52, 0.18), VoxelState::kOccupied);  // floor
  map.Fill(Box(-1.52, -1.52, 1.82, 1.52, 1.52, 1.88), VoxelState::kOccupied);  // ceiling
  map.Fill(Box(1.52, -1.58, 0.12, 1.58, 1.58, 1.88), VoxelState::kOccupied);   // walls, joined at the corners
  map.Fill(Box(-1.58, 1.52, 0.12, 1.58, 1.58, 1.88), VoxelState::kOccupied);
  map.Fill(Box(-1.58, -1.58, 0.12, 1.58, -1.52, 1.88), VoxelState::kOccupied);
  map.Fill(Box(-1.58, -1.58, 0.12, -1.52, 1.58, 1.88), VoxelState::kOccupied);
  map.Fill(Box(0.52, -1.38, 0.22, 1.38, -0.52, 1.78), VoxelState::kUnknown);  // an unknown corner inside
  ExpectEqualEverywhere(map);
  std::vector<VoxelState> scratch;
  EXPECT_GT(InformationGain(tables_->table(14), map, {2, 2, 10}, Eigen::Vector3i::Constant(-1000),
                            Eigen::Vector3i::Constant(1000), scratch),
            100);
}

// Where a surface ends in view, the chain of a voxel's ancestors and its own ray may pass the rim
// on different sides: the tree's stated approximation. A floor and a ceiling that end 1.5 m away,
// unknown beyond: the counts differ by the voxels along the shadows' edges.
TEST_F(HandBuiltMaps, AtASurfacesRimTheTreeApproximatesTheRay) {
  testing::GridMap map(Box(-4, -4, -1, 4, 4, 3), 0.1);
  map.Fill(Box(-1.52, -1.52, 0.18, 1.52, 1.52, 1.82), VoxelState::kFree);
  map.Fill(Box(-1.52, -1.52, 0.12, 1.52, 1.52, 0.18), VoxelState::kOccupied);
  map.Fill(Box(-1.52, -1.52, 1.82, 1.52, 1.52, 1.88), VoxelState::kOccupied);
  for (int h = 0; h < 16; h += 3) {
    const auto [fast, slow] =
        BothGains(*tables_, map, {{0, 0, 10}, h}, Eigen::Vector3i(-40, -40, -10), Eigen::Vector3i(40, 40, 30));
    EXPECT_NEAR(fast, slow, 0.25 * slow) << "heading " << h;
    EXPECT_GT(slow, 500);
  }
}

// A wall with 200 small holes: the ray tree's chains stay near their rays (parents whose centres
// lie nearest to the ray, the voxels skipped checked as extra occluders), so what is seen through
// the holes is near the literal count (a plain previous-voxel tree saw 187 voxels, 2.3 x).
TEST_F(HandBuiltMaps, AWallWithHolesIsSeenThroughAboutAsTheRaysSee) {
  testing::GridMap map(Box(-4, -4, -1, 4, 4, 3), 0.1);
  map.Fill(Box(-4, -4, -1, 1.02, 4, 3), VoxelState::kFree);
  map.Fill(Box(1.02, -4, -1, 1.08, 4, 3), VoxelState::kOccupied);
  std::mt19937 rng(3);
  for (int i = 0; i < 200; ++i) {
    const double y = -2.0 + 4.0 * (rng() % 1000) / 1000.0, z = 2.0 * (rng() % 1000) / 1000.0;
    map.Fill(Box(1.02, y, z, 1.08, y + 0.05, z + 0.05), VoxelState::kFree);
  }
  const auto [fast, slow] =
      BothGains(*tables_, map, {{0, 0, 10}, 0}, Eigen::Vector3i(-40, -40, -10), Eigen::Vector3i(40, 40, 30));
  EXPECT_EQ(slow, 81);
  EXPECT_NEAR(fast, slow, 0.15 * slow);
}

TEST_F(HandBuiltMaps, OnlyVoxelsInsideTheBoundsCount) {
  testing::GridMap map(Box(-4, -4, -1, 4, 4, 3), 0.1);
  const auto [inside, slow] =
      BothGains(*tables_, map, {{0, 0, 10}, 0}, Eigen::Vector3i(-40, -40, -10), Eigen::Vector3i(9, 40, 30));  // x < 1 m
  EXPECT_EQ(inside, slow);
  EXPECT_LT(inside, tables_->table(0).frustum_voxels / 4);
}

// What a view counts, listed, and left out of every view afterwards: the learning of
// lattice_info_gain's learn_unobserved (voxels a reached view still counts are unobservable).
TEST_F(HandBuiltMaps, IgnoredVoxelsCountForNothing) {
  testing::GridMap map(Box(-4, -4, -1, 4, 4, 3), 0.1);
  map.Fill(Box(-4, -4, -1, 4, 4, 3), VoxelState::kFree);
  map.Fill(Box(0.52, -0.48, 0.52, 1.48, 0.48, 1.48), VoxelState::kUnknown);  // an unknown cube ahead, at x 0.6-1.4
  const Eigen::Vector3i lo = Eigen::Vector3i::Constant(-1000), hi = Eigen::Vector3i::Constant(1000);
  std::vector<VoxelState> scratch;
  std::vector<Eigen::Vector3i> counted;
  VoxelSet ignored;
  const int gain = InformationGain(tables_->table(0), map, {0, 0, 10}, lo, hi, scratch, &ignored, &counted);
  ASSERT_GT(gain, 300);
  ASSERT_EQ(counted.size(), static_cast<std::size_t>(gain));
  for (const Eigen::Vector3i& v : counted) {
    EXPECT_EQ(map.State((v.cast<double>() + Eigen::Vector3d::Constant(0.5)) * 0.1), VoxelState::kUnknown);
    ignored.Insert(v);
  }
  ignored.Insert(counted.front());  // a second time: no new member
  EXPECT_EQ(ignored.size(), counted.size());
  EXPECT_TRUE(ignored.Contains(counted.back()));
  EXPECT_FALSE(ignored.Contains({0, 0, 10}));
  EXPECT_EQ(InformationGain(tables_->table(0), map, {0, 0, 10}, lo, hi, scratch, &ignored), 0);
  // From the side (heading 4: +y), with more unknown space beside the cube: the voxels the first
  // view counted count no more, the others still do.
  map.Fill(Box(1.52, -0.48, 0.52, 1.98, 0.48, 1.48), VoxelState::kUnknown);
  std::vector<Eigen::Vector3i> side_counted;
  const int side = InformationGain(tables_->table(4), map, {10, -10, 10}, lo, hi, scratch, nullptr, &side_counted);
  const auto first_view = std::count_if(side_counted.begin(), side_counted.end(),
                                        [&](const Eigen::Vector3i& v) { return ignored.Contains(v); });
  EXPECT_GT(first_view, 100);
  EXPECT_LT(first_view, side);
  EXPECT_EQ(InformationGain(tables_->table(4), map, {10, -10, 10}, lo, hi, scratch, &ignored), side - first_view);
}

// An unknown box no frame can clear (as behind a wall the map lost): once the sensor has
// observed from a lattice view, that view and others at its heading count it no more; another
// heading and a pose off the lattice learn nothing.
TEST_F(HandBuiltMaps, ViewsLearnWhatStaysUnobservedAtTheirHeading) {
  testing::GridMap map(Box(-4, -4, -1, 4, 4, 3), 0.1);
  map.Fill(Box(-4, -4, -1, 4, 4, 3), VoxelState::kFree);
  map.Fill(Box(0.52, -0.48, 0.52, 1.48, 0.48, 1.48), VoxelState::kUnknown);
  const Eigen::Vector3i lo = Eigen::Vector3i::Constant(-1000), hi = Eigen::Vector3i::Constant(1000);
  const ViewSetup& s = tables_->setup();
  const auto pose = [&](const Eigen::Vector3i& voxel, int heading) {
    return Pose((voxel.cast<double>() + s.sub_voxel) * s.resolution_m, Headings()[heading].yaw_rad);
  };
  EXPECT_EQ(ViewVoxel(s, pose({3, -2, 9}, 0).position_W), Eigen::Vector3i(3, -2, 9));
  std::vector<VoxelState> scratch;
  UnobservedVoxels unobserved;
  Pose off = pose({0, 0, 10}, 0);
  off.position_W.x() += 0.02;
  EXPECT_EQ(unobserved.Learn(*tables_, map, off, lo, hi, scratch), -1);
  off = pose({0, 0, 10}, 0);
  off.yaw_rad += 0.01;
  EXPECT_EQ(unobserved.Learn(*tables_, map, off, lo, hi, scratch), -1);
  const int before = InformationGain(tables_->table(0), map, {0, 0, 10}, lo, hi, scratch);
  EXPECT_EQ(unobserved.Learn(*tables_, map, pose({0, 0, 10}, 0), lo, hi, scratch), before);
  EXPECT_EQ(unobserved.Learn(*tables_, map, pose({0, 0, 10}, 0), lo, hi, scratch), 0);  // nothing left to learn
  EXPECT_EQ(InformationGain(tables_->table(0), map, {0, 0, 10}, lo, hi, scratch, &unobserved.at(0)), 0);
  // Farther back at the same heading: only what the first view's frustum left out still counts.
  std::vector<Eigen::Vector3i> back;
  const int back_all = InformationGain(tables_->table(0), map, {-2, 0, 10}, lo, hi, scratch);
  const int back_left = InformationGain(tables_->table(0), map, {-2, 0, 10}, lo, hi, scratch, &unobserved.at(0), &back);
  EXPECT_LT(back_left, back_all / 5);
  for (const Eigen::Vector3i& v : back) EXPECT_FALSE(unobserved.at(0).Contains(v));
  EXPECT_EQ(unobserved.at(1).size(), 0u);
  EXPECT_GT(InformationGain(tables_->table(1), map, {0, 0, 10}, lo, hi, scratch, &unobserved.at(1)), 0);
}

TEST(ViewTables, FacesPassTheIncidenceAndAreaRulesInOrderOfDistance) {
  const ViewTables tables = ViewTables::Build(SmallCamera());
  const ViewTable& t = tables.table(0);
  ASSERT_FALSE(t.faces.empty());
  EXPECT_EQ(t.by_distance.size(), static_cast<std::size_t>(t.frustum_voxels));
  EXPECT_EQ(tables.max_frustum_voxels(), std::max(tables.table(0).frustum_voxels, tables.table(1).frustum_voxels));
  for (const FaceProjection& f : t.faces) {
    double area = 0.0;
    for (int k = 0; k < 4; ++k)
      area += t.faces.empty() ? 0 : (f.uv[2 * k] * f.uv[(2 * k + 3) % 8] - f.uv[(2 * k + 2) % 8] * f.uv[2 * k + 1]);
    EXPECT_GE(0.5 * std::abs(area) / 64.0, 25.0 - 1.0);  // 1/8-pixel rounding
    EXPECT_TRUE(t.counted[f.node]);
  }
}

TEST(ViewTables, TheCacheIsReusedOnlyWhenItMatches) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mavex_view_tables_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::vector<std::string> log;  // "info: ..." or "warning: ..."
  const auto sink = [&](LogLevel level, const std::string& line) {
    log.push_back((level == LogLevel::kInfo ? "info: " : level == LogLevel::kWarning ? "warning: " : "other: ") + line);
  };
  ViewSetup setup = SmallCamera();
  const ViewTables built = ViewTables::LoadOrBuild(setup, dir, sink);
  ASSERT_EQ(log.size(), 1u);
  EXPECT_THAT(log[0], ::testing::StartsWith("info: lattice view tables: built in"));
  const std::filesystem::path file = ViewTables::CacheFile(setup, dir);
  ASSERT_TRUE(std::filesystem::exists(file));
  const ViewTables loaded = ViewTables::LoadOrBuild(setup, dir, sink);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_THAT(log[1], ::testing::StartsWith("info: lattice view tables: loaded"));
  EXPECT_GT(loaded.load_ms, 0.0);
  for (int h = 0; h < 16; ++h) {
    EXPECT_EQ(loaded.table(h).offset, built.table(h).offset);
    EXPECT_EQ(loaded.table(h).end, built.table(h).end);
    EXPECT_EQ(loaded.table(h).faces.size(), built.table(h).faces.size());
  }
  // Another parameter: another file.
  ViewSetup other = setup;
  other.max_incidence_rad = 1.2;
  EXPECT_NE(ViewTables::CacheFile(other, dir), file);
  // A file of other parameters under this name, a truncated and a corrupt one: rebuilt, logged.
  std::filesystem::copy_file(file, ViewTables::CacheFile(other, dir));
  (void)ViewTables::LoadOrBuild(other, dir, sink);
  ASSERT_EQ(log.size(), 4u);
  EXPECT_THAT(log[2], ::testing::StartsWith("warning: "));
  EXPECT_THAT(log[2], ::testing::HasSubstr("was built from other parameters; rebuilding"));
  EXPECT_THAT(log[3], ::testing::StartsWith("info: lattice view tables: built in"));
  std::filesystem::resize_file(file, std::filesystem::file_size(file) / 2);
  (void)ViewTables::LoadOrBuild(setup, dir, sink);
  ASSERT_EQ(log.size(), 6u);
  EXPECT_THAT(log[4], ::testing::StartsWith("warning: "));
  EXPECT_THAT(log[4], ::testing::HasSubstr("truncated or corrupt"));
  {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(200);
    f.put('\x7f');
  }
  std::string why;
  EXPECT_FALSE(ViewTables::Load(file, setup, &why));
  EXPECT_THAT(why, ::testing::HasSubstr("corrupt"));
  std::filesystem::remove_all(dir);
  EXPECT_FALSE(ViewTables::Load(file, setup, &why));
  EXPECT_EQ(why, "cannot be read");
}

}  // namespace
}  // namespace mavex::lattice
