#include "mavex/sim/loaded_world.h"

#include <chrono>

#include "mavex/core/errors.h"
#include "mavex/sim/catalog.h"

namespace mavex::sim {
namespace fs = std::filesystem;

namespace {
double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

WorldConfig WorldConfigFor(const std::string& name_or_file) {
  WorldConfig config;
  std::error_code ec;
  const bool is_file = fs::is_regular_file(name_or_file, ec) || fs::path(name_or_file).extension() == ".yaml";
  (is_file ? config.file : config.name) = name_or_file;
  return config;
}

LoadedWorld LoadWorld(const WorldConfig& config, const ConfigDocument* document) {
  LoadedWorld loaded;
  auto start = std::chrono::steady_clock::now();
  const fs::path file = !config.file.empty() ? (document ? document->Resolve(config.file) : fs::path(config.file))
                                             : ShippedWorldFile(config.name);
  loaded.file = ReadWorldFile(file);
  loaded.geometry = BuildGeometry(loaded.file, config.include_optional);
  loaded.read_ms = MsSince(start);

  if (config.bounds_m) {
    loaded.bounds_W = Aabb{config.bounds_m->min, config.bounds_m->max};
    loaded.bounds_source = "config";
  } else if (loaded.file.exploration_bounds_W) {
    loaded.bounds_W = *loaded.file.exploration_bounds_W;
    loaded.bounds_source = "world file";
  } else {
    loaded.bounds_W = loaded.geometry.bounding_box_W;
    loaded.bounds_source = "bounding box";
  }
  const Aabb& box = loaded.geometry.bounding_box_W;
  const bool overlaps = (loaded.bounds_W.min_W.array() < box.max_W.array()).all() &&
                        (loaded.bounds_W.max_W.array() > box.min_W.array()).all();
  if (!overlaps) {
    throw ConfigError(file.string() + ": the exploration bounds (" + loaded.bounds_source +
                      ") do not overlap the world's geometry; check world.bounds_m");
  }
  start = std::chrono::steady_clock::now();
  loaded.world = std::make_unique<MeshWorld>(loaded.file.name, loaded.geometry.mesh, box);
  loaded.scene_ms = MsSince(start);
  return loaded;
}

}  // namespace mavex::sim
