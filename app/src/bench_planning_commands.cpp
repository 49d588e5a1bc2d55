// mavex bench utility and mavex bench orienteering: the planners' building blocks on recorded
// inputs, against brute force and CBC (docs/performance.md).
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
#include <thread>

#include "bench_support.h"
#include "commands.h"
#include "mavex/core/errors.h"
#include "mavex/core/registry.h"
#include "mavex/core/sensor.h"
#include "mavex/core/utility.h"
#include "mavex/core/vehicle.h"
#include "mavex/sim/experiment.h"
#include "mavex/sim/ground_truth.h"
#include "mavex/sim/loaded_world.h"
#include "orienteering.h"  // plugins/lattice: the bench of lattice_coverage's solvers

namespace mavex::cli {
namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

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
  const auto block = [&](const std::string& yaml, const std::string& key) {
    return ConfigBlock{YAML::Load(yaml), key, &source, {"type"}};
  };

  // The map: a recorded one, or the bench trajectory's frames integrated into an octree.
  const BenchTrajectory trajectory = MakeBenchTrajectory(loaded, args.frames, args.world);
  const Handle<Sensor> camera = BenchCamera(registry, *loaded.world, 640, 480, 0);
  Context map_context;
  map_context.block = "map";
  Handle<Map> map = registry.Create<Map>(
      "octree", block("{type: octree, resolution_m: " + FormatNumber(args.resolution_m) + "}", "map"), map_context);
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
  out["map"] =
      args.map_file.empty() ? "bench trajectory, " + std::to_string(args.frames) + " frames" : args.map_file.string();
  out["views"] = args.views;
  out["utilities"] = Json::array();
  for (const std::string& name : names) {
    const bool lattice = name == "lattice_info_gain" || name == "zbuffer_coverage";
    const Scores fast = score(name, "{type: " + name + (lattice ? ", " + height : "") + "}", views.size());
    Json u{{"name", name},
           {"median_us", Median(fast.us)},
           {"evaluations", fast.us.size()},
           {"construct_ms", fast.construct_ms},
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
  std::cout << "utilities on " << loaded.file.name << " at " << FormatNumber(r) << " m ("
            << out["map"].get<std::string>() << "), " << args.views << " views, 640x480 camera, 90 x 60 deg, 5 m\n";
  for (const Json& u : out["utilities"]) {
    std::cout << std::fixed << std::setprecision(1) << "  " << std::setw(18) << u["name"].get<std::string>() << ": "
              << u["median_us"].get<double>() << " us per evaluation (median), built or loaded in "
              << u["construct_ms"].get<double>() << " ms";
    if (!u["agreement"].is_null()) {
      std::cout << std::setprecision(4) << "; agreement with brute force " << u["agreement"].get<double>() << " over "
                << u["reference_views"] << " views (" << u["reference_equal_views"] << " equal; brute force "
                << std::setprecision(0) << u["reference_median_us"].get<double>() << " us)";
    }
    std::cout << "\n";
  }
  return 0;
}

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
    const lattice::MipSolution cbc = lattice::SolveOrienteeringMip(
        instance, straight, lattice::MipOptions{std::numeric_limits<int>::max(), args.cbc_seconds});
    const double cbc_ms = MsSince(t);
    const double ratio = cbc.solution.objective > 0.0 ? heuristic.objective / cbc.solution.objective : 1.0;
    ratios.push_back(ratio);
    out["instances"].push_back(Json{{"name", file.stem().string()},
                                    {"states", instance.size() - 2},
                                    {"budget_s", instance.budget},
                                    {"heuristic_objective", heuristic.objective},
                                    {"heuristic_ms", heuristic_ms},
                                    {"cbc_objective", cbc.solution.objective},
                                    {"cbc_bound", cbc.bound},
                                    {"cbc_ms", cbc_ms},
                                    {"cbc_optimal", cbc.optimal},
                                    {"cbc_nodes", cbc.nodes},
                                    {"heuristic_vs_cbc", ratio}});
  }
  out["median_heuristic_vs_cbc"] = Median(ratios);
  if (args.json) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::cout << "orienteering instances in " << args.instances.string() << ": the heuristic against CBC ("
            << FormatNumber(args.cbc_seconds) << " s from the straight route)\n";
  for (const Json& i : out["instances"]) {
    std::cout << std::fixed << std::setprecision(1) << "  " << i["name"].get<std::string>() << " (" << i["states"]
              << " states): heuristic " << i["heuristic_objective"].get<double>() << " in " << std::setprecision(3)
              << i["heuristic_ms"].get<double>() << " ms, CBC " << std::setprecision(1)
              << i["cbc_objective"].get<double>() << " (bound " << i["cbc_bound"].get<double>()
              << (i["cbc_optimal"].get<bool>() ? ", optimal" : "") << ") in " << std::setprecision(0)
              << i["cbc_ms"].get<double>() << " ms\n";
  }
  std::cout << std::setprecision(3) << "  median heuristic / CBC: " << out["median_heuristic_vs_cbc"].get<double>()
            << "\n";
  return 0;
}

}  // namespace mavex::cli
