#include "mavex/conformance/map_conformance.h"

#include <gmock/gmock.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <random>
#include <set>

#include "mavex/core/errors.h"

namespace mavex::conformance {

// A program that links every suite and instantiates only its own role's is no failure.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(MapConformance);
namespace {

// A pinhole camera at `eye` with yaw `yaw` (optical axis horizontal), 64 x 48, 90 deg.
DepthFrame Frame(const Eigen::Vector3d& eye, double yaw, float depth) {
  DepthFrame frame;
  frame.intrinsics = CameraIntrinsics::FromHorizontalFov(64, 48, M_PI / 2.0);
  frame.min_range_m = 0.1;
  frame.max_range_m = 5.0;
  Eigen::Matrix3d R_BS;
  R_BS << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  frame.X_WS.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_BS;
  frame.X_WS.translation() = eye;
  frame.depth_m.assign(64 * 48, depth);
  return frame;
}

// Centres of the voxels of a box region, at the map's resolution.
std::vector<Eigen::Vector3d> VoxelCentres(const Map& map, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const double r = map.specs().resolution_m;
  std::vector<Eigen::Vector3d> centres;
  const Eigen::Vector3i a = (lo / r).array().floor().cast<int>(), b = (hi / r).array().floor().cast<int>();
  for (int z = a.z(); z <= b.z(); ++z)
    for (int y = a.y(); y <= b.y(); ++y)
      for (int x = a.x(); x <= b.x(); ++x) centres.emplace_back((x + 0.5) * r, (y + 0.5) * r, (z + 0.5) * r);
  return centres;
}

int Rank(RegionState s) { return s == VoxelState::kOccupied ? 2 : s == VoxelState::kUnknown ? 1 : 0; }

// The worst state over the voxels whose centres lie in the sphere or that hold its centre, one
// State() per voxel (written out here rather than calling SphereCoversVoxel: it is the contract).
RegionState BruteSphere(const Map& map, const Eigen::Vector3d& c, double radius) {
  const double r = map.specs().resolution_m;
  RegionState worst = VoxelState::kFree;
  for (const Eigen::Vector3d& v : VoxelCentres(map, c.array() - radius, c.array() + radius)) {
    const bool holds_centre = (c - v).cwiseAbs().maxCoeff() <= 0.5 * r;
    if ((c - v).norm() > radius && !holds_centre) continue;
    const RegionState s = map.State(v);
    if (Rank(s) > Rank(worst)) worst = s;
  }
  return worst;
}

void IntegrateRandomFrames(Map& map, int frames, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-0.5, 0.5), yaw(-0.6, 0.6);
  std::uniform_real_distribution<float> depth(1.0f, 2.5f), noise(0.0f, 1.0f);
  for (int f = 0; f < frames; ++f) {
    DepthFrame frame = Frame({pos(rng), pos(rng), 0.3 * pos(rng)}, yaw(rng), 0.0f);
    const float base = depth(rng);
    for (float& d : frame.depth_m) d = noise(rng) < 0.05f ? NAN : base + 0.4f * noise(rng);
    map.Integrate(frame);
  }
}

}  // namespace

void MapConformance::SetUp() { registry_.LoadFolders(Registry::SearchPath()); }

Handle<Map> MapConformance::Make(double resolution_m, const std::string& extra) {
  static ConfigSource source{"conformance:map", {}};
  YAML::Node node = YAML::Load(GetParam().params);
  node["resolution_m"] = resolution_m;
  for (const auto& item : YAML::Load(extra)) node[item.first.as<std::string>()] = item.second;
  Context context;
  context.block = "map";
  return registry_.Create<Map>(GetParam().type, ConfigBlock{node, "map", &source, {"type"}}, context);
}

TEST_P(MapConformance, AWallAheadGivesFreeOccupiedAndUnknown) {
  const Handle<Map> map = Make();
  map->Integrate(Frame({0.05, 0.05, 0.05}, 0.0, 2.0f));
  EXPECT_EQ(map->State({1.0, 0.05, 0.05}), VoxelState::kFree);
  EXPECT_EQ(map->State({2.05, 0.05, 0.05}), VoxelState::kOccupied);
  EXPECT_EQ(map->State({3.0, 0.05, 0.05}), VoxelState::kUnknown);
  EXPECT_EQ(map->State({-1.0, 0.05, 0.05}), VoxelState::kUnknown);
  EXPECT_LT(map->OccupancyProbability({1.0, 0.05, 0.05}), 0.5);
  EXPECT_GT(map->OccupancyProbability({2.05, 0.05, 0.05}), 0.5);
  EXPECT_DOUBLE_EQ(map->OccupancyProbability({3.0, 0.05, 0.05}), 0.5);
  EXPECT_NEAR(map->EntropyBits({3.0, 0.05, 0.05}), 1.0, 1e-12);
  EXPECT_GT(map->KnownVolumeM3(), 0.5);
  EXPECT_GT(map->MemoryBytes(), 0u);
}

