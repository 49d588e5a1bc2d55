#include "mavex/sim/ground_truth.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "grid_map.h"
#include "mavex/core/errors.h"
#include "mavex/sim/mesh_world.h"

namespace mavex::sim {
namespace {

void AddBox(TriangleMesh& mesh, const Eigen::Vector3d& min, const Eigen::Vector3d& max) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = 0.5 * (min + max);
  mesh.Append(BoxMesh(max - min), X, Eigen::Vector3d::Ones());
}

// A closed room: six 0.2 m slabs around the cavity [0.45, 2.55]^3, in bounds [0, 3]^3. The slab
// surfaces lie mid-voxel at 0.1 m, so no face sits on a voxel boundary.
TriangleMesh Room() {
  TriangleMesh mesh;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double at : {0.25, 2.55}) {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(0.25), hi = Eigen::Vector3d::Constant(2.75);
      lo[axis] = at;
      hi[axis] = at + 0.2;
      AddBox(mesh, lo, hi);
    }
  }
  return mesh;
}

MeshWorld WorldOf(const TriangleMesh& mesh) { return MeshWorld("test", mesh, Aabb{{0, 0, 0}, {3, 3, 3}}); }

GroundTruthOptions RoomOptions() {
  return GroundTruthOptions{0.1, Aabb{{0, 0, 0}, {3, 3, 3}}, Eigen::Vector3d(1.5, 1.5, 1.5)};
}

TEST(TriangleBoxOverlap, SeparatesAndTouches) {
  const Eigen::Vector3d c(0, 0, 0), h(0.5, 0.5, 0.5);
  EXPECT_TRUE(TriangleBoxOverlap(c, h, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0}));            // cuts through
  EXPECT_FALSE(TriangleBoxOverlap(c, h, {-1, -1, 0.6}, {1, -1, 0.6}, {0, 1, 0.6}));     // above
  EXPECT_TRUE(TriangleBoxOverlap(c, h, {-1, -1, 0.5}, {1, -1, 0.5}, {0, 1, 0.5}));      // on the top face
  EXPECT_FALSE(TriangleBoxOverlap(c, h, {0.6, 0.9, 0}, {0.9, 0.6, 0}, {0.9, 0.9, 0}));  // past the corner
  // In the plane z = 0, which cuts the box, with overlapping AABBs: only an edge axis separates.
  EXPECT_FALSE(TriangleBoxOverlap(c, h, {0.8, 0.3, 0}, {0.3, 0.8, 0}, {1, 1, 0}));  // edge beyond x + y = 1
  EXPECT_TRUE(TriangleBoxOverlap(c, h, {0.6, 0.3, 0}, {0.3, 0.6, 0}, {1, 1, 0}));   // edge cuts the corner
}

TEST(GroundTruth, CountsARoomByHand) {
  const MeshWorld world = WorldOf(Room());
  const GroundTruth truth(world, RoomOptions());
  EXPECT_EQ(truth.dims(), Eigen::Vector3i(30, 30, 30));
  // Free cavity voxels 5..24 on each axis: 20^3. The occupied layer facing it: 6 x 20^2.
  EXPECT_EQ(truth.explorable_voxels(), 8000 + 2400);
  EXPECT_NEAR(truth.explorable_volume_m3(), 10.4, 1e-9);
  EXPECT_EQ(truth.faces().size(), 2400u);
  // Every face faces into the cavity.
  for (const SurfaceFace& f : truth.faces()) {
    const Eigen::Vector3d inward = Eigen::Vector3d::Constant(1.5) - f.centre_W.cast<double>();
    EXPECT_GT(inward.dot(f.Normal()), 0.0);
  }
  // Inside the slabs (not met by a triangle) is free but not explorable; so is outside the room.
  EXPECT_FALSE(truth.IsOccupied(truth.IndexOf({0.35, 1.5, 1.5})));
  EXPECT_FALSE(truth.IsExplorable(truth.IndexOf({0.35, 1.5, 1.5})));
  EXPECT_FALSE(truth.IsExplorable(truth.IndexOf({0.05, 0.05, 0.05})));
  EXPECT_TRUE(truth.IsExplorable(truth.IndexOf({0.45, 1.5, 1.5})));  // the wall's inner layer
}

