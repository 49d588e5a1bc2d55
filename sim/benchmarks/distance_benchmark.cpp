// Distance to the world's surface, for the judge's collision and clearance checks: Embree point
// queries (what mavex uses) against FCL (OBBRSS BVH of the same triangles, a point as a sphere of
// radius 0). Run: build/bin/sim_benchmarks [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <random>

#include "mavex/sim/loaded_world.h"

namespace mavex::sim {
namespace {

struct Fixture {
  LoadedWorld world;
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<Eigen::Vector3d> points;

  explicit Fixture(const std::string& name) : world(LoadWorld(WorldConfigFor(name))) {
    std::vector<fcl::Vector3d> vertices;
    for (const Eigen::Vector3f& v : world.geometry.mesh.vertices) vertices.push_back(v.cast<double>());
    std::vector<fcl::Triangle> triangles;
    for (const Eigen::Vector3i& t : world.geometry.mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    model->beginModel();
    model->addSubModel(vertices, triangles);
    model->endModel();
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Aabb& b = world.bounds_W;
    for (int i = 0; i < 1000; ++i) {
      points.push_back(b.min_W + Eigen::Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(b.Size()));
    }
  }
  double Fcl(const Eigen::Vector3d& p) const {
    static const auto point = std::make_shared<fcl::Sphered>(0.0);
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::Transform3d at = fcl::Transform3d::Identity();
    at.translation() = p;
    return fcl::distance(model.get(), fcl::Transform3d::Identity(), point.get(), at, request, result);
  }
};

Fixture& Get(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Fixture>> fixtures;
  auto& f = fixtures[name];
  if (!f) f = std::make_unique<Fixture>(name);
  return *f;
}

void BM_EmbreePointQuery(benchmark::State& state, const char* world, double max_distance_m) {
  Fixture& f = Get(world);
  std::size_t i = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(f.world.world->DistanceToSurface(f.points[i++ % f.points.size()], max_distance_m));
}

void BM_FclDistance(benchmark::State& state, const char* world) {
  Fixture& f = Get(world);
  std::size_t i = 0;
  double worst = 0.0;
  for (const Eigen::Vector3d& p : f.points) {  // both agree where both answer
    const double embree = f.world.world->DistanceToSurface(p, 1e9);
    worst = std::max(worst, std::abs(embree - std::max(0.0, f.Fcl(p))));
  }
  state.counters["max_abs_difference_m"] = worst;
  for (auto _ : state) benchmark::DoNotOptimize(f.Fcl(f.points[i++ % f.points.size()]));
}

BENCHMARK_CAPTURE(BM_EmbreePointQuery, apartment_unbounded, "apartment", 1e9);
BENCHMARK_CAPTURE(BM_EmbreePointQuery, apartment_within_1m, "apartment", 1.0);
BENCHMARK_CAPTURE(BM_FclDistance, apartment, "apartment");
BENCHMARK_CAPTURE(BM_EmbreePointQuery, powerplant_unbounded, "powerplant", 1e9);
BENCHMARK_CAPTURE(BM_EmbreePointQuery, powerplant_within_1m, "powerplant", 1.0);
BENCHMARK_CAPTURE(BM_FclDistance, powerplant, "powerplant");

}  // namespace
}  // namespace mavex::sim

BENCHMARK_MAIN();