// A backend that records observed faces marks the faces of a wall ahead that face the camera,
// none of their backs, and answers ObservedFacesInBox as its count; one that does not says so.
TEST_P(MapConformance, ObservedFacesAreTheFacesOfAWallTowardsTheCamera) {
  const Handle<Map> probe = Make();
  std::vector<std::uint8_t> masks(40 * 60 * 60);
  if (!probe->specs().observed_faces) {
    EXPECT_THROW(probe->ObservedFacesInBox({0, -30, -30}, {40, 60, 60}, masks.data()), UsageError);
    EXPECT_EQ(probe->ObservedFaceCount(), 0);
    return;
  }
  const Handle<Map> map = Make(0.1, "{face_min_pixels: 1}");  // 64 x 48 px: a face 2 m away covers 2.7 px
  map->Integrate(Frame({0.05, 0.05, 0.05}, 0.0, 2.0f));       // the wall's voxels at x 2.0-2.1
  map->ObservedFacesInBox({0, -30, -30}, {40, 60, 60}, masks.data());
  std::int64_t bits = 0, towards = 0;
  for (int z = 0; z < 60; ++z) {
    for (int y = 0; y < 60; ++y) {
      for (int x = 0; x < 40; ++x) {
        const std::uint8_t m = masks[(static_cast<std::size_t>(z) * 60 + y) * 40 + x];
        bits += __builtin_popcount(m);
        if (m & FaceBit(0, -1)) {
          ++towards;
          EXPECT_EQ(x, 20);
          EXPECT_EQ(map->State({2.05, (y - 30 + 0.5) * 0.1, (z - 30 + 0.5) * 0.1}), VoxelState::kOccupied);
        }
        EXPECT_FALSE(m & FaceBit(0, 1));  // the wall's back
      }
    }
  }
  EXPECT_GT(towards, 200);  // about 40 x 30 voxels in view, less those seen beyond 60 deg
  EXPECT_EQ(bits, map->ObservedFaceCount());
  const std::int64_t once = map->ObservedFaceCount();
  map->Integrate(Frame({0.05, 0.05, 0.05}, 0.0, 2.0f));
  EXPECT_EQ(map->ObservedFaceCount(), once);  // a face counts once
}

// StatesInBox answers as State() at every voxel centre of the box, x fastest, in boxes that cut
// blocks anywhere (negative coordinates included).
TEST_P(MapConformance, StatesInBoxMatchesStateAtEveryVoxel) {
  const Handle<Map> map = Make();
  IntegrateRandomFrames(*map, 6, 7);
  const double r = map->specs().resolution_m;
  for (const auto& [first, size] : {std::pair{Eigen::Vector3i(-13, -9, -5), Eigen::Vector3i(37, 21, 11)},
                                    std::pair{Eigen::Vector3i(3, -1, 0), Eigen::Vector3i(1, 1, 1)},
                                    std::pair{Eigen::Vector3i(-40, -40, -40), Eigen::Vector3i(9, 8, 17)}}) {
    std::vector<VoxelState> states(static_cast<std::size_t>(size.prod()), VoxelState::kFree);
    map->StatesInBox(first, size, states.data());
    int known = 0;
    for (int z = 0; z < size.z(); ++z) {
      for (int y = 0; y < size.y(); ++y) {
        for (int x = 0; x < size.x(); ++x) {
          const Eigen::Vector3d c = ((first + Eigen::Vector3i(x, y, z)).cast<double>().array() + 0.5) * r;
          const VoxelState s = states[(static_cast<std::size_t>(z) * size.y() + y) * size.x() + x];
          ASSERT_EQ(s, map->State(c)) << c.transpose();
          known += s != VoxelState::kUnknown;
        }
      }
    }
    if (size.x() > 30) {
      EXPECT_GT(known, 100);
    }
  }
  EXPECT_THROW(map->StatesInBox({0, 0, 0}, {-1, 1, 1}, nullptr), UsageError);
}

