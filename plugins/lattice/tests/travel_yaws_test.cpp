// Yaws along a path: the arcs' intersection, travel yaws, and turns spread so no segment slows.
#include "travel_yaws.h"

#include <gtest/gtest.h>

#include <cmath>

namespace mavex::lattice {
namespace {

TEST(IntersectYawArcs, OverlapsAcrossPiDisjointAndFull) {
  const auto expect = [](const YawArc& got, double centre, double half) {
    EXPECT_NEAR(YawDistance(got.centre_rad, centre), 0.0, 1e-12);
    EXPECT_NEAR(got.half_width_rad, half, 1e-12);
  };
  expect(IntersectYawArcs({0.0, 0.5}, {0.8, 0.5}), 0.4, 0.1);
  expect(IntersectYawArcs({3.0, 0.3}, {-3.0, 0.3}), M_PI, 0.3 - (M_PI - 3.0));  // meets across +-pi
  expect(IntersectYawArcs({0.0, 0.2}, {2.0, 0.3}), 0.2, 0.0);                   // apart: a's edge towards b
  expect(IntersectYawArcs({0.0, 0.2}, {-2.0, 0.3}), -0.2, 0.0);
  expect(IntersectYawArcs({1.0, 0.2}, {-2.0, M_PI}), 1.0, 0.2);  // b is every yaw
  expect(IntersectYawArcs({1.0, 4.0}, {-2.0, 0.3}), -2.0, 0.3);
}

TEST(NearestYawIn, InsideKeepsOutsideClampsToTheNearEdge) {
  EXPECT_DOUBLE_EQ(NearestYawIn({0.0, 0.5}, 0.3), 0.3);
  EXPECT_DOUBLE_EQ(NearestYawIn({0.0, 0.5}, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(NearestYawIn({0.0, 0.5}, -2.0), -0.5);
  EXPECT_NEAR(NearestYawIn({3.0, 0.3}, -3.0), -3.0, 1e-12);              // across +-pi (0.28 away), inside
  EXPECT_NEAR(NearestYawIn({3.0, 0.2}, -3.0), 3.2 - 2.0 * M_PI, 1e-12);  // outside: the edge past pi
}

Path Polyline(std::initializer_list<Eigen::Vector3d> points, double start_yaw_rad) {
  Path path;
  for (const Eigen::Vector3d& p : points) path.waypoints_W.emplace_back(p, start_yaw_rad);
  return path;
}

// Total time of a kinematic flight through the waypoints: each segment max(length / v, turn / w).
double FlightS(const Path& path, double v, double w) {
  double t = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const auto& a = path.waypoints_W[i - 1];
    const auto& b = path.waypoints_W[i];
    t += std::max((b.position_W - a.position_W).norm() / v, YawDistance(a.yaw_rad, b.yaw_rad) / w);
  }
  return t;
}

TEST(AssignTravelYaws, FaceAlongEachSegmentThenTheTarget) {
  Path path = Polyline({{0, 0, 1}, {2, 0, 1}, {2, 2, 1}, {2, 2, 2}}, M_PI);
  AssignTravelYaws(path, {2, 5, 2});
  EXPECT_DOUBLE_EQ(path.waypoints_W[0].yaw_rad, M_PI);  // the start keeps its yaw
  EXPECT_DOUBLE_EQ(path.waypoints_W[1].yaw_rad, 0.0);
  EXPECT_DOUBLE_EQ(path.waypoints_W[2].yaw_rad, M_PI / 2);
  EXPECT_DOUBLE_EQ(path.waypoints_W[3].yaw_rad, M_PI / 2);  // faces the target
}

// A vehicle facing back along a 6 m path to a goal that faces back too: facing along the
// segments turns pi at the first and pi at the last (both slowed); spread, the turns fit in the
// segments, so the path takes its length's time.
TEST(AssignTravelYaws, SpreadTurnsSlowNoSegmentWhereThePathIsLongEnough) {
  const double v = 1.5, w = 0.75;
  const auto straight = [] { return Polyline({{0, 0, 1}, {1, 0, 1}, {3, 0, 1}, {5, 0, 1}, {6, 0, 1}}, M_PI); };
  Path along = straight(), spread = straight();
  AssignTravelYaws(along, {-1, 0, 1});
  AssignTravelYaws(spread, {-1, 0, 1}, w / v);
  EXPECT_DOUBLE_EQ(along.waypoints_W[1].yaw_rad, 0.0);
  EXPECT_DOUBLE_EQ(spread.waypoints_W.back().yaw_rad, M_PI);
  EXPECT_NEAR(FlightS(along, v, w), 2.0 * M_PI / w + 4.0 / v, 1e-9);
  EXPECT_NEAR(FlightS(spread, v, w), 6.0 / v, 1e-9);

  // Facing nearly back (3 rad) to a goal facing along an 8 m path: it turns towards the path's
  // direction as fast as the segments allow (0.5 rad a metre) and faces along it once there.
  Path ahead = Polyline({{0, 0, 1}, {1, 0, 1}, {3, 0, 1}, {5, 0, 1}, {8, 0, 1}}, 3.0);
  AssignTravelYaws(ahead, {10, 0, 1}, w / v);
  EXPECT_NEAR(ahead.waypoints_W[1].yaw_rad, 2.5, 1e-12);
  EXPECT_NEAR(ahead.waypoints_W[2].yaw_rad, 1.5, 1e-12);
  EXPECT_NEAR(ahead.waypoints_W[3].yaw_rad, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(ahead.waypoints_W[4].yaw_rad, 0.0);
  EXPECT_NEAR(FlightS(ahead, v, w), 8.0 / v, 1e-9);
  along = Polyline({{0, 0, 1}, {1, 0, 1}, {3, 0, 1}, {5, 0, 1}, {8, 0, 1}}, 3.0);
  AssignTravelYaws(along, {10, 0, 1});
  EXPECT_NEAR(FlightS(along, v, w), 3.0 / w + 7.0 / v, 1e-9);  // the first segment turns 3 rad in 1 m
}

TEST(AssignTravelYaws, ATurnLongerThanThePathPaysForSlowsOnlyTheLastSegment) {
  const double v = 1.5, w = 0.75;
  Path path = Polyline({{0, 0, 1}, {0.5, 0, 1}, {1, 0, 1}}, 0.0);
  AssignTravelYaws(path, {1, -1, 1}, w / v);               // the goal faces -pi/2: 0.5 rad of turn, 1.57 needed
  EXPECT_NEAR(path.waypoints_W[1].yaw_rad, -0.25, 1e-12);  // at the full rate towards it
  EXPECT_DOUBLE_EQ(path.waypoints_W[2].yaw_rad, -M_PI / 2);
  EXPECT_NEAR(FlightS(path, v, w), 0.5 / v + (M_PI / 2 - 0.25) / w, 1e-9);
}

}  // namespace
}  // namespace mavex::lattice
