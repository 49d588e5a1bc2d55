// The vehicle's time queries and steps, kinematic (the anchor) against dynamic: selectors ask
// SegmentTimeS for every pair of places and PathTimeS for every planned candidate, the mission
// steps the vehicle every frame. Run: build/bin/multirotor_benchmarks [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <random>

#include "../src/dynamic_model.h"
#include "../src/multirotor_model.h"

namespace mavex::multirotor {
namespace {

const VehicleSpecs kSpecs;
const DynamicLimits kLimits;

std::vector<Pose> Places(int n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> c(-10.0, 10.0), yaw(-M_PI, M_PI);
  std::vector<Pose> poses;
  for (int i = 0; i < n; ++i) poses.emplace_back(Eigen::Vector3d(c(rng), c(rng), 1.5), yaw(rng));
  return poses;
}

Path RandomPath(int waypoints) {
  Path path;
  path.waypoints_W = Places(waypoints);
  return path;
}

template <class Model>
void SegmentTime(benchmark::State& state, const Model& model) {
  const std::vector<Pose> poses = Places(256);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.SegmentTime(poses[i % 256], poses[(i * 7 + 3) % 256]));
    ++i;
  }
}
void BM_SegmentTimeKinematic(benchmark::State& state) { SegmentTime(state, MultirotorModel(kSpecs)); }
void BM_SegmentTimeDynamic(benchmark::State& state) { SegmentTime(state, DynamicModel(kLimits, TrackingParams{}, 1)); }
BENCHMARK(BM_SegmentTimeKinematic);
BENCHMARK(BM_SegmentTimeDynamic);

void BM_PathTimeDynamic(benchmark::State& state) {
  const DynamicModel model(kLimits, TrackingParams{}, 1);
  const Path path = RandomPath(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(model.PathTime(path, Eigen::Vector3d(1.0, 0.5, 0.0)));
}
BENCHMARK(BM_PathTimeDynamic)->Arg(2)->Arg(10)->Arg(40);

// One 0.1 s frame step along a long path.
template <class Model>
void Step(benchmark::State& state, Model model) {
  const Path path = RandomPath(400);
  model.Reset(path.waypoints_W.front());
  model.Follow(path);
  for (auto _ : state) {
    if (model.idle()) model.Follow(path);
    benchmark::DoNotOptimize(model.Advance(0.1));
  }
}
void BM_AdvanceKinematic(benchmark::State& state) { Step(state, MultirotorModel(kSpecs)); }
void BM_AdvanceDynamic(benchmark::State& state) {
  Step(state, DynamicModel(kLimits, TrackingParams{1.0, 1.0, 4.0, 0.5, 2.0}, 1));
}
BENCHMARK(BM_AdvanceKinematic);
BENCHMARK(BM_AdvanceDynamic);

}  // namespace
}  // namespace mavex::multirotor

BENCHMARK_MAIN();