TEST_P(MapConformance, ChangedBlocksHoldEveryVoxelWhoseStateChanged) {
  const Handle<Map> map = Make();
  const int n = map->specs().block_size_voxels;
  const Eigen::Vector3i first(-13, -25, -15), size(45, 50, 30);  // the frames' reach and the sphere below
  const auto states = [&] {
    std::vector<VoxelState> s(static_cast<std::size_t>(size.prod()));
    map->StatesInBox(first, size, s.data());
    return s;
  };
  std::vector<Eigen::Vector3i> blocks;
  EXPECT_TRUE(map->ChangedBlocksSince(map->revision(), blocks));
  EXPECT_TRUE(blocks.empty());
  EXPECT_FALSE(map->ChangedBlocksSince(map->revision() + 1, blocks));
  // Each update alone, and the three together (from the first revision).
  const std::uint64_t start = map->revision();
  const std::vector<VoxelState> initial = states();
  std::vector<VoxelState> before = initial;
  int told = 0;
  const auto expect_listed = [&](std::uint64_t since, const std::vector<VoxelState>& then) {
    if (!map->ChangedBlocksSince(since, blocks)) return;  // a map that cannot tell: allowed
    ++told;
    ASSERT_TRUE(std::is_sorted(blocks.begin(), blocks.end(), BlockIndexLess));
    const std::set<std::array<int, 3>> listed = [&] {
      std::set<std::array<int, 3>> l;
      for (const Eigen::Vector3i& b : blocks) l.insert({b.x(), b.y(), b.z()});
      return l;
    }();
    EXPECT_EQ(listed.size(), blocks.size());  // each once
    const std::vector<VoxelState> now = states();
    int changed = 0;
    for (std::size_t k = 0; k < now.size(); ++k) {
      if (now[k] == then[k]) continue;
      ++changed;
      const Eigen::Vector3i v =
          first + Eigen::Vector3i(static_cast<int>(k % size.x()), static_cast<int>(k / size.x() % size.y()),
                                  static_cast<int>(k / size.x() / size.y()));
      const Eigen::Vector3i b = (v.cast<double>() / n).array().floor().cast<int>();
      ASSERT_TRUE(listed.count({b.x(), b.y(), b.z()})) << "voxel " << v.transpose() << " changed, block not listed";
    }
    EXPECT_GT(changed, 0);
  };
  IntegrateRandomFrames(*map, 1, 11);
  expect_listed(map->revision() - 1, before);
  before = states();
  IntegrateRandomFrames(*map, 1, 12);
  expect_listed(map->revision() - 1, before);
  before = states();
  map->MarkFree(Eigen::Vector3d(0.0, 0.0, -1.0), 0.5);
  expect_listed(map->revision() - 1, before);
  expect_listed(start, initial);
  if (told > 0) {
    EXPECT_EQ(told, 4);  // a map that tells, tells for every update
  }
}

TEST_P(MapConformance, FrontierBlocksMatchAMapWideSearch) {
  const Handle<Map> map = Make();
  EXPECT_TRUE(map->FrontierBlocks().empty());
  IntegrateRandomFrames(*map, 6, 11);
  // Reference: every free voxel of the region with an unknown face neighbour.
  const double r = map->specs().resolution_m;
  std::set<std::tuple<long, long, long>> expected, reported;
  auto key = [r](const Eigen::Vector3d& c) {
    return std::make_tuple(std::lround(c.x() / r - 0.5), std::lround(c.y() / r - 0.5), std::lround(c.z() / r - 0.5));
  };
  for (const Eigen::Vector3d& c : VoxelCentres(*map, {-4, -4, -3}, {4, 4, 3})) {
    if (map->State(c) != VoxelState::kFree) continue;
    for (int axis = 0; axis < 3; ++axis) {
      for (const double d : {-r, r}) {
        Eigen::Vector3d n = c;
        n[axis] += d;
        if (map->State(n) == VoxelState::kUnknown) expected.insert(key(c));
      }
    }
  }
  const auto& blocks = map->FrontierBlocks();
  ASSERT_FALSE(blocks.empty());
  EXPECT_TRUE(
      std::is_sorted(blocks.begin(), blocks.end(), [](const auto& a, const auto& b) { return a.morton < b.morton; }));
  for (const FrontierBlock& block : blocks) {
    const auto voxels = map->FrontierVoxels(block);
    EXPECT_EQ(static_cast<int>(voxels.size()), block.frontier_voxels);
    for (const Eigen::Vector3d& v : voxels) reported.insert(key(v));
  }
  EXPECT_EQ(reported, expected);
  // Observing the unknown side closes frontiers: a frame from behind removes some.
  const std::size_t before = reported.size();
  map->Integrate(Frame({4.0, 0.05, 0.05}, M_PI, 1.5f));
  std::size_t after = 0;
  for (const FrontierBlock& block : map->FrontierBlocks()) after += block.frontier_voxels;
  EXPECT_NE(after, before);
}

