// The reference trajectory against closed forms, and its limits over random paths.
#include "../src/trajectory.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace mavex::multirotor {
namespace {

using testing::kLimits;
using testing::Through;

TEST(SpeedRamp, MatchesTheJerkLimitedProfile) {
  // 0 -> 1.5 m/s: a_max^2 / j_max = 1 <= 1.5, so jerk 0.5 s, plateau 0.25 s, jerk 0.5 s.
  const SpeedRamp full(0.0, 1.5, 2.0, 4.0);
  EXPECT_DOUBLE_EQ(full.DurationS(), 1.25);
  EXPECT_DOUBLE_EQ(full.DistanceM(), 0.75 * 1.25);
  const Eigen::Vector3d end = full.At(full.DurationS());
  EXPECT_NEAR(end[0], full.DistanceM(), 1e-12);
  EXPECT_NEAR(end[1], 1.5, 1e-12);
  EXPECT_NEAR(end[2], 0.0, 1e-12);
  EXPECT_NEAR(full.At(0.5)[2], 2.0, 1e-12);  // a_max reached after a_max / j_max
  // 1.2 -> 0.7 m/s: 0.5 < 1, a triangle of peak sqrt(0.5 * 4) m/s^2 over 2 sqrt(0.5 / 4) s.
  const SpeedRamp down(1.2, 0.7, 2.0, 4.0);
  EXPECT_NEAR(down.DurationS(), 2.0 * std::sqrt(0.125), 1e-12);
  EXPECT_NEAR(down.At(down.DurationS() / 2.0)[2], -std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(down.At(down.DurationS())[1], 0.7, 1e-12);
  EXPECT_NEAR(down.At(down.DurationS())[0], 0.95 * down.DurationS(), 1e-12);
}

TEST(Trajectory, AStraightSegmentTakesTheAnalyticTime) {
  // 10 m from rest to rest: 1.25 s and 0.9375 m each way, the rest at 1.5 m/s.
  const Pose a(Eigen::Vector3d(0, 0, 1), 0.0);
  const Trajectory long_leg(a, Eigen::Vector3d::Zero(), Through({a, Pose({10, 0, 1}, 0.0)}), kLimits);
  EXPECT_NEAR(long_leg.DurationS(), 2.5 + (10.0 - 1.875) / 1.5, 1e-9);
  // 0.5 m never reaches a_max: the peak p has 2 (p / 2) 2 sqrt(p / j) = 0.5, p = 0.5^(2/3).
  const Trajectory short_leg(a, Eigen::Vector3d::Zero(), Through({a, Pose({0, 0.5, 1}, 0.0)}), kLimits);
  const double peak = std::pow(0.5, 2.0 / 3.0);
  EXPECT_NEAR(short_leg.DurationS(), 4.0 * std::sqrt(peak / 4.0), 1e-9);
  EXPECT_NEAR(short_leg.At(short_leg.DurationS() / 2.0).velocity_W.norm(), peak, 1e-9);
  EXPECT_EQ(short_leg.At(short_leg.DurationS()).position_W, Eigen::Vector3d(0, 0.5, 1));
}

TEST(Trajectory, ItsOneLegTimeIsTheClosedForm) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> length(0.0, 6.0), yaw(-M_PI, M_PI);
  for (int i = 0; i < 300; ++i) {
    const double l = i < 100 ? 0.02 * i : length(rng), dyaw = i % 3 ? 0.0 : yaw(rng);
    const Pose a(Eigen::Vector3d(1, 1, 1), 0.2), b(Eigen::Vector3d(1 + l, 1, 1), 0.2 + dyaw);
    const double expected = std::max(RestToRestTimeS(l, kLimits), YawTurnTimeS(dyaw, kLimits));
    EXPECT_NEAR(Trajectory(a, Eigen::Vector3d::Zero(), Through({b}), kLimits).DurationS(), expected, 1e-9)
        << "length " << l << " turn " << dyaw;
  }
}

TEST(Trajectory, ACornerIsPassedAtTheSpeedOfItsArc) {
  const Pose a(Eigen::Vector3d(0, 0, 1), 0.0);
  const Trajectory corner(a, Eigen::Vector3d::Zero(), Through({a, Pose({5, 0, 1}, 0.0), Pose({5, 5, 1}, 0.0)}),
                          kLimits);
  // A 90 degree turn: c = cos(45 deg), r = 0.05 c / (1 - c) = 0.1207 m, v = sqrt(2 r) = 0.491 m/s.
  const double c = std::sqrt(0.5), v = std::sqrt(2.0 * 0.05 * c / (1.0 - c));
  ASSERT_EQ(corner.EntrySpeeds().size(), 2u);
  EXPECT_NEAR(corner.EntrySpeeds()[1], v, 1e-12);
  EXPECT_NEAR(CornerSpeed(M_PI / 2.0, kLimits), v, 1e-12);
  EXPECT_EQ(CornerSpeed(0.0, kLimits), 1.5);
  EXPECT_EQ(CornerSpeed(M_PI, kLimits), 0.0);
  // Straight on through a waypoint: no slowing down.
  const Trajectory straight(a, Eigen::Vector3d::Zero(), Through({a, Pose({5, 0, 1}, 0.0), Pose({10, 0, 1}, 0.0)}),
                            kLimits);
  EXPECT_NEAR(straight.EntrySpeeds()[1], 1.5, 1e-12);
  EXPECT_NEAR(straight.DurationS(), 2.5 + (10.0 - 1.875) / 1.5, 1e-9);
}

TEST(Trajectory, AYawTurnTakesItsTrapezoidsTime) {
  // pi / 2 at 0.75 rad/s and 1.5 rad/s^2: 0.5 s up, 0.5 s down, the rest at 0.75 rad/s.
  const Pose a(Eigen::Vector3d(1, 2, 1), 0.3);
  const Pose b(a.position_W, 0.3 + M_PI / 2.0);
  EXPECT_NEAR(YawTurnTimeS(M_PI / 2.0, kLimits), M_PI / 2.0 / 0.75 + 0.5, 1e-12);
  const Trajectory turn(a, Eigen::Vector3d::Zero(), Through({a, b}), kLimits);
  EXPECT_NEAR(turn.DurationS(), M_PI / 2.0 / 0.75 + 0.5, 1e-12);
  EXPECT_NEAR(turn.At(turn.DurationS() / 2.0).yaw_rad, 0.3 + M_PI / 4.0, 1e-12);
  EXPECT_NEAR(turn.At(turn.DurationS()).yaw_rad, b.yaw_rad, 1e-12);
  // 0.2 rad never reaches w_max: a triangle of 2 sqrt(0.2 / 1.5) s.
  EXPECT_NEAR(YawTurnTimeS(-0.2, kLimits), 2.0 * std::sqrt(0.2 / 1.5), 1e-12);
  // A leg whose yaw needs longer than its translation is flown slower, arriving with the yaw.
  const Trajectory slow(a, Eigen::Vector3d::Zero(), Through({a, Pose({1.5, 2, 1}, 0.3 + M_PI)}), kLimits);
  EXPECT_NEAR(slow.DurationS(), M_PI / 0.75 + 0.5, 1e-6);
}

TEST(Trajectory, YawKeepsItsRateThroughWaypointsThatTurnTheSameWay) {
  // From rate to rate: 0.5 rad from 0.25 to 0.5 rad/s, a triangle peaking at sqrt(1.5 * 0.5 +
  // (0.25^2 + 0.5^2) / 2) = 0.9465 > w_max, so a trapezoid through 0.75 rad/s.
  EXPECT_NEAR(YawTurnTimeS(0.5, 0.25, 0.5, kLimits),
              (0.5 + 0.25) / 1.5 + (0.5 - (2 * 0.5625 - 0.0625 - 0.25) / 3.0) / 0.75, 1e-12);
  // A turn in place of three thirds (the mission's look around) flies nearly as one turn of 2 pi
  // (its waypoints passed at the legs' mean rate, 0.69 rad/s, just below w_max), not as three
  // from rest to rest (9.87 s).
  const Pose a(Eigen::Vector3d(1, 2, 1), 0.0);
  Path around;
  for (int i = 0; i <= 3; ++i) around.waypoints_W.emplace_back(a.position_W, i * 2.0 * M_PI / 3.0);
  const Trajectory turn(a, Eigen::Vector3d::Zero(), around, kLimits);
  EXPECT_NEAR(turn.DurationS(), 2.0 * M_PI / 0.75 + 0.5, 0.01);
  EXPECT_LT(turn.DurationS(), 3.0 * YawTurnTimeS(2.0 * M_PI / 3.0, kLimits) - 0.9);
  // Along a straight line, the yaw spread over two legs passes the middle waypoint turning.
  const Path line = Through({a, Pose({4, 2, 1}, 0.6), Pose({7, 2, 1}, 1.2)});
  const Trajectory along(a, Eigen::Vector3d::Zero(), line, kLimits);
  double middle_s = 0.0;
  while (along.WaypointAt(middle_s) == 1) middle_s += 1e-4;
  const double h = 1e-3;
  const double before = WrapAngle(along.At(middle_s).yaw_rad - along.At(middle_s - h).yaw_rad) / h;
  const double after = WrapAngle(along.At(middle_s + h).yaw_rad - along.At(middle_s).yaw_rad) / h;
  EXPECT_GT(before, 0.1);
  EXPECT_NEAR(before, after, 1e-2);
  EXPECT_NEAR(along.At(middle_s).yaw_rad, 0.6, 1e-3);
  // A reversal passes the waypoint at rest.
  const Trajectory back(a, Eigen::Vector3d::Zero(), Through({a, Pose({4, 2, 1}, 0.6), Pose({7, 2, 1}, 0.0)}), kLimits);
  while (back.WaypointAt(middle_s) == 1) middle_s -= 1e-4;  // the same leg times: no yaw-limited leg
  EXPECT_NEAR(WrapAngle(back.At(middle_s + h).yaw_rad - back.At(middle_s).yaw_rad) / h, 0.0, 2e-3);
}

TEST(Trajectory, ANewPathKeepsTheSpeedItsFirstLegAllows) {
  const Pose a(Eigen::Vector3d(0, 0, 1), 0.0);
  const Eigen::Vector3d moving(1.5, 0.0, 0.0);
  const auto entry = [&](const Eigen::Vector3d& to) {
    return Trajectory(a, moving, Through({a, Pose(to, 0.0)}), kLimits).EntrySpeeds().front();
  };
  EXPECT_NEAR(entry({10, 0, 1}), 1.5, 1e-12);                               // straight on
  EXPECT_NEAR(entry({0, 10, 1}), CornerSpeed(M_PI / 2.0, kLimits), 1e-12);  // a 90 degree turn
  EXPECT_EQ(entry({-10, 0, 1}), 0.0);                                       // back
  EXPECT_LT(entry({0.5, 0, 1}), 1.5);  // too short to stop in from 1.5 m/s (0.94 m): what it can
  const Path ahead = Through({a, Pose({10, 0, 1}, 0.0)});
  EXPECT_LT(Trajectory(a, moving, ahead, kLimits).DurationS(),
            Trajectory(a, Eigen::Vector3d::Zero(), ahead, kLimits).DurationS());
}

TEST(Trajectory, NoLimitIsEverExceededOverRandomPaths) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coordinate(-4.0, 4.0), yaw(-M_PI, M_PI), unit(0.0, 1.0);
  constexpr double h = 1e-3;
  for (int trial = 0; trial < 40; ++trial) {
    Path path;
    Pose at(Eigen::Vector3d(coordinate(rng), coordinate(rng), 1.0), yaw(rng));
    path.waypoints_W.push_back(at);
    for (int i = 0; i < 6; ++i) {
      Eigen::Vector3d next = at.position_W;
      if (unit(rng) > 0.2) next += Eigen::Vector3d(coordinate(rng), coordinate(rng), 0.25 * coordinate(rng)) * 0.5;
      at = Pose(next, unit(rng) > 0.5 ? yaw(rng) : at.yaw_rad);  // some legs turn in place, some keep the yaw
      path.waypoints_W.push_back(at);
    }
    Eigen::Vector3d start_velocity = Eigen::Vector3d::Zero();
    if (trial % 2) start_velocity = Eigen::Vector3d(coordinate(rng), coordinate(rng), 0.0) * 0.3;
    const Trajectory trajectory(path.waypoints_W.front(), start_velocity, path, kLimits);
    ReferenceState before = trajectory.At(0.0);
    double yaw_rate_before = 0.0;
    for (double t = h; t <= trajectory.DurationS(); t += h) {
      const ReferenceState now = trajectory.At(t);
      const double yaw_rate = WrapAngle(now.yaw_rad - before.yaw_rad) / h;
      ASSERT_LE(now.velocity_W.norm(), kLimits.max_speed_mps * (1 + 1e-9)) << "trial " << trial << " t " << t;
      ASSERT_LE(now.accel_W.norm(), kLimits.max_accel_mps2 * (1 + 1e-9)) << "trial " << trial << " t " << t;
      ASSERT_LE((now.accel_W - before.accel_W).norm() / h, kLimits.max_jerk_mps3 * (1 + 1e-6))
          << "trial " << trial << " t " << t;
      ASSERT_LE((now.position_W - before.position_W).norm(), kLimits.max_speed_mps * h * (1 + 1e-6) + 1e-12)
          << "trial " << trial << " t " << t;
      ASSERT_LE(std::abs(yaw_rate), kLimits.max_yaw_rate_radps * (1 + 1e-6)) << "trial " << trial << " t " << t;
      ASSERT_LE(std::abs(yaw_rate - yaw_rate_before) / h, kLimits.max_yaw_accel_radps2 * (1 + 1e-3) + 1e-6)
          << "trial " << trial << " t " << t;
      if (trajectory.WaypointAt(t) == trajectory.WaypointAt(t - h)) {  // within a leg: v = p', a = v'
        ASSERT_LT(((now.position_W - before.position_W) / h - 0.5 * (now.velocity_W + before.velocity_W)).norm(), 1e-6)
            << "trial " << trial << " t " << t;
        // (the acceleration has kinks where the jerk switches: j h / 8 = 5e-4 m/s^2 off there)
        ASSERT_LT(((now.velocity_W - before.velocity_W) / h - 0.5 * (now.accel_W + before.accel_W)).norm(), 1e-3)
            << "trial " << trial << " t " << t;
      }
      before = now;
      yaw_rate_before = yaw_rate;
    }
    const ReferenceState end = trajectory.At(trajectory.DurationS());
    EXPECT_EQ(end.position_W, path.waypoints_W.back().position_W);
    EXPECT_NEAR(YawDistance(end.yaw_rad, path.waypoints_W.back().yaw_rad), 0.0, 1e-9);
    EXPECT_EQ(end.velocity_W, Eigen::Vector3d::Zero());
    EXPECT_EQ(trajectory.WaypointAt(trajectory.DurationS()), path.size());
  }
}

}  // namespace
}  // namespace mavex::multirotor
