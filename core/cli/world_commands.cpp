// mavex world and mavex bench sensor: the ground-truth side of mavex (worlds, camera, judge).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <numeric>
#include <random>
#include <iostream>
#include <nlohmann/json.hpp>
#include <thread>

#include "commands.h"
#include "mavex/core/errors.h"
#include "mavex/core/experiment.h"
#include "mavex/core/registry.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "mavex/core/vehicle.h"
#include "mavex/sim/ground_truth.h"
#include "mavex/sim/loaded_world.h"
#include "orienteering.h"  // plugins/lattice: the bench of lattice_coverage's solvers

namespace mavex::cli {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {

// Past this many voxels `mavex world` reports the geometry and leaves the ground truth out.
constexpr double kMaxGroundTruthVoxels = 60e6;

Json Vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }
Json Box(const Aabb& box) { return Json{{"min", Vec(box.min_W)}, {"max", Vec(box.max_W)}}; }

std::string Percent(double fraction) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(1) << 100.0 * fraction;
  return out.str();
}

double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

bool IsWorldFile(const fs::path& file) {
  try {
    const YAML::Node root = YAML::LoadFile(file.string());
    return root.IsMap() && Lookup(root, "format").IsDefined();
  } catch (const YAML::Exception&) {
    return false;  // ReadWorldFile or ConfigDocument reports the problem with its position
  }
}

// A default start: the bounds' centre in x and y, 1 m above their floor.
Eigen::Vector3d DefaultStart(const Aabb& bounds) {
  Eigen::Vector3d start = 0.5 * (bounds.min_W + bounds.max_W);
  start.z() = std::min(bounds.min_W.z() + 1.0, 0.5 * (bounds.min_W.z() + bounds.max_W.z()));
  return start;
}

}  // namespace

