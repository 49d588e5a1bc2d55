#pragma once
// What the bench commands share (bench_commands.cpp, bench_planning_commands.cpp).
#include <Eigen/Core>
#include <chrono>
#include <string>
#include <vector>

#include "mavex/core/registry.h"
#include "mavex/core/sensor.h"
#include "mavex/core/types.h"
#include "mavex/core/world.h"
#include "mavex/sim/loaded_world.h"

namespace mavex::cli {

double MsSince(std::chrono::steady_clock::time_point start);
double Median(std::vector<double> values);

/// The benchmarks' fixed trajectory: circling 0.3 m around a free point near the bounds' centre
/// while the yaw turns once.
struct BenchTrajectory {
  Eigen::Vector3d centre_W;  // the free point circled
  std::vector<Pose> poses;
};
BenchTrajectory MakeBenchTrajectory(const sim::LoadedWorld& loaded, int frames, const std::string& world);

/// The seed-001 apartment camera (640 x 480 unless told, 90 x 60 deg, 5 m) from the registry.
Handle<Sensor> BenchCamera(const Registry& registry, const mavex::World& world, int width, int height, int threads,
                           const std::string& renderer = "auto");

}  // namespace mavex::cli
