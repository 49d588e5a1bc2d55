#include "mavex/conformance/sensor_conformance.h"

#include <cmath>

#include "mavex/core/errors.h"

namespace mavex::conformance {

// A program that links every suite and instantiates only its own role's is no failure.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SensorConformance);
namespace {

// The depth the contract gives pixel (u, v) of `frame` in `world`, NaN for none.
double ExpectedDepth(const BoxWorld& world, const DepthFrame& frame, int u, int v) {
  const CameraIntrinsics& k = frame.intrinsics;
  const Eigen::Vector3d ray_S((u + 0.5 - k.cx_px) / k.fx_px, (v + 0.5 - k.cy_px) / k.fy_px, 1.0);
  const double norm = ray_S.norm();
  const Eigen::Vector3d direction_W = frame.X_WS.linear() * (ray_S / norm);
  // The first surface along the ray; none within max range, or one nearer than min range (it
  // hides what is behind it), is no return.
  const double t = world.Cast(frame.X_WS.translation(), direction_W, 0.0, frame.max_range_m * norm);
  return std::isfinite(t) && t / norm >= frame.min_range_m ? t / norm : std::nan("");
}

bool SameDepth(float a, float b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

}  // namespace

Handle<Sensor> SensorConformance::Make() {
  Context context = scene_->ContextFor("sensor");
  context.world_ptr = &scene_->world();
  return scene_->registry().Create<Sensor>(GetParam().type, scene_->Block(GetParam(), "sensor"), context);
}

TEST_P(SensorConformance, RendersAnImageOfItsSpecsFromTheCameraPose) {
  const Handle<Sensor> sensor = Make();
  const SensorSpecs& specs = sensor->specs();
  ASSERT_TRUE(specs.intrinsics.IsValid());
  EXPECT_GT(specs.rate_hz, 0.0);
  EXPECT_GE(specs.min_range_m, 0.0);
  EXPECT_GT(specs.max_range_m, specs.min_range_m);
  const Pose X_WB(Eigen::Vector3d(2.0, 3.0, 1.2), 0.3);
  const DepthFrame frame = sensor->Render(X_WB, 1.5);
  EXPECT_EQ(frame.time_s, 1.5);
  EXPECT_TRUE(frame.X_WS.isApprox(X_WB.ToIsometry() * specs.X_BS, 1e-12));
  EXPECT_EQ(frame.depth_m.size(), static_cast<std::size_t>(specs.intrinsics.width_px) * specs.intrinsics.height_px);
}

TEST_P(SensorConformance, EveryPixelSeesTheFirstSurfaceAlongItsRay) {
  const Handle<Sensor> sensor = Make();
  // Across room A towards the divider and its door, up to the ceiling, and out of room B.
  for (const Pose& X_WB : {Pose(Eigen::Vector3d(1.5, 3.0, 1.0), 0.0), Pose(Eigen::Vector3d(2.0, 1.0, 2.0), 1.0),
                           Pose(Eigen::Vector3d(6.0, 3.0, 1.5), M_PI - 0.2)}) {
    const DepthFrame frame = sensor->Render(X_WB, 0.0);
    const int w = frame.intrinsics.width_px, h = frame.intrinsics.height_px;
    int disagree = 0, valid = 0;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const double expected = ExpectedDepth(scene_->world(), frame, u, v);
        const float got = frame.At(u, v);
        if (!std::isnan(got)) ++valid;
        const bool agree =
            std::isnan(expected) ? std::isnan(got) : !std::isnan(got) && std::abs(got - expected) <= kDepthToleranceM;
        if (!agree) ++disagree;
      }
    }
    EXPECT_GT(valid, w * h / 2) << "from " << X_WB.position_W.transpose();
    EXPECT_LE(disagree, kMaxDisagreeingPixelFraction * w * h)
        << disagree << " of " << w * h << " pixels differ from the exact depth by more than " << kDepthToleranceM
        << " m, from " << X_WB.position_W.transpose();
  }
}

TEST_P(SensorConformance, TwoSensorsOfOneSeedRenderTheSameImage) {
  const Handle<Sensor> a = Make(), b = Make();
  const Pose X_WB(Eigen::Vector3d(6.0, 2.0, 1.0), 2.0);
  const DepthFrame fa = a->Render(X_WB, 0.0), fb = b->Render(X_WB, 0.0);
  ASSERT_EQ(fa.depth_m.size(), fb.depth_m.size());
  for (std::size_t i = 0; i < fa.depth_m.size(); ++i)
    ASSERT_TRUE(SameDepth(fa.depth_m[i], fb.depth_m[i])) << "pixel " << i;
}

TEST_P(SensorConformance, RejectsANonFinitePoseOrTime) {
  const Handle<Sensor> sensor = Make();
  EXPECT_THROW(sensor->Render(Pose(Eigen::Vector3d(1, NAN, 1), 0), 0.0), UsageError);
  EXPECT_THROW(sensor->Render(Scene::Start(), INFINITY), UsageError);
}

}  // namespace mavex::conformance
