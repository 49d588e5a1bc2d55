#pragma once
// A world ready for a run: its file, geometry, Embree scene and exploration bounds.
#include <memory>
#include <optional>
#include <string>

#include "mavex/sim/experiment.h"
#include "mavex/sim/mesh_world.h"
#include "mavex/sim/world_file.h"

namespace mavex::sim {

struct LoadedWorld {
  WorldFile file;
  WorldGeometry geometry;
  std::unique_ptr<MeshWorld> world;
  Aabb bounds_W;              // exploration bounds
  std::string bounds_source;  // "config", "world file" or "bounding box"
  double read_ms = 0.0;       // world file and meshes
  double scene_ms = 0.0;      // Embree BVH
};

/// Loads a world by shipped name or file, with the exploration bounds of the config (else the
/// world file's, else the geometry's bounding box). Throws ConfigError (unknown name, malformed
/// file, bounds outside the world) or RuntimeError (unreadable mesh, empty world).
LoadedWorld LoadWorld(const WorldConfig& config, const ConfigDocument* document = nullptr);

/// "apartment" or "path/to/world.yaml": a file when it names an existing file or ends in .yaml.
WorldConfig WorldConfigFor(const std::string& name_or_file);

}  // namespace mavex::sim