TEST_P(MapConformance, MarkFreeFreesOnlyUnknownVoxelsAndUpdatesFrontiersAndRegions) {
  const Handle<Map> map = Make();
  map->Integrate(Frame({0.05, 0.05, 0.05}, 0.0, 2.0f));  // wall at x = 2
  const Eigen::Vector3d centre(1.0, 0.05, -1.3);         // mostly below the frustum
  const Eigen::Vector3d seen(1.3, 0.05, -0.9);           // in the sphere and observed free
  ASSERT_EQ(map->State(centre), VoxelState::kUnknown);
  ASSERT_EQ(map->State(seen), VoxelState::kFree);
  const double seen_probability = map->OccupancyProbability(seen);
  map->MarkFree(centre, 0.6);
  std::size_t known = 0;
  for (const Eigen::Vector3d& v : VoxelCentres(*map, centre.array() - 0.6, centre.array() + 0.6)) {
    if ((v - centre).norm() <= 0.6) known += map->State(v) != VoxelState::kUnknown;
  }
  EXPECT_GT(known, 850u);  // ~ 4/3 pi 6^3 voxels
  EXPECT_EQ(map->State(centre), VoxelState::kFree);
  EXPECT_DOUBLE_EQ(map->OccupancyProbability(seen), seen_probability);  // observed: left alone
  EXPECT_EQ(map->State({1.0, 0.05, -2.05}), VoxelState::kUnknown);      // outside the sphere
  EXPECT_EQ(map->SphereState(centre + Eigen::Vector3d(-0.2, 0, 0), 0.2), VoxelState::kFree);
  // The sphere's rim is a frontier now (free voxels with unknown neighbours below it).
  bool rim = false;
  for (const FrontierBlock& block : map->FrontierBlocks()) {
    for (const Eigen::Vector3d& v : map->FrontierVoxels(block))
      rim = rim || ((v - centre).norm() <= 0.6 && v.z() < centre.z() - 0.3);
  }
  EXPECT_TRUE(rim);
  EXPECT_THROW(map->MarkFree({NAN, 0, 0}, 0.5), UsageError);
}

TEST_P(MapConformance, RegionQueriesAgreeWithBruteForce) {
  const Handle<Map> map = Make();
  IntegrateRandomFrames(*map, 4, 5);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> x(-0.5, 3.0), yz(-1.0, 1.0), radius(0.05, 0.6);
  int each[3] = {0, 0, 0};
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d c(x(rng), yz(rng), 0.5 * yz(rng));
    const double rr = radius(rng);
    const RegionState expected = BruteSphere(*map, c, rr);
    ASSERT_EQ(map->SphereState(c, rr), expected) << "sphere at " << c.transpose() << " r " << rr;
    ++each[Rank(expected)];
    // The free-space queries, which may stop early, give the answers of the full states.
    EXPECT_EQ(map->IsSphereFree(c, rr, UnknownSpace::kBlocked), expected == VoxelState::kFree);
    EXPECT_EQ(map->IsSphereFree(c, rr, UnknownSpace::kFree), expected != VoxelState::kOccupied);
    // A swept sphere is at least as bad as the spheres at its ends.
    const Eigen::Vector3d e = c + Eigen::Vector3d(0.3, 0.1, 0.0);
    const RegionState swept = map->SweptSphereState(c, e, rr);
    EXPECT_GE(Rank(swept), std::max(Rank(expected), Rank(BruteSphere(*map, e, rr))));
    EXPECT_EQ(map->IsSweptSphereFree(c, e, rr, UnknownSpace::kBlocked), swept == VoxelState::kFree);
    EXPECT_EQ(map->IsSweptSphereFree(c, e, rr, UnknownSpace::kFree), swept != VoxelState::kOccupied);
  }
  EXPECT_GT(each[0], 0);  // free, unknown and occupied answers were all exercised
  EXPECT_GT(each[1], 0);
  EXPECT_GT(each[2], 0);
}

