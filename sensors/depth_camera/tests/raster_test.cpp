// The rasteriser against the ray caster, image for image: on the shipped worlds and on the cases
// where they could part (shared edges, grazing surfaces, triangles behind the camera).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mavex/sim/loaded_world.h"
#include "mavex/sim/mesh_world.h"
#include "pinhole_renderer.h"
#include "raster_renderer.h"

namespace mavex::depth_camera {
namespace {

struct Comparison {
  std::size_t both_valid = 0, differ = 0;  // differ: both valid, more than 1e-4 m apart
  std::size_t one_valid = 0;               // a depth in one image, NaN in the other
  std::size_t unexplained = 0;             // a difference of either kind away from any depth edge
  double max_difference_m = 0.0;
};

// A pixel on a depth edge: the ray caster's image jumps by more than 5 % of the depth or meets
// NaN within one pixel of it (a silhouette, where a pixel centre may fall either side of an edge
// in float and double arithmetic).
bool OnDepthEdge(const std::vector<float>& image, int w, int h, int u, int v) {
  const float d = image[static_cast<std::size_t>(v) * w + u];
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const int x = u + du, y = v + dv;
      if (x < 0 || y < 0 || x >= w || y >= h) continue;
      const float e = image[static_cast<std::size_t>(y) * w + x];
      if (std::isnan(d) != std::isnan(e) || std::abs(e - d) > 0.05f * std::max(d, e)) return true;
    }
  }
  return false;
}

Comparison Compare(const World& world, const CameraIntrinsics& k, const Eigen::Isometry3d& X_WS, double max_range_m,
                   double min_range_m = 0.1) {
  const PinholeRenderer rays(k, min_range_m, max_range_m);
  const RasterRenderer raster(k, min_range_m, max_range_m, world.Triangles());
  std::vector<float> a(rays.pixels()), b(rays.pixels());
  rays.Render(world, X_WS, 1, a.data());
  raster.Render(X_WS, 1, b.data());
  Comparison c;
  for (int v = 0; v < k.height_px; ++v) {
    for (int u = 0; u < k.width_px; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * k.width_px + u;
      bool differs = false;
      if (std::isnan(a[i]) != std::isnan(b[i])) {
        ++c.one_valid;
        differs = true;
      } else if (!std::isnan(a[i])) {
        ++c.both_valid;
        const double d = std::abs(static_cast<double>(a[i]) - b[i]);
        if (d > 1e-4) {
          ++c.differ;
          differs = true;
        }
        if (!OnDepthEdge(a, k.width_px, k.height_px, u, v)) c.max_difference_m = std::max(c.max_difference_m, d);
      }
      if (differs && !OnDepthEdge(a, k.width_px, k.height_px, u, v)) ++c.unexplained;
    }
  }
  return c;
}

// The camera pose of a body at (p, yaw) with the depth_camera's default mount.
Eigen::Isometry3d CameraPose(const Eigen::Vector3d& p, double yaw, double pitch = 0.0) {
  Eigen::Matrix3d R_BS;
  R_BS << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix() * R_BS;
  X.translation() = p;
  return X;
}

TEST(RasterRenderer, MatchesTheRayCasterOnTheShippedWorlds) {
  const CameraIntrinsics k = CameraIntrinsics::FromHorizontalFov(640, 480, M_PI / 2.0);
  for (const char* name : {"apartment", "maze", "powerplant"}) {
    const sim::LoadedWorld loaded = sim::LoadWorld(sim::WorldConfigFor(name));
    const Aabb& box = loaded.bounds_W;
    std::mt19937_64 rng(3);
    Comparison total;
    for (int frame = 0; frame < 12; ++frame) {
      Eigen::Vector3d p;
      for (int i = 0; i < 3; ++i) p[i] = std::uniform_real_distribution<double>(box.min_W[i], box.max_W[i])(rng);
      const double yaw = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
      const double pitch = std::uniform_real_distribution<double>(-0.5, 0.5)(rng);
      const Comparison c = Compare(*loaded.world, k, CameraPose(p, yaw, pitch), 7.0);
      total.both_valid += c.both_valid;
      total.differ += c.differ;
      total.one_valid += c.one_valid;
      total.unexplained += c.unexplained;
      total.max_difference_m = std::max(total.max_difference_m, c.max_difference_m);
    }
    const double pixels = 12.0 * k.width_px * k.height_px;
    EXPECT_GT(total.both_valid, 0.3 * pixels) << name;
    // Away from depth edges every valid pixel agrees within 1e-4 m; on them, a pixel centre may
    // fall either side of an edge: a few per thousand pixels.
    EXPECT_LT(total.max_difference_m, 1e-4) << name;
    EXPECT_EQ(total.unexplained, 0u) << name << ": " << total.differ << " differ, " << total.one_valid << " one valid";
    EXPECT_LT(static_cast<double>(total.differ + total.one_valid), 2e-3 * pixels) << name;
  }
}