TEST(GroundTruth, ExcludesTheInsideOfAClosedBox) {
  TriangleMesh mesh = Room();
  AddBox(mesh, {1.05, 1.05, 1.05}, {1.95, 1.95, 1.95});  // a closed crate in the room
  GroundTruthOptions options = RoomOptions();
  options.start_W = Eigen::Vector3d(0.7, 0.7, 0.7);
  const MeshWorld world = WorldOf(mesh);
  const GroundTruth truth(world, options);
  EXPECT_FALSE(truth.IsExplorable(truth.IndexOf({1.5, 1.5, 1.5})));
  // The crate's surface voxels 10..19 on each axis: its hollow inside 11..18 is left out, and the
  // free voxels it takes from the cavity are its 10^3 shell; its 6 x 10^2 outer faces are surface.
  EXPECT_EQ(truth.explorable_voxels(), 8000 + 2400 - 8 * 8 * 8);
  EXPECT_EQ(truth.faces().size(), 2400u + 600u);
}

TEST(GroundTruth, RejectsAStartOutsideOrInsideGeometry) {
  GroundTruthOptions options = RoomOptions();
  options.start_W = Eigen::Vector3d(5, 5, 5);
  const MeshWorld room = WorldOf(Room());
  EXPECT_THAT([&] { GroundTruth(room, options); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr("outside the exploration bounds")));
  options.start_W = Eigen::Vector3d(0.45, 1.5, 1.5);
  EXPECT_THAT([&] { GroundTruth(room, options); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr("meets the world's geometry")));
  TriangleMesh with_crate = Room();
  AddBox(with_crate, {1.05, 1.05, 1.05}, {1.95, 1.95, 1.95});
  const MeshWorld crate = WorldOf(with_crate);
  // (1.5, 1.5, 1.5) is inside the crate: its inside would have been the explorable set.
  EXPECT_THAT([&] { GroundTruth(crate, RoomOptions()); },
              ::testing::ThrowsMessage<ConfigError>(::testing::HasSubstr("is inside a solid")));
  options = RoomOptions();
  options.bounds_W.max_W = options.bounds_W.min_W;
  EXPECT_THROW(GroundTruth(room, options), ConfigError);
}

// A room with a floor and walls to z = 2.32 but no ceiling, in bounds up to z = 3: the flood fill
// leaks over the walls and around them; the enclosed set stops at the walls' top (issue 20).
TEST(GroundTruth, TheEnclosedSetOfAnOpenTopStopsAtTheWalls) {
  TriangleMesh mesh;
  AddBox(mesh, {0.25, 0.25, 0.25}, {2.75, 2.75, 0.45});  // floor
  for (const double at : {0.25, 2.55}) {
    AddBox(mesh, {at, 0.25, 0.25}, {at + 0.2, 2.75, 2.32});
    AddBox(mesh, {0.25, at, 0.25}, {2.75, at + 0.2, 2.32});
  }
  const MeshWorld world = WorldOf(mesh);
  GroundTruthOptions options = RoomOptions();
  options.enclosed_only = true;
  const GroundTruth enclosed(world, options);
  // Free: 20 x 20 voxels on layers 5-22 (centres 0.55-2.25 m; at 2.35 m rays pass over the walls).
  // Occupied: the floor's top layer and the walls' inner layer beside them.
  EXPECT_EQ(enclosed.explorable_voxels(), 20 * 20 * 18 + 400 + 4 * 20 * 18);
  EXPECT_TRUE(enclosed.IsExplorable(enclosed.IndexOf({1.5, 1.5, 2.25})));
  EXPECT_FALSE(enclosed.IsExplorable(enclosed.IndexOf({1.5, 1.5, 2.35})));
  EXPECT_EQ(enclosed.open_voxels(), 20 * 20);        // the layer above the walls' top, where it stopped
  EXPECT_FALSE(IsEnclosed(world, {0.1, 1.5, 1.0}));  // beside the room: no floor under it

  options.enclosed_only = false;
  const GroundTruth leaking(world, options);
  EXPECT_GT(leaking.explorable_voxels(), 2 * enclosed.explorable_voxels());
  EXPECT_TRUE(leaking.IsExplorable(leaking.IndexOf({0.1, 0.1, 0.1})));
  const Openness open = MeasureOpenness(leaking, world);
  EXPECT_GT(open.not_enclosed, open.sampled / 2);
  EXPECT_GT(open.open_above, open.sampled / 2);  // all but those under the floor
  const Openness closed = MeasureOpenness(enclosed, world);
  EXPECT_EQ(closed.not_enclosed, 0);
  EXPECT_EQ(closed.open_above, closed.sampled);
  EXPECT_NEAR(closed.floor_m2, 4.0, 1e-9);
  EXPECT_EQ(closed.ceiling_m2, 0.0);
  EXPECT_NEAR(closed.explorable_box_W.max_W.z(), 2.3, 1e-9);

  options.start_W = Eigen::Vector3d(1.5, 1.5, 2.8);  // above the walls
  options.enclosed_only = true;
  EXPECT_THROW(GroundTruth(world, options), ConfigError);
}