TEST_P(MapConformance, RaycastStopsAtTheFirstOccupiedVoxel) {
  const Handle<Map> map = Make();
  map->Integrate(Frame({0.05, 0.05, 0.05}, 0.0, 2.0f));
  const RaycastResult hit = map->Raycast({0.05, 0.05, 0.05}, {1, 0, 0}, 5.0);
  EXPECT_EQ(hit.status, RaycastResult::Status::kHit);
  EXPECT_NEAR(hit.distance_m, 1.95, 0.11);  // the wall's first occupied voxel
  EXPECT_GT(hit.entropy_bits, 0.0);
  EXPECT_LT(hit.entropy_bits, hit.voxels_crossed * 1.0);  // known free voxels carry less than 1 bit
  const RaycastResult up = map->Raycast({0.05, 0.05, 0.05}, {0, 0, 1}, 0.5);
  EXPECT_EQ(up.status, RaycastResult::Status::kMaxRange);
}

TEST_P(MapConformance, SavesAndLoadsBtAndWritesPly) {
  const Handle<Map> map = Make();
  IntegrateRandomFrames(*map, 3, 7);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mavex_conformance_" + FileSafe(GetParam().type) + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  map->Save(dir / "map.bt");
  map->Save(dir / "map.ply");
  const Handle<Map> loaded = Make();
  loaded->Load(dir / "map.bt");
  std::vector<Eigen::Vector3i> blocks;
  EXPECT_FALSE(loaded->ChangedBlocksSince(loaded->revision() - 1, blocks));  // anything may have changed
  int mismatches = 0, occupied = 0;
  for (const Eigen::Vector3d& c : VoxelCentres(*map, {-1, -2, -1.5}, {3.5, 2, 1.5})) {
    mismatches += loaded->State(c) != map->State(c);
    occupied += map->State(c) == VoxelState::kOccupied;
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_NEAR(loaded->KnownVolumeM3(), map->KnownVolumeM3(), 1e-9);
  std::ifstream ply(dir / "map.ply");
  std::string line;
  std::getline(ply, line);
  EXPECT_EQ(line, "ply");
  int vertices = -1;
  while (std::getline(ply, line)) {
    if (line.rfind("element vertex ", 0) == 0) vertices = std::stoi(line.substr(15));
  }
  EXPECT_GE(vertices, occupied);
  EXPECT_THROW(map->Save(dir / "map.obj"), UsageError);
  EXPECT_THROW(loaded->Load(dir / "missing.bt"), RuntimeError);
}

TEST_P(MapConformance, RejectsBadFramesAndSkipsBadPixelsWithoutCorruption) {
  const Handle<Map> map = Make();
  map->Integrate(Frame({0.05, 0.05, 0.05}, 0.0, 2.0f));
  const double known = map->KnownVolumeM3();
  DepthFrame bad = Frame({NAN, 0.05, 0.05}, 0.0, 2.0f);
  EXPECT_THROW(map->Integrate(bad), UsageError);
  DepthFrame empty = Frame({0.05, 0.05, 0.05}, 0.0, 2.0f);
  empty.depth_m.clear();
  EXPECT_THROW(map->Integrate(empty), UsageError);
  EXPECT_DOUBLE_EQ(map->KnownVolumeM3(), known);
  DepthFrame junk = Frame({0.05, 0.05, 0.05}, M_PI, 0.0f);
  for (std::size_t i = 0; i < junk.depth_m.size(); ++i) {
    junk.depth_m[i] = i % 3 == 0 ? NAN : (i % 3 == 1 ? INFINITY : -1.0f);
  }
  const IntegrationStats stats = map->Integrate(junk);
  EXPECT_EQ(stats.pixels_skipped, static_cast<std::int64_t>(junk.depth_m.size()));
  EXPECT_DOUBLE_EQ(map->KnownVolumeM3(), known);
  EXPECT_THROW(map->State({NAN, 0, 0}), UsageError);
  EXPECT_THROW(map->IsSphereFree({0, NAN, 0}, 0.5, UnknownSpace::kBlocked), UsageError);
  EXPECT_THROW(map->IsSweptSphereFree({0, 0, 0}, {0, 0, 1}, NAN, UnknownSpace::kFree), UsageError);
}

}  // namespace mavex::conformance
