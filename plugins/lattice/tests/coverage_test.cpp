#include "coverage.h"

#include <gtest/gtest.h>

#include <memory>

#include "grid_map.h"
#include "state_lattice.h"

namespace mavex::lattice {
namespace {

using testing::Box;

// 160 x 120 px, 90 deg, 2 m, faces of 4 px and more (a 0.1 m face 2 m away covers 16 px).
ViewSetup CoverageCamera() {
  ViewSetup s;
  s.resolution_m = 0.1;
  s.sub_voxel = Eigen::Vector3d(0.5, 0.5, 0.5);
  s.intrinsics = CameraIntrinsics::FromHorizontalFov(160, 120, M_PI / 2.0);
  Eigen::Matrix3d R_BS;
  R_BS << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  s.X_BS.linear() = R_BS;
  s.max_range_m = 2.0;
  s.max_incidence_rad = 60.0 * M_PI / 180.0;
  s.min_face_pixels = 4.0;
  return s;
}

struct View {
  Eigen::Vector3i voxel;
  int heading;
};

class CoverageOnHandBuiltMaps : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { tables_ = new ViewTables(ViewTables::Build(CoverageCamera())); }
  static void TearDownTestSuite() { delete tables_; }
  static Eigen::Isometry3d CameraPose(const View& v) {
    const ViewSetup& s = tables_->setup();
    return Pose((v.voxel.cast<double>() + s.sub_voxel) * s.resolution_m, Headings()[v.heading].yaw_rad).ToIsometry() *
           s.X_BS;
  }
  int Fast(const Map& map, const View& v, const FaceSet* claimed = nullptr, std::vector<VoxelFace>* counted = nullptr) {
    const CameraIntrinsics& k = tables_->setup().intrinsics;
    return Coverage(tables_->table(v.heading), map, v.voxel, k.width_px, k.height_px, claimed, scratch_, counted);
  }
  int Slow(const Map& map, const View& v, const FaceSet* claimed = nullptr) {
    const ViewSetup& s = tables_->setup();
    return BruteForceCoverage(map, CameraPose(v), s.intrinsics, s.min_range_m, s.max_range_m, s.max_incidence_rad,
                              s.min_face_pixels, claimed);
  }
  // The tables against the definition, over views of several headings.
  void ExpectAgreement(const Map& map, double tolerance) {
    for (const View& v : {View{{0, 0, 10}, 0}, View{{0, 0, 10}, 1}, View{{0, 0, 10}, 2}, View{{2, -3, 10}, 15},
                          View{{-1, 2, 11}, 14}}) {
      const int fast = Fast(map, v), slow = Slow(map, v);
      EXPECT_NEAR(fast, slow, tolerance * slow + 1.0) << "heading " << v.heading;
    }
  }
  static ViewTables* tables_;
  CoverageScratch scratch_;
};
ViewTables* CoverageOnHandBuiltMaps::tables_ = nullptr;

// Free space with a wall 1.5 m ahead (x 1.5-1.8) across the view.
std::unique_ptr<testing::GridMap> WallAhead() {
  auto map = std::make_unique<testing::GridMap>(Box(-3, -3, -1, 3, 3, 3), 0.1);
  map->Fill(Box(-3, -3, -1, 3, 3, 3), VoxelState::kFree);
  map->Fill(Box(1.5, -3, -1, 1.8, 3, 3), VoxelState::kOccupied);
  return map;
}

TEST_F(CoverageOnHandBuiltMaps, AWallSeenHeadOnCountsItsFacingFacesAsTheDefinition) {
  const auto owned = WallAhead();
  const testing::GridMap& map = *owned;
  const View ahead{{0, 0, 10}, 0};
  const int fast = Fast(map, ahead), slow = Slow(map, ahead);
  // The image spans +-1.5 m across and about +-1.1 m up and down at 1.5 m: some 30 x 22 faces,
  // less those seen beyond 60 deg (beyond 2.6 m aside: none) and those past the range.
  EXPECT_GT(fast, 400);
  EXPECT_EQ(fast, slow);
  ExpectAgreement(map, 0.03);
}

TEST_F(CoverageOnHandBuiltMaps, ANearBoxHidesTheWallBehindIt) {
  const auto owned = WallAhead();
  testing::GridMap& map = *owned;
  const View ahead{{0, 0, 10}, 0};
  const int open = Fast(map, ahead);
  map.Fill(Box(0.5, -0.3, 0.7, 0.8, 0.3, 1.3), VoxelState::kOccupied);  // a box 0.5 m ahead
  const int hidden = Fast(map, ahead);
  EXPECT_LT(hidden, open);
  // Around the box's outline the tables hide a wall voxel whose centre the box hides, where the
  // definition still counts its face for the pixels it shows: within 8 %.
  EXPECT_NEAR(hidden, Slow(map, ahead), 0.08 * hidden + 1.0);
  ExpectAgreement(map, 0.08);
}

TEST_F(CoverageOnHandBuiltMaps, FacesObservedBeforeOrClaimedByEarlierViewsCountNoMore) {
  const auto owned = WallAhead();
  testing::GridMap& map = *owned;
  const View ahead{{0, 0, 10}, 0};
  std::vector<VoxelFace> counted;
  const int all = Fast(map, ahead, nullptr, &counted);
  ASSERT_EQ(static_cast<int>(counted.size()), all);
  for (const VoxelFace& f : counted) EXPECT_EQ(f.face, 0);  // the wall's -x faces
  // Mark a tenth of them observed in the map.
  int marked = 0;
  for (std::size_t i = 0; i < counted.size(); i += 10, ++marked) {
    map.MarkFaceObserved(((counted[i].voxel.cast<double>().array() + 0.5) * 0.1).matrix(), counted[i].face);
  }
  EXPECT_EQ(Fast(map, ahead), all - marked);
  EXPECT_EQ(Slow(map, ahead), all - marked);
  // The faces an earlier view claimed: C(s | {s}) = 0; from beside it, fewer than alone.
  FaceSet claimed;
  std::vector<VoxelFace> first;
  Fast(map, ahead, nullptr, &first);
  for (const VoxelFace& f : first) claimed.Insert(f);
  EXPECT_EQ(Fast(map, ahead, &claimed), 0);
  EXPECT_EQ(Slow(map, ahead, &claimed), 0);
  const View beside{{0, 5, 10}, 0};
  const int alone = Fast(map, beside), given = Fast(map, beside, &claimed);
  EXPECT_GT(given, 0);
  EXPECT_LT(given, alone);
  EXPECT_EQ(given, Slow(map, beside, &claimed));
}

TEST_F(CoverageOnHandBuiltMaps, ARoomSeenFromInsideAgreesWithTheDefinition) {
  testing::GridMap map(Box(-3, -3, -1, 3, 3, 3), 0.1);
  map.Fill(Box(-3, -3, -1, 3, 3, 3), VoxelState::kOccupied);
  map.Fill(Box(-1.2, -1.3, 0.1, 1.4, 1.1, 2.2), VoxelState::kFree);  // the room's inside
  ExpectAgreement(map, 0.05);
  EXPECT_GT(Fast(map, View{{0, 0, 10}, 1}), 100);
}

}  // namespace
}  // namespace mavex::lattice