TEST(GroundTruth, CountsExploredVoxelsOfAMap) {
  const MeshWorld world = WorldOf(Room());
  const GroundTruth truth(world, RoomOptions());
  testing::GridMap map(Aabb{{0, 0, 0}, {3, 3, 3}}, 0.1);
  EXPECT_EQ(truth.CountExplored(map), 0);
  map.Fill(Aabb{{0, 0, 0}, {1.5, 3, 3}}, VoxelState::kFree);  // centres x < 1.5: voxels 0..14
  // Explorable with x index <= 14: the wall layer x = 4 (20 x 20), the cavity x = 5..14
  // (10 x 400), and the side walls' layers y, z = 4 or 25 along x = 5..14 (4 x 10 x 20).
  EXPECT_EQ(truth.CountExplored(map), 400 + 4000 + 800);
}

TEST(ExploredCounter, CountsWhatAFrameCanChangeAsARecountDoes) {
  const MeshWorld world = WorldOf(Room());
  const GroundTruth truth(world, RoomOptions());
  testing::GridMap map(Aabb{{0, 0, 0}, {3, 3, 3}}, 0.1);
  ExploredCounter counter(truth, 0.3);
  DepthFrame frame;  // at the cavity's centre looking along +x, 90 deg, to 5 m
  frame.intrinsics = CameraIntrinsics::FromHorizontalFov(64, 48, M_PI / 2.0);
  frame.max_range_m = 5.0;
  Eigen::Matrix3d R_BS;
  R_BS << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  frame.X_WS.linear() = R_BS;
  frame.X_WS.translation() = Eigen::Vector3d(1.5, 1.5, 1.5);
  EXPECT_EQ(counter.Update(map, frame), 0);
  map.Fill(Aabb{{1.5, 1.0, 1.0}, {3.0, 2.0, 2.0}}, VoxelState::kFree);  // in view
  EXPECT_EQ(counter.Update(map, frame), truth.CountExplored(map));
  EXPECT_GT(counter.explored(), 0);
  // A change behind the camera is not this frame's doing: the counter does not look there.
  const std::int64_t before = counter.explored();
  map.Fill(Aabb{{0.3, 1.2, 1.2}, {0.7, 1.8, 1.8}}, VoxelState::kFree);
  EXPECT_EQ(counter.Update(map, frame), before);
  EXPECT_GT(counter.Recount(map), before);
  // Seen from the other side, it is counted, and the two agree again.
  frame.X_WS.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_BS;
  EXPECT_EQ(counter.Update(map, frame), counter.Recount(map));
}

// Faces seen by a camera at the cavity's centre looking along +x at the wall x = 2.55.
class FaceObservation : public ::testing::Test {
 protected:
  FaceObservation() : mesh_(Room()), world_("room", mesh_, Aabb{{0, 0, 0}, {3, 3, 3}}), truth_(world_, RoomOptions()) {}

  static Eigen::Isometry3d LookingAlongX(const Eigen::Vector3d& at, double yaw) {
    Eigen::Matrix3d R_BS;  // optical frame: z forward (body x), x right (-body y), y down (-body z)
    R_BS << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_BS;
    X.translation() = at;
    return X;
  }
  static CameraModel Camera() { return CameraModel{CameraIntrinsics::FromHorizontalFov(640, 480, M_PI / 2), 0.1, 5.0}; }
  const SurfaceFace& FaceAt(const Eigen::Vector3d& centre) const {
    for (const SurfaceFace& f : truth_.faces()) {
      if ((f.centre_W.cast<double>() - centre).norm() < 1e-6) return f;
    }
    throw std::runtime_error("no face there");
  }

  TriangleMesh mesh_;
  MeshWorld world_;
  GroundTruth truth_;
};

