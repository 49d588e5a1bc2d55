// The depth_camera plugin through the loader, against worlds whose depths are known in closed form.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mavex/core/registry.h"
#include "mavex/core/sensor.h"
#include "mavex/sim/mesh_world.h"

namespace mavex {
namespace {

using ::testing::HasSubstr;

// A 40 x 40 m slab 0.2 m thick whose front face passes through `front` with normal `normal`.
sim::MeshWorld Slab(const Eigen::Vector3d& front, const Eigen::Vector3d& normal) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitX(), -normal.normalized()).toRotationMatrix();
  X.translation() = front - 0.1 * normal.normalized();
  sim::TriangleMesh mesh;
  mesh.Append(sim::BoxMesh({0.2, 40.0, 40.0}), X, Eigen::Vector3d::Ones());
  return sim::MeshWorld("slab", mesh, Aabb{{-20, -20, -20}, {20, 20, 20}});
}

// Every test runs with each renderer (GetParam()), given to the camera's config.
class DepthCameraTest : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override { registry_.LoadLibrary(MAVEX_PLUGIN_FILE); }
  Handle<Sensor> Make(std::string yaml, const World* world, std::uint64_t seed = 1) {
    yaml.insert(1, std::string("renderer: ") + GetParam() + ", ");
    static ConfigSource source{"sensor.yaml", {}};
    Context context;
    context.block = "sensor";
    context.seed = seed;
    context.world_ptr = world;
    return registry_.Create<Sensor>("depth_camera", ConfigBlock{YAML::Load(yaml), "sensor", &source, {"type"}},
                                    context);
  }
  // The analytic depth of pixel (u, v) on the plane n.(p - p0) = 0, or NaN when the ray misses it.
  static double PlaneDepth(const DepthFrame& f, int u, int v, const Eigen::Vector3d& p0, const Eigen::Vector3d& n) {
    const CameraIntrinsics& k = f.intrinsics;
    const Eigen::Vector3d ray_S((u + 0.5 - k.cx_px) / k.fx_px, (v + 0.5 - k.cy_px) / k.fy_px,
                                1.0);  // z = 1: t is depth
    const Eigen::Vector3d ray_W = f.X_WS.linear() * ray_S;
    const double denominator = n.dot(ray_W);
    if (std::abs(denominator) < 1e-12) return NAN;
    const double depth = n.dot(p0 - f.X_WS.translation()) / denominator;
    return depth > 0 ? depth : NAN;
  }
  Registry registry_;
};

TEST_P(DepthCameraTest, FacingAWallEveryPixelHasItsDistance) {
  const sim::MeshWorld wall = Slab({2.0, 0.0, 0.0}, {-1.0, 0.0, 0.0});
  const Handle<Sensor> camera = Make("{type: depth_camera, width_px: 64, height_px: 48, hfov_deg: 90}", &wall);
  const DepthFrame frame = camera->Render(Pose({0, 0, 0}, 0.0), 1.0);
  ASSERT_EQ(frame.depth_m.size(), 64u * 48u);
  for (float depth : frame.depth_m) EXPECT_NEAR(depth, 2.0, 1e-4);
  EXPECT_EQ(frame.time_s, 1.0);
}

TEST_P(DepthCameraTest, AWallAtAnAngleMatchesTheAnalyticDepthPerPixel) {
  const Eigen::Vector3d p0(2.0, 0.5, 1.0);
  const Eigen::Vector3d n = -Eigen::Vector3d(std::cos(0.5), std::sin(0.5), 0.2).normalized();
  const sim::MeshWorld wall = Slab(p0, n);
  const Handle<Sensor> camera =
      Make("{type: depth_camera, width_px: 80, height_px: 60, hfov_deg: 90, range_m: 10}", &wall);
  const DepthFrame frame = camera->Render(Pose({0.1, -0.2, 1.1}, 0.3), 0.0);
  int valid = 0;
  for (int v = 0; v < 60; ++v) {
    for (int u = 0; u < 80; ++u) {
      const double expected = PlaneDepth(frame, u, v, p0, n);
      if (std::isnan(expected) || expected > 10.0) {
        EXPECT_TRUE(std::isnan(frame.At(u, v))) << u << "," << v;
      } else {
        EXPECT_NEAR(frame.At(u, v), expected, 1e-4) << u << "," << v;
        ++valid;
      }
    }
  }
  EXPECT_GT(valid, 4000);
}

