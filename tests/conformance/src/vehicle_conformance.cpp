#include "mavex/conformance/vehicle_conformance.h"

#include <cmath>
#include <random>

#include "mavex/core/errors.h"

namespace mavex::conformance {

// A program that links every suite and instantiates only its own role's is no failure.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(VehicleConformance);
namespace {

constexpr double kDt = 0.05;

Path Corner(const Pose& start) {
  Path path;
  path.waypoints_W = {start, Pose(Eigen::Vector3d(3.0, 3.0, 1.0), 0.0),
                      Pose(Eigen::Vector3d(3.0, 4.5, 1.0), M_PI / 2.0), Pose(Eigen::Vector3d(2.0, 4.5, 1.5), M_PI)};
  return path;
}

struct Flight {
  std::vector<VehicleStep> steps;
  bool done = false;
};

// Steps until the path is done, at most `max_steps`.
Flight Fly(Vehicle& vehicle, const Path& path, int max_steps) {
  Flight flight;
  vehicle.Follow(path);
  for (int i = 0; i < max_steps && !flight.done; ++i) {
    flight.steps.push_back(vehicle.Advance(kDt));
    flight.done = flight.steps.back().path_done;
  }
  return flight;
}

// A vehicle that flies through a tracking loop may end a path off its last waypoint by the loop's
// error: it holds the waypoint and settles there.
double Settle(Vehicle& vehicle, const Pose& last, int max_steps = 400) {
  for (int i = 0; i < max_steps && (vehicle.pose().position_W - last.position_W).norm() >= 1e-6; ++i) {
    EXPECT_TRUE(vehicle.Advance(kDt).path_done);
  }
  return (vehicle.pose().position_W - last.position_W).norm();
}

int MaxSteps(const Vehicle& vehicle, const Path& path) {
  return static_cast<int>(std::ceil(vehicle.PathTimeS(path) / kDt)) * 2 +
         10 * static_cast<int>(path.waypoints_W.size()) + 100;
}

}  // namespace

TEST_P(VehicleConformance, ResetPlacesItIdleAndAnIdleVehicleHovers) {
  const Handle<Vehicle> vehicle = Make();
  const Pose start = Scene::Start();
  vehicle->Reset(start);
  EXPECT_EQ(vehicle->pose().position_W, start.position_W);
  EXPECT_EQ(vehicle->pose().yaw_rad, start.yaw_rad);
  EXPECT_TRUE(vehicle->idle());
  const VehicleStep step = vehicle->Advance(kDt);
  EXPECT_TRUE(step.path_done);
  EXPECT_EQ(step.distance_m, 0.0);
  EXPECT_EQ(step.pose_W.position_W, start.position_W);
}

TEST_P(VehicleConformance, FliesAPathToItsLastWaypointWithinItsLimits) {
  const Handle<Vehicle> vehicle = Make();
  const VehicleSpecs& specs = vehicle->specs();
  const Pose start = Scene::Start();
  vehicle->Reset(start);
  const Path path = Corner(start);
  Pose before = start;
  const Flight flight = Fly(*vehicle, path, MaxSteps(*vehicle, path));
  ASSERT_TRUE(flight.done) << "the path was not done after " << flight.steps.size() << " steps of " << kDt << " s";
  double flown_s = 0.0;
  for (const VehicleStep& step : flight.steps) {
    const double moved = (step.pose_W.position_W - before.position_W).norm();
    EXPECT_LE(moved, specs.max_speed_mps * step.elapsed_s * (1.0 + 1e-9) + 1e-9)
        << "faster than max_speed_mps at t " << flown_s;
    EXPECT_LE(YawDistance(before.yaw_rad, step.pose_W.yaw_rad),
              specs.max_yaw_rate_radps * step.elapsed_s * (1.0 + 1e-9) + 1e-9)
        << "turned faster than max_yaw_rate_radps at t " << flown_s;
    EXPECT_GE(step.distance_m, moved - 1e-9) << "the step's distance is shorter than the chord";
    // The mission narrows its path check by it: never negative or NaN, under the planning margin.
    EXPECT_GE(vehicle->tracking_error_m(), 0.0) << "t " << flown_s;
    EXPECT_LT(vehicle->tracking_error_m(), specs.safety_radius_m - specs.body_radius_m) << "t " << flown_s;
    flown_s += step.elapsed_s;
    before = step.pose_W;
  }
  EXPECT_LT(YawDistance(before.yaw_rad, path.waypoints_W.back().yaw_rad), 1e-6);
  EXPECT_TRUE(vehicle->idle());
  // Its own estimate of the flight is no faster than the flight (planners rank goals by it).
  EXPECT_GE(flown_s, vehicle->PathTimeS(path) - 1e-6);
  EXPECT_LT(Settle(*vehicle, path.waypoints_W.back()), 1e-6);
  EXPECT_LT(vehicle->tracking_error_m(), 1e-6) << "settled on its reference";
}

TEST_P(VehicleConformance, SegmentTimeIsAtLeastDistanceOverSpeedAndTurnOverYawRate) {
  const Handle<Vehicle> vehicle = Make();
  const VehicleSpecs& specs = vehicle->specs();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coordinate(0.5, 7.5), yaw(-M_PI, M_PI);
  for (int i = 0; i < 200; ++i) {
    const Pose a(Eigen::Vector3d(coordinate(rng), coordinate(rng) * 0.75, 1.0), yaw(rng));
    const Pose b(Eigen::Vector3d(coordinate(rng), coordinate(rng) * 0.75, 1.5), yaw(rng));
    const double bound = std::max((b.position_W - a.position_W).norm() / specs.max_speed_mps,
                                  YawDistance(a.yaw_rad, b.yaw_rad) / specs.max_yaw_rate_radps);
    EXPECT_GE(vehicle->SegmentTimeS(a, b), bound - 1e-9);
  }
  EXPECT_EQ(vehicle->SegmentTimeS(Scene::Start(), Scene::Start()), 0.0);
}

TEST_P(VehicleConformance, AFollowMidFlightReplacesThePath) {
  const Handle<Vehicle> vehicle = Make();
  vehicle->Reset(Scene::Start());
  const Path first = Corner(Scene::Start());
  vehicle->Follow(first);
  for (int i = 0; i < 10; ++i) (void)vehicle->Advance(kDt);
  Path second;
  second.waypoints_W = {vehicle->pose(), Pose(Eigen::Vector3d(1.0, 2.0, 1.2), -1.0)};
  const Flight flight = Fly(*vehicle, second, MaxSteps(*vehicle, second));
  ASSERT_TRUE(flight.done);
  EXPECT_LT(Settle(*vehicle, second.waypoints_W.back()), 1e-6);
}

TEST_P(VehicleConformance, TheSameInputsFlyTheSameWay) {
  const Handle<Vehicle> a = Make(), b = Make();
  a->Reset(Scene::Start());
  b->Reset(Scene::Start());
  const Path path = Corner(Scene::Start());
  const Flight fa = Fly(*a, path, MaxSteps(*a, path)), fb = Fly(*b, path, MaxSteps(*b, path));
  ASSERT_EQ(fa.steps.size(), fb.steps.size());
  for (std::size_t i = 0; i < fa.steps.size(); ++i) {
    ASSERT_EQ(fa.steps[i].pose_W.position_W, fb.steps[i].pose_W.position_W) << "step " << i;
    ASSERT_EQ(fa.steps[i].pose_W.yaw_rad, fb.steps[i].pose_W.yaw_rad) << "step " << i;
  }
}

// The mission renders the frame of PoseAfter(dt) ahead and uses it only if Advance(dt) lands
// there: a vehicle that predicts must predict that pose bit for bit, and move nothing.
TEST_P(VehicleConformance, PoseAfterIsTheNextStepsPoseAndMovesNothing) {
  const Handle<Vehicle> vehicle = Make();
  vehicle->Reset(Scene::Start());
  const Path path = Corner(Scene::Start());
  vehicle->Follow(path);
  for (int i = 0; i < MaxSteps(*vehicle, path); ++i) {
    const Pose before = vehicle->pose();
    const std::optional<Pose> ahead = vehicle->PoseAfter(kDt);
    EXPECT_EQ(vehicle->pose().position_W, before.position_W);
    EXPECT_EQ(vehicle->pose().yaw_rad, before.yaw_rad);
    const VehicleStep step = vehicle->Advance(kDt);
    if (ahead) {
      ASSERT_EQ(ahead->position_W, step.pose_W.position_W) << "step " << i;
      ASSERT_EQ(ahead->yaw_rad, step.pose_W.yaw_rad) << "step " << i;
    }
    if (step.path_done) break;
  }
  EXPECT_THROW((void)vehicle->PoseAfter(0.0), UsageError);
}

TEST_P(VehicleConformance, RejectsNonFiniteInputs) {
  const Handle<Vehicle> vehicle = Make();
  EXPECT_THROW(vehicle->Reset(Pose(Eigen::Vector3d(NAN, 0, 0), 0)), UsageError);
  vehicle->Reset(Scene::Start());
  Path bad;
  bad.waypoints_W = {Scene::Start(), Pose(Eigen::Vector3d(1, 1, 1), INFINITY)};
  EXPECT_THROW(vehicle->Follow(bad), UsageError);
  EXPECT_THROW((void)vehicle->Advance(0.0), UsageError);
}

}  // namespace mavex::conformance