TEST_F(FaceObservation, SeesTheWallInFrontHeadOn) {
  FaceObserver observer(truth_, world_, Camera(), FaceObservationOptions{60.0, 25.0});
  const Eigen::Isometry3d X_WS = LookingAlongX({1.5, 1.5, 1.5}, 0.0);
  EXPECT_EQ(observer.Check(FaceAt({2.5, 1.55, 1.55}), X_WS), FaceObserver::Test::kVisible);
  const std::int64_t seen = observer.Observe(X_WS);
  // The wall is 1 m away; the image spans +-1 m across (y 0.5..2.5: 20 columns) and +-0.75 m up
  // and down (face centres z 0.85..2.15: 14 rows).
  std::int64_t on_wall = 0;
  for (std::size_t f = 0; f < truth_.faces().size(); ++f) {
    on_wall += observer.IsObserved(f) && std::abs(truth_.faces()[f].centre_W.x() - 2.5f) < 1e-5f;
  }
  EXPECT_EQ(on_wall, 20 * 14);
  EXPECT_GE(seen, on_wall);
  EXPECT_EQ(observer.Observe(X_WS), 0);  // nothing new from the same pose
  EXPECT_EQ(observer.observed(), seen);
}

TEST_F(FaceObservation, RejectsAFaceSeenAtSeventyDegreesWithSixtyAllowed) {
  // A face of the wall x = 2.5, seen from 0.5 m in front of the wall and 0.5 tan(70) m aside.
  const Eigen::Vector3d face_centre(2.5, 0.55, 1.55);
  const Eigen::Vector3d eye(2.0, 0.55 + 0.5 * std::tan(70.0 * M_PI / 180.0), 1.55);
  ASSERT_LT(eye.y(), 2.5);
  const double yaw = std::atan2(face_centre.y() - eye.y(), face_centre.x() - eye.x());
  const Eigen::Isometry3d X_WS = LookingAlongX(eye, yaw);
  const FaceObserver strict(truth_, world_, Camera(), FaceObservationOptions{60.0, 0.0});
  const FaceObserver lenient(truth_, world_, Camera(), FaceObservationOptions{75.0, 0.0});
  EXPECT_EQ(strict.Check(FaceAt(face_centre), X_WS), FaceObserver::Test::kGrazing);
  EXPECT_EQ(lenient.Check(FaceAt(face_centre), X_WS), FaceObserver::Test::kVisible);
}

TEST_F(FaceObservation, RejectsFacesTooSmallOrOutOfRange) {
  FaceObserver observer(truth_, world_, CameraModel{CameraIntrinsics::FromHorizontalFov(64, 48, M_PI / 2), 0.1, 5.0},
                        FaceObservationOptions{60.0, 25.0});
  // 64 px across 90 deg: a 0.1 m face 1 m away covers about 3.2 x 3.2 px.
  EXPECT_EQ(observer.Check(FaceAt({2.5, 1.55, 1.55}), LookingAlongX({1.5, 1.5, 1.5}, 0.0)),
            FaceObserver::Test::kTooSmall);
  const FaceObserver short_range(truth_, world_, CameraModel{Camera().intrinsics, 0.1, 0.5}, FaceObservationOptions{});
  EXPECT_EQ(short_range.Check(FaceAt({2.5, 1.55, 1.55}), LookingAlongX({1.5, 1.5, 1.5}, 0.0)),
            FaceObserver::Test::kOutOfRange);
  EXPECT_EQ(short_range.Check(FaceAt({2.5, 1.55, 1.55}), LookingAlongX({1.5, 1.5, 1.5}, M_PI)),
            FaceObserver::Test::kBehind);
}

TEST(FaceObserverOcclusion, DoesNotCountAFaceBehindAnObstacle) {
  TriangleMesh mesh = Room();
  AddBox(mesh, {1.95, 1.35, 1.35}, {2.05, 1.75, 1.75});  // a small block between camera and wall
  const MeshWorld world("room", mesh, Aabb{{0, 0, 0}, {3, 3, 3}});
  GroundTruthOptions options = RoomOptions();
  options.start_W = Eigen::Vector3d(1.0, 1.0, 1.0);
  const GroundTruth truth(world, options);
  FaceObserver observer(truth, world, CameraModel{CameraIntrinsics::FromHorizontalFov(640, 480, M_PI / 2), 0.1, 5.0},
                        FaceObservationOptions{60.0, 25.0});
  Eigen::Matrix3d R_BS;
  R_BS << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  X_WS.linear() = R_BS;
  X_WS.translation() = Eigen::Vector3d(1.2, 1.55, 1.55);
  observer.Observe(X_WS);
  // The block (0.75 m ahead, 0.4 m wide) shades y, z in 1.55 +- 0.35 on the wall 1.3 m ahead.
  int core = 0, hidden = 0, clear = 0, seen = 0;
  for (std::size_t f = 0; f < truth.faces().size(); ++f) {
    const Eigen::Vector3d c = truth.faces()[f].centre_W.cast<double>();
    if (std::abs(c.x() - 2.5) > 1e-5) continue;  // the far wall only
    const double off = std::max(std::abs(c.y() - 1.55), std::abs(c.z() - 1.55));
    if (off < 0.3) {
      ++core;
      hidden += !observer.IsObserved(f);
    } else if (off > 0.45 && off < 0.9) {
      ++clear;
      seen += observer.IsObserved(f);
    }
  }
  EXPECT_EQ(core, 25);
  EXPECT_EQ(hidden, core);
  EXPECT_GT(clear, 100);
  EXPECT_EQ(seen, clear);
}