TEST_P(DepthCameraTest, MountOffsetAndPitchLookDownAtTheFloor) {
  const sim::MeshWorld floor = Slab({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0});
  const Handle<Sensor> camera = Make(
      "{type: depth_camera, width_px: 40, height_px: 30, hfov_deg: 80, vfov_deg: 60, range_m: 10, "
      "offset_m: [0.1, 0.0, 0.05], pitch_deg: 30}",
      &floor);
  EXPECT_NEAR(camera->specs().vfov_rad, 60.0 * M_PI / 180.0, 1e-12);
  const DepthFrame frame = camera->Render(Pose({1.0, 2.0, 1.0}, 0.7), 0.0);
  EXPECT_TRUE(
      frame.X_WS.translation().isApprox(Eigen::Vector3d(1.0 + 0.1 * std::cos(0.7), 2.0 + 0.1 * std::sin(0.7), 1.05)));
  // The optical axis points 30 degrees below the horizon.
  EXPECT_NEAR(frame.X_WS.linear().col(2).z(), -std::sin(30.0 * M_PI / 180.0), 1e-12);
  for (int v = 0; v < 30; ++v) {
    for (int u = 0; u < 40; ++u) {
      const double expected = PlaneDepth(frame, u, v, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
      if (std::isnan(expected) || expected > 10.0) {  // the top rows reach the horizon
        EXPECT_TRUE(std::isnan(frame.At(u, v))) << u << "," << v;
      } else {
        EXPECT_NEAR(frame.At(u, v), expected, 1e-4) << u << "," << v;
      }
    }
  }
}

TEST_P(DepthCameraTest, RangesInvalidateTooCloseAndTooFar) {
  const sim::MeshWorld wall = Slab({0.05, 0.0, 0.0}, {-1.0, 0.0, 0.0});
  const Handle<Sensor> camera = Make("{type: depth_camera, width_px: 8, height_px: 6, min_range_m: 0.1}", &wall);
  for (float depth : camera->Render(Pose(), 0.0).depth_m) EXPECT_TRUE(std::isnan(depth));
  const sim::MeshWorld far = Slab({6.0, 0.0, 0.0}, {-1.0, 0.0, 0.0});
  const Handle<Sensor> short_camera = Make("{type: depth_camera, width_px: 8, height_px: 6, range_m: 5}", &far);
  for (float depth : short_camera->Render(Pose(), 0.0).depth_m) EXPECT_TRUE(std::isnan(depth));
}

TEST_P(DepthCameraTest, NoiseIsSeededAndProportionalToDepth) {
  const sim::MeshWorld wall = Slab({2.0, 0.0, 0.0}, {-1.0, 0.0, 0.0});
  const std::string yaml = "{type: depth_camera, width_px: 320, height_px: 240, noise_stddev_per_m: 0.01}";
  const DepthFrame a = Make(yaml, &wall, 7)->Render(Pose(), 0.0);
  const DepthFrame b = Make(yaml, &wall, 7)->Render(Pose(), 0.0);
  const DepthFrame c = Make(yaml, &wall, 8)->Render(Pose(), 0.0);
  EXPECT_EQ(a.depth_m, b.depth_m);
  EXPECT_NE(a.depth_m, c.depth_m);
  double sum = 0, sum2 = 0;
  for (float d : a.depth_m) {
    sum += d - 2.0;
    sum2 += (d - 2.0) * (d - 2.0);
  }
  const double n = static_cast<double>(a.depth_m.size());
  EXPECT_NEAR(sum / n, 0.0, 0.001);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.02, 0.0005);  // 0.01 per m at 2 m
}

TEST_P(DepthCameraTest, DropoutsLeaveTheConfiguredShareOfPixelsInvalid) {
  const sim::MeshWorld wall = Slab({2.0, 0.0, 0.0}, {-1.0, 0.0, 0.0});
  const DepthFrame frame = Make("{type: depth_camera, width_px: 320, height_px: 240, dropout_probability: 0.25}", &wall)
                               ->Render(Pose(), 0.0);
  const auto dropped = std::count_if(frame.depth_m.begin(), frame.depth_m.end(), [](float d) { return std::isnan(d); });
  EXPECT_NEAR(static_cast<double>(dropped) / frame.depth_m.size(), 0.25, 0.01);
}