int World(const WorldArgs& args) {
  WorldConfig world_config;
  std::optional<ConfigDocument> document;
  std::optional<double> resolution = args.resolution_m;
  std::optional<Eigen::Vector3d> start;
  std::string explorable = args.explorable;
  bool clears_empty_pixels = false;  // the config's map.clear_invalid_to_max_range
  VehicleSpecs defaults;  // the radii a start is checked with: the config's vehicle's, else these
  double body_radius = defaults.body_radius_m, safety_radius = defaults.safety_radius_m;
  if (args.start.size() == 3) start = Eigen::Vector3d(args.start[0], args.start[1], args.start[2]);
  std::error_code ec;
  if (fs::is_regular_file(args.world_or_config, ec) && !IsWorldFile(args.world_or_config)) {
    // An experiment config: its world, start and resolution (plugin blocks are not needed).
    document.emplace(ConfigDocument::Load(args.world_or_config));
    Diagnostics diagnostics = document->problems();
    HostBlocks host = ReadHostBlocks(*document, diagnostics);
    diagnostics.ThrowIfAny();
    if (!host.world) throw ConfigError(args.world_or_config + ": the config has no world block");
    world_config = *host.world;
    if (!resolution) resolution = host.metrics.resolution_m;
    const YAML::Node map_resolution = Lookup(Lookup(document->root(), "map"), "resolution_m");
    double value = 0.0;
    if (!resolution && map_resolution.IsScalar() && YAML::convert<double>::decode(map_resolution, value)) resolution = value;
    if (explorable.empty()) explorable = host.metrics.explorable;
    const YAML::Node clears = Lookup(Lookup(document->root(), "map"), "clear_invalid_to_max_range");
    clears_empty_pixels = clears.IsScalar() && YAML::convert<bool>::decode(clears, clears_empty_pixels) && clears_empty_pixels;
    const YAML::Node vehicle = Lookup(document->root(), "vehicle");
    for (auto [key, value] : {std::pair{"body_radius_m", &body_radius}, std::pair{"safety_radius_m", &safety_radius}}) {
      double number = 0.0;
      const YAML::Node node = Lookup(vehicle, key);
      if (node.IsScalar() && YAML::convert<double>::decode(node, number)) *value = number;
    }
    if (!start && Lookup(document->root(), "mission").IsDefined()) {
      start = Eigen::Vector3d(host.mission.start[0], host.mission.start[1], host.mission.start[2]);
    }
  } else {
    world_config = sim::WorldConfigFor(args.world_or_config);
  }
  world_config.include_optional = world_config.include_optional || args.include_optional;
  const double r = resolution.value_or(0.1);
  if (!(r > 0.0) || !std::isfinite(r)) throw ConfigError("--resolution: expected a number > 0, got " + std::to_string(r));

  sim::LoadedWorld loaded = sim::LoadWorld(world_config, document ? &*document : nullptr);
  const sim::WorldGeometry& g = loaded.geometry;
  const bool explicit_start = start.has_value();
  // Default start: a free point near the bounds' centre, far enough from every surface that its
  // voxel (half-diagonal sqrt(3) r / 2) meets none, and at least 0.3 m clear.
  const double clearance_m = std::max(0.3, std::sqrt(3.0) * r);
  const Eigen::Vector3d start_W = start ? *start
                                        : sim::FindFreePoint(*loaded.world, loaded.bounds_W, clearance_m)
                                              .value_or(DefaultStart(loaded.bounds_W));

  const std::string start_key = args.start.empty() ? "mission.start: " : "--start: ";  // where an explicit start came from
  if (explicit_start) {
    const std::string problem = sim::StartProblem(*loaded.world, loaded.bounds_W, start_W, body_radius);
    if (!problem.empty()) throw ConfigError(start_key + problem);
  }

  Json out;
  out["name"] = loaded.file.name;
  out["file"] = loaded.file.file.string();
  out["bounding_box"] = Box(g.bounding_box_W);
  out["triangles"] = g.solid_triangles;
  out["plane_triangles"] = g.plane_triangles;
  out["degenerate_triangles"] = g.degenerate_triangles;
  out["bounds"] = Box(loaded.bounds_W);
  out["bounds"]["source"] = loaded.bounds_source;
  out["resolution_m"] = r;
  out["start"] = Vec(start_W);
  Json timings{{"read", loaded.read_ms}, {"scene", loaded.scene_ms}};
  std::vector<std::string> warnings = g.warnings;

  const Eigen::Vector3d cells = (loaded.bounds_W.Size() / r).array().ceil();
  if (cells.prod() > kMaxGroundTruthVoxels) {
    warnings.push_back("ground truth skipped: " + std::to_string(static_cast<long long>(cells.prod())) +
                       " voxels at " + FormatNumber(r) + " m; use a coarser --resolution");
    out["ground_truth"] = nullptr;
  } else {
    try {
      const bool enclosed = explorable == "enclosed";
      const sim::GroundTruth truth(*loaded.world, sim::GroundTruthOptions{r, loaded.bounds_W, start_W, enclosed});
      out["ground_truth"] = Json{{"grid", Json::array({truth.dims().x(), truth.dims().y(), truth.dims().z()})},
                                 {"explorable_set", enclosed ? "enclosed" : "flood_fill"},
                                 {"gt_occupied_voxels", truth.occupied_voxels()},
                                 {"explorable_voxels", truth.explorable_voxels()},
                                 {"explorable_volume_m3", truth.explorable_volume_m3()},
                                 {"surface_faces", truth.faces().size()}};
      timings["occupied"] = truth.timings().occupied_ms;
      timings["explorable"] = truth.timings().explorable_ms;
      timings["faces"] = truth.timings().faces_ms;
      warnings.insert(warnings.end(), truth.warnings().begin(), truth.warnings().end());
      if (!sim::ExplorableSpaceHolds(truth, *loaded.world, safety_radius)) {
        const std::string problem = "the free space the start reaches has no room for a safety sphere of " + FormatNumber(safety_radius) +
                                    " m (vehicle.safety_radius_m): the start is inside a solid or a small sealed pocket";
        if (explicit_start) throw ConfigError(start_key + problem);
        warnings.push_back(problem + " (the default start; give --start)");
      }
      const auto openness_start = std::chrono::steady_clock::now();
      const sim::Openness open = sim::MeasureOpenness(truth, *loaded.world);
      timings["openness"] = MsSince(openness_start);
      const double sampled = std::max<std::int64_t>(1, open.sampled);
      out["openness"] = Json{{"sampled_free_voxels", open.sampled},
                             {"not_enclosed_fraction", open.not_enclosed / sampled},
                             {"open_above_fraction", open.open_above / sampled},
                             {"floor_m2", open.floor_m2},
                             {"ceiling_m2", open.ceiling_m2},
                             {"suggested_bounds", Box(open.explorable_box_W)}};
      if (enclosed) out["openness"]["open_voxels"] = truth.open_voxels();
      if (!enclosed && open.not_enclosed / sampled > 0.05) {
        warnings.push_back("the flood fill leaks: " + Percent(open.not_enclosed / sampled) +
                           " % of the explorable free voxels are not enclosed by the world (an open top, an entrance, walls "
                           "only); judge with metrics.explorable: enclosed (--explorable enclosed), or bounds that cut the openings "
                           "(outdoors, where the bounds are the limit, this is expected)");
      }
      if (open.open_above / sampled > 0.05 && !clears_empty_pixels) {
        warnings.push_back("open top: " + Percent(open.open_above / sampled) +
                           " % of the explorable free voxels are under no surface; their voxels near the top never clear "
                           "unless the map sets clear_invalid_to_max_range (DESIGN §7)");
      }

    } catch (const ConfigError& e) {
      if (explicit_start) throw;
      warnings.push_back(std::string("ground truth skipped: ") + e.what() + " (the default start; give --start)");
      out["ground_truth"] = nullptr;
    }
  }
  out["timings_ms"] = timings;
  out["warnings"] = warnings;

  if (args.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  auto vec = [](const Json& v) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(2) << "(" << v[0].get<double>() << ", " << v[1].get<double>() << ", " << v[2].get<double>() << ")";
    return s.str();
  };
  std::cout << "world        " << loaded.file.name << "  (" << loaded.file.file.string() << ")\n"
            << "bounding box " << vec(out["bounding_box"]["min"]) << " - " << vec(out["bounding_box"]["max"]) << "\n"
            << "triangles    " << g.solid_triangles << " (+" << g.plane_triangles << " of ground planes)\n"
            << "bounds       " << vec(out["bounds"]["min"]) << " - " << vec(out["bounds"]["max"]) << "  (" << loaded.bounds_source << ")\n"
            << "start        " << vec(out["start"]) << ", resolution " << FormatNumber(r) << " m\n";
  if (!out["ground_truth"].is_null()) {
    const Json& t = out["ground_truth"];
    std::cout << "grid         " << t["grid"][0] << " x " << t["grid"][1] << " x " << t["grid"][2] << " voxels\n"
              << "GT-occupied  " << t["gt_occupied_voxels"] << " voxels\n"
              << "explorable   " << t["explorable_voxels"] << " voxels, " << std::fixed << std::setprecision(2)
              << t["explorable_volume_m3"].get<double>() << " m^3\n"
              << "surface      " << t["surface_faces"] << " faces\n";
    const Json& o = out["openness"];
    std::cout << "openness     " << std::fixed << std::setprecision(1) << 100.0 * o["not_enclosed_fraction"].get<double>()
              << " % of the explorable free voxels not enclosed, " << 100.0 * o["open_above_fraction"].get<double>()
              << " % under an open top (" << o["sampled_free_voxels"] << " sampled)\n"
              << "floor        " << o["floor_m2"].get<double>() << " m^2, ceiling " << o["ceiling_m2"].get<double>() << " m^2\n"
              << "suggested    bounds " << vec(o["suggested_bounds"]["min"]) << " - " << vec(o["suggested_bounds"]["max"])
              << " (the box of the explorable voxels)\n";
  }
  std::cout << "took         ";
  for (const auto& [step, ms] : timings.items()) std::cout << step << " " << std::fixed << std::setprecision(1) << ms.get<double>() << " ms  ";
  std::cout << "\n";
  for (const std::string& w : warnings) std::cerr << "warning: " << w << "\n";
  return 0;
}