// The room with a shelf, a plate at z 1.05-1.15 over x < 1.55 (voxels z 1.0-1.2): its underside
// can be seen only from below it, its top only from above.
TEST(ObservableFaces, AreThoseAPoseInTheBandObservesAndNoneOther) {
  TriangleMesh mesh = Room();
  AddBox(mesh, {0.45, 0.45, 1.05}, {1.55, 2.55, 1.15});
  const MeshWorld world("room", mesh, Aabb{{0, 0, 0}, {3, 3, 3}});
  GroundTruthOptions options = RoomOptions();
  options.start_W = Eigen::Vector3d(2.0, 1.5, 1.5);
  const GroundTruth truth(world, options);
  Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();
  X_BS.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical frame: z along body x
  const CameraModel camera{CameraIntrinsics::FromHorizontalFov(640, 480, M_PI / 2), 0.1, 5.0};
  const FaceObservationOptions rules{60.0, 25.0};
  const auto observable = [&](double min_z, double max_z) {
    ObservableOptions poses;
    poses.min_z_m = min_z;
    poses.max_z_m = max_z;
    poses.planning_radius_m = 0.2;  // between the floor (voxels up to z 0.5) and the plate: z 0.7
    poses.stride_m = 0.3;
    poses.X_BS = X_BS;
    return FindObservableFaces(truth, world, camera, rules, poses);
  };
  const auto count = [&](const ObservableFaces& o, double z, int sign) {
    int n = 0, all = 0;
    for (std::size_t f = 0; f < truth.faces().size(); ++f) {
      const SurfaceFace& face = truth.faces()[f];
      if (face.axis != 2 || face.sign != sign || std::abs(face.centre_W.z() - z) > 1e-4 || face.centre_W.x() > 1.6f)
        continue;
      ++all;
      n += o.observable[f];
    }
    EXPECT_EQ(all, 11 * 20);  // the plate's faces: centres x 0.55..1.55, y 0.55..2.45
    return n;
  };
  const ObservableFaces high = observable(1.4, 1.6), low = observable(0.7, 0.7);
  EXPECT_GT(high.positions, 20);
  EXPECT_EQ(count(high, 1.0, -1), 0);  // the underside, from above the plate: never
  EXPECT_GT(count(high, 1.2, 1), 0);
  EXPECT_GT(count(low, 1.0, -1), 0);
  EXPECT_EQ(count(low, 1.2, 1), 0);
  std::int64_t flagged = 0;
  for (const std::uint8_t o : high.observable) flagged += o;
  EXPECT_EQ(flagged, high.count);

  // A run's observer counts what it observes of them, and walls apart from floors and ceilings.
  FaceObserver observer(truth, world, camera, rules);
  observer.SetObservable(high.observable);
  EXPECT_EQ(observer.all().observable, high.count);
  EXPECT_EQ(observer.walls().observable + observer.floors_ceilings().observable, high.count);
  EXPECT_EQ(observer.walls().total + observer.floors_ceilings().total, observer.total());
  observer.Observe(Pose(Eigen::Vector3d(2.0, 1.5, 1.5), 0.0).ToIsometry() * X_BS);
  EXPECT_GT(observer.walls().observed_observable, 0);
  EXPECT_LE(observer.all().observed_observable, observer.observed());
  EXPECT_NEAR(observer.coverage_observable_fraction(),
              static_cast<double>(observer.all().observed_observable) / high.count, 1e-12);
}

}  // namespace
}  // namespace mavex::sim
