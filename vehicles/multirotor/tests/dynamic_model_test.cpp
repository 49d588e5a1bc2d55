// The tracking loop against its closed-form response; flights, replans and gusts.
#include "../src/dynamic_model.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mavex::multirotor {
namespace {

using testing::kLimits;
using testing::Through;

// Flies until the path is done, then settle_s more.
void FlyOut(DynamicModel& model, double dt_s, double settle_s = 0.0) {
  for (int i = 0; i < 100000 && !model.idle(); ++i) (void)model.Advance(dt_s);
  for (double t = 0.0; t < settle_s; t += dt_s) (void)model.Advance(dt_s);
}

TEST(DynamicModel, TheLoopAnswersAVelocityStepAsASecondOrderLag) {
  // Flying +x at u, the reference stops where the vehicle is: the error obeys e'' + 2 z w e' +
  // w^2 e = 0 with e(0) = 0, e'(0) = u, so the vehicle runs on by u e^(-z w t) sin(w_d t) / w_d
  // (u t e^(-w t) when critically damped). A command cap far above it keeps the loop linear.
  for (const double damping : {0.5, 1.0}) {
    DynamicModel model(kLimits, TrackingParams{1.0, damping, 100.0, 0.0, 2.0}, 1);
    model.Reset(Pose(Eigen::Vector3d(0, 0, 1), 0.0));
    model.Follow(Through({Pose({20, 0, 1}, 0.0)}));
    for (int i = 0; i < 30; ++i) (void)model.Advance(0.1);  // at cruise after 3 s: 1.5 m/s, no error
    const double u = model.velocity().x();
    ASSERT_NEAR(u, 1.5, 1e-9);
    const double x0 = model.pose().position_W.x();
    model.Follow(Through({model.pose()}));
    const double w = 2.0 * M_PI, wd = w * std::sqrt(std::max(0.0, 1.0 - damping * damping));
    for (int i = 1; i <= 40; ++i) {
      (void)model.Advance(0.05);
      const double t = 0.05 * i;
      const double expected =
          damping < 1.0 ? u * std::exp(-damping * w * t) * std::sin(wd * t) / wd : u * t * std::exp(-w * t);
      ASSERT_NEAR(model.pose().position_W.x() - x0, expected, 1e-6) << "damping " << damping << " t " << t;
    }
  }
}

TEST(DynamicModel, FliesACornerCloseToItsPathAndSettlesOnTheLastWaypoint) {
  DynamicModel model(kLimits, TrackingParams{}, 1);
  model.Reset(Pose(Eigen::Vector3d(0, 0, 1), 0.0));
  const Path path = Through({Pose({0, 0, 1}, 0.0), Pose({5, 0, 1}, 0.0), Pose({5, 5, 1}, M_PI / 2.0)});
  model.Follow(path);
  double off_path = 0.0, top_speed = 0.0, largest_error = 0.0;
  double flown_s = 0.0;
  while (!model.idle()) {
    const VehicleStep step = model.Advance(0.05);
    flown_s += step.elapsed_s;
    const Eigen::Vector3d& p = step.pose_W.position_W;
    off_path = std::max(off_path, std::min(std::abs(p.y()) + std::max(0.0, p.x() - 5.0), std::abs(p.x() - 5.0)));
    top_speed = std::max(top_speed, model.velocity().norm());
    largest_error = std::max(largest_error, model.tracking_error_m());
    ASSERT_LT(flown_s, 60.0);
  }
  EXPECT_GE(flown_s, model.PathTime(path, Eigen::Vector3d::Zero()) - 1e-9);
  EXPECT_LE(top_speed, 1.5 + 1e-12);
  EXPECT_LT(off_path, 0.1) << "the corner's overshoot";
  EXPECT_GT(off_path, 1e-4) << "a tracking loop cuts or overshoots a corner";
  EXPECT_GE(largest_error, off_path - 1e-9) << "off the path is at least as far off the reference";
  EXPECT_LT(largest_error, 0.15);
  FlyOut(model, 0.05, 5.0);
  EXPECT_LT((model.pose().position_W - path.waypoints_W.back().position_W).norm(), 1e-6);
  EXPECT_LT(model.tracking_error_m(), 1e-6);
  EXPECT_NEAR(model.pose().yaw_rad, M_PI / 2.0, 1e-12);
}

TEST(DynamicModel, ANewPathMidFlightStartsFromTheVelocity) {
  DynamicModel model(kLimits, TrackingParams{}, 1);
  model.Reset(Pose(Eigen::Vector3d(0, 0, 1), 0.0));
  model.Follow(Through({Pose({20, 0, 1}, 0.0)}));
  for (int i = 0; i < 40; ++i) (void)model.Advance(0.1);
  const Eigen::Vector3d velocity = model.velocity();
  ASSERT_NEAR(velocity.x(), 1.5, 1e-9);
  const Path on = Through({model.pose(), Pose({15, 1, 1}, 0.0)});
  EXPECT_LT(model.PathTime(on, velocity), model.PathTime(on, Eigen::Vector3d::Zero()));
  model.Follow(on);
  (void)model.Advance(0.1);
  EXPECT_GT(model.velocity().norm(), 1.4) << "no stop at a replan";
}

TEST(DynamicModel, GustsPushItAboutAsTheirStrengthAndTheLoopSay) {
  const auto hover_rms = [](std::uint64_t seed, double gust) {
    DynamicModel model(kLimits, TrackingParams{1.0, 1.0, 4.0, gust, 2.0}, seed);
    const Eigen::Vector3d at(1, 2, 1);
    model.Reset(Pose(at, 0.0));
    double sum = 0.0;
    int n = 0;
    for (int i = 0; i < 4000; ++i) {
      (void)model.Advance(0.05);
      sum += (model.pose().position_W - at).squaredNorm();
      ++n;
    }
    return std::sqrt(sum / (3.0 * n));
  };
  EXPECT_EQ(hover_rms(1, 0.0), 0.0);
  EXPECT_EQ(hover_rms(1, 0.5), hover_rms(1, 0.5));
  EXPECT_NE(hover_rms(1, 0.5), hover_rms(2, 0.5));
  // A slow gust a is held against by an error of a / w^2: 0.5 / (2 pi)^2 = 0.0127 m per axis.
  const double rms = hover_rms(3, 0.5);
  EXPECT_GT(rms, 0.5 * 0.0127);
  EXPECT_LT(rms, 2.0 * 0.0127);
}

}  // namespace
}  // namespace mavex::multirotor