TEST_P(DepthCameraTest, ThreadsDoNotChangeTheImage) {
  const sim::MeshWorld wall = Slab({2.0, 0.3, 0.0}, Eigen::Vector3d(-1.0, 0.4, 0.1));
  const std::string yaml = "{type: depth_camera, width_px: 160, height_px: 120, noise_stddev_per_m: 0.01, threads: ";
  const DepthFrame one = Make(yaml + "1}", &wall)->Render(Pose({0, 0, 1}, 0.2), 0.0);
  const DepthFrame three = Make(yaml + "3}", &wall)->Render(Pose({0, 0, 1}, 0.2), 0.0);
  EXPECT_EQ(0, std::memcmp(one.depth_m.data(), three.depth_m.data(), one.depth_m.size() * sizeof(float)));
}

TEST_P(DepthCameraTest, RejectsBadConfigAndAMissingWorld) {
  const sim::MeshWorld wall = Slab({2.0, 0.0, 0.0}, {-1.0, 0.0, 0.0});
  EXPECT_THAT([&] { Make("{type: depth_camera, min_range_m: 6, range_m: 5}", &wall); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("sensor.min_range_m: must be below range_m (5.0)")));
  EXPECT_THAT([&] { Make("{type: depth_camera, fx_px: 300}", &wall); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("give fx_px and fy_px together")));
  EXPECT_THAT(
      [&] { Make("{type: depth_camera, hfov_deg: 180}", &wall); },
      ::testing::ThrowsMessage<ConfigError>(HasSubstr("sensor.hfov_deg: expected a number in [1, 179], got '180'")));
  EXPECT_THAT([&] { Make("{type: depth_camera}", nullptr); },
              ::testing::ThrowsMessage<UsageError>(HasSubstr("plugin of block 'sensor' needs the world")));
  EXPECT_THROW(Make("{type: depth_camera}", &wall)->Render(Pose({0, NAN, 0}, 0), 0.0), UsageError);
}

// A world that only casts rays (no triangles): `auto` ray casts it, `raster` is refused.
class RaysOnlyWorld final : public World {
 public:
  const std::string& name() const override { return name_; }
  Aabb bounding_box_W() const override { return Aabb{{-1, -1, -1}, {1, 1, 1}}; }
  void CastRays(const Eigen::Vector3f*, const Eigen::Vector3f*, std::size_t count, float, float,
                float* range_m) const override {
    std::fill(range_m, range_m + count, std::numeric_limits<float>::infinity());
  }

 private:
  std::string name_ = "rays_only";
};

TEST(DepthCameraRenderer, AutoRasterisesAWorldOfTrianglesAndRayCastsOneWithout) {
  Registry registry;
  registry.LoadLibrary(MAVEX_PLUGIN_FILE);
  const auto make = [&](const std::string& yaml, const World& world) {
    static ConfigSource source{"sensor.yaml", {}};
    Context context;
    context.block = "sensor";
    context.world_ptr = &world;
    return registry.Create<Sensor>("depth_camera", ConfigBlock{YAML::Load(yaml), "sensor", &source, {"type"}}, context);
  };
  const RaysOnlyWorld rays_only;
  const sim::MeshWorld wall = Slab({2.0, 0.0, 0.0}, {-1.0, 0.0, 0.0});
  EXPECT_EQ(make("{type: depth_camera}", wall)->specs().renderer, "raster");
  EXPECT_EQ(make("{type: depth_camera, renderer: embree}", wall)->specs().renderer, "embree");
  EXPECT_EQ(make("{type: depth_camera}", rays_only)->specs().renderer, "embree");
  EXPECT_THAT([&] { make("{type: depth_camera, renderer: raster}", rays_only); },
              ::testing::ThrowsMessage<ConfigError>(
                  HasSubstr("sensor.renderer: raster needs a world made of triangles; world 'rays_only' has none")));
  EXPECT_THAT([&] { make("{type: depth_camera, renderer: opengl}", wall); },
              ::testing::ThrowsMessage<ConfigError>(HasSubstr("sensor.renderer")));
}

INSTANTIATE_TEST_SUITE_P(Renderers, DepthCameraTest, ::testing::Values("raster", "embree"));

}  // namespace
}  // namespace mavex
