// mavex world: a world's geometry, ground truth and start, judged as a run would judge it.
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

#include "commands.h"
#include "mavex/core/errors.h"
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

}  // namespace

int World(const WorldArgs& args) {
  WorldConfig world_config;
  std::optional<ConfigDocument> document;
  std::optional<double> resolution = args.resolution_m;
  std::optional<Eigen::Vector3d> start;
  std::string explorable = args.explorable;
  bool clears_empty_pixels = false;  // the config's map.clear_invalid_to_max_range
  VehicleSpecs defaults;             // the radii a start is checked with: the config's vehicle's, else these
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
    if (!resolution && map_resolution.IsScalar() && YAML::convert<double>::decode(map_resolution, value))
      resolution = value;
    if (explorable.empty()) explorable = host.metrics.explorable;
    const YAML::Node clears = Lookup(Lookup(document->root(), "map"), "clear_invalid_to_max_range");
    clears_empty_pixels =
        clears.IsScalar() && YAML::convert<bool>::decode(clears, clears_empty_pixels) && clears_empty_pixels;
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
  if (!(r > 0.0) || !std::isfinite(r))
    throw ConfigError("--resolution: expected a number > 0, got " + std::to_string(r));

  sim::LoadedWorld loaded = sim::LoadWorld(world_config, document ? &*document : nullptr);
  const sim::WorldGeometry& g = loaded.geometry;
  const bool explicit_start = start.has_value();
  // Default start: a free point near the bounds' centre, far enough from every surface that its
  // voxel (half-diagonal sqrt(3) r / 2) meets none, and at least 0.3 m clear.
  const double clearance_m = std::max(0.3, std::sqrt(3.0) * r);
  if (!start) start = sim::FindFreePoint(*loaded.world, loaded.bounds_W, clearance_m);
  if (!start) {
    throw ConfigError("world: no point of the exploration bounds tried is in free space " + FormatNumber(clearance_m) +
                      " m clear of the world's surfaces (every one is inside a solid or too close to one): nothing "
                      "to explore, or give --start");
  }
  const Eigen::Vector3d start_W = *start;

  const std::string start_key =
      args.start.empty() ? "mission.start: " : "--start: ";  // where an explicit start came from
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
    warnings.push_back("ground truth skipped: " + std::to_string(static_cast<long long>(cells.prod())) + " voxels at " +
                       FormatNumber(r) + " m; use a coarser --resolution");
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
      if (!sim::ExplorableSpaceHolds(truth, *loaded.world, safety_radius)) {
        const std::string problem =
            "the free space the start reaches has no room for a safety sphere of " + FormatNumber(safety_radius) +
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
        warnings.push_back(
            "the flood fill leaks: " + Percent(open.not_enclosed / sampled) +
            " % of the explorable free voxels are not enclosed by the world (an open top, an entrance, walls "
            "only); judge with metrics.explorable: enclosed (--explorable enclosed), or bounds that cut the openings "
            "(outdoors, where the bounds are the limit, this is expected)");
      }
      if (open.open_above / sampled > 0.05 && !clears_empty_pixels) {
        warnings.push_back(
            "open top: " + Percent(open.open_above / sampled) +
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
    s << std::fixed << std::setprecision(2) << "(" << v[0].get<double>() << ", " << v[1].get<double>() << ", "
      << v[2].get<double>() << ")";
    return s.str();
  };
  std::cout << "world        " << loaded.file.name << "  (" << loaded.file.file.string() << ")\n"
            << "bounding box " << vec(out["bounding_box"]["min"]) << " - " << vec(out["bounding_box"]["max"]) << "\n"
            << "triangles    " << g.solid_triangles << " (+" << g.plane_triangles << " of ground planes)\n"
            << "bounds       " << vec(out["bounds"]["min"]) << " - " << vec(out["bounds"]["max"]) << "  ("
            << loaded.bounds_source << ")\n"
            << "start        " << vec(out["start"]) << ", resolution " << FormatNumber(r) << " m\n";
  if (!out["ground_truth"].is_null()) {
    const Json& t = out["ground_truth"];
    std::cout << "grid         " << t["grid"][0] << " x " << t["grid"][1] << " x " << t["grid"][2] << " voxels\n"
              << "GT-occupied  " << t["gt_occupied_voxels"] << " voxels\n"
              << "explorable   " << t["explorable_voxels"] << " voxels, " << std::fixed << std::setprecision(2)
              << t["explorable_volume_m3"].get<double>() << " m^3\n"
              << "surface      " << t["surface_faces"] << " faces\n";
    const Json& o = out["openness"];
    std::cout << "openness     " << std::fixed << std::setprecision(1)
              << 100.0 * o["not_enclosed_fraction"].get<double>() << " % of the explorable free voxels not enclosed, "
              << 100.0 * o["open_above_fraction"].get<double>() << " % under an open top (" << o["sampled_free_voxels"]
              << " sampled)\n"
              << "floor        " << o["floor_m2"].get<double>() << " m^2, ceiling " << o["ceiling_m2"].get<double>()
              << " m^2\n"
              << "suggested    bounds " << vec(o["suggested_bounds"]["min"]) << " - "
              << vec(o["suggested_bounds"]["max"]) << " (the box of the explorable voxels)\n";
  }
  std::cout << "took         ";
  for (const auto& [step, ms] : timings.items())
    std::cout << step << " " << std::fixed << std::setprecision(1) << ms.get<double>() << " ms  ";
  std::cout << "\n";
  for (const std::string& w : warnings) std::cerr << "warning: " << w << "\n";
  return 0;
}

}  // namespace mavex::cli