sim::MeshWorld Box(const Eigen::Vector3d& size, const Eigen::Vector3d& centre, const Eigen::Vector3d& axis,
                   double angle) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  X.translation() = centre;
  sim::TriangleMesh mesh;
  mesh.Append(sim::BoxMesh(size), X, Eigen::Vector3d::Ones());
  return sim::MeshWorld("box", mesh, Aabb{{-50, -50, -50}, {50, 50, 50}});
}

TEST(RasterRenderer, LeavesNoHoleAlongSharedEdges) {
  // Head-on at a face whose diagonal runs through pixel centres (an even image, centred): every
  // pixel sees the face, none falls between its two triangles.
  const sim::MeshWorld box = Box({1.0, 8.0, 8.0}, {3.0, 0.0, 0.0}, Eigen::Vector3d::UnitX(), 0.0);
  const CameraIntrinsics k = CameraIntrinsics::FromHorizontalFov(64, 64, M_PI / 2.0);
  const RasterRenderer raster(k, 0.1, 10.0, box.Triangles());
  std::vector<float> image(64 * 64);
  raster.Render(CameraPose({0, 0, 0}, 0.0), 1, image.data());
  for (std::size_t i = 0; i < image.size(); ++i) EXPECT_NEAR(image[i], 2.5, 1e-5) << i;
}

TEST(RasterRenderer, AgreesAtGrazingAnglesAndWithTrianglesBehindTheCamera) {
  const CameraIntrinsics k = CameraIntrinsics::FromHorizontalFov(320, 240, M_PI / 2.0);
  // A floor plate seen from 0.3 m above: the far rows graze it at 86 degrees; half of it lies
  // behind the camera, so its triangles are clipped at the near plane.
  const sim::MeshWorld floor = Box({20.0, 20.0, 0.1}, {0.0, 0.0, -0.05}, Eigen::Vector3d::UnitZ(), 0.3);
  const Comparison flat = Compare(floor, k, CameraPose({0.2, 0.1, 0.3}, 0.4, 0.05), 8.0);
  EXPECT_GT(flat.both_valid, 10000u);
  EXPECT_EQ(flat.unexplained, 0u) << flat.differ << " differ, " << flat.one_valid << " one valid";
  // A plate 20 km wide: where it crosses the near plane its corners project 10^10 pixels away.
  const sim::MeshWorld plain = Box({2e4, 2e4, 0.1}, {0.0, 0.0, -0.05}, Eigen::Vector3d::UnitZ(), 0.0);
  const Comparison wide = Compare(plain, k, CameraPose({0.0, 0.0, 0.3}, 0.2, 0.3), 8.0);
  EXPECT_GT(wide.both_valid, 10000u);
  EXPECT_EQ(wide.unexplained, 0u) << wide.differ << " differ, " << wide.one_valid << " one valid";
  // A wall turned 80 degrees from the optical axis.
  const sim::MeshWorld wall = Box({0.1, 10.0, 10.0}, {3.0, 0.0, 0.0}, Eigen::Vector3d::UnitZ(), 80.0 * M_PI / 180.0);
  const Comparison grazing = Compare(wall, k, CameraPose({0, 0, 0}, 0.0), 8.0);
  EXPECT_GT(grazing.both_valid, 5000u);
  EXPECT_EQ(grazing.unexplained, 0u) << grazing.differ << " differ, " << grazing.one_valid << " one valid";
  // A surface nearer than min_range occludes what lies behind it, as a first hit does.
  const sim::MeshWorld near_wall = Box({0.02, 10.0, 10.0}, {0.06, 0.0, 0.0}, Eigen::Vector3d::UnitZ(), 0.0);
  const Comparison occluded = Compare(near_wall, k, CameraPose({0, 0, 0}, 0.0), 8.0, 0.1);
  EXPECT_EQ(occluded.both_valid, 0u);
  EXPECT_EQ(occluded.one_valid, 0u);
}

}  // namespace
}  // namespace mavex::depth_camera