namespace {

// The benchmarks' fixed trajectory: circling 0.3 m around a free point near the bounds' centre
// while the yaw turns once.
struct BenchTrajectory {
  Eigen::Vector3d centre_W;  // the free point circled
  std::vector<Pose> poses;
};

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

// The seed-001 apartment camera (640 x 480, 90 x 60 deg, 5 m) from the registry.
Handle<Sensor> BenchCamera(const Registry& registry, const mavex::World& world, int width, int height, int threads) {
  static ConfigSource source{"bench", {}};
  const std::string yaml = "{type: depth_camera, width_px: " + std::to_string(width) + ", height_px: " + std::to_string(height) +
                           ", hfov_deg: 90, vfov_deg: 60, range_m: 5, threads: " + std::to_string(threads) + "}";
  Context context;
  context.block = "sensor";
  context.world_ptr = &world;
  return registry.Create<Sensor>("depth_camera", ConfigBlock{YAML::Load(yaml), "sensor", &source, {"type"}}, context);
}

// Microseconds per query of IsSphereFree (unknown blocked: it may stop at the first voxel that
// is not free) and of SphereState (the worst state: it stops only at an occupied voxel), each the
// best of `passes` passes over the centres.
struct SphereTimes {
  double free_us = 0.0, state_us = 0.0;
  long long free = 0, occupied = 0;
};
SphereTimes TimeSphereQueries(const Map& map, const std::vector<Eigen::Vector3d>& centres, double radius_m, int passes) {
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

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

}  // namespace

int BenchSensor(const BenchSensorArgs& args) {
  if (args.frames < 1 || args.width_px < 1 || args.height_px < 1) throw ConfigError("bench sensor: frames and image size must be >= 1");
  sim::LoadedWorld loaded = sim::LoadWorld(sim::WorldConfigFor(args.world));
  Registry registry;
  registry.LoadFolders(Registry::SearchPath());
  if (!registry.Find(Role::kSensor, "depth_camera")) throw PluginLoadError("bench sensor: the depth_camera plugin was not found");

  const BenchTrajectory trajectory = MakeBenchTrajectory(loaded, args.frames, args.world);
  const std::vector<Pose>& poses = trajectory.poses;
  const Eigen::Vector3d& centre = trajectory.centre_W;

  auto run = [&](int threads, double* valid_fraction) {
    const Handle<Sensor> sensor = BenchCamera(registry, *loaded.world, args.width_px, args.height_px, threads);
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

  double valid_fraction = 0.0;
  const double single_ms = run(1, &valid_fraction);
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const double all_ms = run(cores, nullptr);
  const double rays = static_cast<double>(args.width_px) * args.height_px;

  Json out;
  out["world"] = loaded.file.name;
  out["width_px"] = args.width_px;
  out["height_px"] = args.height_px;
  out["frames"] = args.frames;
  out["triangles"] = loaded.geometry.mesh.size();
  out["single_thread"] = Json{{"median_ms", single_ms}};
  out["all_threads"] = Json{{"median_ms", all_ms}, {"threads", cores}};
  out["mrays_per_s"] = rays / (single_ms * 1e-3) / 1e6;
  out["valid_fraction"] = valid_fraction;
  out["face_observation"] = Json{{"median_ms", judge_ms}, {"faces_observed", faces_seen}, {"faces_total", faces_total}};
  if (args.json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << std::fixed << std::setprecision(2) << "depth_camera " << args.width_px << "x" << args.height_px << " on "
              << loaded.file.name << " (" << loaded.geometry.mesh.size() << " triangles), " << args.frames << " frames\n"
              << "  1 thread:   " << single_ms << " ms per frame (median), " << out["mrays_per_s"].get<double>() << " Mrays/s\n"
              << "  " << cores << " threads:  " << all_ms << " ms per frame (median)\n"
              << "  valid pixels: " << 100.0 * valid_fraction << " %\n"
              << "  face observation (judge, 0.1 m): " << judge_ms << " ms per frame (median), " << faces_seen << " of "
              << faces_total << " faces seen\n";
  }
  return 0;
}

int BenchMap(const BenchMapArgs& args) {
  if (args.frames < 1 || args.repeat < 1 || args.queries < 1 || !(args.resolution_m > 0.0) || !(args.query_radius_m > 0.0)) {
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
  for (int i = 0; i < args.queries; ++i) centres.push_back(trajectory.centre_W + Eigen::Vector3d(offset(rng), offset(rng), 0.2 * offset(rng)));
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
  std::cout << "map integration on " << loaded.file.name << " at " << FormatNumber(args.resolution_m) << " m, " << args.frames
            << " frames of 640x480 (the same for every backend), best of " << args.repeat << " per frame, median over frames\n";
  for (const Json& b : out["backends"]) {
    std::cout << std::fixed << std::setprecision(2) << "  " << std::setw(8) << b["name"].get<std::string>() << ": "
              << b["median_ms"].get<double>() << " ms/frame (integration " << b["integration_median_ms"].get<double>()
              << ", frontiers " << b["frontier_median_ms"].get<double>() << "), " << b["known_voxels"] << " known voxels ("
              << 100.0 * b["known_voxels_vs_first"].get<double>() << " % of the first), " << b["frontier_blocks"]
              << " frontier blocks, " << b["memory_bytes"].get<std::size_t>() / 1024 << " KiB\n";
  }
  std::cout << "sphere queries, r " << FormatNumber(args.query_radius_m) << " m at " << args.queries
            << " random centres within 3 m (unknown blocked), best of " << args.repeat << " passes\n";
  for (const Json& b : out["backends"]) {
    std::cout << std::fixed << std::setprecision(2) << "  " << std::setw(8) << b["name"].get<std::string>()
              << ": IsSphereFree " << b["sphere_free_us"].get<double>() << " us, SphereState " << b["sphere_state_us"].get<double>()
              << " us per query; " << b["spheres_free"] << " free, " << b["spheres_occupied"] << " occupied\n";
  }
  return 0;
}

}  // namespace mavex::cli

namespace mavex::cli {

int BenchUtility(const BenchUtilityArgs& args) {
  if (args.views < 1 || args.frames < 1 || args.reference_views < 0 || !(args.resolution_m > 0.0)) {
    throw ConfigError("bench utility: --views, --frames and --resolution must be > 0, --reference-views >= 0");
  }
  sim::LoadedWorld loaded = sim::LoadWorld(sim::WorldConfigFor(args.world));
  Registry registry;
  registry.LoadFolders(Registry::SearchPath());
  std::vector<std::string> names = args.utilities;
  if (names.empty()) {
    for (const char* name : {"lattice_info_gain", "zbuffer_coverage", "sparse_entropy"}) {
      if (registry.Find(Role::kUtility, name)) names.emplace_back(name);
    }
  }
  if (names.empty()) throw PluginLoadError("bench utility: no utility plugin found");
  static ConfigSource source{"bench", {}};
  const auto block = [&](const std::string& yaml, const std::string& key) { return ConfigBlock{YAML::Load(yaml), key, &source, {"type"}}; };

  // The map: a recorded one, or the bench trajectory's frames integrated into an octree.
  const BenchTrajectory trajectory = MakeBenchTrajectory(loaded, args.frames, args.world);
  const Handle<Sensor> camera = BenchCamera(registry, *loaded.world, 640, 480, 0);
  Context map_context;
  map_context.block = "map";
  Handle<Map> map = registry.Create<Map>("octree", block("{type: octree, resolution_m: " + FormatNumber(args.resolution_m) + "}", "map"), map_context);
  if (!args.map_file.empty()) {
    map->Load(args.map_file);
  } else {
    for (const Pose& pose : trajectory.poses) map->Integrate(camera->Render(pose, 0.0));
  }

  // The views: lattice-aligned positions (voxel centres in x, y; the trajectory's height) within
  // 3 m of its centre, any yaw, drawn from a fixed seed.
  const double r = args.resolution_m;
  const double z = trajectory.centre_W.z();
  std::vector<Pose> views;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> offset(-3.0, 3.0), yaw(-M_PI, M_PI);
  while (static_cast<int>(views.size()) < args.views) {
    Eigen::Vector3d p = trajectory.centre_W + Eigen::Vector3d(offset(rng), offset(rng), 0.0);
    p.head<2>() = ((p.head<2>() / r).array().floor() + 0.5) * r;
    p.z() = z;
    if (!loaded.bounds_W.Contains(p)) continue;
    views.emplace_back(p, yaw(rng));
  }

  StderrLogger logger(LogLevel::kWarning);
  Context context;
  context.logger = &logger;
  context.world_ptr = loaded.world.get();
  context.map_ptr = map.get();
  context.sensor_ptr = camera.get();
  context.exploration_bounds_W = loaded.bounds_W;
  context.sampling_min_z_m = z;
  context.sampling_max_z_m = z;
  const std::string height = "fixed_height_m: " + FormatNumber(z);
  struct Scores {
    std::vector<double> values, us;
    double construct_ms = 0.0;
  };
  const auto score = [&](const std::string& name, const std::string& yaml, std::size_t count) {
    context.block = "utilities." + name;
    Scores s;
    const auto start = std::chrono::steady_clock::now();
    const Handle<Utility> utility = registry.Create<Utility>(name, block(yaml, context.block), context);
    s.construct_ms = MsSince(start);
    for (std::size_t i = 0; i < count; ++i) {
      UtilityRequest request;
      request.view_W = views[i];
      const auto t = std::chrono::steady_clock::now();
      s.values.push_back(utility->Evaluate(request).value);
      s.us.push_back(MsSince(t) * 1e3);
    }
    return s;
  };

  Json out;
  out["world"] = loaded.file.name;
  out["resolution_m"] = r;
  out["map"] = args.map_file.empty() ? "bench trajectory, " + std::to_string(args.frames) + " frames" : args.map_file.string();
  out["views"] = args.views;
  out["utilities"] = Json::array();
  for (const std::string& name : names) {
    const bool lattice = name == "lattice_info_gain" || name == "zbuffer_coverage";
    const Scores fast = score(name, "{type: " + name + (lattice ? ", " + height : "") + "}", views.size());
    Json u{{"name", name}, {"median_us", Median(fast.us)}, {"evaluations", fast.us.size()}, {"construct_ms", fast.construct_ms},
           {"mean_value", std::accumulate(fast.values.begin(), fast.values.end(), 0.0) / fast.values.size()}};
    if (lattice && args.reference_views > 0) {
      // The paper's definitions on the same views (Alg. 1: ray marching, where the tables' ray tree
      // differs only where a ray passes a surface's rim; Alg. 2: a z-buffer with true depths):
      // agreement = 1 - sum |I - I_ref| / sum I_ref.
      const std::size_t n = std::min<std::size_t>(views.size(), static_cast<std::size_t>(args.reference_views));
      const Scores ref = score(name, "{type: " + name + ", " + height + ", method: brute_force}", n);
      double diff = 0.0, total = 0.0;
      int equal = 0;
      for (std::size_t i = 0; i < n; ++i) {
        diff += std::abs(fast.values[i] - ref.values[i]);
        total += ref.values[i];
        equal += fast.values[i] == ref.values[i];
      }
      u["agreement"] = total > 0.0 ? 1.0 - diff / total : (diff == 0.0 ? 1.0 : 0.0);
      u["reference_views"] = n;
      u["reference_equal_views"] = equal;
      u["reference_median_us"] = Median(ref.us);
      u["values"] = std::vector<double>(fast.values.begin(), fast.values.begin() + static_cast<std::ptrdiff_t>(n));
      u["reference_values"] = ref.values;
    } else {
      u["agreement"] = nullptr;
    }
    out["utilities"].push_back(u);
  }
  if (args.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << "utilities on " << loaded.file.name << " at " << FormatNumber(r) << " m (" << out["map"].get<std::string>() << "), "
            << args.views << " views, 640x480 camera, 90 x 60 deg, 5 m\n";
  for (const Json& u : out["utilities"]) {
    std::cout << std::fixed << std::setprecision(1) << "  " << std::setw(18) << u["name"].get<std::string>() << ": "
              << u["median_us"].get<double>() << " us per evaluation (median), built or loaded in " << u["construct_ms"].get<double>() << " ms";
    if (!u["agreement"].is_null()) {
      std::cout << std::setprecision(4) << "; agreement with brute force " << u["agreement"].get<double>() << " over "
                << u["reference_views"] << " views (" << u["reference_equal_views"] << " equal; brute force "
                << std::setprecision(0) << u["reference_median_us"].get<double>() << " us)";
    }
    std::cout << "\n";
  }
  return 0;
}

}  // namespace mavex::cli

namespace mavex::cli {

// Recorded orienteering instances: the heuristic (the planner's default, best of 3 timings)
// against CBC from the straight route under a long time limit (its best and its bound).
int BenchOrienteering(const BenchOrienteeringArgs& args) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(args.instances)) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw ConfigError("bench orienteering: no instance (*.json) in " + args.instances.string());
  Json out;
  out["cbc_seconds"] = args.cbc_seconds;
  out["instances"] = Json::array();
  std::vector<double> ratios;
  for (const std::filesystem::path& file : files) {
    std::ifstream in(file);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    lattice::OrienteeringInstance instance;
    try {
      instance = lattice::InstanceFromJson(text, file.string());
    } catch (const std::runtime_error& e) {
      throw ConfigError(e.what());
    }
    lattice::OrienteeringSolution heuristic;
    double heuristic_ms = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
      const auto t = std::chrono::steady_clock::now();
      heuristic = lattice::SolveOrienteeringHeuristic(instance);
      heuristic_ms = std::min(heuristic_ms, MsSince(t));
    }
    lattice::OrienteeringSolution straight;
    straight.route = {0, instance.size() - 1};
    straight.cost = lattice::RouteCost(instance, straight.route);
    const auto t = std::chrono::steady_clock::now();
    const lattice::MipSolution cbc = lattice::SolveOrienteeringMip(instance, straight, lattice::MipOptions{std::numeric_limits<int>::max(), args.cbc_seconds});
    const double cbc_ms = MsSince(t);
    const double ratio = cbc.solution.objective > 0.0 ? heuristic.objective / cbc.solution.objective : 1.0;
    ratios.push_back(ratio);
    out["instances"].push_back(Json{{"name", file.stem().string()}, {"states", instance.size() - 2}, {"budget_s", instance.budget},
                                    {"heuristic_objective", heuristic.objective}, {"heuristic_ms", heuristic_ms},
                                    {"cbc_objective", cbc.solution.objective}, {"cbc_bound", cbc.bound}, {"cbc_ms", cbc_ms},
                                    {"cbc_optimal", cbc.optimal}, {"cbc_nodes", cbc.nodes}, {"heuristic_vs_cbc", ratio}});
  }
  out["median_heuristic_vs_cbc"] = Median(ratios);
  if (args.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << "orienteering instances in " << args.instances.string() << ": the heuristic against CBC (" << FormatNumber(args.cbc_seconds)
            << " s from the straight route)\n";
  for (const Json& i : out["instances"]) {
    std::cout << std::fixed << std::setprecision(1) << "  " << i["name"].get<std::string>() << " (" << i["states"] << " states): heuristic "
              << i["heuristic_objective"].get<double>() << " in " << std::setprecision(3) << i["heuristic_ms"].get<double>() << " ms, CBC "
              << std::setprecision(1) << i["cbc_objective"].get<double>() << " (bound " << i["cbc_bound"].get<double>() << (i["cbc_optimal"].get<bool>() ? ", optimal" : "")
              << ") in " << std::setprecision(0) << i["cbc_ms"].get<double>() << " ms\n";
  }
  std::cout << std::setprecision(3) << "  median heuristic / CBC: " << out["median_heuristic_vs_cbc"].get<double>() << "\n";
  return 0;
}

}  // namespace mavex::cli
