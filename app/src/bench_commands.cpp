// mavex bench: sensor, map backends, utilities and orienteering solvers on fixed inputs, side
// by side with their anchors (docs/performance.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>

#include "bench_support.h"
#include "commands.h"
#include "mavex/core/errors.h"
#include "mavex/core/parallel.h"
#include "mavex/core/registry.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "mavex/core/vehicle.h"
#include "mavex/sim/experiment.h"
#include "mavex/sim/ground_truth.h"
#include "mavex/sim/loaded_world.h"

namespace mavex::cli {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

BenchTrajectory MakeBenchTrajectory(const sim::LoadedWorld& loaded, int frames, const std::string& world) {
  constexpr double kRadiusM = 0.3;
  const std::optional<Eigen::Vector3d> free_point = sim::FindFreePoint(*loaded.world, loaded.bounds_W, 0.8);
  if (!free_point) throw RuntimeError("bench: no point with 0.8 m clearance in the bounds of " + world);
  BenchTrajectory trajectory{*free_point, {}};
  for (int i = 0; i < frames; ++i) {
    const double a = 2.0 * M_PI * i / frames;
    trajectory.poses.emplace_back(*free_point + kRadiusM * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0), a);
  }
  return trajectory;
}

Handle<Sensor> BenchCamera(const Registry& registry, const mavex::World& world, int width, int height, int threads,
                           const std::string& renderer) {
  static ConfigSource source{"bench", {}};
  const std::string yaml =
      "{type: depth_camera, width_px: " + std::to_string(width) + ", height_px: " + std::to_string(height) +
      ", hfov_deg: 90, vfov_deg: 60, range_m: 5, threads: " + std::to_string(threads) + ", renderer: " + renderer + "}";
  Context context;
  context.block = "sensor";
  context.world_ptr = &world;
  return registry.Create<Sensor>("depth_camera", ConfigBlock{YAML::Load(yaml), "sensor", &source, {"type"}}, context);
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

namespace {

// Microseconds per query of IsSphereFree (unknown blocked: it may stop at the first voxel that
// is not free) and of SphereState (the worst state: it stops only at an occupied voxel), each the
// best of `passes` passes over the centres.
struct SphereTimes {
  double free_us = 0.0, state_us = 0.0;
  long long free = 0, occupied = 0;
};
SphereTimes TimeSphereQueries(const Map& map, const std::vector<Eigen::Vector3d>& centres, double radius_m,
                              int passes) {
  SphereTimes times;
  times.free_us = times.state_us = std::numeric_limits<double>::infinity();
  const double per_query_us = 1000.0 / static_cast<double>(centres.size());
  for (int pass = 0; pass < passes; ++pass) {
    long long free = 0, occupied = 0;
    auto start = std::chrono::steady_clock::now();
    for (const Eigen::Vector3d& c : centres) free += map.IsSphereFree(c, radius_m, UnknownSpace::kBlocked);
    times.free_us = std::min(times.free_us, MsSince(start) * per_query_us);
    start = std::chrono::steady_clock::now();
    for (const Eigen::Vector3d& c : centres) occupied += map.SphereState(c, radius_m) == VoxelState::kOccupied;
    times.state_us = std::min(times.state_us, MsSince(start) * per_query_us);
    times.free = free;
    times.occupied = occupied;
  }
  return times;
}

}  // namespace

int BenchSensor(const BenchSensorArgs& args) {
  if (args.frames < 1 || args.width_px < 1 || args.height_px < 1)
    throw ConfigError("bench sensor: frames and image size must be >= 1");
  sim::LoadedWorld loaded = sim::LoadWorld(sim::WorldConfigFor(args.world));
  Registry registry;
  registry.LoadFolders(Registry::SearchPath());
  if (!registry.Find(Role::kSensor, "depth_camera"))
    throw PluginLoadError("bench sensor: the depth_camera plugin was not found");

  const BenchTrajectory trajectory = MakeBenchTrajectory(loaded, args.frames, args.world);
  const std::vector<Pose>& poses = trajectory.poses;
  const Eigen::Vector3d& centre = trajectory.centre_W;

  auto run = [&](int threads, const std::string& renderer, double* valid_fraction) {
    const Handle<Sensor> sensor =
        BenchCamera(registry, *loaded.world, args.width_px, args.height_px, threads, renderer);
    for (int i = 0; i < 3; ++i) (void)sensor->Render(poses[i % poses.size()], 0.0);  // warm caches
    std::vector<double> ms;
    std::size_t valid = 0, total = 0;
    for (const Pose& pose : poses) {
      const auto start = std::chrono::steady_clock::now();
      const DepthFrame frame = sensor->Render(pose, 0.0);
      ms.push_back(MsSince(start));
      valid += std::count_if(frame.depth_m.begin(), frame.depth_m.end(), [](float d) { return !std::isnan(d); });
      total += frame.depth_m.size();
    }
    if (valid_fraction) *valid_fraction = static_cast<double>(valid) / total;
    return Median(ms);
  };
  // The judge's per-frame share: face observation along the same trajectory (0.1 m ground truth).
  double judge_ms = 0.0;
  std::int64_t faces_seen = 0, faces_total = 0;
  {
    const sim::GroundTruth truth(*loaded.world, sim::GroundTruthOptions{0.1, loaded.bounds_W, centre});
    const CameraIntrinsics k = CameraIntrinsics::FromHorizontalFov(args.width_px, args.height_px, M_PI / 2.0);
    sim::FaceObserver observer(truth, *loaded.world, sim::CameraModel{k, 0.1, 5.0}, sim::FaceObservationOptions{});
    Eigen::Matrix3d R_BS;
    R_BS << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    std::vector<double> ms;
    for (const Pose& pose : poses) {
      Eigen::Isometry3d X_WS = pose.ToIsometry();
      X_WS.linear() = X_WS.linear() * R_BS;
      const auto start = std::chrono::steady_clock::now();
      observer.Observe(X_WS);
      ms.push_back(MsSince(start));
    }
    judge_ms = Median(ms);
    faces_seen = observer.observed();
    faces_total = observer.total();
  }

  // Each renderer, in the same process; the figures of the one `renderer: auto` picks for this
  // world are also the headline ones.
  const int cores = ThreadsFor(0);
  const std::string chosen = BenchCamera(registry, *loaded.world, args.width_px, args.height_px, 1)->specs().renderer;
  Json renderers;
  double valid_fraction = 0.0;
  for (const char* renderer : {"embree", "raster"}) {
    const double single = run(1, renderer, renderer == chosen ? &valid_fraction : nullptr);
    renderers[renderer] = Json{{"single_thread_ms", single}, {"all_threads_ms", run(cores, renderer, nullptr)}};
  }
  const double single_ms = renderers[chosen]["single_thread_ms"].get<double>();
  const double all_ms = renderers[chosen]["all_threads_ms"].get<double>();
  const double rays = static_cast<double>(args.width_px) * args.height_px;

  Json out;
  out["world"] = loaded.file.name;
  out["width_px"] = args.width_px;
  out["height_px"] = args.height_px;
  out["frames"] = args.frames;
  out["triangles"] = loaded.geometry.mesh.size();
  out["renderer"] = chosen;
  out["renderers"] = renderers;
  out["single_thread"] = Json{{"median_ms", single_ms}};
  out["all_threads"] = Json{{"median_ms", all_ms}, {"threads", cores}};
  out["mrays_per_s"] = rays / (single_ms * 1e-3) / 1e6;
  out["valid_fraction"] = valid_fraction;
  out["face_observation"] = Json{{"median_ms", judge_ms}, {"faces_observed", faces_seen}, {"faces_total", faces_total}};
  if (args.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << std::fixed << std::setprecision(2) << "depth_camera " << args.width_px << "x" << args.height_px
              << " on " << loaded.file.name << " (" << loaded.geometry.mesh.size() << " triangles), " << args.frames
              << " frames\n"
              << "  embree:  1 thread " << renderers["embree"]["single_thread_ms"].get<double>() << " ms, " << cores
              << " threads " << renderers["embree"]["all_threads_ms"].get<double>() << " ms per frame (median)\n"
              << "  raster:  1 thread " << renderers["raster"]["single_thread_ms"].get<double>() << " ms, " << cores
              << " threads " << renderers["raster"]["all_threads_ms"].get<double>() << " ms per frame (median)\n"
              << "  auto (" << chosen << "):\n"
              << "  1 thread:   " << single_ms << " ms per frame (median), " << out["mrays_per_s"].get<double>()
              << " Mrays/s\n"
              << "  " << cores << " threads:  " << all_ms << " ms per frame (median)\n"
              << "  valid pixels: " << 100.0 * valid_fraction << " %\n"
              << "  face observation (judge, 0.1 m): " << judge_ms << " ms per frame (median), " << faces_seen << " of "
              << faces_total << " faces seen\n";
  }
  return 0;
}

int BenchMap(const BenchMapArgs& args) {
  if (args.frames < 1 || args.repeat < 1 || args.queries < 1 || !(args.resolution_m > 0.0) ||
      !(args.query_radius_m > 0.0)) {
    throw ConfigError("bench map: --frames, --repeat, --queries, --resolution and --query-radius must be > 0");
  }
  sim::LoadedWorld loaded = sim::LoadWorld(sim::WorldConfigFor(args.world));
  Registry registry;
  registry.LoadFolders(Registry::SearchPath());
  std::vector<std::string> backends = args.backends;
  if (backends.empty()) {
    for (const char* name : {"octree", "block", "octomap"}) {
      if (registry.Find(Role::kMap, name)) backends.emplace_back(name);
    }
  }
  if (backends.empty()) throw PluginLoadError("bench map: no map plugin found");

  // Render the frames once; every backend integrates the same ones.
  const BenchTrajectory trajectory = MakeBenchTrajectory(loaded, args.frames, args.world);
  const std::vector<Pose>& poses = trajectory.poses;
  const Handle<Sensor> camera = BenchCamera(registry, *loaded.world, 640, 480, 0);
  std::vector<DepthFrame> frames;
  for (const Pose& pose : poses) frames.push_back(camera->Render(pose, 0.0));

  Json out;
  out["world"] = loaded.file.name;
  out["resolution_m"] = args.resolution_m;
  out["frames"] = args.frames;
  out["repeat"] = args.repeat;
  out["backends"] = Json::array();
  // One backend after the other, each over all the frames, `repeat` times into a fresh map; a
  // frame's time is its best over the repeats (the machine's noise only ever adds), then the
  // median over the frames. (Taking the frames in turn across backends was tried: whichever
  // backend followed OctoMap paid about 5 ms a frame for the pages OctoMap's frees had returned
  // to the system, a cost no mission with one map has.)
  struct Run {
    std::string name;
    Handle<Map> map;
    std::vector<double> total, integration, frontier, updated;
    SphereTimes spheres;
  };
  // The planners' queries: spheres anywhere within the camera's range, over known free space,
  // walls and unknown space alike.
  std::vector<Eigen::Vector3d> centres;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> offset(-3.0, 3.0);
  for (int i = 0; i < args.queries; ++i)
    centres.push_back(trajectory.centre_W + Eigen::Vector3d(offset(rng), offset(rng), 0.2 * offset(rng)));
  out["queries"] = args.queries;
  out["query_radius_m"] = args.query_radius_m;
  std::vector<Run> runs;
  for (const std::string& name : backends) {
    static ConfigSource source{"bench", {}};
    Context context;
    context.block = "map";
    const std::string yaml = "{type: " + name + ", resolution_m: " + FormatNumber(args.resolution_m) + "}";
    Run run{name, nullptr, {}, {}, {}, {}, {}};
    const std::size_t n = frames.size();
    run.total.assign(n, std::numeric_limits<double>::infinity());
    run.integration = run.frontier = run.total;
    run.updated.assign(n, 0.0);
    for (int repeat = 0; repeat < args.repeat; ++repeat) {
      run.map.reset();  // first: the next pass reuses its memory instead of faulting in new pages
      run.map = registry.Create<Map>(name, ConfigBlock{YAML::Load(yaml), "map", &source, {"type"}}, context);
      for (std::size_t f = 0; f < n; ++f) {
        const auto start = std::chrono::steady_clock::now();
        const IntegrationStats stats = run.map->Integrate(frames[f]);
        run.total[f] = std::min(run.total[f], MsSince(start));
        run.integration[f] = std::min(run.integration[f], stats.integration_ms);
        run.frontier[f] = std::min(run.frontier[f], stats.frontier_ms);
        run.updated[f] = static_cast<double>(stats.voxels_updated);
      }
    }
    run.spheres = TimeSphereQueries(*run.map, centres, args.query_radius_m, args.repeat);
    runs.push_back(std::move(run));
  }
  double reference_known = -1.0;
  for (const Run& run : runs) {
    const double known = run.map->KnownVolumeM3() / std::pow(args.resolution_m, 3);
    if (reference_known < 0.0) reference_known = known;
    out["backends"].push_back(Json{{"name", run.name},
                                   {"median_ms", Median(run.total)},
                                   {"integration_median_ms", Median(run.integration)},
                                   {"frontier_median_ms", Median(run.frontier)},
                                   {"voxels_updated_median", Median(run.updated)},
                                   {"known_voxels", static_cast<long long>(std::llround(known))},
                                   {"known_voxels_vs_first", reference_known > 0 ? known / reference_known : 0.0},
                                   {"frontier_blocks", run.map->FrontierBlocks().size()},
                                   {"sphere_free_us", run.spheres.free_us},
                                   {"sphere_state_us", run.spheres.state_us},
                                   {"spheres_free", run.spheres.free},
                                   {"spheres_occupied", run.spheres.occupied},
                                   {"memory_bytes", run.map->MemoryBytes()}});
  }
  if (args.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << "map integration on " << loaded.file.name << " at " << FormatNumber(args.resolution_m) << " m, "
            << args.frames << " frames of 640x480 (the same for every backend), best of " << args.repeat
            << " per frame, median over frames\n";
  for (const Json& b : out["backends"]) {
    std::cout << std::fixed << std::setprecision(2) << "  " << std::setw(8) << b["name"].get<std::string>() << ": "
              << b["median_ms"].get<double>() << " ms/frame (integration " << b["integration_median_ms"].get<double>()
              << ", frontiers " << b["frontier_median_ms"].get<double>() << "), " << b["known_voxels"]
              << " known voxels (" << 100.0 * b["known_voxels_vs_first"].get<double>() << " % of the first), "
              << b["frontier_blocks"] << " frontier blocks, " << b["memory_bytes"].get<std::size_t>() / 1024
              << " KiB\n";
  }
  std::cout << "sphere queries, r " << FormatNumber(args.query_radius_m) << " m at " << args.queries
            << " random centres within 3 m (unknown blocked), best of " << args.repeat << " passes\n";
  for (const Json& b : out["backends"]) {
    std::cout << std::fixed << std::setprecision(2) << "  " << std::setw(8) << b["name"].get<std::string>()
              << ": IsSphereFree " << b["sphere_free_us"].get<double>() << " us, SphereState "
              << b["sphere_state_us"].get<double>() << " us per query; " << b["spheres_free"] << " free, "
              << b["spheres_occupied"] << " occupied\n";
  }
  return 0;
}

}  // namespace mavex::cli
